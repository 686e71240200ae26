"""ROS parameter conventions of every CCAV node (docs/parameters.md), in process and fast.

Every declared parameter carries a ParameterDescriptor with a description; read-only ones are
refused at run time; out-of-range values are refused with a reason (at run time where the
parameter is mutable, at start-up from a parameter file where it is read-only); the router
applies a new snap_tolerance_m; QoS overrides from a parameter file take effect; and the nodes
default scenario-level settings (min_samples) to the scenario, with no override in the
packaged parameter file.
"""

from __future__ import annotations

import pathlib

import pytest
import yaml
from conftest import REPO, SMALL_SCENARIO
from rcl_interfaces.msg import ParameterType
from rclpy.exceptions import InvalidParameterValueException
from rclpy.parameter import Parameter

from ccav_core.model.scenario import load_scenario
from ccav_msgs.srv import GetRoute
from ccav_ros.parameters import parameters_of

pytestmark = pytest.mark.ros

PARAMS_FILE = REPO / "ccav_ws/src/ccav_bringup/config/ccav.params.yaml"
RCLPY_OWN = {"use_sim_time", "start_type_description_service"}  # declared by rclpy itself


def node_classes():
    from ccav_bringup.foxglove_node import FoxgloveBridgeNode
    from ccav_bringup.recorder_node import RecorderNode
    from ccav_bringup.view_node import ViewNode
    from ccav_cell_controller.allocator_node import AllocatorNode
    from ccav_cell_controller.cell_controller_node import CellControllerNode
    from ccav_ratemap.ratemap_node import RateMapNode
    from ccav_router.router_node import RouterNode
    from ccav_sim.fleet_node import FleetNode

    return {
        "ratemap": RateMapNode,
        "router": RouterNode,
        "cell_controller": CellControllerNode,
        "allocator": AllocatorNode,
        "fleet": FleetNode,
        "recorder": RecorderNode,
        "view": ViewNode,
        "foxglove_bridge": FoxgloveBridgeNode,
    }


# node -> (overrides it needs, a read-only parameter and a new value, an out-of-range start-up value)
CASES = {
    "ratemap": ({}, ("min_samples", 3), ("recompute_period_s", 0.0)),
    "router": ({}, ("scenario", ""), ("max_top_layer_paths", 0)),
    "cell_controller": ({"bs_id": 0}, ("gamma_mbps", 40.0), ("bs_id", 99)),
    "allocator": ({}, ("total_channels", 5.0), ("solve_period_s", -1.0)),
    "fleet": ({"exit_when_done": False}, ("min_samples", 3), ("sim_rate", 0.0)),
    "recorder": ({}, ("flush_period_s", 5.0), ("discovery_period_s", 1e9)),
    "view": ({"port": 0}, ("max_viewers", 5), ("publish_period_s", 0.0)),
    "foxglove_bridge": ({"port": 0}, ("queue_depth", 5), ("drain_period_s", 0.0)),
}


def make(name: str, context, tmp_path: pathlib.Path, **overrides):
    parameters = {"scenario": str(SMALL_SCENARIO), **CASES[name][0], **overrides}
    if name == "recorder":
        parameters = {"output": str(tmp_path / "run.mcap"), **overrides}
    elif name == "foxglove_bridge":  # holds no scenario
        parameters = {**CASES[name][0], **overrides}
    node = node_classes()[name](
        context=context,
        namespace="/ccav",
        parameter_overrides=[Parameter(k, value=v) for k, v in parameters.items()],
    )
    return node


@pytest.mark.parametrize("name", sorted(CASES))
def test_parameters_are_described_and_read_only_ones_refused(name, ros_context, tmp_path) -> None:
    node = make(name, ros_context, tmp_path)
    try:
        names = [
            n for n in node._parameters if n not in RCLPY_OWN and not n.startswith("qos_overrides.")
        ]
        assert len(names) >= 2
        for descriptor in node.describe_parameters(names):
            assert descriptor.description.strip(), f"{name}: {descriptor.name} has no description"
            assert descriptor.type != ParameterType.PARAMETER_NOT_SET, descriptor.name
            if descriptor.type in (ParameterType.PARAMETER_DOUBLE, ParameterType.PARAMETER_INTEGER):
                assert descriptor.floating_point_range or descriptor.integer_range, (
                    f"{name}: {descriptor.name}"
                )
        read_only, value = CASES[name][1]
        assert node.describe_parameter(read_only).read_only
        before = node.get_parameter(read_only).value
        result = node.set_parameters([Parameter(read_only, value=value)])[0]
        assert not result.successful and "read-only" in result.reason
        assert node.get_parameter(read_only).value == before
    finally:
        close(node)


@pytest.mark.parametrize("name", sorted(CASES))
def test_an_out_of_range_start_up_value_fails_with_its_reason(name, ros_context, tmp_path) -> None:
    parameter, value = CASES[name][2]
    with pytest.raises(InvalidParameterValueException, match=parameter):
        close(make(name, ros_context, tmp_path, **{parameter: value}))


def close(node) -> None:
    if hasattr(node, "close"):
        node.close()
    node.destroy_node()


def test_run_time_changes_are_validated(ros_context, tmp_path) -> None:
    ratemap = make("ratemap", ros_context, tmp_path)
    controller = make("cell_controller", ros_context, tmp_path)
    try:
        refused = ratemap.set_parameters([Parameter("ingest_slice_reports", value=0)])[0]
        assert not refused.successful and "out of range" in refused.reason
        assert ratemap.set_parameters([Parameter("ingest_slice_reports", value=5)])[0].successful
        assert ratemap.ingest_slice_reports == 5  # applied
        refused = controller.set_parameters([Parameter("alpha", value=0.5)])[0]  # below the range
        assert not refused.successful and "out of range" in refused.reason
        refused = controller.set_parameters([Parameter("alpha", value=1.0)])[
            0
        ]  # in range, not > 1: CctcParameters
        assert not refused.successful and "alpha" in refused.reason
        assert controller.get_parameter("alpha").value == 2.0 and controller.parameters.alpha == 2.0
        assert parameters_of(controller).refused["alpha"] == 1
        assert controller._diagnostics.counts["rejected_parameter_change"] == 1
        load = controller.set_parameters([Parameter("message_rate_hz", value=300.0)])[
            0
        ]  # lambda_m T_m >= 1
        assert not load.successful and "message_rate_hz" in load.reason
        assert controller.set_parameters([Parameter("alpha", value=4.0)])[0].successful
        assert controller.parameters.alpha == 4.0
        wrong_type = ratemap.set_parameters([Parameter("ingest_slice_reports", value="many")])[0]
        assert not wrong_type.successful and "type" in wrong_type.reason
    finally:
        close(ratemap)
        close(controller)


def test_router_applies_a_new_snap_tolerance(ros_context, tmp_path) -> None:
    router = make("router", ros_context, tmp_path)
    try:
        x0, y0, x1, y1 = router.scenario.network.bounding_box_m()
        request = GetRoute.Request(start_intersection=GetRoute.Request.NONE, goal_intersection=0)
        request.start_position.x, request.start_position.y = (
            x1 + 400.0,
            y0,
        )  # 400 m east of the corner RI

        def status() -> int:
            service = router.route_service
            return service.on_get_route(
                request, GetRoute.Response(), service.route_client(request)
            ).status

        assert status() == GetRoute.Response.STATUS_OFF_NETWORK
        assert router.set_parameters([Parameter("snap_tolerance_m", value=500.0)])[0].successful
        assert status() != GetRoute.Response.STATUS_OFF_NETWORK  # snapped to the corner RI now
        refused = router.set_parameters([Parameter("snap_tolerance_m", value=-1.0)])[0]
        assert not refused.successful and "out of range" in refused.reason
        assert router.snap_tolerance_m == 500.0
        assert router.set_parameters([Parameter("snap_tolerance_m", value=50.0)])[0].successful
        assert status() == GetRoute.Response.STATUS_OFF_NETWORK
    finally:
        close(router)


def test_qos_override_from_a_parameter_file_takes_effect(ros_context, tmp_path) -> None:
    from ccav_ratemap.ratemap_node import RateMapNode

    params_file = tmp_path / "qos.yaml"
    params_file.write_text(
        yaml.safe_dump(
            {
                "/ccav/ratemap": {
                    "ros__parameters": {
                        "scenario": str(SMALL_SCENARIO),
                        "qos_overrides./ccav/rate_reports.subscription.depth": 37,
                        "qos_overrides./ccav/cell_maps/gamma_55.publisher.depth": 3,
                    }
                }
            }
        )
    )
    node = RateMapNode(
        context=ros_context,
        namespace="/ccav",
        cli_args=["--ros-args", "--params-file", str(params_file)],
    )
    try:
        depths = {s.topic_name: s.qos_profile.depth for s in node.subscriptions}
        assert depths["/ccav/rate_reports"] == 37
        assert depths["/ccav/rate_report_batches"] == 10_000  # not overridden: the default
        publishers = {p.topic_name: p.qos_profile.depth for p in node.publishers}
        assert publishers["/ccav/cell_maps/gamma_55"] == 3
        assert (
            publishers["/ccav/cell_maps/gamma_40"] == publishers["/ccav/cell_markers"] == 1
        )  # the profile's
        assert node.describe_parameter(
            "qos_overrides./ccav/rate_reports.subscription.depth"
        ).read_only
    finally:
        close(node)


def test_min_samples_has_one_source(ros_context, tmp_path) -> None:
    """The live graph's min_samples (rate map bins, fleet survey passes) is the scenario's."""
    for scope in yaml.safe_load(PARAMS_FILE.read_text()).values():
        assert "min_samples" not in scope["ros__parameters"]
    expected = load_scenario(str(SMALL_SCENARIO)).min_samples
    ratemap = make("ratemap", ros_context, tmp_path)
    fleet = make("fleet", ros_context, tmp_path)
    try:
        assert ratemap._estimator.min_samples == expected == fleet.survey_passes
    finally:
        close(ratemap)
        close(fleet)


def test_security_on_fixes_every_parameter_once_running(ros_context, tmp_path) -> None:
    """ccav_ros.security's refusal is one guard of the node's one callback: declarations pass, a
    run-time change of a mutable parameter is refused with the reason and counted once."""
    from rclpy.executors import SingleThreadedExecutor

    from ccav_core.trust import identities, key_files

    keys = key_files.provision(
        tmp_path / "keys",
        identities.av_ids(2),
        range(len(load_scenario(str(SMALL_SCENARIO)).bs_xy_m)),
    )
    router = make("router", ros_context, tmp_path, security="on", keys_dir=str(keys))
    try:
        executor = SingleThreadedExecutor(context=ros_context)
        executor.add_node(router)
        executor.spin_once(timeout_sec=1.0)  # the first spin: construction is over, the node runs
        executor.remove_node(router)
        executor.shutdown()
        refused = router.set_parameters([Parameter("snap_tolerance_m", value=500.0)])[0]
        assert not refused.successful and refused.reason.startswith("security on")
        assert router.snap_tolerance_m == 50.0
        assert router._diagnostics.counts["rejected_parameter_change"] == 1
    finally:
        close(router)


@pytest.mark.parametrize("name", sorted(CASES))
def test_every_declaration_is_the_parameter_tables(name, ros_context, tmp_path) -> None:
    """A node declares exactly its rows of ccav_ros.parameter_table, each with the row's type,
    description, range and read-only flag (the SUMO fleet's rows: test_sumo_end_to_end)."""
    from ccav_ros.parameter_table import node_parameters

    rows = {r.name: r for r in node_parameters(name) if not r.name.startswith("sumo_")}
    node = make(name, ros_context, tmp_path)
    try:
        declared = [
            n for n in node._parameters if n not in RCLPY_OWN and not n.startswith("qos_overrides.")
        ]
        assert sorted(declared) == sorted(rows)
        for descriptor in node.describe_parameters(declared):
            row = rows[descriptor.name]
            assert descriptor.description == row.description and (
                descriptor.read_only == row.read_only
            ), descriptor.name
            ranges = [*descriptor.floating_point_range, *descriptor.integer_range]
            if row.min is not None:
                assert ranges and ranges[0].from_value == row.min, descriptor.name
            if row.max is not None:
                assert ranges and ranges[0].to_value == row.max, descriptor.name
    finally:
        close(node)
