"""Cell graphs G_cell^m and the layered expansion on small hand-checked cases."""

import numpy as np
import pytest
from test_routing_helpers import (
    STRIP,
    cell_map,
    make_cell,
    reentry_cells,
    segment_between,
    split_segment_cells,
)

from ccav_core.cells.disc_cells import disc_cell_map, uniform_disc_cells
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing.cell_graph import CellGraphError
from ccav_core.routing.facade import build_snapshot, route
from ccav_core.routing.layered import SegmentCells, build_layered_cells
from ccav_core.routing.oracle import oracle_graph, oracle_route


def test_split_segment_pieces_end_at_the_core_node():
    strip = STRIP
    esm = np.full(strip.n_segments, 10.0)
    layered = build_layered_cells(strip, esm, split_segment_cells(strip))
    a, b = layered.graphs
    s12, s21 = segment_between(strip, 1, 2), segment_between(strip, 2, 1)
    pieces_a = {
        (a.location(u), a.location(v)): (int(s), x0, x1, t)
        for u, v, s, x0, x1, t in zip(
            a.piece_tail,
            a.piece_head,
            a.piece_segment,
            a.piece_start_m,
            a.piece_end_m,
            a.piece_time_s,
        )
    }
    assert pieces_a[(1, (s12, 50.0))] == (s12, 0.0, 50.0, 5.0)  # covered end up to the core node
    assert pieces_a[((s21, 50.0), 1)] == (s21, 50.0, 100.0, 5.0)
    assert len(pieces_a) == 4  # plus 0 -> 1 and 1 -> 0
    pieces_b = {(b.location(u), b.location(v)) for u, v in zip(b.piece_tail, b.piece_head)}
    assert pieces_b == {(2, 3), (3, 2), ((s12, 50.0), 2), (2, (s21, 50.0))}
    assert {tuple(t) for t in layered.transitions[0].tolist()} == {
        (int(u), 1, int(b.core_lookup[(0, a.location(int(u)))])) for u in a.core_nodes
    }


def test_route_across_a_split_segment():
    strip = STRIP
    snapshot = build_snapshot(strip, np.full(strip.n_segments, 10.0), [split_segment_cells(strip)])
    result = route(snapshot, 0, 3, 55.0)
    assert result.status.name == "OK"
    assert result.intersection_ids == (0, 1, 2, 3)
    assert result.segment_ids == tuple(
        segment_between(strip, u, v) for u, v in [(0, 1), (1, 2), (2, 3)]
    )
    assert result.trip_duration_s == pytest.approx(30.0) and result.length_m == pytest.approx(300.0)
    assert result.cell_sequence == (0, 1) and result.covered_fraction == 1.0
    back = route(snapshot, 3, 0, 55.0)
    assert back.cell_sequence == (1, 0) and back.trip_duration_s == pytest.approx(30.0)


def test_cells_touching_only_at_an_ri():
    strip = STRIP
    a = make_cell(strip, 0, {0, 1}, [(0, 1), (1, 0)], cores=[(1, 1)])
    b = make_cell(strip, 1, {1, 2}, [(1, 2), (2, 1)], cores=[(0, 1)])
    snapshot = build_snapshot(strip, np.full(strip.n_segments, 20.0), [cell_map(a, b)])
    result = route(snapshot, 0, 2, 55.0)
    assert result.intersection_ids == (0, 1, 2) and result.cell_sequence == (0, 1)
    assert result.trip_duration_s == pytest.approx(10.0)
    assert route(snapshot, 0, 3, 55.0).status.name == "NO_ROUTE"  # 3 is in no cell


def test_a_core_node_listed_by_one_cell_only_is_no_transition():
    strip = STRIP
    a = make_cell(strip, 0, {0, 1}, [(0, 1), (1, 0)], cores=[(1, 1)])
    b = make_cell(strip, 1, {1, 2}, [(1, 2), (2, 1)])
    snapshot = build_snapshot(strip, np.full(strip.n_segments, 20.0), [cell_map(a, b)])
    assert route(snapshot, 0, 2, 55.0).status.name == "NO_ROUTE"


def test_runs_that_only_touch_are_not_connected():
    strip = STRIP
    a = make_cell(strip, 0, {0, 1}, [(0, 1)], [(1, 2, 0.0, 50.0)])
    b = make_cell(strip, 1, {2, 3}, [(2, 3)], [(1, 2, 50.0, 100.0)])
    layered = build_layered_cells(strip, np.full(strip.n_segments, 10.0), cell_map(a, b))
    s12 = segment_between(strip, 1, 2)
    assert layered.segment_covered_fraction[s12] == pytest.approx(1.0)
    assert not layered.segment_cc_drivable[s12]
    assert layered.segment_cc_drivable[segment_between(strip, 0, 1)]
    split = build_layered_cells(strip, np.full(strip.n_segments, 10.0), split_segment_cells(strip))
    assert (
        split.segment_cc_drivable[s12] and split.segment_cc_drivable[segment_between(strip, 2, 1)]
    )


def test_zero_speed_segments_are_not_drivable():
    strip = STRIP
    esm = np.full(strip.n_segments, 10.0)
    esm[segment_between(strip, 1, 2)] = 0.0
    snapshot = build_snapshot(strip, esm, [split_segment_cells(strip)])
    assert route(snapshot, 0, 3, 55.0).status.name == "NO_ROUTE"
    assert route(snapshot, 3, 0, 55.0).status.name == "OK"


def test_the_optimum_may_enter_a_cell_twice():
    strip = STRIP
    cells = reentry_cells(strip)
    esm = np.full(strip.n_segments, 10.0)
    snapshot = build_snapshot(strip, esm, [cells])
    fast = route(snapshot, 0, 3, 55.0)
    assert fast.cell_sequence == (0, 1, 0) and fast.intersection_ids == (0, 1, 2, 3)
    assert fast.trip_duration_s == pytest.approx(30.0)
    layered = snapshot.maps[0].layered
    assert oracle_route(oracle_graph(layered), layered, 0, 3).trip_duration_s == pytest.approx(30.0)
    # Remark 2's limit: no simple top-layer path A -> B -> A, so the paper's scheme detours in A.
    paper = route(snapshot, 0, 3, 55.0, "two_layer_paper")
    assert (
        paper.status.name == "OK" and not paper.enumeration_truncated and paper.top_layer_paths == 1
    )
    assert paper.intersection_ids == (0, 1, 5, 6, 2, 3) and paper.trip_duration_s == pytest.approx(
        50.0
    )


def test_cell_map_must_index_cells_by_bs_id():
    strip = STRIP
    a = make_cell(strip, 1, {0, 1}, [(0, 1)])
    with pytest.raises(CellGraphError):
        build_layered_cells(strip, np.full(strip.n_segments, 10.0), cell_map(a))


def test_bad_esm_is_rejected():
    strip = STRIP
    for esm in (
        np.full(strip.n_segments - 1, 10.0),
        np.full(strip.n_segments, np.nan),
        np.full(strip.n_segments, -1.0),
    ):
        with pytest.raises(ValueError):
            build_snapshot(strip, esm, [split_segment_cells(strip)])


def test_disc_cells_follow_the_cell_map_contract():
    network = manhattan_grid(avenues=8, streets=12)
    cells = uniform_disc_cells(network, 6).cells
    assert any(not c.is_empty for c in cells)
    for cell in cells:
        for q in cell.core_nodes:  # listed by both cells, inside both
            twin = [
                k
                for k in cells[q.neighbour_cell_id].core_nodes
                if k.neighbour_cell_id == cell.bs_id
                and (k.intersection_id, k.segment_id, k.offset_m)
                == (q.intersection_id, q.segment_id, q.offset_m)
            ]
            assert len(twin) == 1
            for c in (cell, cells[q.neighbour_cell_id]):
                assert (
                    q.intersection_id in c.intersections
                    if q.intersection_id is not None
                    else any(
                        r.segment_id == q.segment_id and r.start_m < q.offset_m < r.end_m
                        for r in c.segments
                    )
                )
        for s in cell.full_segments:
            assert {network.segment_from[s], network.segment_to[s]} <= cell.intersections
    larger = disc_cell_map(network, [c.bs_xy_m for c in cells], 800.0).cells
    smaller = disc_cell_map(network, [c.bs_xy_m for c in cells], 400.0).cells
    assert all(s.intersections <= b.intersections for s, b in zip(smaller, larger))


def test_segment_cells_finds_the_cells_of_base_and_patch():
    none = np.zeros(0, np.int64)
    index = SegmentCells(np.array([1, 1, 2, 5]), np.array([0, 1, 1, 2]), none, none)
    assert index.cells_of(np.array([1])).tolist() == [0, 1]
    assert index.cells_of(np.array([3])).tolist() == []
    patched = SegmentCells(index.base_segment, index.base_cell, np.array([5, 7]), np.array([0, 0]))
    assert patched.cells_of(np.array([5])).tolist() == [0, 2]
    assert patched.cells_of(np.array([7, 2])).tolist() == [0, 1]


def test_segment_cells_after_updates_hold_every_cell_run():
    network = manhattan_grid(avenues=10, streets=12)
    cells = uniform_disc_cells(network, 12, gamma_mbps=55.0)
    esm = np.full(network.n_segments, 10.0)
    layered = build_layered_cells(network, esm, cells)
    graphs = layered.graphs
    patched = layered.segment_cells.added(graphs, (3,))  # a small patch, kept as one
    assert patched.base_segment is layered.segment_cells.base_segment
    assert len(patched.patch_segment) == len(graphs[3].run_segments)
    for c, g in enumerate(graphs):
        for s in g.run_segments.tolist():
            assert c in patched.cells_of(np.array([s])).tolist()
    merged = layered.segment_cells.added(graphs, tuple(range(len(graphs))))  # too large a patch
    assert len(merged.patch_segment) == 0 and len(merged.base_segment) == len(
        layered.segment_cells.base_segment
    )
