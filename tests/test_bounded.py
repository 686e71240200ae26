"""ccav_ros.bounded: a node's own bounded subscriptions (create_bounded_subscription, the rate
map's reports and the fleet's /diagnostics; Security.subscribe, every map consumer, which hands
the callback the bytes too when asked) drop a message above its type's size bound in rmw,
before it is copied into Python, count it as rejected_oversized_<Kind> and keep serving; bytes
that are no message of the type are counted as rejected_malformed_<Kind>; a reentrant callback
group is refused."""

from __future__ import annotations

import time

import pytest
from conftest import Deadline

from ccav_core.trust.envelope import MessageSizeBounds
from ccav_msgs.msg import AvState
from ccav_ros.qos import STREAM_QOS

ROGUE_BYTES = b"\x00\x01\x00\x00\xff"  # a rogue writer's bytes: no AvState
BOUNDS = MessageSizeBounds(n_segments=10, n_intersections=10, n_bs=1)
OVERSIZED_BYTES = ROGUE_BYTES + bytes(BOUNDS.max_bytes("AvState"))


@pytest.mark.ros
def test_bounded_subscriptions_drop_oversized_messages_before_python_and_count_them(
    ros_context, monkeypatch
) -> None:
    from rclpy.callback_groups import ReentrantCallbackGroup
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.serialization import deserialize_message

    from ccav_ros import bounded
    from ccav_ros import security as security_module
    from ccav_ros.diagnostics import DiagnosticCounters
    from ccav_ros.security import Security

    taken: list[int] = []  # the sizes of the bytes copied into Python
    real_decode = bounded.decode

    def decoding(raw: bytes, *arguments):
        taken.append(len(raw))
        return real_decode(raw, *arguments)

    for module in (bounded, security_module):
        monkeypatch.setattr(module, "decode", decoding)
    executor = SingleThreadedExecutor(context=ros_context)
    writer_node = Node("bounded_writer", context=ros_context)
    executor.add_node(writer_node)
    node = Node("cell_controller", namespace="/bounded", context=ros_context)
    diagnostics = DiagnosticCounters(node)
    security = Security(node, diagnostics, BOUNDS)  # off: the size bound only
    executor.add_node(node)
    received: dict[str, list[AvState]] = {"bounded": [], "security": []}
    bounded.create_bounded_subscription(
        node,
        AvState,
        "/test/bounded_av_states",
        received["bounded"].append,
        STREAM_QOS,
        lambda: BOUNDS.max_bytes("AvState"),  # a bound read at each take
        diagnostics,
    )
    raws: list[bytes] = []  # with_bytes: the bytes each message was decoded from

    def on_secured(message: AvState, raw: bytes) -> None:
        received["security"].append(message)
        raws.append(raw)

    security.subscribe(AvState, "/test/secured_av_states", on_secured, STREAM_QOS, with_bytes=True)
    writers = [
        writer_node.create_publisher(AvState, topic, STREAM_QOS)
        for topic in ("/test/bounded_av_states", "/test/secured_av_states")
    ]

    def spin_until(done, timeout_s: float = 10.0) -> None:
        deadline = Deadline(timeout_s, progress=time.process_time)  # while this process works
        while not done() and deadline.open():
            executor.spin_once(timeout_sec=0.05)
        assert done()

    try:
        spin_until(lambda: all(w.get_subscription_count() == 1 for w in writers))
        for writer in writers:
            writer.publish(OVERSIZED_BYTES)
            writer.publish(ROGUE_BYTES)
            for k in range(3):
                writer.publish(AvState(av_id=f"av{k}", segment_id=k))
        spin_until(lambda: all(len(got) == 3 for got in received.values()))
        for got in received.values():
            assert [m.av_id for m in got] == ["av0", "av1", "av2"]
        assert [deserialize_message(r, AvState) for r in raws] == received["security"]
        assert len(taken) == 8 and len(OVERSIZED_BYTES) not in taken  # never copied
        assert diagnostics.counts["rejected_oversized_AvState"] == 2
        assert diagnostics.counts["rejected_malformed_AvState"] == 2
        with pytest.raises(ValueError, match="reentrant"):  # its drain takes into one buffer
            bounded.subscribe_bytes(
                node,
                AvState,
                "/test/reentrant",
                lambda _raw: None,
                STREAM_QOS,
                BOUNDS.max_bytes("AvState"),
                lambda: (diagnostics,),
                callback_group=ReentrantCallbackGroup(),
            )
    finally:
        executor.shutdown()
        for each in (node, writer_node):
            each.destroy_node()
