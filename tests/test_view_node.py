"""The live web view's ROS shell: what the graph publishes reaches a WebSocket viewer."""

from __future__ import annotations

import asyncio
import json
import threading

import pytest
from conftest import SMALL_SCENARIO


def small_view(ros_context, **parameters):
    """A ViewNode on the small scenario, any free port, a 50 ms publish period."""
    from rclpy.parameter import Parameter

    from ccav_bringup.view_node import ViewNode

    values = {"scenario": str(SMALL_SCENARIO), "port": 0, "publish_period_s": 0.05, **parameters}
    return ViewNode(
        context=ros_context,
        parameter_overrides=[Parameter(name, value=value) for name, value in values.items()],
    )


@pytest.mark.ros
def test_view_node_serves_the_graphs_avs_and_cells_and_counts_a_malformed_state(
    ros_context,
) -> None:
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from tornado.websocket import websocket_connect

    from ccav_msgs.msg import AvState, GammaCell, GammaCellMap, SegmentCoverage
    from ccav_ros.qos import MAP_QOS, STREAM_QOS

    view = small_view(ros_context)
    graph = Node("graph", namespace="/ccav", context=ros_context)
    states = graph.create_publisher(AvState, "/ccav/av_states", STREAM_QOS)
    maps = graph.create_publisher(GammaCellMap, "/ccav/cell_maps/gamma_55", MAP_QOS)
    maps.publish(
        GammaCellMap(
            revision=1,
            gamma_mbps=55.0,
            cells=[
                GammaCell(cell_id=0, bs_id=0, segments=[SegmentCoverage(segment_id=0, end_m=100.0)])
            ],
        )
    )
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(view)
    executor.add_node(graph)
    spinning = threading.Thread(target=executor.spin, daemon=True)
    spinning.start()

    def publish(x_m: float) -> None:
        state = AvState(av_id="av_0", segment_id=0, offset_m=50.0, serving_bs_id=0)
        state.pose.position.x = x_m
        states.publish(state)
        states.publish(b"\x00\x01\x00\x00garbage")  # serialized, but not an AvState

    async def until_state(client, predicate) -> dict:
        while (message := await client.read_message()) is not None:
            document = json.loads(message)
            if document["layer"] == "state" and predicate(document):
                return document
        raise AssertionError("the view closed the connection")

    async def run() -> tuple[dict, dict, dict]:
        client = await websocket_connect(f"ws://127.0.0.1:{view.server.port}/ws")
        cells = None
        while cells is None:  # the transient-local map reaches a late-joining view
            document = json.loads(await client.read_message())
            if document["layer"] == "cells" and document["cells"]:
                cells = document
        first = None
        while first is None:  # best effort: publish until the view has it (progress, no clock)
            publish(100.0)
            try:
                first = await asyncio.wait_for(until_state(client, lambda d: d["avs"]), 0.5)
            except TimeoutError:
                continue
        moved = None
        while moved is None:
            publish(200.0)
            try:
                moved = await asyncio.wait_for(
                    until_state(client, lambda d: d["avs"][0]["x_m"] == 200.0), 0.5
                )
            except TimeoutError:
                continue
        client.close()
        while view.server.viewers:  # the view sees it leave
            await asyncio.sleep(0.01)
        await asyncio.sleep(0.2)  # a period or more with no viewer: no AV state is read
        for _ in range(3):  # while nobody watches (best effort: more than once)
            publish(300.0)
        later = await websocket_connect(f"ws://127.0.0.1:{view.server.port}/ws")
        # the next viewer's first state is fresh, read from the states waiting in the reader's
        # history, not the one the last viewer was sent
        again = await asyncio.wait_for(until_state(later, lambda d: True), 30)
        later.close()
        return cells, first, moved, again

    try:
        cells, first, moved, again = asyncio.run(run())
    finally:
        executor.shutdown()
        spinning.join(timeout=10)
        view.close()
        view.destroy_node()
        graph.destroy_node()
    assert len(cells["cells"]) == 1 and cells["cells"][0]["bs_id"] == 0
    assert first["avs"][0]["av_id"] == "av_0" and first["avs"][0]["in_cell"]
    assert moved["avs"][0]["x_m"] == 200.0
    assert again["avs"][0]["x_m"] == 300.0
    assert first["load"] == [] and any("no cell control" in n for n in first["missing"])
    assert view._diagnostics.counts["rejected_malformed_av_state"] >= 1


@pytest.mark.ros
def test_with_security_on_the_view_draws_only_signed_maps(ros_context, tmp_path) -> None:
    """A cell map signed by a rogue key is refused (counted) before it is read, and an unsigned
    rate-map status is not drawn (counted); the genuine map, signed by the rate map's key, is
    drawn."""
    from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from tornado.websocket import websocket_connect

    from ccav_bringup.view_node import STREAM_BEST_EFFORT
    from ccav_core.trust import identities, key_files
    from ccav_msgs.msg import GammaCell, GammaCellMap, SegmentCoverage
    from ccav_ros.message_signing import signed_map_bytes
    from ccav_ros.qos import MAP_QOS

    keys = key_files.provision(tmp_path / "keys", identities.av_ids(1), range(2))
    view = small_view(ros_context, security="on", keys_dir=str(keys))
    graph = Node("graph", namespace="/ccav", context=ros_context)
    topic = "/ccav/cell_maps/gamma_55"
    maps = graph.create_publisher(GammaCellMap, topic, MAP_QOS)

    def cell_map(bs_id: int) -> GammaCellMap:
        cell = GammaCell(cell_id=0, bs_id=bs_id, segments=[SegmentCoverage(segment_id=0)])
        return GammaCellMap(revision=1, gamma_mbps=55.0, cells=[cell])

    ratemap_key = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap"))
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(view)
    executor.add_node(graph)
    statuses = graph.create_publisher(DiagnosticArray, "/diagnostics", STREAM_BEST_EFFORT)
    unsigned = DiagnosticArray(status=[DiagnosticStatus(name="/ccav/ratemap")])

    def status_refused() -> bool:
        return any(
            k.startswith("rejected_") and k.endswith("_DiagnosticStatus") and v
            for k, v in view._diagnostics.counts.items()
        )

    try:
        maps.publish(signed_map_bytes(cell_map(0), topic, "ratemap", Ed25519PrivateKey.generate()))
        for _ in range(2400):  # at most 120 s of spins without the forgeries counted
            if view._diagnostics.counts["rejected_forged_GammaCellMap"] and status_refused():
                break
            statuses.publish(unsigned)  # best effort: until one is taken
            executor.spin_once(timeout_sec=0.05)
        assert view.state.layers()["state"][1].find('"diagnostics":{}') > 0  # not drawn
        maps.publish(signed_map_bytes(cell_map(1), topic, "ratemap", ratemap_key))
        spinning = threading.Thread(target=executor.spin, daemon=True)
        spinning.start()

        async def drawn_cells() -> list:
            client = await websocket_connect(f"ws://127.0.0.1:{view.server.port}/ws")
            while True:
                document = json.loads(await client.read_message())
                if document["layer"] == "cells" and document["cells"]:
                    client.close()
                    return document["cells"]

        cells = asyncio.run(asyncio.wait_for(drawn_cells(), 120))
    finally:
        executor.shutdown()
        view.close()
        view.destroy_node()
        graph.destroy_node()
    assert [c["bs_id"] for c in cells] == [1]
    assert view._diagnostics.counts["rejected_forged_GammaCellMap"] == 1


@pytest.mark.ros
def test_view_node_draws_load_the_rate_maps_status_and_routes_and_refuses_oversized(
    ros_context,
) -> None:
    """Cell controls, the rate map's /diagnostics status and tracked-route feedback, all taken by
    the view's timer (none wakes the executor), reach the page; other nodes' statuses are not
    drawn, and a /diagnostics array above its size bound is refused before decoding, counted."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from tornado.websocket import websocket_connect

    from ccav_bringup.view_node import STREAM_BEST_EFFORT
    from ccav_bringup.view_scene import FEEDBACK_TOPIC
    from ccav_msgs.action import TrackRoute
    from ccav_msgs.msg import CellControl
    from ccav_ros.qos import MAP_QOS
    from ccav_ros.raw_take import TakenGroup

    view = small_view(ros_context)
    assert all(isinstance(s.callback_group, TakenGroup) for s in view.subscriptions)
    graph = Node("graph", namespace="/ccav", context=ros_context)
    controls = graph.create_publisher(CellControl, "/ccav/bs_1/cell_control", MAP_QOS)
    controls.publish(CellControl(bs_id=1, optimal_speed_mps=12.5, max_controllable_avs=7))
    diagnostics = graph.create_publisher(DiagnosticArray, "/diagnostics", STREAM_BEST_EFFORT)
    feedback = graph.create_publisher(
        TrackRoute.Impl.FeedbackMessage, FEEDBACK_TOPIC, STREAM_BEST_EFFORT
    )

    def status(name: str, key: str) -> DiagnosticStatus:
        return DiagnosticStatus(name=name, values=[KeyValue(key=key, value="1")])

    def publish_streams() -> None:
        diagnostics.publish(
            DiagnosticArray(
                status=[
                    status("/ccav/router", "router_only"),
                    status("/ccav/ratemap", "reports_received"),
                ]
            )
        )
        diagnostics.publish(DiagnosticArray(status=[status("/ccav/ratemap", "x" * 2_000_000)]))
        message = TrackRoute.Impl.FeedbackMessage()
        message.goal_id.uuid = list(range(16))
        message.feedback.segment_ids = [0, 1]
        feedback.publish(message)

    async def until(client, layer: str, predicate) -> dict:
        while (message := await client.read_message()) is not None:
            document = json.loads(message)
            if document["layer"] == layer and predicate(document):
                return document
        raise AssertionError("the view closed the connection")

    async def run() -> tuple[dict, dict]:
        client = await websocket_connect(
            f"ws://127.0.0.1:{view.server.port}/ws", max_message_size=2**26
        )
        state = routes = None
        while state is None or routes is None:  # best effort: publish until drawn (no clock)
            publish_streams()
            try:
                state = state or await asyncio.wait_for(
                    until(client, "state", lambda d: d["load"] and d["diagnostics"]), 0.5
                )
                routes = routes or await asyncio.wait_for(
                    until(client, "routes", lambda d: d["routes"]), 0.5
                )
            except TimeoutError:
                continue
        client.close()
        return state, routes

    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(view)
    executor.add_node(graph)
    spinning = threading.Thread(target=executor.spin, daemon=True)
    spinning.start()
    try:
        state, routes = asyncio.run(asyncio.wait_for(run(), 120))
    finally:
        executor.shutdown()
        spinning.join(timeout=10)
        view.close()
        view.destroy_node()
        graph.destroy_node()
    assert [(row["bs_id"], row["v_star_mps"], row["n_max"]) for row in state["load"]] == [
        (1, 12.5, 7)
    ]
    assert state["diagnostics"] == {"reports_received": "1"}
    assert len(routes["routes"]) == 1 and routes["routes"][0]["revisions"][0]["xy_m"]
    assert view._diagnostics.counts["rejected_oversized_DiagnosticArray"] >= 1
