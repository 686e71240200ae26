"""The router's warm standby: it builds from the maps the router would accept, and only those."""

from __future__ import annotations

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


def test_a_woken_router_answers_on_the_standby_snapshot_without_a_forged_map(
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
    publishers = {}
    maps = {m.gamma_mbps: m for m in model_cell_maps(SCENARIO, (40.0, 55.0))}
    for gamma, key in ((55.0, ratemap), (40.0, allocator)):  # 40: signed with another key
        topic = f"/ccav/{gamma_topic(gamma)}"
        cells = maps[gamma]
        publishers[gamma] = ros_probe.create_publisher(GammaCellMap, topic, MAP_QOS)
        publishers[gamma].publish(
            signed_map_bytes(
                cell_map_to_msg(cells, stamp, SCENARIO.bin_length_m, 0), topic, "ratemap", key
            )
        )
    executor.add_node(ros_probe)

    def spin(predicate, what: str) -> None:
        wait_for(lambda: executor.spin_once(timeout_sec=0.05) or predicate(), 30.0, 0.0, what)

    spin(lambda: standby.snapshot.gammas_mbps == (55.0,), "the standby's gamma-55 snapshot")
    spin(
        lambda: standby.diagnostics.counts["rejected_forged_GammaCellMap"] >= 1,
        "the forged gamma-40 map refused",
    )
    built = standby.snapshot
    router = RouterNode(
        warm=standby.handover(), namespace="/ccav", parameter_overrides=parameters, context=context
    )
    try:
        assert router._snapshot is built  # served at once, nothing rebuilt
        assert 40.0 not in router._snapshot.gammas_mbps
    finally:
        router.close()
        router.destroy_node()
        executor.remove_node(standby)
        standby.destroy_node()
