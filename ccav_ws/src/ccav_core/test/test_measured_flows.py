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
from ccav_core.sim.measured_flows import ControllerPoint, measure_flows, spread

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
