"""A write that Fast DDS refuses under load (rmw's "cannot publish data", raised by rclpy as
RCLError) ends no node: DiagnosticCounters.publish_on counts it and the node carries on; the
fleet's simulation tick, which died of one on its /clock, goes on with the next step."""

from __future__ import annotations

import pytest
from rclpy._rclpy_pybind11 import RCLError
from std_msgs.msg import String

from ccav_ros.diagnostics import DiagnosticCounters

pytestmark = pytest.mark.ros


class RefusingPublisher:
    """A publisher whose writes fail as rmw_fastrtps' do when its history stays full."""

    topic_name = "/ccav/refused"

    def __init__(self, failures: int) -> None:
        self.failures, self.sent = failures, []

    def publish(self, message) -> None:
        if self.failures:
            self.failures -= 1
            raise RCLError("Failed to publish: cannot publish data, at rmw_publish.cpp:66")
        self.sent.append(message)


def test_a_refused_write_is_counted_and_the_next_goes_out(ros_context) -> None:
    from rclpy.node import Node

    node = Node("publish_failures", context=ros_context)
    try:
        counters = DiagnosticCounters(node)
        publisher = RefusingPublisher(failures=2)
        sent = [counters.publish_on(publisher, String(data=str(i))) for i in range(4)]
        assert sent == [False, False, True, True]
        assert [m.data for m in publisher.sent] == ["2", "3"]
        assert counters.counts["error_publish_failed"] == 2
    finally:
        node.destroy_node()


def test_a_refused_diagnostics_message_is_sent_on_the_next_period(ros_context) -> None:
    from rclpy.node import Node

    node = Node("publish_failures_status", context=ros_context)
    try:
        counters = DiagnosticCounters(node)
        refusing = RefusingPublisher(failures=1)
        counters._publisher = refusing
        counters.increment("reports_received")
        counters._publish_if_due()  # refused: nothing recorded as published
        assert not refusing.sent and counters.counts["error_publish_failed"] == 1
        counters._publish_if_due()  # changed since the last one sent: sent now
        (array,) = refusing.sent
        values = {kv.key: kv.value for kv in array.status[0].values}
        assert values["reports_received"] == "1" and values["error_publish_failed"] == "1"
    finally:
        node.destroy_node()
