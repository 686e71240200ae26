"""ccav_ros.shared_subscription: nodes of one process deserialize a message once, and bytes that
are no message of the type are counted and logged while the nodes keep serving."""

from __future__ import annotations

import time

import pytest

from ccav_msgs.msg import AvState
from ccav_ros import shared_subscription
from ccav_ros.qos import STREAM_QOS

TOPIC = "/test/shared_av_states"


@pytest.mark.ros
def test_composed_nodes_share_one_deserialization_and_count_malformed_bytes(
    ros_context, monkeypatch
) -> None:
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    from ccav_ros.diagnostics import DiagnosticCounters

    decoded: list[bytes] = []
    real = shared_subscription.deserialize_message

    def counting(raw: bytes, message_type):
        decoded.append(raw)
        return real(raw, message_type)

    monkeypatch.setattr(shared_subscription, "deserialize_message", counting)
    nodes = [Node(f"shared_{i}", context=ros_context) for i in range(3)]
    received: list[list[AvState]] = [[] for _ in nodes]
    counters = [DiagnosticCounters(node) for node in nodes]
    for node, got, diagnostics in zip(nodes, received, counters):
        shared_subscription.create_shared_subscription(
            node, AvState, TOPIC, got.append, STREAM_QOS, diagnostics
        )
    writer = nodes[0].create_publisher(AvState, TOPIC, STREAM_QOS)
    executor = SingleThreadedExecutor(context=ros_context)
    for node in nodes:
        executor.add_node(node)

    def spin_until(done, timeout_s: float = 10.0) -> None:
        deadline = time.monotonic() + timeout_s
        while not done() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        assert done()

    try:
        deadline = time.monotonic() + 10.0
        while writer.get_subscription_count() < len(nodes) and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        writer.publish(b"\x00\x01\x00\x00\xff")  # a rogue writer's bytes: no AvState
        for k in range(5):
            writer.publish(AvState(av_id=f"av{k}", segment_id=k))
        spin_until(lambda: all(len(got) == 5 for got in received))
        for got in received:
            assert [m.av_id for m in got] == [f"av{k}" for k in range(5)]
        for k in range(5):  # every node got the same object: deserialized once
            assert received[1][k] is received[0][k] and received[2][k] is received[0][k]
        assert len(decoded) - decoded.count(b"\x00\x01\x00\x00\xff") == 5
        for diagnostics in counters:
            assert diagnostics.counts["rejected_malformed_AvState"] == 1
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
