"""The controllers -> Lemma 2 loop: a BS that a solve gives 0 channels keeps its operating point
per channel and is in every later solve, so a map that needs it gives it channels back."""

import numpy as np
import pytest

from ccav_core.cctc.association import serving_association
from ccav_core.cctc.cell_kpi import (
    cell_sum_flow_av_per_min,
    controller_operating_point,
    controller_parameters,
)
from ccav_core.cctc.channel_allocation import allocate_or_share
from ccav_core.cctc.traffic_geometry import (
    cell_geometry,
    lemma2_problem,
    one_way_roads,
    roads_through_cells,
)
from ccav_core.cells.types import CellMap, GammaCell, SegmentCoverage
from ccav_core.model.roadnet import manhattan_grid

TOTAL_CHANNELS = 10.0
PARAMETERS = controller_parameters(1e9)


@pytest.fixture(scope="module")
def grid():
    return manhattan_grid(avenues=2, streets=4, block_length_m=250.0, block_width_m=100.0)


def cell(bs_id: int, bs_xy_m, covers) -> GammaCell:
    return GammaCell(
        bs_id=bs_id,
        bs_xy_m=tuple(bs_xy_m),
        gamma_mbps=55.0,
        epsilon=0.05,
        intersections=frozenset(),
        segments=tuple(SegmentCoverage(s, a, b) for s, a, b in sorted(covers)),
        full_segments=frozenset(),
        core_nodes=(),
    )


def solve(network, cells: CellMap, channels: dict[int, float]) -> dict[int, float]:
    """One turn of the loop: each BS's controller at the channels it holds (its operating point,
    as it publishes it), then the allocator's Lemma 2 solve; the channels per BS it gives."""
    association = serving_association(network, cells)
    roads = roads_through_cells(network, cells, association)
    flow_per_channel = {}
    for bs in channels:
        geometry = cell_geometry(network, cells, bs, PARAMETERS.lane_width_m, roads, association)
        if geometry is None:
            continue
        point = controller_operating_point(PARAMETERS, geometry, channels[bs])
        assert point.speed_mps > 0 and point.avs_per_channel > 0  # with 0 channels too
        assert point.controllable_avs == int(channels[bs] * point.avs_per_channel)
        flow_per_channel[bs] = float(
            cell_sum_flow_av_per_min(point.avs_per_channel, point.speed_mps, geometry, PARAMETERS)
        )
    result, _objective = allocate_or_share(*lemma2_problem(roads, flow_per_channel), TOTAL_CHANNELS)
    return {bs: result.channels.get(str(bs), 0.0) for bs in channels}


def test_a_bs_given_no_channels_gets_them_back_when_a_road_crosses_it(grid) -> None:
    road = next(road for road in one_way_roads(grid) if len(road) == 3)
    first, second, _third = road
    other = next(r for r in one_way_roads(grid) if not set(r) & set(road))[0]
    length = grid.segment_length_m
    site_0 = grid.point_at(first, 0.0)
    site_1 = grid.point_at(other, 0.0)
    # BS 0 serves 50 m of the road, BS 1 a whole segment of another: BS 0's flow per channel
    # (L / C) is the larger, and no road crosses both, so the best total throughput is BS 0 alone
    apart = CellMap(
        55.0,
        0.05,
        (cell(0, site_0, [(first, 0.0, 50.0)]), cell(1, site_1, [(other, 0.0, length[other])])),
        1,
        0,
    )
    equal_share = {0: TOTAL_CHANNELS / 2, 1: TOTAL_CHANNELS / 2}
    channels = solve(grid, apart, equal_share)
    assert channels[1] == 0.0 and channels[0] == pytest.approx(TOTAL_CHANNELS)
    # the map changes: BS 1 now also serves the road's next segment, so the road crosses both
    crossed = CellMap(
        55.0,
        0.05,
        (
            cell(0, site_0, [(first, 0.0, 50.0)]),
            cell(1, site_1, [(other, 0.0, length[other]), (second, 0.0, length[second])]),
        ),
        2,
        0,
    )
    again = solve(grid, crossed, channels)  # BS 1's controller holds 0 channels
    assert again[1] > 0 and again[0] > 0
    assert sum(again.values()) == pytest.approx(TOTAL_CHANNELS)
    assert np.isclose(solve(grid, crossed, again)[1], again[1])  # and stays
