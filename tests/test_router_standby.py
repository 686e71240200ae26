"""The router's warm standby: it builds from the maps the router would accept, and only those;
the router it wakes as serves that snapshot at once and takes the same maps in again for nothing."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import pytest
from conftest import SMALL_SCENARIO, wait_for
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter

from ccav_core.model.scenario import load_scenario
from ccav_core.offline import model_cell_maps, result_document
from ccav_core.routing.facade import build_snapshot, route
from ccav_core.trust import identities, key_files
from ccav_msgs.msg import GammaCellMap
from ccav_ros.conversions import cell_map_to_msg, gamma_topic
from ccav_ros.message_signing import signed_map_bytes
from ccav_ros.qos import MAP_QOS
from ccav_router.router_node import RouterNode
from ccav_router.standby import RouterStandby

pytestmark = pytest.mark.ros
SCENARIO = load_scenario(SMALL_SCENARIO)
MAPS = {m.gamma_mbps: m for m in model_cell_maps(SCENARIO, SCENARIO.gamma_levels_mbps)}


class StandbyBench:
    """A RouterStandby (security on) and the probe's signed cell map publishers, one executor."""

    def __init__(self, ros_probe, tmp_path) -> None:
        keys = key_files.provision(
            tmp_path / "keys", identities.av_ids(2), range(len(SCENARIO.bs_xy_m))
        )
        self.keys = {
            role: key_files.load_signing_key(key_files.signing_key_path(keys, role))
            for role in ("ratemap", "allocator")
        }
        self.parameters = [
            Parameter("scenario", value=str(SMALL_SCENARIO)),
            Parameter("security", value="on"),
            Parameter("keys_dir", value=str(keys)),
        ]
        self.context, self.probe = ros_probe.context, ros_probe
        self.standby = RouterStandby("/ccav", self.parameters, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.standby)
        self.executor.add_node(ros_probe)
        self.publishers = {
            g: ros_probe.create_publisher(GammaCellMap, f"/ccav/{gamma_topic(g)}", MAP_QOS)
            for g in MAPS
        }

    def publish(self, gamma: float, cells, signer: str = "ratemap") -> None:
        """``cells`` signed as the rate map with ``signer``'s key (another's: a forgery)."""
        topic = f"/ccav/{gamma_topic(gamma)}"
        stamp = self.probe.get_clock().now().to_msg()
        message = cell_map_to_msg(cells, stamp, SCENARIO.bin_length_m, 0)
        self.publishers[gamma].publish(
            signed_map_bytes(message, topic, "ratemap", self.keys[signer])
        )

    def spin(self, predicate, what: str) -> None:
        wait_for(lambda: self.executor.spin_once(timeout_sec=0.05) or predicate(), 30.0, 0.0, what)

    def held(self) -> dict[float, tuple]:
        return {m.cell_map.gamma_mbps: m.cell_map.cells for m in self.standby.snapshot.maps}

    def wake(self) -> RouterNode:
        """The router woken with the standby's handover, spun in the standby's place."""
        router = RouterNode(
            warm=self.standby.handover(),
            namespace="/ccav",
            parameter_overrides=self.parameters,
            context=self.context,
        )
        self.executor.add_node(router)
        self.executor.remove_node(self.standby)
        self.standby.destroy_node()
        return router


def test_a_woken_router_serves_the_standby_snapshot_of_genuine_maps_only(
    ros_probe, tmp_path
) -> None:
    bench = StandbyBench(ros_probe, tmp_path)
    forged = dataclasses.replace(MAPS[40.0], cells=MAPS[40.0].cells[:1])
    bench.publish(40.0, forged, signer="allocator")
    for gamma in (55.0, 70.0):
        bench.publish(gamma, MAPS[gamma])
    diagnostics = bench.standby.diagnostics
    bench.spin(
        lambda: (
            diagnostics.counts["rejected_forged_GammaCellMap"] >= 1
            and set(bench.held()) == {55.0, 70.0}
        ),
        "the forged gamma-40 map refused, the genuine ones built",
    )
    assert diagnostics.values["warm"] == "false"  # the scenario lists gamma 40 too
    bench.publish(40.0, MAPS[40.0])  # the genuine one
    bench.spin(lambda: 40.0 in bench.held(), "the standby's genuine gamma-40 snapshot")
    assert diagnostics.values["warm"] == "true"
    assert len(bench.held()[40.0]) == len(MAPS[40.0].cells) > len(forged.cells)
    built = bench.standby.snapshot
    router = bench.wake()
    try:
        assert router._snapshot is built  # served at once
        counts = router._diagnostics.counts
        bench.spin(  # the transient-local maps again: recognized by their bytes, not decoded
            lambda: counts["repeated_GammaCellMap"] == len(MAPS), "the maps taken in again"
        )
        assert router._snapshot is built and not router._inputs.builder.busy
    finally:
        router.close()
        router.destroy_node()


def test_a_standby_woken_with_a_build_pending_hands_no_digests(ros_probe, tmp_path) -> None:
    bench = StandbyBench(ros_probe, tmp_path)
    for gamma, cell_map in MAPS.items():
        bench.publish(gamma, cell_map)
    bench.spin(lambda: bench.standby.diagnostics.values["warm"] == "true", "a warm standby")
    bench.publish(55.0, dataclasses.replace(MAPS[55.0], revision=MAPS[55.0].revision + 1))
    bench.spin(lambda: bench.standby._inputs.builder.busy, "the new gamma-55 map handed in")
    router = bench.wake()  # its build unfinished: the router must take that map in itself
    try:
        counts = router._diagnostics.counts
        bench.spin(
            lambda: router._snapshot.maps[1].cell_map.revision == MAPS[55.0].revision + 1,
            "the woken router's build of the new gamma-55 map",
        )
        assert counts["repeated_GammaCellMap"] == 0
    finally:
        router.close()
        router.destroy_node()


STANDBY_PROCESS = """
import json, sys, time
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from ccav_core.kernels import interpreted
from ccav_core.model.scenario import load_scenario
from ccav_core.offline import model_cell_maps, result_document
from ccav_core.routing.facade import route
from ccav_msgs.msg import GammaCellMap
from ccav_ros.conversions import cell_map_to_msg, gamma_topic
from ccav_ros.qos import MAP_QOS
from ccav_router.router_node import RouterNode
from ccav_router.standby import RouterStandby
scenario = load_scenario(sys.argv[1])
with interpreted():
    maps = model_cell_maps(scenario, scenario.gamma_levels_mbps)
context = Context()
rclpy.init(context=context, domain_id=int(sys.argv[2]))
parameters = [Parameter("scenario", value=sys.argv[1])]
standby = RouterStandby("/ccav", parameters, context=context)
probe = rclpy.create_node("ccav_test_maps", context=context)
executor = SingleThreadedExecutor(context=context)
executor.add_node(standby)
executor.add_node(probe)
for m in maps:
    publisher = probe.create_publisher(GammaCellMap, f"/ccav/{gamma_topic(m.gamma_mbps)}", MAP_QOS)
    publisher.publish(cell_map_to_msg(m, probe.get_clock().now().to_msg(), scenario.bin_length_m, 0))
deadline = time.monotonic() + 60.0
while standby.diagnostics.values["warm"] != "true" and time.monotonic() < deadline:
    executor.spin_once(timeout_sec=0.05)
assert standby.diagnostics.values["warm"] == "true", "the standby never held every gamma"
assert "numba" not in sys.modules, "the standby ran a kernel compiled"
router = RouterNode(warm=standby.handover(), namespace="/ccav", parameter_overrides=parameters,
                    context=context)
with interpreted():
    answers = [result_document(route(router._snapshot, *q)) for q in json.load(sys.stdin)]
assert router._kernels_loaded.wait(60.0) and "numba" in sys.modules, "the router loaded no numba"
router.close()
print(json.dumps(answers))
"""


@pytest.mark.slow
def test_a_standby_process_holds_no_numba_and_its_snapshot_routes_as_a_compiled_one(
    ros_domain,
) -> None:
    """The standby builds with its kernels as Python (no numba while it waits); the snapshot it
    hands over answers as one built compiled from the same maps; the woken router loads numba."""
    n = SCENARIO.network.n_intersections
    queries = [[s, g, gamma, ""] for s in range(n) for g in range(0, n, 3) for gamma in MAPS]
    child = subprocess.run(
        [sys.executable, "-c", STANDBY_PROCESS, str(SMALL_SCENARIO), str(ros_domain)],
        input=json.dumps(queries),
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert child.returncode == 0, child.stderr[-2000:]
    compiled = build_snapshot(SCENARIO.network, SCENARIO.esm_speeds_mps, list(MAPS.values()))
    expected = [result_document(route(compiled, *q)) for q in queries]
    drop = "planning_time_s"
    assert [{k: v for k, v in d.items() if k != drop} for d in json.loads(child.stdout)] == [
        {k: v for k, v in d.items() if k != drop} for d in json.loads(json.dumps(expected))
    ]
    assert {d["status"] for d in expected} >= {"OK"}
