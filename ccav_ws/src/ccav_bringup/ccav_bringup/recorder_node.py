"""ccav recorder: records every topic under the CCAV namespace to one MCAP file, raw.

Topics are discovered at runtime; each is subscribed with `raw=True` (serialized CDR, never
deserialised), with the QoS its publishers offer (transient local when they all are, so
map-like state published before the recorder started is captured too). Router calls appear
through service introspection (`/ccav/get_route/_service_event`). SIGINT/SIGTERM finalise the
file; a periodic flush bounds what a kill -9 loses to the last `flush_period_s`.

The recorder never overwrites a file: when `output` exists (a recorder restarted by the
launcher after a crash, which leaves the torn file for `ccav bag recover`), it records into
the next split, `<stem>_1.mcap`, `<stem>_2.mcap`, ... (`run_files` lists a run's files).

Throughput: the recorded subscriptions are waited on by one waitable, `_Drains` (the
executor never takes their messages one callback at a time), which takes every message ready
on each (up to `max_batch`) through rcl (`raw_take.RawTaker`) into the file, and while
messages keep coming drains again every LINGER_S (for at most MAX_LINGER_S) before it returns
to the executor, whose wake-up costs more than many messages. The reader history is
`queue_depth` (5,000) deep, Fast DDS's default cap of a reader: a deeper one (an unlimited
profile, or 10,000) doubled the recorder's CPU a message at 50,000 msg/s and lost more (same-run
A/B, scripts/bench_recorder.py). `main` gives Fast DDS a reader profile
(config/recorder_fastdds.xml) that acknowledges a writer's heartbeat at once, so the writer frees
its history sooner.

Loss is counted exactly from the writers' sequence numbers: each message carries its
publisher's GID and `publication_sequence_number`, and a writer's sequence jumping from s to
s + k + 1 means k of its messages were never recorded (overwritten in the writer's history, the
reader's, or lost on the wire). They are counted as `lost` on /diagnostics and logged; messages
a writer sent before the recorder's first message of it (before discovery), and its last
ones when it exits before delivering them, are not counted.
What DDS itself reports lost (its message-lost event, which can miss many of these) is counted as
`lost_dds`.

A message larger than `max_message_bytes` (service events: `max_service_event_bytes`, since a
hostile client's huge request reaches the introspection topic before the router refuses it) is
not recorded: it is counted as `skipped_oversized` on /diagnostics and logged.
"""

from __future__ import annotations

import datetime
import functools
import os
import pathlib
import sys
import time
from collections.abc import Callable

from rclpy.duration import Duration
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.subscription import Subscription
from rclpy.waitable import NumberOfEntities, Waitable

from ccav_bringup.bag import BagWriter, qos_profiles_yaml
from ccav_bringup.graph import NODES_FASTDDS_PROFILES, share_file
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.interfaces import interface_class
from ccav_ros.parameters import declare
from ccav_ros.raw_take import RawTaker, TakenGroup
from ccav_ros.runtime import run_nodes

_INFINITE_NS = 9223372036854775807
FASTDDS_PROFILES_VARIABLE = "FASTRTPS_DEFAULT_PROFILES_FILE"  # read by Fast DDS 2.14 at init
FASTDDS_PROFILES_FILE = "config/recorder_fastdds.xml"  # in ccav_bringup's share directory
LINGER_S = 0.001  # a drain that took messages looks again this soon, without the executor,
MAX_LINGER_S = 0.05  # for this long at most (timers and discovery run at most this late)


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


def matching_qos(offered: list[QoSProfile], depth: int) -> QoSProfile:
    """A subscription that every publisher of a topic serves (their offered QoS): reliable and
    transient local only when they all are, so map-like state published earlier arrives too."""
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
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


class _Drains(Waitable):
    """Waits on every recorded subscription (one waitable for all, so a wake-up costs the
    executor one entity check) and runs the drain of each that has data (a drain returns how
    many messages it took)."""

    def __init__(self, callback_group) -> None:
        super().__init__(callback_group)
        self._handles: list = []
        self._entered: list = []
        self._drains: list[Callable[[], int]] = []
        self._indices: list[int] = []
        self._ready: list[Callable[[], int]] = []

    def add(self, subscription: Subscription, drain: Callable[[], int]) -> None:
        self._handles.append(subscription.handle)
        self._drains.append(drain)

    def __enter__(self) -> None:
        self._entered = list(self._handles)  # a topic discovered meanwhile was not entered
        for handle in self._entered:
            handle.__enter__()

    def __exit__(self, *exception) -> None:
        for handle in self._entered:
            handle.__exit__(*exception)

    def add_to_wait_set(self, wait_set) -> None:
        self._indices = [wait_set.add_subscription(handle) for handle in self._entered]

    def is_ready(self, wait_set) -> bool:
        self._ready = [
            drain
            for drain, index in zip(self._drains, self._indices)
            if wait_set.is_ready("subscription", index)
        ]
        return bool(self._ready)

    def take_data(self) -> list[Callable[[], int]]:
        ready, self._ready = self._ready, []
        return ready  # execute takes the messages, all of them at once

    async def execute(self, taken_data: list[Callable[[], int]]) -> None:
        """Drain the ready subscriptions; while messages keep coming, linger (drain every
        subscription again each LINGER_S, for at most MAX_LINGER_S) instead of paying an
        executor wake-up, which costs far more than a message, for every few messages."""
        end = time.monotonic() + MAX_LINGER_S
        taken = sum(drain() for drain in taken_data)
        while taken and time.monotonic() < end:
            time.sleep(LINGER_S)
            taken = sum(drain() for drain in self._drains)

    def get_num_entities(self) -> NumberOfEntities:
        return NumberOfEntities(num_subs=len(self._handles))


class RecorderNode(Node):
    """Discovers and records the CCAV topics."""

    def __init__(self, **node_options) -> None:
        super().__init__("recorder", **node_options)
        output = declare(self, "output")
        directory = declare(self, "output_dir")
        self._prefix = declare(
            self,
            "topic_prefix",
            check=lambda p: None if p.startswith("/") else "must be an absolute namespace",
        )
        self._prefix = self._prefix.rstrip("/")
        self._extra_topics = set(declare(self, "extra_topics"))
        discovery_period_s = declare(self, "discovery_period_s")
        flush_period_s = declare(self, "flush_period_s")
        self._max_bytes = declare(self, "max_message_bytes")
        self._max_event_bytes = declare(self, "max_service_event_bytes")
        self._depth = declare(self, "queue_depth")
        self._max_batch = declare(self, "max_batch")
        self._diagnostics = DiagnosticCounters(self)
        self.path = free_path(pathlib.Path(output) if output else default_bag_path(directory))
        self._writer = BagWriter(self.path)
        self._recorded: dict[str, object] = {}  # topic -> its subscription (None: not recordable)
        self._takers: dict[str, RawTaker] = {}
        self._last_sequence: dict[bytes, int] = {}  # writer GID -> its last recorded sequence
        self._drained_group = TakenGroup()  # _Drains takes their messages
        self._drains = _Drains(self.default_callback_group)
        self.add_waitable(self._drains)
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
            subscription = self.create_subscription(
                message_class,
                topic,
                lambda _message: None,  # never called: the drain takes the messages
                matching_qos(offered, self._depth),
                callback_group=self._drained_group,
                raw=True,
                event_callbacks=SubscriptionEventCallbacks(
                    message_lost=self._make_lost_callback(topic), use_default_callbacks=False
                ),
            )
            self._recorded[topic] = subscription
            self._takers[topic] = RawTaker(subscription)
            self._drains.add(
                subscription,
                functools.partial(self._drain, topic, self._make_record(topic), self._max_batch),
            )
            self.get_logger().debug(f"recording {topic} [{type_name}]")

    def _make_record(self, topic: str) -> Callable[[bytes, int, int], None]:
        """`record(cdr, received_ns, source_ns)` of ``topic``: writes one message, or counts
        and logs it as skipped_oversized."""
        write = self._writer.write
        max_bytes = self._max_event_bytes if topic.endswith("/_service_event") else self._max_bytes

        def record(data: bytes, received_ns: int, source_ns: int) -> None:
            if len(data) > max_bytes:
                self._diagnostics.increment("skipped_oversized")
                self.get_logger().warn(
                    f"not recording a {len(data)}-byte message on {topic} (limit {max_bytes})",
                    throttle_duration_sec=5.0,
                )
                return
            received_ns = received_ns or time.time_ns()
            write(topic, data, received_ns, source_ns or received_ns)

        return record

    def _drain(self, topic: str, record: Callable[[bytes, int, int], None], limit: int) -> int:
        """Record up to ``limit`` messages ready on ``topic``; count the gaps in each writer's
        sequence numbers as lost. Returns how many messages were taken."""
        last_sequence = self._last_sequence
        lost = taken = 0
        for data, source_ns, received_ns, sequence, writer in self._takers[topic].take(limit):
            taken += 1
            previous = last_sequence.get(writer)
            if previous is None or sequence > previous:
                if previous is not None:
                    lost += sequence - previous - 1  # the writer sent these, we never got them
                last_sequence[writer] = sequence
            record(data, received_ns, source_ns)
        if lost:
            self._diagnostics.increment("lost", lost)
            self.get_logger().warn(
                f"{lost} messages on {topic} were never recorded (gaps in their writers' "
                f"sequence numbers; {self._diagnostics.counts['lost']} lost in all)",
                throttle_duration_sec=5.0,
            )
        return taken

    def _make_lost_callback(self, topic: str):
        def on_lost(status) -> None:
            self._diagnostics.increment("lost_dds", status.total_count_change)
            self.get_logger().warn(
                f"DDS reports {status.total_count_change} messages on {topic} lost "
                f"({status.total_count} in all)",
                throttle_duration_sec=5.0,
            )

        return on_lost

    def close(self) -> None:
        """Record what is still queued, then finalise the MCAP file (summary, indexes, footer)."""
        if not self._closed:
            self._closed = True
            for topic, taker in self._takers.items():  # what arrived but was not taken yet
                self._drain(topic, self._make_record(topic), self._depth)
                taker.close()
            self._writer.close()
            counts = self._diagnostics.counts
            self.get_logger().info(
                f"wrote {self._writer.message_count} messages to {self.path}; "
                f"lost={counts['lost']} lost_dds={counts['lost_dds']} "
                f"skipped_oversized={counts['skipped_oversized']}"
            )


def main() -> None:
    """The recorder process: Fast DDS readers that acknowledge heartbeats at once (unless the
    environment names a profiles file of its own other than the nodes' one), then one
    RecorderNode."""
    if os.environ.get(FASTDDS_PROFILES_VARIABLE) in (
        None,
        str(share_file("ccav_bringup", NODES_FASTDDS_PROFILES)),
    ):
        os.environ[FASTDDS_PROFILES_VARIABLE] = str(
            share_file("ccav_bringup", FASTDDS_PROFILES_FILE)
        )
    sys.exit(run_nodes([RecorderNode]))
