"""Controllers (Lemma 1) and the allocator (Lemma 2, ESM) as running nodes, fed a cell map."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SMALL_SCENARIO, spin_until, start_graph, stop_graph
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient

from ccav_core.cctc.cell_kpi import (
    cell_sum_flow_av_per_min,
    lemma1_optimal_speed_mps,
    max_controllable_avs,
    maximise_cell_flow,
)
from ccav_core.cctc.esm import effective_speed_map
from ccav_core.cctc.traffic_geometry import cell_geometry
from ccav_core.cells.model_cells import cells_from_model
from ccav_core.model.scenario import load_scenario
from ccav_msgs.msg import CellControl, ChannelAllocation, EffectiveSpeedMap, GammaCellMap
from ccav_ros.conversions import cctc_parameters_from_msg, cell_map_to_msg
from ccav_ros.qos import MAP_QOS

pytestmark = pytest.mark.ros


def set_parameter(node, target: str, name: str, value):
    client = AsyncParameterClient(node, target)
    assert client.wait_for_services(timeout_sec=30)
    future = client.set_parameters([Parameter(name, value=value)])
    spin_until(node, future.done, what=f"setting {name}")
    return future.result().results[0]


def test_controllers_and_allocator_follow_the_cell_map(ros_probe, tmp_path) -> None:
    scenario = load_scenario(str(SMALL_SCENARIO))
    cells = cells_from_model(
        scenario.network,
        scenario.radio_model(),
        scenario.bs_xy_m,
        scenario.esm_speeds_mps,
        scenario.gamma_mbps,
        scenario.epsilon,
        scenario.bin_length_m,
    )
    received: dict[str, list] = {"control_0": [], "control_1": [], "allocation": [], "esm": []}
    ros_probe.create_subscription(
        CellControl, "/ccav/bs_0/cell_control", received["control_0"].append, MAP_QOS
    )
    ros_probe.create_subscription(
        CellControl, "/ccav/bs_1/cell_control", received["control_1"].append, MAP_QOS
    )
    ros_probe.create_subscription(
        ChannelAllocation, "/ccav/channel_allocation", received["allocation"].append, MAP_QOS
    )
    ros_probe.create_subscription(EffectiveSpeedMap, "/ccav/esm", received["esm"].append, MAP_QOS)
    publisher = ros_probe.create_publisher(GammaCellMap, "/ccav/cell_maps/gamma_55", MAP_QOS)
    publisher.publish(
        cell_map_to_msg(cells, ros_probe.get_clock().now().to_msg(), scenario.bin_length_m, 0)
    )
    launcher = start_graph(
        tmp_path, "--no-record", "--compose", "all", "--insecure"
    )  # injects an unsigned map
    try:
        allocation = spin_until(  # the allocator solves again as each controller's control comes
            ros_probe,
            lambda: (
                received["allocation"]
                and sorted(received["allocation"][-1].bs_ids) == [0, 1]
                and received["allocation"][-1]
            ),
            what="a channel allocation over both BSs",
        )
        assert sum(allocation.channels) == pytest.approx(10.0)

        def applied(key: str, bs: int):
            share = allocation.channels[list(allocation.bs_ids).index(bs)]
            return next(
                (
                    m
                    for m in reversed(received[key])
                    if m.allocated_channels == pytest.approx(share)
                ),
                None,
            )

        for bs, key in ((0, "control_0"), (1, "control_1")):
            control = spin_until(
                ros_probe,
                lambda key=key, bs=bs: applied(key, bs),
                what=f"bs {bs} applying its channels",
            )
            geometry = cell_geometry(scenario.network, cells, bs, 3.0)
            parameters = cctc_parameters_from_msg(control.parameters)
            v_star = maximise_cell_flow(parameters, geometry).speed_mps
            assert control.optimal_speed_mps == pytest.approx(v_star)  # Lemma 1
            assert v_star == pytest.approx(
                lemma1_optimal_speed_mps(parameters)
            )  # = the closed form here
            n = max_controllable_avs(v_star, parameters, control.allocated_channels)
            assert control.max_controllable_avs == n
            assert control.cell_sum_flow_av_per_min == pytest.approx(
                cell_sum_flow_av_per_min(n, v_star, geometry, parameters)
            )
            assert (control.lanes, control.road_area_m2) == (
                geometry.lanes,
                pytest.approx(geometry.road_area_m2),
            )
        v_star = {
            0: received["control_0"][-1].optimal_speed_mps,
            1: received["control_1"][-1].optimal_speed_mps,
        }
        expected_esm = effective_speed_map(scenario.network, cells, v_star)
        spin_until(
            ros_probe,
            lambda: received["esm"] and np.allclose(received["esm"][-1].speeds_mps, expected_esm),
            what="the ESM of the controllers' v*",
        )
        assert [e.revision for e in received["esm"]] == sorted(
            {e.revision for e in received["esm"]}
        )

        refused = set_parameter(ros_probe, "/ccav/bs_0/cell_controller", "alpha", 0.5)
        assert not refused.successful and "alpha" in refused.reason
        accepted = set_parameter(ros_probe, "/ccav/bs_0/cell_controller", "alpha", 4.0)
        assert accepted.successful
        slower = spin_until(
            ros_probe,
            lambda: next(
                (m for m in reversed(received["control_0"]) if m.parameters.alpha == 4.0), None
            ),
            what="the controller applying alpha = 4",
        )
        assert slower.optimal_speed_mps < v_star[0]  # v* falls with alpha (Lemma 1)
    finally:
        assert stop_graph(launcher) == 0, (tmp_path / "launcher.log").read_text()
    # --insecure: the launcher warns once for the graph; no node repeats it as a warning (a
    # node's warnings are still shown: every node but the fleet runs at log level warn)
    log = (tmp_path / "launcher.log").read_text()
    assert log.count("SECURITY OFF") == 1 and "[ccav] --insecure: SECURITY OFF" in log, log
