"""Hypothesis strategies for CCAV messages: mostly valid values, often hostile ones (NaN, infinities,
1e300, out-of-range ids, short columns, long strings). Shared by the in-process and the ROS fuzz tests."""

from __future__ import annotations

import dataclasses
import math

from conftest import SMALL_SCENARIO
from hypothesis import strategies as st

from ccav_core.cells.model_cells import cells_from_model
from ccav_core.model.scenario import load_scenario
from ccav_core.trust.validation import REPORT_COLUMNS
from ccav_msgs.msg import (
    CellControl,
    CoreNode,
    EffectiveSpeedMap,
    GammaCell,
    GammaCellMap,
    RateReport,
    RateReportArray,
    SegmentCoverage,
)
from ccav_msgs.srv import GetRoute
from ccav_ros.conversions import cell_map_to_msg

SCENARIO = load_scenario(str(SMALL_SCENARIO))
NET = SCENARIO.network

floats = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from(
    [1e300, -1e300, 0.0, 10.0, 60.0]
)
int32 = st.integers(-(2**31), 2**31 - 1) | st.integers(-2, 5)
int64 = st.integers(-(2**63), 2**63 - 1) | st.integers(-2, 700)
uint32 = st.integers(0, 2**32 - 1) | st.integers(0, 5)
uint64 = st.integers(0, 2**64 - 1)
value = st.floats(0.0, 100.0) | floats  # mostly valid, often not
bs = st.integers(0, 1) | int32
segment = st.just(RateReport.NO_SEGMENT) | int64
offset = st.just(math.nan) | floats
names = st.text(max_size=90) | st.sampled_from(
    ["two_layer", "greedy", "shortest_time", "", "x" * 1000]
)


def on_road() -> st.SearchStrategy:
    """A position near the road network (so that valid reports happen too)."""
    return st.tuples(
        st.integers(0, NET.n_intersections - 1), st.floats(-30, 30), st.floats(-30, 30)
    ).map(lambda t: tuple(NET.intersection_xy_m[t[0]] + (t[1], t[2])))


def position() -> st.SearchStrategy:
    return on_road() | st.tuples(floats, floats)


@st.composite
def reports(draw) -> RateReport:
    x, y = draw(position())
    message = RateReport(
        av_id=draw(names),
        bs_id=draw(bs),
        segment_id=draw(segment),
        offset_m=draw(offset),
        speed_mps=draw(value),
        rate_mbps=draw(value),
    )
    message.position.x, message.position.y = x, y
    return message


@st.composite
def batches(draw) -> RateReportArray:
    n = draw(st.integers(0, 30))
    lengths = {name: n for name in REPORT_COLUMNS}
    if draw(st.booleans()):  # a malformed batch: one column of another length
        lengths[draw(st.sampled_from(REPORT_COLUMNS))] = draw(st.integers(0, 30))
    xy = [draw(position()) for _ in range(max(lengths["x_m"], lengths["y_m"]))]
    column = {
        "av_ids": names,
        "bs_ids": bs,
        "segment_ids": segment,
        "offsets_m": offset,
        "speeds_mps": value,
        "rates_mbps": value,
        "stamps_ns": int64,
    }
    values = {
        name: draw(st.lists(strategy, min_size=lengths[name], max_size=lengths[name]))
        for name, strategy in column.items()
    }
    return RateReportArray(
        x_m=[p[0] for p in xy[: lengths["x_m"]]], y_m=[p[1] for p in xy[: lengths["y_m"]]], **values
    )


CELLS = cells_from_model(
    NET,
    SCENARIO.radio_model(),
    SCENARIO.bs_xy_m,
    SCENARIO.esm_speeds_mps,
    SCENARIO.gamma_mbps,
    SCENARIO.epsilon,
    SCENARIO.bin_length_m,
)


def valid_cell_map(revision: int = 1) -> GammaCellMap:
    return cell_map_to_msg(
        dataclasses.replace(CELLS, revision=revision),
        GammaCellMap().header.stamp,
        SCENARIO.bin_length_m,
        0,
    )


@st.composite
def cell_maps(draw) -> GammaCellMap:
    """A valid map with one field corrupted, or a random one."""
    message = valid_cell_map(draw(uint64))
    cell = message.cells[draw(st.integers(0, len(message.cells) - 1))]
    field = draw(
        st.sampled_from(["segment", "intersection", "core", "bs", "gamma", "random", "none"])
    )
    if field == "segment":
        cell.segments.append(
            SegmentCoverage(segment_id=draw(int64), start_m=draw(floats), end_m=draw(floats))
        )
    elif field == "intersection":
        cell.intersection_ids.append(draw(int64))
    elif field == "core":
        core = CoreNode(
            neighbour_cell_id=draw(int32),
            intersection_id=draw(int64),
            segment_id=draw(int64),
            offset_m=draw(floats),
        )
        core.position.x, core.position.y = draw(position())
        cell.core_nodes.append(core)
    elif field == "bs":
        cell.bs_id = draw(int32)
        cell.bs_position.x = draw(floats)
    elif field == "gamma":
        message.gamma_mbps, message.epsilon = draw(floats), draw(floats)
    elif field == "random":
        message.cells = [
            GammaCell(
                bs_id=draw(int32),
                intersection_ids=draw(st.lists(int64, max_size=3)),
                segments=[
                    SegmentCoverage(
                        segment_id=draw(int64), start_m=draw(floats), end_m=draw(floats)
                    )
                ],
            )
            for _ in range(draw(st.integers(0, 3)))
        ]
    return message


@st.composite
def esms(draw) -> EffectiveSpeedMap:
    n = draw(st.integers(0, 5))
    return EffectiveSpeedMap(
        revision=draw(uint64),
        segment_ids=draw(st.lists(int64, min_size=n, max_size=n)),
        speeds_mps=draw(
            st.lists(floats, min_size=draw(st.sampled_from([n, n + 1])), max_size=n + 1)
        ),
    )


@st.composite
def controls(draw) -> CellControl:
    message = CellControl(
        bs_id=draw(int32 | st.integers(0, 1)),
        optimal_speed_mps=draw(floats),
        lanes=draw(int32),
        road_area_m2=draw(floats),
        allocated_channels=draw(floats),
    )
    for field in ("alpha", "t_pilot_s", "message_rate_hz", "speed_limit_mps"):
        if draw(st.booleans()):
            setattr(message.parameters, field, draw(floats))
    return message


@st.composite
def route_requests(draw) -> GetRoute.Request:
    request = GetRoute.Request(
        start_intersection=draw(int64 | st.just(GetRoute.Request.NONE)),
        goal_intersection=draw(int64 | st.just(GetRoute.Request.NONE)),
        gamma_mbps=draw(floats | st.sampled_from([40.0, 55.0])),
        algorithm=draw(names),
        allow_gamma_relaxation=draw(st.booleans()),
        seed=draw(uint32),
        max_top_layer_paths=draw(uint32),
    )
    for point in (request.start_position, request.goal_position):
        point.x, point.y = draw(position())
    return request
