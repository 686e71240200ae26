"""The router's warm standby: it builds from the maps the router would accept, and only those."""

from __future__ import annotations

import dataclasses

import pytest
from conftest import SMALL_SCENARIO, wait_for
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter

from ccav_core.model.scenario import load_scenario
from ccav_core.offline import model_cell_maps
from ccav_core.trust import identities, key_files
from ccav_msgs.msg import GammaCellMap
from ccav_ros.conversions import cell_map_to_msg, gamma_topic
from ccav_ros.message_signing import signed_map_bytes
from ccav_ros.qos import MAP_QOS
from ccav_router.router_node import RouterNode
from ccav_router.standby import RouterStandby

pytestmark = pytest.mark.ros
SCENARIO = load_scenario(SMALL_SCENARIO)


def test_a_woken_router_answers_on_the_standby_snapshot_of_genuine_maps_only(
    ros_probe, tmp_path
) -> None:
    keys = key_files.provision(
        tmp_path / "keys", identities.av_ids(2), range(len(SCENARIO.bs_xy_m))
    )
    ratemap = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap"))
    allocator = key_files.load_signing_key(key_files.signing_key_path(keys, "allocator"))
    context = ros_probe.context
    parameters = [
        Parameter("scenario", value=str(SMALL_SCENARIO)),
        Parameter("security", value="on"),
        Parameter("keys_dir", value=str(keys)),
    ]
    standby = RouterStandby("/ccav", parameters, context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(standby)
    stamp = ros_probe.get_clock().now().to_msg()
    maps = {m.gamma_mbps: m for m in model_cell_maps(SCENARIO, SCENARIO.gamma_levels_mbps)}
    publishers = {
        g: ros_probe.create_publisher(GammaCellMap, f"/ccav/{gamma_topic(g)}", MAP_QOS)
        for g in maps
    }

    def publish(gamma: float, cells, key) -> None:
        topic = f"/ccav/{gamma_topic(gamma)}"
        message = cell_map_to_msg(cells, stamp, SCENARIO.bin_length_m, 0)
        publishers[gamma].publish(signed_map_bytes(message, topic, "ratemap", key))

    forged = dataclasses.replace(maps[40.0], cells=maps[40.0].cells[:1])
    publish(40.0, forged, allocator)  # signed as the rate map with another key
    for gamma in (55.0, 70.0):
        publish(gamma, maps[gamma], ratemap)
    executor.add_node(ros_probe)

    def spin(predicate, what: str) -> None:
        wait_for(lambda: executor.spin_once(timeout_sec=0.05) or predicate(), 30.0, 0.0, what)

    def held() -> dict[float, tuple]:
        return {m.cell_map.gamma_mbps: m.cell_map.cells for m in standby.snapshot.maps}

    spin(
        lambda: (
            standby.diagnostics.counts["rejected_forged_GammaCellMap"] >= 1
            and set(held()) == {55.0, 70.0}
        ),
        "the forged gamma-40 map refused, the genuine ones built",
    )
    assert standby.diagnostics.values["warm"] == "false"  # the scenario lists gamma 40 too
    publish(40.0, maps[40.0], ratemap)  # the genuine one
    spin(lambda: 40.0 in held(), "the standby's genuine gamma-40 snapshot")
    assert standby.diagnostics.values["warm"] == "true"
    assert len(held()[40.0]) == len(maps[40.0].cells) > len(forged.cells)
    built = standby.snapshot
    router = RouterNode(
        warm=standby.handover(), namespace="/ccav", parameter_overrides=parameters, context=context
    )
    try:
        assert router._snapshot is built  # served at once, nothing rebuilt
    finally:
        router.close()
        router.destroy_node()
        executor.remove_node(standby)
        standby.destroy_node()
