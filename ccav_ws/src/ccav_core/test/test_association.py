"""The association rule: each covered road point served by one BS, the nearest covering one; L, C
and Lemma 2's road parts follow from what each BS serves (cells overlap, a BS may own several)."""

import numpy as np
import pytest
from small_grid_cells import cell, small_grid

from ccav_core.cctc.association import serving_association
from ccav_core.cctc.traffic_geometry import (
    cell_geometry,
    cell_lanes,
    one_way_roads,
    roads_through_cells,
)
from ccav_core.cells.types import CellMap, GammaCell

LANE_WIDTH_M = 3.0


@pytest.fixture(scope="module")
def grid():
    return small_grid()


def cell_map(*cells: GammaCell) -> CellMap:
    return CellMap(55.0, 0.05, cells, 1, 0)


def straight_road(grid) -> list[int]:
    """The segments of a straight one-way road of three segments, in driving order."""
    return list(next(road for road in one_way_roads(grid) if len(road) == 3))


def test_overlapping_cells_split_a_segment_at_the_midpoint_between_their_bss(grid) -> None:
    (segment, *_rest) = straight_road(grid)
    start, end = grid.point_at([segment, segment], [0.0, grid.segment_length_m[segment]])
    length = float(grid.segment_length_m[segment])
    both = cell_map(  # both cells cover the whole segment; each BS stands off one end
        cell(0, start + [-10.0, 0.0], [(segment, 0.0, length)]),
        cell(1, end + [-10.0, 0.0], [(segment, 0.0, length)]),
    )
    association = serving_association(grid, both)
    runs = [association.runs[k] for k in association.segment_run_indices(segment)]
    assert [(r.bs_id, r.start_m, r.end_m) for r in runs] == [
        (0, 0.0, length / 2),
        (1, length / 2, length),
    ]
    assert association.bs_of(segment, 10.0) == 0 and association.bs_of(segment, length - 1) == 1
    # a point only one cell covers goes to it, however far its BS; no cell: no BS
    far = cell_map(
        cell(0, start, [(segment, 0.0, 40.0)]),
        cell(1, end + [0.0, 5000.0], [(segment, 20.0, length)]),
    )
    association = serving_association(grid, far)
    assert [association.bs_of(segment, x) for x in (10.0, 30.0, 60.0)] == [0, 0, 1]
    assert association.bs_of(segment, -1.0) == -1 and association.bs_of(-1, 0.0) == -1
    assert association.bs_of(segment, float("nan")) == -1


def test_a_bs_with_two_cells_serves_both_and_counts_their_lanes(grid) -> None:
    first, _second, third = straight_road(grid)
    site = grid.point_at(first, 0.0)
    length = grid.segment_length_m
    two = cell_map(  # BS 3 owns two cells (listed apart), BS 0 none; the index is not the BS
        cell(3, site, [(first, 0.0, length[first])]),
        cell(5, site + [0.0, 1e4], [(third, 0.0, 50.0)]),
        cell(3, site, [(third, 50.0, length[third])]),
    )
    association = serving_association(grid, two)
    assert association.served_bs_ids == {3, 5}
    geometry = cell_geometry(grid, two, 3, LANE_WIDTH_M)
    lanes = grid.segment_lanes
    assert geometry.road_area_m2 == pytest.approx(
        LANE_WIDTH_M * (length[first] * lanes[first] + (length[third] - 50.0) * lanes[third])
    )
    (road,) = [r for r in roads_through_cells(grid, two) if len(r.segments) > 1]
    assert [p.cell for p in road.segments] == ["3", "5", "3"]  # 3 enters, leaves, enters again
    assert geometry.lanes == cell_lanes([road])["3"] == lanes[first] + lanes[third]
    assert cell_geometry(grid, two, 0, LANE_WIDTH_M) is None  # a BS without a cell serves nothing


def test_a_road_crossing_three_overlapping_cells_has_three_parts_in_order(grid) -> None:
    road = straight_road(grid)
    length = grid.segment_length_m
    assert np.all(length[road] == 100.0)
    xy = [grid.point_at(s, 20.0) for s in road]  # BSs 100 m apart, 20 m into each segment
    whole = [(s, 0.0, float(length[s])) for s in road]
    cells = cell_map(  # every cell covers the whole road: the nearest BS serves each stretch
        cell(0, xy[0], whole), cell(1, xy[1], whole), cell(2, xy[2], whole)
    )
    association = serving_association(grid, cells)
    (through,) = [r for r in roads_through_cells(grid, cells, association) if len(r.segments) > 1]
    assert [p.cell for p in through.segments] == ["0", "1", "2"]
    # the boundaries lie halfway between neighbouring BSs, inside segments (sub-segment parts)
    assert [(r.segment_id, r.start_m, r.bs_id) for r in association.runs if r.start_m > 0] == [
        (road[0], 70.0, 1),
        (road[1], 70.0, 2),
    ]


def test_every_bs_serving_road_has_lanes_and_road_area(grid) -> None:
    """Random overlapping cells (BS ids repeat, some BSs own none): every covered point is served
    by exactly one BS among those covering it, and every BS serving road has L >= 1, C > 0."""
    rng = np.random.default_rng(0)
    length = grid.segment_length_m
    for _trial in range(30):
        cells = []
        for _k in range(int(rng.integers(1, 8))):
            bs = int(rng.integers(0, 5))
            chosen = rng.choice(grid.n_segments, size=int(rng.integers(1, 6)), replace=False)
            covers = []
            for s in chosen.tolist():
                a, b = np.sort(rng.integers(0, int(length[s] // 10) + 1, size=2) * 10.0)
                if b > a:
                    covers.append((s, float(a), float(b)))
            cells.append(cell(bs, rng.uniform(-200, 1000, size=2), covers))
        cells_map = cell_map(*cells)
        association = serving_association(grid, cells_map)
        roads = roads_through_cells(grid, cells_map, association)
        for bs in association.served_bs_ids:
            geometry = cell_geometry(grid, cells_map, bs, LANE_WIDTH_M, roads, association)
            assert geometry is not None and geometry.lanes >= 1 and geometry.road_area_m2 > 0
        served_m = sum(r.end_m - r.start_m for r in association.runs)
        union_m = 0.0
        for s in range(grid.n_segments):
            marks = np.zeros(int(length[s]) + 1, dtype=bool)
            for c in cells:
                for cover in c.segments:
                    if cover.segment_id == s:
                        marks[int(cover.start_m) : int(cover.end_m)] = True
            union_m += marks.sum()
            for x in np.arange(0.5, length[s], 5.0):
                covering = {
                    c.bs_id
                    for c in cells
                    for cover in c.segments
                    if cover.segment_id == s and cover.start_m <= x <= cover.end_m
                }
                bs = association.bs_of(s, float(x))
                assert (bs in covering) if covering else bs == -1
        assert served_m == pytest.approx(union_m)  # no overlap, nothing covered left out
