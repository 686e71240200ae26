"""The fleet's AV states and simulated clock are signed (docs/security.md): with security on,
every consumer ignores and counts an unsigned, forged or replayed one, and it has no effect:
a cell controller's AV count, the web view's AVs, what the Foxglove bridge sends, the router's
simulated time. (The recorded ones, and the scenario: tests/test_recorded_signatures.py.)"""

from __future__ import annotations

import asyncio
import json
import struct
import threading

import pytest
from conftest import SMALL_SCENARIO, Deadline
from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey

from ccav_core.model.scenario import load_scenario
from ccav_core.trust import identities, key_files

pytestmark = pytest.mark.ros
SCENARIO = load_scenario(str(SMALL_SCENARIO))
AV_STATES = "/ccav/av_states"


def provisioned(tmp_path):
    """A keys directory for the small scenario and the fleet's signing key."""
    keys = key_files.provision(
        tmp_path / "keys", identities.av_ids(2), range(len(SCENARIO.bs_xy_m))
    )
    fleet = key_files.load_signing_key(key_files.signing_key_path(keys, identities.FLEET_ROLE))
    return keys, fleet


def state_bytes(key, av_id: str, segment_id: int, offset_m: float = 10.0) -> bytes:
    """An AvState signed as the fleet with ``key`` for /ccav/av_states."""
    from ccav_msgs.msg import AvState
    from ccav_ros.message_signing import signed_map_bytes

    state = AvState(av_id=av_id, segment_id=segment_id, offset_m=offset_m, serving_bs_id=0)
    x, y = SCENARIO.network.point_at(segment_id, offset_m)
    state.pose.position.x, state.pose.position.y = float(x), float(y)
    return signed_map_bytes(state, AV_STATES, identities.FLEET_ROLE, key)


def unsigned_bytes(av_id: str, segment_id: int) -> bytes:
    from rclpy.serialization import serialize_message

    from ccav_msgs.msg import AvState

    return serialize_message(AvState(av_id=av_id, segment_id=segment_id, offset_m=10.0))


def spin_while(executor, pending, what: str, timeout_s: float = 30.0) -> None:
    """Spin ``executor`` until ``pending()`` is false."""
    deadline = Deadline(timeout_s)
    while deadline.open():
        if not pending():
            return
        executor.spin_once(timeout_sec=0.05)
    raise deadline.expired(what)


def test_a_controller_counts_only_the_fleets_signed_av_states(ros_context, tmp_path) -> None:
    """Genuine states add and move AVs; a forged, an unsigned and a replayed one (an older
    genuine state recorded and sent again) change nothing and are counted."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    from ccav_cell_controller.cell_controller_node import CellControllerNode
    from ccav_core.cctc.association import serving_association
    from ccav_core.cells.model_cells import cells_from_model
    from ccav_msgs.msg import AvState, GammaCellMap
    from ccav_ros.conversions import cell_map_to_msg, gamma_topic
    from ccav_ros.message_signing import signed_map_bytes
    from ccav_ros.qos import MAP_QOS, STREAM_QOS

    keys, fleet = provisioned(tmp_path)
    controller = CellControllerNode(
        context=ros_context,
        namespace="/ccav",
        parameter_overrides=[
            Parameter("scenario", value=str(SMALL_SCENARIO)),
            Parameter("bs_id", value=0),
            Parameter("security", value="on"),
            Parameter("keys_dir", value=str(keys)),
        ],
    )
    graph = Node("graph", namespace="/ccav", context=ros_context)
    cells = cells_from_model(
        SCENARIO.network,
        SCENARIO.radio_model(),
        SCENARIO.bs_xy_m,
        SCENARIO.esm_speeds_mps,
        SCENARIO.gamma_mbps,
        SCENARIO.epsilon,
        SCENARIO.bin_length_m,
        revision=1,
    )
    topic = f"/ccav/{gamma_topic(SCENARIO.gamma_mbps)}"
    ratemap = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap"))
    stamp = graph.get_clock().now().to_msg()
    graph.create_publisher(GammaCellMap, topic, MAP_QOS).publish(
        signed_map_bytes(
            cell_map_to_msg(cells, stamp, SCENARIO.bin_length_m, 0), topic, "ratemap", ratemap
        )
    )
    association = serving_association(SCENARIO.network, cells)
    served = [s for s in range(SCENARIO.network.n_segments) if association.bs_of(s, 10.0) == 0]
    elsewhere = next(
        s for s in range(SCENARIO.network.n_segments) if association.bs_of(s, 10.0) != 0
    )
    states = graph.create_publisher(AvState, AV_STATES, STREAM_QOS)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(controller)
    executor.add_node(graph)
    counts = controller._diagnostics.counts
    try:
        spin_while(executor, lambda: controller._association is None, "the genuine cell map")
        states.publish(state_bytes(fleet, "av_0", served[0]))
        first_of_av_1 = state_bytes(fleet, "av_1", served[1])
        states.publish(first_of_av_1)
        spin_while(executor, lambda: len(controller._av_seen_s) < 2, "two genuine AVs")
        states.publish(state_bytes(fleet, "av_1", elsewhere))  # av_1 leaves BS 0's road
        spin_while(executor, lambda: "av_1" in controller._av_seen_s, "av_1 leaving")
        rogue = Ed25519PrivateKey.generate()
        states.publish(first_of_av_1)  # replayed: it would bring av_1 back
        states.publish(state_bytes(rogue, "av_2", served[2]))  # forged
        states.publish(unsigned_bytes("av_3", served[3]))
        spin_while(executor, lambda: not counts["rejected_unsigned_AvState"], "the unsigned state")
    finally:
        executor.shutdown()
        controller.destroy_node()
        graph.destroy_node()
    assert set(controller._av_seen_s) == {"av_0"}
    assert counts["rejected_replayed_AvState"] == 1
    assert counts["rejected_forged_AvState"] == 1
    assert counts["rejected_unsigned_AvState"] == 1


def test_the_view_draws_only_the_fleets_signed_av_states(ros_context, tmp_path) -> None:
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from test_view_node import small_view

    from ccav_msgs.msg import AvState
    from ccav_ros.qos import STREAM_QOS

    keys, fleet = provisioned(tmp_path)
    view = small_view(ros_context, security="on", keys_dir=str(keys))
    graph = Node("graph", namespace="/ccav", context=ros_context)
    states = graph.create_publisher(AvState, AV_STATES, STREAM_QOS)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(view)
    executor.add_node(graph)
    counts = view._diagnostics.counts

    def drawn() -> set[str]:
        return {av["av_id"] for av in json.loads(view.state.layers()["state"][1])["avs"]}

    try:
        states.publish(state_bytes(Ed25519PrivateKey.generate(), "av_forged", 0))
        states.publish(unsigned_bytes("av_unsigned", 1))
        states.publish(state_bytes(fleet, "av_0", 2))
        spin_while(executor, lambda: "av_0" not in drawn(), "the genuine AV drawn")
    finally:
        executor.shutdown()
        view.close()
        view.destroy_node()
        graph.destroy_node()
    assert drawn() == {"av_0"}
    assert counts["rejected_forged_AvState"] == 1 and counts["rejected_unsigned_AvState"] == 1


# Not root-caused: in full-suite runs on fresh clones (2 of the last 3) the bridge never took
# the client's subscription within the 60 s, while the test passes alone in the same clone;
# rerun, so a third failure in a row still fails.
@pytest.mark.flaky(reruns=2)
def test_the_foxglove_bridge_sends_only_the_fleets_signed_av_states(ros_context, tmp_path):
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from rclpy.serialization import deserialize_message
    from test_foxglove_live import MESSAGE_DATA, PROTOCOL
    from tornado.websocket import websocket_connect

    from ccav_bringup.foxglove_node import FoxgloveBridgeNode
    from ccav_msgs.msg import AvState
    from ccav_ros.qos import STREAM_QOS

    keys, fleet = provisioned(tmp_path)
    overrides = {
        "scenario": str(SMALL_SCENARIO),
        "security": "on",
        "keys_dir": str(keys),
        "port": 0,
        "discovery_period_s": 0.05,
        "drain_period_s": 0.01,
    }
    bridge = FoxgloveBridgeNode(
        context=ros_context,
        parameter_overrides=[Parameter(name, value=value) for name, value in overrides.items()],
    )
    graph = Node("graph", namespace="/ccav", context=ros_context)
    states = graph.create_publisher(AvState, AV_STATES, STREAM_QOS)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(bridge)
    executor.add_node(graph)
    threading.Thread(target=executor.spin, daemon=True).start()
    counts = bridge._diagnostics.counts

    async def run() -> list[str]:
        client = await websocket_connect(f"ws://127.0.0.1:{bridge.port}", subprotocols=[PROTOCOL])
        channel = None
        while channel is None:
            message = await client.read_message()
            assert message is not None, "the bridge closed the connection"
            if isinstance(message, str) and (document := json.loads(message))["op"] == "advertise":
                channel = next((c for c in document["channels"] if c["topic"] == AV_STATES), None)
            if channel is None:  # advertised once a publisher is seen
                states.publish(unsigned_bytes("av_unsigned", 1))
        subscribe = {"op": "subscribe", "subscriptions": [{"id": 1, "channelId": channel["id"]}]}
        await client.write_message(json.dumps(subscribe))
        while AV_STATES not in bridge._takers:
            await asyncio.sleep(0.01)
        sent = []
        while "av_0" not in sent:  # the genuine one, published last, ends what was sent
            # the three again until the bridge's reader has matched (a volatile topic: what
            # was published before it is lost), each signed anew
            states.publish(state_bytes(Ed25519PrivateKey.generate(), "av_forged", 0))
            states.publish(unsigned_bytes("av_unsigned", 1))
            states.publish(state_bytes(fleet, "av_0", 2))
            try:
                message = await asyncio.wait_for(client.read_message(), 1.0)
            except TimeoutError:
                continue
            assert message is not None, "the bridge closed the connection"
            if isinstance(message, bytes) and message[0] == MESSAGE_DATA:
                assert struct.unpack_from("<I", message, 1) == (1,)  # our subscription
                sent.append(deserialize_message(message[13:], AvState).av_id)
        client.close()
        return sent

    try:
        sent = asyncio.run(asyncio.wait_for(run(), 60))
    finally:
        executor.shutdown()
        bridge.close()
        bridge.destroy_node()
        graph.destroy_node()
    assert set(sent) == {"av_0"}  # only the fleet's signed states, however often sent
    assert counts["rejected_forged_AvState"] >= 1 and counts["rejected_unsigned_AvState"] >= 1


def test_the_router_books_by_the_fleets_signed_clock_only(ros_context, tmp_path) -> None:
    """A forged simulated clock (a rogue key) and a /clock far ahead (which cannot be signed,
    so is not read) leave the router's simulated time as the fleet's; the genuine clock keeps
    advancing it."""
    from builtin_interfaces.msg import Time
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.parameter import Parameter
    from rosgraph_msgs.msg import Clock

    from ccav_core.trust.envelope import MessageSizeBounds
    from ccav_msgs.msg import SimClock
    from ccav_ros.diagnostics import DiagnosticCounters
    from ccav_ros.message_signing import signed_map_bytes
    from ccav_ros.security import Security
    from ccav_router.capacity import RouterCapacity

    keys, fleet = provisioned(tmp_path)
    router = Node(
        "router",
        namespace="/ccav",
        context=ros_context,
        parameter_overrides=[
            Parameter("security", value="on"),
            Parameter("keys_dir", value=str(keys)),
        ],
    )
    router.scenario = SCENARIO
    diagnostics = DiagnosticCounters(router)
    security = Security(
        router, diagnostics, MessageSizeBounds.of(SCENARIO.network, len(SCENARIO.bs_xy_m))
    )
    capacity = RouterCapacity(router, security, diagnostics, router.default_callback_group)
    graph = Node("graph", namespace="/ccav", context=ros_context)
    topic = "/ccav/sim_clock"
    clocks = graph.create_publisher(SimClock, topic, 10)
    ros_clock = graph.create_publisher(Clock, "/clock", 10)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(router)
    executor.add_node(graph)

    def signed_clock(seconds: int, key) -> bytes:
        return signed_map_bytes(
            SimClock(clock=Time(sec=seconds)), topic, identities.FLEET_ROLE, key
        )

    try:
        clocks.publish(signed_clock(1_000, fleet))
        spin_while(executor, lambda: capacity.now_s() != 1_000.0, "the genuine clock")
        ros_clock.publish(Clock(clock=Time(sec=2_000_000_000)))  # 2033: not read
        clocks.publish(signed_clock(2_000_000_000, Ed25519PrivateKey.generate()))
        spin_while(
            executor, lambda: not diagnostics.counts["rejected_forged_SimClock"], "the forgery"
        )
        assert capacity.now_s() == 1_000.0
        clocks.publish(signed_clock(1_001, fleet))  # not locked out by the forgery
        spin_while(executor, lambda: capacity.now_s() != 1_001.0, "the next genuine tick")
    finally:
        executor.shutdown()
        router.destroy_node()
        graph.destroy_node()
    assert diagnostics.counts["rejected_clock_back"] == 0
