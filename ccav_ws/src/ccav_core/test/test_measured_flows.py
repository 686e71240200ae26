"""Lemma 1 / Lemma 2 measured from AV states: entries per minute, occupancy, eq. (flow), spreads."""

from __future__ import annotations

import numpy as np
import pytest

from ccav_core.cctc.association import serving_association
from ccav_core.cctc.channel_allocation import Cell, allocate_channels
from ccav_core.cctc.traffic_geometry import cell_lanes, road_parts, roads_through_cells
from ccav_core.cells.model_cells import cells_from_model
from ccav_core.model.radio import RadioModel
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.sim.measured_flows import (
    ControllerPoint,
    FlowMeasurementError,
    measure_flows,
    spread,
)

LANE_WIDTH_M = 3.0


@pytest.fixture(scope="module")
def area():
    network = manhattan_grid(6, 2, 250.0, 100.0)
    bs_xy = [[250.0, 0.0], [1000.0, 100.0]]
    radio = RadioModel(network, bs_xy, seed=1)
    cell_map = cells_from_model(
        network, radio, bs_xy, np.full(network.n_segments, 20.0), 55.0, 0.05
    )
    return network, cell_map


def test_cell_and_road_flows_follow_from_the_states(area):
    network, cell_map = area
    association = serving_association(network, cell_map)
    roads = roads_through_cells(network, cell_map, association)
    parts = next(p for _index, p in road_parts(network, association) if len(p) == 2)
    a, b = parts[0].bs_id, parts[1].bs_id
    # a point in each part (the middle of its first run): the states carry segment and offset
    first, second = (association.runs[part.run_indices[0]] for part in parts)
    point = {r: (r.segment_id, (r.start_m + r.end_m) / 2) for r in (first, second)}
    # AV "x" 4 ticks on `first`, 6 on `second`; AV "y" 10 ticks on `first`; one state per second
    t_s = np.concatenate([np.arange(10.0), np.arange(10.0)])
    av = np.array(["x"] * 10 + ["y"] * 10)
    segment, offset = np.array([point[first]] * 4 + [point[second]] * 6 + [point[first]] * 10).T
    speed = np.array([5.0] * 4 + [10.0] * 6 + [8.0] * 10)
    lanes = cell_lanes(roads)
    controllers = {
        bs: ControllerPoint(11.0, 40, lanes[str(bs)], 4000.0 * (bs + 1), 2.0, 30.0 * (bs + 1))
        for bs in (a, b)
    }
    cells = [
        Cell(str(bs), p.cell_sum_flow_av_per_min / p.allocated_channels, lanes[str(bs)])
        for bs, p in controllers.items()
    ]
    multi = [r for r in roads if len(r.segments) >= 2]
    allocation = allocate_channels(cells, multi, 4.0)
    channels = {int(name): value for name, value in allocation.channels.items()}
    # states in shuffled order: the measurement sorts them by AV and time
    order = np.random.default_rng(0).permutation(len(t_s))
    result = measure_flows(
        network,
        cell_map,
        t_s[order],
        av[order],
        segment[order].astype(np.int64),
        offset[order],
        speed[order],
        controllers,
        channels,
        LANE_WIDTH_M,
    )
    assert result.window_s == 9.0
    minutes = 9.0 / 60.0
    by_bs = {c.bs_id: c for c in result.cells}
    assert by_bs[a].measured_av_per_min == pytest.approx(2 / minutes)  # x and y entered a
    assert by_bs[b].measured_av_per_min == pytest.approx(1 / minutes)
    # occupancy: each sample stands for 1 s (the last of an AV as long as the one before)
    assert by_bs[a].mean_avs == pytest.approx(14 / 9) and by_bs[b].mean_avs == pytest.approx(6 / 9)
    assert by_bs[a].mean_speed_mps == pytest.approx((4 * 5.0 + 10 * 8.0) / 14)
    point = controllers[b]
    assert by_bs[b].model_at_measured_av_per_min == pytest.approx(
        60.0 * point.lanes * LANE_WIDTH_M * (6 / 9) * 10.0 / point.road_area_m2
    )
    assert by_bs[b].lemma1_capacity_av_per_min == point.cell_sum_flow_av_per_min
    # roads: Lemma 2's allocation matches every road's flows, the equal split does not here
    assert result.roads and all(
        spread(r.lemma2_av_per_min) == pytest.approx(1.0) for r in result.roads
    )
    assert max(spread(r.equal_split_av_per_min) for r in result.roads) > 1.01
    driven = next(
        r for r in result.roads if r.cells == (str(a), str(b)) and r.measured_av_per_min[0] > 0
    )
    assert driven.measured_av_per_min == pytest.approx((2 / minutes, 1 / minutes))
    assert spread(driven.measured_av_per_min) == pytest.approx(2.0)


def test_no_states_measure_nothing(area):
    network, cell_map = area
    point = ControllerPoint(11.0, 40, 4, 4000.0, 2.0, 30.0)
    empty = np.zeros(0)
    result = measure_flows(
        network,
        cell_map,
        empty,
        empty.astype(str),
        empty.astype(np.int64),
        empty,
        empty,
        {0: point},
        {0: 2.0},
        3.0,
    )
    assert result.window_s == 0.0 and result.cells[0].measured_av_per_min == 0.0
    assert result.cells[0].mean_avs == 0.0


def _two_points(network, cell_map):
    """A point served by BS a and one served by BS b (the middles of a run of each)."""
    association = serving_association(network, cell_map)
    run_a = association.runs[0]
    run_b = next(r for r in association.runs if r.bs_id != run_a.bs_id)
    return (
        (run_a.bs_id, run_a.segment_id, (run_a.start_m + run_a.end_m) / 2),
        (run_b.bs_id, run_b.segment_id, (run_b.start_m + run_b.end_m) / 2),
    )


def _measure(network, cell_map, points, speed_mps, controllers):
    """One AV, one state per second at the given (segment, offset) points and speeds."""
    segment, offset = np.array(points, dtype=float).T
    return measure_flows(
        network,
        cell_map,
        np.arange(float(len(points))),
        np.array(["x"] * len(points)),
        segment.astype(np.int64),
        offset,
        np.asarray(speed_mps, dtype=float),
        controllers,
        {bs: 2.0 for bs in controllers},
        LANE_WIDTH_M,
    )


@pytest.mark.parametrize("elsewhere", ["other_bs", "no_bs"])
@pytest.mark.parametrize(("outside_states", "visits"), [(1, 1), (5, 1), (6, 2)])
def test_a_visit_survives_a_short_gap_and_ends_at_a_long_one(
    area, elsewhere, outside_states, visits
):
    network, cell_map = area
    (a, *in_a), (b, *in_b) = _two_points(network, cell_map)
    gap = tuple(in_b) if elsewhere == "other_bs" else (-1, float("nan"))  # -1: in a junction
    points = [tuple(in_a)] * 3 + [gap] * outside_states + [tuple(in_a)] * 3
    speed = 10.0  # m/s: each state outside drives 10 m there (REENTRY_GAP_M = 50 m)
    point = ControllerPoint(11.0, 40, 4, 6000.0, 2.0, 30.0)
    result = _measure(network, cell_map, points, [speed] * len(points), {a: point, b: point})
    by_bs = {c.bs_id: c for c in result.cells}
    minutes = result.window_s / 60.0
    assert by_bs[a].measured_av_per_min * minutes == pytest.approx(visits)
    assert by_bs[a].trip_starts_av_per_min * minutes == pytest.approx(1)  # it started in a
    assert by_bs[b].measured_av_per_min * minutes == pytest.approx(int(elsewhere == "other_bs"))
    # 6 states of 1 s at 10 m/s in a, over `visits` visits; eq. (flow) relates to it exactly
    assert by_bs[a].driven_per_visit_m == pytest.approx(60.0 / visits)
    assert by_bs[a].lane_length_per_lane_m == pytest.approx(6000.0 / (LANE_WIDTH_M * 4))
    assert by_bs[a].measured_av_per_min / by_bs[a].model_at_measured_av_per_min == pytest.approx(
        by_bs[a].lane_length_per_lane_m / by_bs[a].driven_per_visit_m
    )


def test_the_gap_is_distance_driven_not_time(area):
    network, cell_map = area
    (a, *in_a), (b, *in_b) = _two_points(network, cell_map)
    # 20 s outside, standing (a red light in a coverage hole), then back: one visit
    points = [tuple(in_a)] * 3 + [(-1, float("nan"))] * 20 + [tuple(in_a)] * 3
    speed = [10.0] * 3 + [0.0] * 20 + [10.0] * 3
    point = ControllerPoint(11.0, 40, 4, 6000.0, 2.0, 30.0)
    result = _measure(network, cell_map, points, speed, {a: point})
    assert result.cells[0].measured_av_per_min * result.window_s / 60.0 == pytest.approx(1)


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("t_s", np.array([0.0, np.nan]), "t_s: must be finite"),
        ("speed_mps", np.array([1.0, -1.0]), "speed_mps: must be finite and >= 0"),
        ("speed_mps", np.array([1.0, np.inf]), "speed_mps: must be finite and >= 0"),
        ("av_ids", np.array(["x"]), r"av_ids: shape \(1,\), t_s has \(2,\)"),
        ("segment_ids", np.array([0.5, 1.0]), "segment_ids: integers"),
        ("lane_width_m", 0.0, "lane_width_m: must be finite and > 0"),
    ],
)
def test_states_it_cannot_use_are_refused_with_a_typed_error(area, field, value, message):
    network, cell_map = area
    arguments = {
        "t_s": np.array([0.0, 1.0]),
        "av_ids": np.array(["x", "x"]),
        "segment_ids": np.array([0, 0], dtype=np.int64),
        "offsets_m": np.array([1.0, 2.0]),
        "speed_mps": np.array([1.0, 1.0]),
        "lane_width_m": LANE_WIDTH_M,
    }
    arguments[field] = value
    point = ControllerPoint(11.0, 40, 4, 6000.0, 2.0, 30.0)
    with pytest.raises(FlowMeasurementError, match=message):
        measure_flows(network, cell_map, controllers={0: point}, channels={0: 2.0}, **arguments)
