"""ccav recorder: records every topic under the CCAV namespace to one MCAP file, raw.

Topics are discovered at runtime; each is subscribed with `raw=True` (serialized CDR, never
deserialised), with the QoS its publishers offer (transient local when they all are, so
map-like state published before the recorder started is captured too). Router calls appear
through service introspection (`/ccav/get_route/_service_event`). SIGINT/SIGTERM finalise the
file; a periodic flush bounds what a kill -9 loses to the last `flush_period_s`.

The recorder never overwrites a file: when `output` exists (a recorder restarted by the
launcher after a crash, which leaves the torn file for `ccav bag recover`), it records into
the next split, `<stem>_1.mcap`, `<stem>_2.mcap`, ... (`run_files` lists a run's files).

Throughput: a wake-up of a subscription takes every message ready on it (up to
`max_batch` of them) straight from its reader, rather than one executor callback per message,
and the reader history is `queue_depth` deep. Messages DDS reports lost (the reader history
overflowed before they were taken) are counted as `lost` on /diagnostics and logged.

A message larger than `max_message_bytes` (service events: `max_service_event_bytes`, since a
hostile client's huge request reaches the introspection topic before the router refuses it) is
not recorded: it is counted as `skipped_oversized` on /diagnostics and logged.
"""

from __future__ import annotations

import datetime
import pathlib
import time

from rclpy.duration import Duration
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ccav_bringup.bag import BagWriter, qos_profiles_yaml
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.interfaces import interface_class
from ccav_ros.parameters import declare
from ccav_ros.runtime import main_for

_INFINITE_NS = 9223372036854775807


def _duration_map(duration: Duration) -> dict[str, int]:
    nanoseconds = duration.nanoseconds
    if nanoseconds <= 0 or nanoseconds >= _INFINITE_NS:
        return {"sec": 9223372036, "nsec": 854775807}  # RMW_DURATION_INFINITE, as rosbag2 writes it
    return {"sec": nanoseconds // 1_000_000_000, "nsec": nanoseconds % 1_000_000_000}


def qos_map(qos: QoSProfile) -> dict:
    """One QoS profile as rosbag2 (Jazzy) writes it in offered_qos_profiles."""
    return {
        "history": qos.history.name.lower(),
        "depth": qos.depth,
        "reliability": qos.reliability.name.lower(),
        "durability": qos.durability.name.lower(),
        "deadline": _duration_map(qos.deadline),
        "lifespan": _duration_map(qos.lifespan),
        "liveliness": qos.liveliness.name.lower(),
        "liveliness_lease_duration": _duration_map(qos.liveliness_lease_duration),
        "avoid_ros_namespace_conventions": qos.avoid_ros_namespace_conventions,
    }


def default_bag_path(directory: str) -> pathlib.Path:
    stamp = datetime.datetime.now().strftime("%Y%m%d_%H%M%S")
    return pathlib.Path(directory) / f"ccav_{stamp}.mcap"


def split_path(path: pathlib.Path, index: int) -> pathlib.Path:
    """Split `index` of a recording: 0 is `path` itself, then `<stem>_<index><suffix>`."""
    return path if index == 0 else path.with_name(f"{path.stem}_{index}{path.suffix}")


def run_files(path: pathlib.Path | str) -> list[pathlib.Path]:
    """The files one recording run wrote to `path`: the file, then its splits, in order."""
    path = pathlib.Path(path)
    files = []
    while split_path(path, len(files)).exists():
        files.append(split_path(path, len(files)))
    return files


def free_path(path: pathlib.Path) -> pathlib.Path:
    """`path`, or its first split that does not exist yet."""
    return split_path(path, len(run_files(path)))


class RecorderNode(Node):
    """Discovers and records the CCAV topics."""

    def __init__(self, **node_options) -> None:
        super().__init__("recorder", **node_options)
        output = declare(
            self,
            "output",
            "",
            "MCAP file to write (a split suffix _<n> is added when it exists); "
            '"" = a timestamped file in output_dir',
        )
        directory = declare(
            self,
            "output_dir",
            "bags",
            'directory of the timestamped recordings (when output is "")',
        )
        self._prefix = declare(
            self,
            "topic_prefix",
            "/ccav",
            "topics under this namespace are recorded",
            check=lambda p: None if p.startswith("/") else "must be an absolute namespace",
        )
        self._prefix = self._prefix.rstrip("/")
        self._extra_topics = set(
            declare(
                self,
                "extra_topics",
                ["/diagnostics", "/clock"],
                "topics recorded besides those under topic_prefix",
            )
        )
        discovery_period_s = declare(
            self,
            "discovery_period_s",
            0.25,
            "period of the topic discovery [s]",
            min=1e-3,
            max=3600.0,
        )
        flush_period_s = declare(
            self,
            "flush_period_s",
            1.0,
            "the MCAP file is flushed this often [s]: a crash loses at most this last period",
            min=1e-3,
            max=3600.0,
        )
        self._max_bytes = declare(
            self,
            "max_message_bytes",
            64 * 2**20,
            "larger messages are not recorded (counted as skipped_oversized) [bytes]",
            min=1,
            max=2**31 - 1,
        )
        self._max_event_bytes = declare(
            self,
            "max_service_event_bytes",
            2**20,
            "larger service events (a request or response) are not recorded (counted) [bytes]",
            min=1,
            max=2**31 - 1,
        )
        self._depth = declare(
            self,
            "queue_depth",
            10_000,
            "history depth of each recorded topic's reader (a burst beyond it is lost) [msgs]",
            min=1,
            max=1_000_000,
        )
        self._max_batch = declare(
            self,
            "max_batch",
            10_000,
            "messages taken from one reader per wake-up at most (bounds a callback) [msgs]",
            min=1,
            max=1_000_000,
        )
        self._diagnostics = DiagnosticCounters(self)
        self.path = free_path(pathlib.Path(output) if output else default_bag_path(directory))
        self._writer = BagWriter(self.path)
        self._recorded: dict[str, object] = {}
        self._records: dict[str, object] = {}  # topic -> its record(data, info)
        self._closed = False
        self.create_timer(discovery_period_s, self._discover)
        self.create_timer(flush_period_s, self._writer.flush)
        self.get_logger().info(f"recording {self._prefix}/** to {self.path}")
        self._discover()

    def _selected(self, topic: str) -> bool:
        return topic in self._extra_topics or topic.startswith(self._prefix + "/")

    def _discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self._recorded or not self._selected(topic):
                continue
            publishers = self.get_publishers_info_by_topic(topic)
            if not publishers:
                continue
            type_name = types[0]
            try:
                message_class = interface_class(type_name)
                offered = [p.qos_profile for p in publishers]
                self._writer.add_topic(
                    topic, type_name, qos_profiles_yaml(qos_map(q) for q in offered)
                )
            except (ImportError, AttributeError, LookupError, ValueError) as error:
                self.get_logger().error(f"cannot record {topic} ({type_name}): {error}")
                self._recorded[topic] = None  # do not retry every period
                continue
            qos = QoSProfile(
                history=HistoryPolicy.KEEP_LAST,
                depth=self._depth,
                reliability=(
                    ReliabilityPolicy.RELIABLE
                    if all(q.reliability == ReliabilityPolicy.RELIABLE for q in offered)
                    else ReliabilityPolicy.BEST_EFFORT
                ),
                durability=(
                    DurabilityPolicy.TRANSIENT_LOCAL
                    if all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offered)
                    else DurabilityPolicy.VOLATILE
                ),
            )
            self._recorded[topic] = self.create_subscription(
                message_class,
                topic,
                self._make_callback(topic),
                qos,
                raw=True,
                event_callbacks=SubscriptionEventCallbacks(
                    message_lost=self._make_lost_callback(topic), use_default_callbacks=False
                ),
            )
            self.get_logger().debug(f"recording {topic} [{type_name}]")

    def _make_callback(self, topic: str):
        """The callback of ``topic``: records its message, then every other message ready on
        the subscription (at most ``max_batch`` in all), taken without the executor."""
        write = self._writer.write
        max_bytes = self._max_event_bytes if topic.endswith("/_service_event") else self._max_bytes

        def record(data: bytes, info: dict) -> None:
            if len(data) > max_bytes:
                self._diagnostics.increment("skipped_oversized")
                self.get_logger().warn(
                    f"not recording a {len(data)}-byte message on {topic} (limit {max_bytes})",
                    throttle_duration_sec=5.0,
                )
                return
            received_ns = info.get("received_timestamp") or time.time_ns()
            write(topic, data, received_ns, info.get("source_timestamp") or received_ns)

        def on_message(data: bytes, info: dict) -> None:
            record(data, info)
            self._drain(topic, record, self._max_batch - 1)

        self._records[topic] = record
        return on_message

    def _drain(self, topic: str, record, limit: int) -> None:
        """Record up to ``limit`` messages ready on ``topic``'s subscription (if it has one)."""
        subscription = self._recorded.get(topic)
        if subscription is None:
            return
        handle = subscription.handle
        with handle:
            for _ in range(limit):
                taken = handle.take_message(subscription.msg_type, True)
                if taken is None:
                    break
                record(*taken)

    def _make_lost_callback(self, topic: str):
        def on_lost(status) -> None:
            self._diagnostics.increment("lost", status.total_count_change)
            self.get_logger().warn(
                f"{status.total_count_change} messages on {topic} lost before they were "
                f"recorded ({status.total_count} in all)",
                throttle_duration_sec=5.0,
            )

        return on_lost

    def close(self) -> None:
        """Record what is still queued, then finalise the MCAP file (summary, indexes, footer)."""
        if not self._closed:
            self._closed = True
            for topic, record in self._records.items():  # what arrived but was not taken yet
                self._drain(topic, record, self._depth)
            self._writer.close()
            self.get_logger().info(f"wrote {self._writer.message_count} messages to {self.path}")


main = main_for(RecorderNode)
