"""Lanes, road area and one-way roads of cells; the ESM rule."""

import numpy as np
import pytest

from ccav_core.cctc.association import serving_association
from ccav_core.cctc.esm import effective_speed_map
from ccav_core.cctc.traffic_geometry import (
    cell_geometry,
    cell_lanes,
    entry_lanes,
    one_way_roads,
    roads_through_cells,
)
from ccav_core.cells.types import CellMap, GammaCell, SegmentCoverage
from ccav_core.model.roadnet import manhattan_grid


@pytest.fixture(scope="module")
def grid():
    return manhattan_grid(avenues=3, streets=4, block_length_m=250.0, block_width_m=100.0)


def segment_between(network, a: int, b: int) -> int:
    return int(np.flatnonzero((network.segment_from == a) & (network.segment_to == b))[0])


def cell(bs_id, network, covers, intersections, bs_xy_m=(0.0, 0.0)) -> GammaCell:
    segments = tuple(SegmentCoverage(s, a, b) for s, a, b in covers)
    full = frozenset(s for s, a, b in covers if a == 0 and b == network.segment_length_m[s])
    return GammaCell(bs_id, bs_xy_m, 55.0, 0.05, frozenset(intersections), segments, full, ())


def test_one_way_roads_are_the_grid_lines_in_each_direction(grid) -> None:
    roads = one_way_roads(grid)
    assert sorted(s for road in roads for s in road) == list(range(grid.n_segments))  # each once
    assert len(roads) == 2 * (3 + 4)  # every avenue and street, both directions
    for road in roads:
        headings = {
            tuple(
                np.round(
                    grid.intersection_xy_m[grid.segment_to[s]]
                    - grid.intersection_xy_m[grid.segment_from[s]]
                )
                / grid.segment_length_m[s]
            )
            for s in road
        }
        assert len(headings) == 1  # straight
        for before, after in zip(road, road[1:]):
            assert grid.segment_to[before] == grid.segment_from[after]  # connected in order


def test_lanes_sum_the_road_parts_and_area_the_covered_surface(grid) -> None:
    roads = one_way_roads(grid)
    road = next(r for r in roads if len(r) >= 2)
    first, second = road[0], road[1]
    reverse = int(grid.segment_reverse[first])
    length = grid.segment_length_m
    cells = CellMap(
        55.0,
        0.05,
        (
            cell(0, grid, [(first, 0.0, length[first]), (reverse, 0.0, 60.0)], set()),
            cell(1, grid, [(second, 0.0, length[second])], set()),
        ),
        1,
        0,
    )
    geometry = cell_geometry(grid, cells, 0, lane_width_m=3.0)
    # cell 0 holds a part of two one-way roads (the road and its reverse direction)
    assert geometry.lanes == grid.segment_lanes[first] + grid.segment_lanes[reverse]
    assert geometry.road_area_m2 == pytest.approx(
        3.0 * (length[first] * grid.segment_lanes[first] + 60.0 * grid.segment_lanes[reverse])
    )
    assert cell_lanes(roads_through_cells(grid, cells)) == {
        "0": geometry.lanes,
        "1": grid.segment_lanes[second],
    }
    empty = CellMap(55.0, 0.05, (cell(0, grid, [], set()),), 1, 0)
    assert cell_geometry(grid, empty, 0, 3.0) is None


def test_roads_through_cells_follow_the_road_order(grid) -> None:
    roads = one_way_roads(grid)
    road = next(r for r in roads if len(r) >= 2)
    first, second = road[0], road[1]
    length = grid.segment_length_m
    cells = CellMap(
        55.0,
        0.05,
        (
            cell(0, grid, [(first, 0.0, length[first])], set()),
            cell(1, grid, [(second, 0.0, length[second])], set()),
        ),
        1,
        0,
    )
    through = [r for r in roads_through_cells(grid, cells) if len(r.segments) > 1]
    assert len(through) == 1
    assert [part.cell for part in through[0].segments] == ["0", "1"]


def test_esm_takes_the_slowest_covering_cell_capped_by_the_limit(grid) -> None:
    a, b, c = 0, 1, 2
    near_c = tuple(grid.point_at([c], [grid.segment_length_m[c] / 2])[0])
    cells = CellMap(
        55.0,
        0.05,
        (
            cell(0, grid, [(a, 0.0, 10.0), (b, 0.0, 5.0)], set(), (1e4, 1e4)),
            cell(1, grid, [(b, 5.0, 20.0)], set(), near_c),
        ),
        1,
        0,
    )
    speeds = effective_speed_map(grid, cells, {0: 12.0, 1: 8.0})
    assert speeds[a] == 12.0 and speeds[b] == 8.0  # b is in both cells: the slower v*
    assert speeds[c] == 8.0  # uncovered: the v* of the BS nearest to it
    assert (
        effective_speed_map(grid, cells, {0: 1e6})[a] == grid.segment_speed_limit_mps[a]
    )  # capped
    assert np.array_equal(effective_speed_map(grid, cells, {}), grid.segment_speed_limit_mps)


@pytest.mark.parametrize(
    ("hole_bs", "far_stretch", "lanes_l", "lanes_as_visits"),
    [
        (1, False, 4, 2),  # a 20 m stretch of BS 1: L counts the road again, a visit goes on
        (None, True, 2, 4),  # 20 m unserved, then 200 m unserved: L never counts it again
    ],
)
def test_entry_lanes_count_a_road_again_only_after_a_long_stretch_outside(
    grid, hole_bs, far_stretch, lanes_l, lanes_as_visits
) -> None:
    first, second = segment_between(grid, 0, 1), segment_between(grid, 1, 2)  # street 0, east
    covers = [(first, 0.0, 100.0), (first, 120.0, 250.0)] + [(second, 200.0, 250.0)] * far_stretch
    cells = [cell(0, grid, covers, {0})]
    if hole_bs is not None:
        cells.append(cell(hole_bs, grid, [(first, 100.0, 120.0)], set(), (250.0, 0.0)))
    cell_map = CellMap(55.0, 0.05, tuple(cells), 1, 1)
    association = serving_association(grid, cell_map)
    assert association.bs_of(first, 110.0) == (-1 if hole_bs is None else hole_bs)
    assert cell_lanes(roads_through_cells(grid, cell_map, association))["0"] == lanes_l
    assert entry_lanes(grid, association)[0] == lanes_as_visits
    assert entry_lanes(grid, association, gap_m=10.0)[0] == 2 * (2 + far_stretch)  # 20 m > 10
