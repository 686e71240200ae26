"""ccav_ros.shared_subscription: the nodes of one process share one subscription of a topic, so a
message is taken and deserialized once; bytes above the type's size bound (dropped by rmw, never
copied into Python) and bytes that are no message of the type are counted and logged while the
nodes keep serving; nodes made after the owner's destruction get a new one."""

from __future__ import annotations

import time

import pytest

from ccav_core.trust.envelope import MessageSizeBounds
from ccav_msgs.msg import AvState
from ccav_ros import shared_subscription
from ccav_ros.qos import STREAM_QOS

TOPIC = "/test/shared_av_states"
ROGUE_BYTES = b"\x00\x01\x00\x00\xff"  # a rogue writer's bytes: no AvState
BOUNDS = MessageSizeBounds(n_segments=10, n_intersections=10, n_bs=1)
OVERSIZED_BYTES = ROGUE_BYTES + bytes(BOUNDS.max_bytes("AvState"))


@pytest.mark.ros
def test_composed_nodes_share_one_subscription_and_count_malformed_bytes(
    ros_context, monkeypatch
) -> None:
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    from ccav_ros import bounded
    from ccav_ros.diagnostics import DiagnosticCounters
    from ccav_ros.security import Security

    decoded: list[bytes] = []
    real = bounded.deserialize_message

    def counting(raw: bytes, message_type):
        decoded.append(raw)
        return real(raw, message_type)

    monkeypatch.setattr(bounded, "deserialize_message", counting)
    screened: list[int] = []  # the sizes of the bytes taken into Python
    real_screen = Security.screen

    def screening(self, raw: bytes, *arguments) -> str | None:
        screened.append(len(raw))
        return real_screen(self, raw, *arguments)

    monkeypatch.setattr(Security, "screen", screening)
    executor = SingleThreadedExecutor(context=ros_context)
    writer_node = Node("shared_writer", context=ros_context)
    writer = writer_node.create_publisher(AvState, TOPIC, STREAM_QOS)
    executor.add_node(writer_node)

    def spin_until(done, timeout_s: float = 10.0) -> None:
        deadline = time.monotonic() + timeout_s
        while not done() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        assert done()

    def composed(prefix: str, count: int):
        nodes = [  # named as the composed controllers, whose parameters Security declares
            Node("cell_controller", namespace=f"/{prefix}_{i}", context=ros_context)
            for i in range(count)
        ]
        received: list[list[AvState]] = [[] for _ in nodes]
        counters = [DiagnosticCounters(node) for node in nodes]
        for node, got, diagnostics in zip(nodes, received, counters):
            security = Security(node, diagnostics, BOUNDS)  # off: the size bound only
            shared_subscription.create_shared_subscription(
                node, AvState, TOPIC, got.append, STREAM_QOS, security
            )
            executor.add_node(node)
        return nodes, received, counters

    try:
        nodes, received, counters = composed("first", 3)
        assert sum(len(list(n.subscriptions)) for n in nodes) == 1
        spin_until(lambda: writer.get_subscription_count() == 1)
        writer.publish(ROGUE_BYTES)
        writer.publish(OVERSIZED_BYTES)
        for k in range(5):
            writer.publish(AvState(av_id=f"av{k}", segment_id=k))
        spin_until(lambda: all(len(got) == 5 for got in received))
        for got in received:
            assert [m.av_id for m in got] == [f"av{k}" for k in range(5)]
        for k in range(5):  # every node got the same object: deserialized once
            assert received[1][k] is received[0][k] and received[2][k] is received[0][k]
        assert decoded.count(ROGUE_BYTES) == 1 and len(decoded) == 6
        assert len(screened) == 6 and len(OVERSIZED_BYTES) not in screened  # never taken
        for diagnostics in counters:
            assert diagnostics.counts["rejected_malformed_AvState"] == 1
            assert diagnostics.counts["rejected_oversized_AvState"] == 1  # never decoded
        for node in nodes:  # the process's nodes go together; new ones share a new subscription
            executor.remove_node(node)
            node.destroy_node()
        nodes, received, _ = composed("second", 2)
        spin_until(lambda: writer.get_subscription_count() == 1)
        writer.publish(AvState(av_id="again"))
        spin_until(lambda: all(len(got) == 1 for got in received))
        assert received[0][0] is received[1][0] and received[0][0].av_id == "again"
        # Once the process is asked to stop, the other nodes' callbacks are skipped.
        asked = []

        def first_asks_to_stop(message: AvState) -> None:
            received[0].append(message)
            asked.append(True)

        monkeypatch.setattr(shared_subscription, "stopping", lambda: bool(asked))
        receivers = shared_subscription._shared[
            next(k for k in shared_subscription._shared if k[2] == TOPIC)
        ][2]
        receivers[0] = (first_asks_to_stop, *receivers[0][1:])
        writer.publish(AvState(av_id="last"))
        spin_until(lambda: len(received[0]) == 2)
        executor.spin_once(timeout_sec=0.2)
        assert received[0][1].av_id == "last" and len(received[1]) == 1
    finally:
        executor.shutdown()
        for node in executor.get_nodes():
            node.destroy_node()
