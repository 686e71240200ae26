"""The router's snapshot builder: the scenario's gamma is built first, and the maps handed in
during a build are built together in the next one."""

from __future__ import annotations

import pytest
import rclpy
from conftest import SMALL_SCENARIO, Deadline
from rclpy.executors import SingleThreadedExecutor

from ccav_core.model.scenario import load_scenario
from ccav_core.offline import model_cell_maps
from ccav_core.routing.facade import build_snapshot
from ccav_router.snapshot_builder import Built, SnapshotBuilder

pytestmark = pytest.mark.ros
SCENARIO = load_scenario(str(SMALL_SCENARIO))
MAPS = {m.gamma_mbps: m for m in model_cell_maps(SCENARIO, SCENARIO.gamma_levels_mbps)}


def built_gammas(first_gamma_wait_s: float, handed_in: list[list[float]], ros_context):
    """The gammas of each snapshot built when the maps of each group of ``handed_in`` are
    handed in at once, a group after the builder finished the previous one."""
    node = rclpy.create_node("snapshot_builder_test", context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    builds: list[Built] = []
    builder = SnapshotBuilder(
        node,
        build_snapshot(SCENARIO.network, SCENARIO.esm_speeds_mps),
        SCENARIO.gamma_mbps,
        builds.append,
        first_gamma_wait_s,
    )
    try:
        for group in handed_in:
            for gamma in group:
                builder.submit(cell_map=MAPS[gamma])
            deadline = Deadline(30.0)
            while builder.busy:
                assert deadline.open(), "the builder did not finish"
                executor.spin_once(timeout_sec=0.01)
    finally:
        builder.close()
        executor.remove_node(node)
        node.destroy_node()
    assert all(b.error is None for b in builds)
    return [b.snapshot.gammas_mbps for b in builds]


def test_the_scenarios_gamma_is_built_first_and_the_others_in_one_build(ros_context) -> None:
    assert SCENARIO.gamma_mbps == 55.0 and set(MAPS) == {40.0, 55.0, 70.0}
    # handed in together: the gamma the fleet asks for alone first, the other two in one build
    assert built_gammas(30.0, [[40.0, 70.0, 55.0]], ros_context) == [
        (55.0,),
        (40.0, 55.0, 70.0),
    ]


def test_a_map_waits_for_the_scenarios_gamma_at_most_the_wait(ros_context) -> None:
    # the scenario's gamma never comes: the others are built once they waited their bound
    assert built_gammas(0.2, [[40.0, 70.0]], ros_context) == [(40.0, 70.0)]
    # once the snapshot holds the scenario's gamma, a new gamma is built without waiting
    assert built_gammas(30.0, [[55.0], [70.0]], ros_context) == [(55.0,), (55.0, 70.0)]
