"""Property-based fuzzing of every node's callbacks, in process (the nodes are real rclpy nodes on
a private domain; the tests call their callbacks directly with generated messages).

The properties: no callback raises; the rate map accounts for every report it received
(accepted + rejected by reason + dropped + still queued); the router answers every request
with a status code (never INTERNAL_ERROR) and never echoes a long string; the controllers,
the allocator and the fleet ignore bad maps, allocations and controls and count them.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from ccav_msgs.msg import (AvState, CellControl, ChannelAllocation, CoreNode, EffectiveSpeedMap, GammaCell,
                           GammaCellMap, RateReport, RateReportArray, SegmentCoverage)
from ccav_msgs.srv import GetRoute
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rclpy.parameter import Parameter

from ccav_core.gamma_cells import cells_from_model
from ccav_core.scenario import load_scenario
from ccav_core.validation import MAX_NAME_BYTES, REPORT_COLUMNS
from ccav_ros.conversions import cell_map_to_msg, esm_to_msg
from conftest import SMALL_SCENARIO

pytestmark = pytest.mark.ros

SCENARIO = load_scenario(str(SMALL_SCENARIO))
NET = SCENARIO.network
FUZZ = settings(max_examples=60, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

floats = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([1e300, -1e300, 0.0, 10.0, 60.0])
int32 = st.integers(-2**31, 2**31 - 1) | st.integers(-2, 5)
int64 = st.integers(-2**63, 2**63 - 1) | st.integers(-2, 700)
uint32 = st.integers(0, 2**32 - 1) | st.integers(0, 5)
uint64 = st.integers(0, 2**64 - 1)
value = st.floats(0.0, 100.0) | floats  # mostly valid, often not
bs = st.integers(0, 1) | int32
segment = st.just(RateReport.NO_SEGMENT) | int64
offset = st.just(math.nan) | floats
names = st.text(max_size=90) | st.sampled_from(["two_layer", "greedy", "shortest_time", "", "x" * 1000])


def on_road() -> st.SearchStrategy:
    """A position near the road network (so that valid reports happen too)."""
    return st.tuples(st.integers(0, NET.n_intersections - 1), st.floats(-30, 30), st.floats(-30, 30)).map(
        lambda t: tuple(NET.intersection_xy_m[t[0]] + (t[1], t[2])))


def position() -> st.SearchStrategy:
    return on_road() | st.tuples(floats, floats)


@st.composite
def reports(draw) -> RateReport:
    x, y = draw(position())
    message = RateReport(av_id=draw(names), bs_id=draw(bs), segment_id=draw(segment), offset_m=draw(offset),
                         speed_mps=draw(value), rate_mbps=draw(value))
    message.position.x, message.position.y = x, y
    return message


@st.composite
def batches(draw) -> RateReportArray:
    n = draw(st.integers(0, 30))
    lengths = {name: n for name in REPORT_COLUMNS}
    if draw(st.booleans()):  # a malformed batch: one column of another length
        lengths[draw(st.sampled_from(REPORT_COLUMNS))] = draw(st.integers(0, 30))
    xy = [draw(position()) for _ in range(max(lengths["x_m"], lengths["y_m"]))]
    column = {"av_ids": names, "bs_ids": bs, "segment_ids": segment, "offsets_m": offset, "speeds_mps": value,
              "rates_mbps": value, "stamps_ns": int64}
    values = {name: draw(st.lists(strategy, min_size=lengths[name], max_size=lengths[name]))
              for name, strategy in column.items()}
    return RateReportArray(x_m=[p[0] for p in xy[:lengths["x_m"]]], y_m=[p[1] for p in xy[:lengths["y_m"]]],
                           **values)


CELLS = cells_from_model(NET, SCENARIO.radio_model(), SCENARIO.bs_xy_m, SCENARIO.esm_speeds_mps,
                         SCENARIO.gamma_mbps, SCENARIO.epsilon, SCENARIO.bin_length_m)


def valid_cell_map(revision: int = 1) -> GammaCellMap:
    return cell_map_to_msg(CELLS.__class__(CELLS.gamma_mbps, CELLS.epsilon, CELLS.cells, revision, 0),
                           GammaCellMap().header.stamp, SCENARIO.bin_length_m, 0)


@st.composite
def cell_maps(draw) -> GammaCellMap:
    """A valid map with one field corrupted, or a random one."""
    message = valid_cell_map(draw(uint64))
    cell = message.cells[draw(st.integers(0, len(message.cells) - 1))]
    field = draw(st.sampled_from(["segment", "intersection", "core", "bs", "gamma", "random", "none"]))
    if field == "segment":
        cell.segments.append(SegmentCoverage(segment_id=draw(int64), start_m=draw(floats), end_m=draw(floats)))
    elif field == "intersection":
        cell.intersection_ids.append(draw(int64))
    elif field == "core":
        core = CoreNode(neighbour_bs_id=draw(int32), intersection_id=draw(int64), segment_id=draw(int64),
                        offset_m=draw(floats))
        core.position.x, core.position.y = draw(position())
        cell.core_nodes.append(core)
    elif field == "bs":
        cell.bs_id = draw(int32)
        cell.bs_position.x = draw(floats)
    elif field == "gamma":
        message.gamma_mbps, message.epsilon = draw(floats), draw(floats)
    elif field == "random":
        message.cells = [GammaCell(bs_id=draw(int32), intersection_ids=draw(st.lists(int64, max_size=3)),
                                   segments=[SegmentCoverage(segment_id=draw(int64), start_m=draw(floats),
                                                             end_m=draw(floats))])
                         for _ in range(draw(st.integers(0, 3)))]
    return message


@st.composite
def esms(draw) -> EffectiveSpeedMap:
    n = draw(st.integers(0, 5))
    return EffectiveSpeedMap(revision=draw(uint64), segment_ids=draw(st.lists(int64, min_size=n, max_size=n)),
                             speeds_mps=draw(st.lists(floats, min_size=draw(st.sampled_from([n, n + 1])),
                                                      max_size=n + 1)))


@st.composite
def controls(draw) -> CellControl:
    message = CellControl(bs_id=draw(int32 | st.integers(0, 1)), optimal_speed_mps=draw(floats),
                          lanes=draw(int32), road_area_m2=draw(floats), allocated_channels=draw(floats))
    for field in ("alpha", "t_pilot_s", "message_rate_hz", "speed_limit_mps"):
        if draw(st.booleans()):
            setattr(message.parameters, field, draw(floats))
    return message


@pytest.fixture
def ros_context(ros_domain):
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context, domain_id=ros_domain)
    yield context
    rclpy.shutdown(context=context)


def make(node_class, context, **parameters):
    overrides = [Parameter("scenario", value=str(SMALL_SCENARIO))] + [Parameter(k, value=v) for k, v in parameters.items()]
    return node_class(context=context, parameter_overrides=overrides)


def rate_map_balance(node) -> tuple[int, int]:
    """(received, accounted for): accepted + rejected by every reason + dropped + queued."""
    counts = node._diagnostics.counts
    rejected = sum(v for k, v in counts.items() if k.startswith("rejected_") and k != "rejected_esm")
    accounted = (counts["reports_accepted"] + rejected
                 + counts["dropped_queue_full"] + len(node._queue))
    return counts["reports_received"], accounted


def test_rate_map_callbacks(ros_context) -> None:
    from ccav_ratemap.ratemap_node import RateMapNode

    node = make(RateMapNode, ros_context, max_batch_reports=20, ingest_slice_reports=7, max_queued_reports=50)
    try:
        @FUZZ
        @given(st.lists(reports() | batches() | esms(), min_size=1, max_size=12), st.booleans())
        def fuzz(messages, drain_between) -> None:
            for message in messages:
                if isinstance(message, RateReport):
                    node._on_report(message)
                elif isinstance(message, RateReportArray):
                    node._on_batch(message)
                else:
                    node._on_esm(message)
                if drain_between:
                    node._drain()
                received, accounted = rate_map_balance(node)
                assert received == accounted
            while len(node._queue):
                node._drain()
            assert node._drain_timer.is_canceled()
            node._recompute()
            received, accounted = rate_map_balance(node)
            assert received == accounted and len(node._queue) == 0

        fuzz()
        counts = node._diagnostics.counts
        assert counts["reports_accepted"] > 0 and counts["rejected_malformed_batch"] > 0
        assert counts["rejected_out_of_bounds"] > 0 and counts["rejected_oversized_string"] > 0
        assert float(node._diagnostics.values["max_ingest_slice_ms"]) > 0
    finally:
        node.destroy_node()


@st.composite
def route_requests(draw) -> GetRoute.Request:
    request = GetRoute.Request(
        start_intersection=draw(int64 | st.just(GetRoute.Request.NONE)),
        goal_intersection=draw(int64 | st.just(GetRoute.Request.NONE)),
        gamma_mbps=draw(floats | st.sampled_from([40.0, 55.0])), algorithm=draw(names),
        allow_gamma_relaxation=draw(st.booleans()), seed=draw(uint32), max_top_layer_paths=draw(uint32))
    for point in (request.start_position, request.goal_position):
        point.x, point.y = draw(position())
    return request


def test_router_callbacks(ros_context) -> None:
    from ccav_router.router_node import RouterNode

    node = make(RouterNode, ros_context, max_top_layer_paths=200)
    try:
        node._on_cells(valid_cell_map())
        node._on_esm(esm_to_msg(np.asarray(SCENARIO.esm_speeds_mps), 1, GammaCellMap().header.stamp))
        assert node._diagnostics.counts["rejected_cell_map"] == 0

        @FUZZ
        @given(st.lists(route_requests() | cell_maps() | esms(), min_size=1, max_size=5))
        def fuzz(messages) -> None:
            for message in messages:
                if isinstance(message, GammaCellMap):
                    node._on_cells(message)
                elif isinstance(message, EffectiveSpeedMap):
                    node._on_esm(message)
                else:
                    response = node._on_get_route(message, GetRoute.Response())
                    assert response.status != GetRoute.Response.STATUS_INTERNAL_ERROR, response.message
                    assert len(response.algorithm.encode()) <= MAX_NAME_BYTES
                    assert len(response.message) < 400
                    if len(message.algorithm.encode()) > MAX_NAME_BYTES:
                        assert response.status == GetRoute.Response.STATUS_UNKNOWN_ALGORITHM
            # a valid request still gets a route after whatever came before
            node._on_cells(valid_cell_map())
            ok = node._on_get_route(GetRoute.Request(start_intersection=0, goal_intersection=0, gamma_mbps=55.0),
                                    GetRoute.Response())
            assert ok.status == GetRoute.Response.STATUS_OK

        fuzz()
        counts = node._diagnostics.counts
        assert counts["rejected_cell_map"] > 0 and counts["rejected_oversized_string"] > 0
    finally:
        node.destroy_node()


def test_controller_allocator_and_fleet_callbacks(ros_context) -> None:
    from ccav_cell_controller.allocator_node import AllocatorNode
    from ccav_cell_controller.cell_controller_node import CellControllerNode
    from ccav_sim.fleet_node import FleetNode

    controller = make(CellControllerNode, ros_context, bs_id=0)
    allocator = make(AllocatorNode, ros_context)
    fleet = make(FleetNode, ros_context, exit_when_done=False)
    nodes = (controller, allocator, fleet)
    try:
        @FUZZ
        @given(st.lists(cell_maps() | esms() | controls() | st.builds(
            ChannelAllocation, bs_ids=st.lists(int32, max_size=3), channels=st.lists(floats, max_size=3))
            | st.builds(AvState, av_id=names, serving_bs_id=int32), min_size=1, max_size=6))
        def fuzz(messages) -> None:
            for message in messages:
                if isinstance(message, GammaCellMap):
                    for node in nodes:
                        node._on_cells(message)
                elif isinstance(message, EffectiveSpeedMap):
                    fleet._on_esm(message)
                elif isinstance(message, CellControl):
                    allocator._on_control(message, 0)
                    fleet._on_control(message)
                elif isinstance(message, ChannelAllocation):
                    controller._on_allocation(message)
                else:
                    controller._on_av_state(message)
            controller._update(force=True)
            allocator._solve()
            assert math.isfinite(controller._channels) and controller._channels >= 0
            assert np.all(fleet.driven_speeds_mps() > 0)

        fuzz()
        for node in nodes:
            counts = node._diagnostics.counts
            assert sum(v for k, v in counts.items() if k.startswith("rejected_")) > 0, node.get_name()
    finally:
        for node in nodes:
            node.destroy_node()
