"""The live Foxglove bridge: the graph's topics on a Foxglove WebSocket server (the `foxglove-sdk`
package), which Foxglove's app opens as it opens foxglove_bridge (Open connection, Foxglove
WebSocket, ws://127.0.0.1:PORT), with the layout of `foxglove/ccav.layout.json`.

Every topic under `topic_prefix` (and each of `extra_topics`) is advertised as a channel with
its ros2msg schema (`bag.message_definition`, what the recordings carry) and the `cdr`
encoding. A topic is subscribed in ROS only while some client subscribes to its channel (no
client: no subscription and no cost), with the QoS its publishers offer
(`recorder_node.matching_qos`: map-like state arrives at once). Its messages are taken raw
(`raw_take`) every `drain_period_s` and sent as they are, never decoded; a message over
`max_message_bytes` is not sent (counted). A message of a signed kind (maps, cell controls,
trip results, AV states, the scenario: ccav_core.trust.envelope) is sent only when it passes
``Security.acceptor`` (with security on: its owner's signature for its topic, fresh; refused
ones counted as rejected_<reason>_<Kind>), so Foxglove never shows a forgery. Each client has a backlog of
`message_backlog_size` messages whose oldest are dropped when it fills (the SDK), so a slow
client never holds the graph back. Read-only: the server offers no client publishing, services
or parameters, and binds loopback unless `host` says otherwise.

Counters on /diagnostics: `foxglove_channels`, `foxglove_subscriptions` (client subscriptions
now), `foxglove_messages_sent`, `foxglove_bytes_sent`, `skipped_oversized`.
"""

from __future__ import annotations

import queue
import sys
from collections.abc import Callable

import foxglove
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node

from ccav_bringup.bag import SCHEMA_ENCODING, message_definition
from ccav_bringup.recorder_node import matching_qos
from ccav_core.trust.envelope import MessageSizeBounds, topic_bs_id
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.interfaces import interface_class
from ccav_ros.parameters import declare
from ccav_ros.raw_take import RawTaker, TakenGroup
from ccav_ros.runtime import run_nodes
from ccav_ros.scenario_param import declare_scenario
from ccav_ros.security import Security

MESSAGE_ENCODING = "cdr"


class _Subscriptions:
    """The foxglove-sdk server's listener: (topic, +1 / -1) per client (un)subscribe, queued
    for the node's thread (the SDK calls it on its own)."""

    def __init__(self) -> None:
        self.changes: queue.SimpleQueue[tuple[str, int]] = queue.SimpleQueue()

    def on_subscribe(self, _client, channel) -> None:
        self.changes.put((channel.topic, 1))

    def on_unsubscribe(self, _client, channel) -> None:
        self.changes.put((channel.topic, -1))


class FoxgloveBridgeNode(Node):
    """Serves the graph's topics to Foxglove on loopback (parameters host, port)."""

    def __init__(self, **node_options) -> None:
        super().__init__("foxglove_bridge", **node_options)
        host = declare(self, "host")
        port = declare(self, "port")
        self._prefix = declare(
            self,
            "topic_prefix",
            check=lambda p: None if p.startswith("/") else "must be an absolute namespace",
        ).rstrip("/")
        self._extra_topics = set(declare(self, "extra_topics"))
        self._depth = declare(self, "queue_depth")
        self._max_bytes = declare(self, "max_message_bytes")
        self._max_batch = declare(self, "max_batch")
        self._diagnostics = DiagnosticCounters(self)
        scenario = declare_scenario(self)  # the size bounds of its messages
        self._security = Security(  # the trust file only: forged messages are not sent
            self, self._diagnostics, MessageSizeBounds.of(scenario.network, len(scenario.bs_xy_m))
        )
        # topic -> the check of its signed kind's bytes (None: not a signed kind)
        self._accepts: dict[str, Callable[[bytes, str], bool] | None] = {}
        self._foxglove_context = foxglove.Context()
        self._listener = _Subscriptions()
        self.server = foxglove.start_server(
            name="ccav",
            host=host,
            port=port,
            context=self._foxglove_context,
            server_listener=self._listener,
            capabilities=[],  # read-only
            supported_encodings=[MESSAGE_ENCODING],
            message_backlog_size=declare(self, "message_backlog_size"),
        )
        self._channels: dict[str, foxglove.Channel] = {}  # topic -> its channel (None: unusable)
        self._types: dict[str, str] = {}
        self._client_count: dict[str, int] = {}  # topic -> client subscriptions now
        self._takers: dict[str, RawTaker] = {}  # topic -> its ROS subscription, while wanted
        self._group = TakenGroup()  # drained by the timer, never one callback a message
        self.create_timer(declare(self, "discovery_period_s"), self._discover)
        self.create_timer(declare(self, "drain_period_s"), self._drain)
        self.get_logger().info(f"Foxglove WebSocket server on ws://{host}:{self.server.port}")
        self._discover()

    @property
    def port(self) -> int:
        return self.server.port

    def _selected(self, topic: str) -> bool:
        return topic in self._extra_topics or topic.startswith(self._prefix + "/")

    def _discover(self) -> None:
        """A channel for every new selected topic that has publishers."""
        for topic, types in self.get_topic_names_and_types():
            if topic in self._channels or not self._selected(topic):
                continue
            if not self.get_publishers_info_by_topic(topic):
                continue
            type_name = types[0]
            try:
                interface_class(type_name)
                schema = foxglove.Schema(
                    name=type_name,
                    encoding=SCHEMA_ENCODING,
                    data=message_definition(type_name).encode(),
                )
            except (ImportError, AttributeError, LookupError, ValueError, OSError) as error:
                self.get_logger().error(f"cannot bridge {topic} ({type_name}): {error}")
                self._channels[topic] = None  # not retried every period
                continue
            self._channels[topic] = foxglove.Channel(
                topic,
                message_encoding=MESSAGE_ENCODING,
                schema=schema,
                context=self._foxglove_context,
            )
            self._types[topic] = type_name
        self._diagnostics.values["foxglove_channels"] = str(
            sum(c is not None for c in self._channels.values())
        )

    def _apply_subscription_changes(self) -> None:
        """Subscribe a topic in ROS at its first client, unsubscribe it after its last."""
        while True:
            try:
                topic, change = self._listener.changes.get_nowait()
            except queue.Empty:
                break
            clients = max(0, self._client_count.get(topic, 0) + change)
            self._client_count[topic] = clients
            if clients and topic not in self._takers and self._channels.get(topic) is not None:
                offered = [p.qos_profile for p in self.get_publishers_info_by_topic(topic)]
                message_type = interface_class(self._types[topic])
                bs_id = topic_bs_id(topic)
                self._accepts[topic] = (
                    self._security.acceptor(message_type, bs_id)
                    if self._security.signer_of(message_type, bs_id)
                    else None
                )
                subscription = self.create_subscription(
                    message_type,
                    topic,
                    lambda _message: None,  # never called: the timer takes the messages
                    matching_qos(offered, self._depth),
                    callback_group=self._group,
                    raw=True,
                    event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False),
                )
                self._takers[topic] = RawTaker(subscription)
            elif not clients and topic in self._takers:
                taker = self._takers.pop(topic)
                self.destroy_subscription(taker.subscription)
                taker.close()
        self._diagnostics.values["foxglove_subscriptions"] = str(sum(self._client_count.values()))

    def _drain(self) -> None:
        """Send every message taken since the last period on its channel, as it is (CDR)."""
        self._apply_subscription_changes()
        for topic, taker in self._takers.items():
            channel, accepts = self._channels[topic], self._accepts[topic]
            for data, source_ns, *_rest in taker.take(self._max_batch):
                if len(data) > self._max_bytes:
                    self._diagnostics.increment("skipped_oversized")
                    continue
                if accepts is not None and not accepts(data, topic):
                    continue
                channel.log(data, log_time=source_ns)
                self._diagnostics.increment("foxglove_messages_sent")
                self._diagnostics.increment("foxglove_bytes_sent", len(data))

    def close(self) -> None:
        self.server.stop()
        for taker in self._takers.values():
            taker.close()


def main() -> None:
    sys.exit(run_nodes([FoxgloveBridgeNode]))
