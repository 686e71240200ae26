"""Counters published as diagnostic_msgs/DiagnosticArray on /diagnostics (signed by the node's
role when its Security has a signing key: ccav_core.trust.status_signature), and the node's
publishing of what it sends (``publish_on``): Fast DDS refuses a write now and then under load
(rmw's "cannot publish data": a reliable writer blocked past its max_blocking_time), which
rclpy raises; the message is then counted as ``error_publish_failed`` and logged, and the node
carries on (its next message, or the same on its next period, goes out). A refused request
(a service call, an action's goal, result or cancel request: ``send``) is counted as
``error_request_failed`` and handled by its caller as a request lost on the way."""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from typing import TypeVar

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy._rclpy_pybind11 import RCLError  # rcl_publish's failure, as rclpy raises it
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.publisher import Publisher

Sent = TypeVar("Sent")
DIAGNOSTICS_TOPIC = "/diagnostics"
DIAGNOSTICS_PERIOD_S = 1.0  # checked this often, published when a counter or value changed,
DIAGNOSTICS_HEARTBEAT_S = 4.0  # and at least this often (diagnostic_aggregator: stale after 5 s)
LOG_THROTTLE_S = 5.0

# (topic, name, level, message, hardware_id, values) -> the values with their signature
StatusSigner = Callable[[str, str, int, str, str, list[tuple[str, str]]], list[tuple[str, str]]]


class DiagnosticCounters:
    """Named counters of one node (accepted, rejected by reason, ...), published periodically;
    keys starting with rejected/error/dropped/lost make the status WARN."""

    def __init__(self, node: Node, hardware_id: str = "") -> None:
        self._node = node
        self._hardware_id = hardware_id
        self.counts: Counter[str] = Counter()
        self.values: dict[str, str] = {}
        self._publisher = node.create_publisher(DiagnosticArray, DIAGNOSTICS_TOPIC, 10)
        self._published: tuple[dict, dict] | None = None
        self._published_ns = 0
        self.signer: StatusSigner | None = None  # set by ccav_ros.security.Security
        node.create_timer(DIAGNOSTICS_PERIOD_S, self._publish_if_due)

    @property
    def node(self) -> Node:
        return self._node

    def _publish_if_due(self) -> None:
        """Publish on change or heartbeat: an idle graph then sends almost nothing."""
        now_ns = self._node.get_clock().now().nanoseconds
        if (
            self._published != (self.counts, self.values)
            or now_ns - self._published_ns >= DIAGNOSTICS_HEARTBEAT_S * 1e9
        ):
            self.publish()

    def increment(self, key: str, by: int = 1) -> None:
        self.counts[key] += by

    def reject(self, error: Exception, what: str, reason: str = "invalid_input") -> None:
        """Count an ignored input as rejected_<reason> (the error's own reason when it has one,
        e.g. ccav_core.trust.validation.InvalidInput) and log it, throttled to one line per 5 s."""
        self.increment(f"rejected_{getattr(error, 'reason', reason)}")
        self._node.get_logger().warn(
            f"ignoring {what}: {error}", throttle_duration_sec=LOG_THROTTLE_S
        )

    def publish_on(self, publisher: Publisher, message) -> bool:
        """``publisher.publish(message)``; False when the write was refused (counted, logged)."""
        try:
            publisher.publish(message)
        except RCLError as error:
            self._refused("error_publish_failed", f"a message on {publisher.topic_name}", error)
            return False
        return True

    def send(
        self, what: str, write: Callable[[], Sent], counter: str = "error_request_failed"
    ) -> Sent | None:
        """``write()``'s value (a request's future, a goal's...), or None when rmw refused the
        write: ``counter`` counts it and it is logged (throttled); the caller treats it as a
        message lost on the way."""
        try:
            return write()
        except RCLError as error:
            self._refused(counter, what, error)
            return None

    def _refused(self, counter: str, what: str, error: RCLError) -> None:
        self.increment(counter)
        self._node.get_logger().error(
            f"{what} not sent: {error}", throttle_duration_sec=LOG_THROTTLE_S
        )

    def publish(self) -> None:
        errors = sum(
            v
            for k, v in self.counts.items()
            if k.startswith(("rejected", "error", "dropped", "lost"))
        )
        level = DiagnosticStatus.WARN if errors else DiagnosticStatus.OK
        name = self._node.get_fully_qualified_name()
        message = f"{errors} rejected, dropped or failed" if errors else "ok"
        values = [(k, str(v)) for k, v in sorted(self.counts.items())]
        values += sorted(self.values.items())
        if self.signer is not None:
            values = self.signer(
                self._publisher.topic_name, name, level[0], message, self._hardware_id, values
            )
        status = DiagnosticStatus(
            level=level,
            name=name,
            message=message,
            hardware_id=self._hardware_id,
            values=[KeyValue(key=k, value=v) for k, v in values],
        )
        array = DiagnosticArray(status=[status])
        now = self._node.get_clock().now()
        array.header.stamp = now.to_msg()
        if not self.publish_on(self._publisher, array):
            return  # sent on the next period
        self._published, self._published_ns = (
            (dict(self.counts), dict(self.values)),
            now.nanoseconds,
        )

    def flush(self, timeout_s: float = 2.0) -> None:
        """Publish now and wait until every subscriber has the message (a node's final counters)."""
        self.publish()
        self._publisher.wait_for_all_acked(Duration(seconds=timeout_s))
