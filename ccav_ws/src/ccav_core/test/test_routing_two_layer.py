"""two_layer is the CCR optimum: equal to the oracle on random small cases and on the model
cells of the default scenario; CC-feasible; never faster than Shortest Time; paper mode
agrees unless the optimum enters a cell twice; incremental updates equal a full rebuild."""

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_routing_helpers import draw_disc_case, walk_is_cc_feasible

from ccav_core import chunked, offline
from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.cells.model_cells import cells_from_model
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.model.scenario import load_scenario
from ccav_core.routing.baselines import RoadGraph, cruise_route
from ccav_core.routing.facade import build_snapshot, route, update_snapshot
from ccav_core.routing.oracle import oracle_graph, oracle_route

REL = 1e-9


def same_time(a: float, b: float) -> bool:
    return abs(a - b) <= REL * max(1.0, abs(a), abs(b))


@st.composite
def cases(draw):
    """A random small grid, random disc cells (split segments arise where discs overlap
    between RIs), an ESM from {10, 20, 30} m/s and random queries."""
    network = manhattan_grid(
        avenues=draw(st.integers(2, 5)),
        streets=draw(st.integers(2, 5)),
        block_length_m=draw(st.sampled_from([60.0, 100.0, 150.0])),
        block_width_m=draw(st.sampled_from([60.0, 100.0])),
        two_way=draw(st.booleans()),
    )
    return draw_disc_case(draw, network, max_bs=6, max_queries=8)


@pytest.mark.slow
@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cases())
def test_two_layer_is_the_oracle_optimum_and_cc_feasible(case):
    network, cells, esm, queries = case
    snapshot = build_snapshot(network, esm, [cells])
    layered = snapshot.maps[0].layered
    graph = oracle_graph(layered)
    for start, goal in queries:
        fast = route(snapshot, start, goal, 55.0)
        best = oracle_route(graph, layered, start, goal)
        if start == goal:
            assert (
                fast.status.name == "OK"
                and fast.intersection_ids == (start,)
                and fast.trip_duration_s == 0
            )
            continue
        assert (fast.status.name == "OK") == (best is not None)
        if best is None:
            continue
        assert same_time(fast.trip_duration_s, best.trip_duration_s)
        assert fast.intersection_ids[0] == start and fast.intersection_ids[-1] == goal
        assert walk_is_cc_feasible(network, cells, fast.intersection_ids, fast.segment_ids)
        free = cruise_route(RoadGraph(network, esm), start, goal)  # least cruise time, no CC
        free_s = float(np.sum(network.segment_length_m[free] / esm[free]))
        assert fast.trip_duration_s >= free_s * (1 - REL)
        assert same_time(
            fast.trip_duration_s,
            float(
                np.sum(
                    network.segment_length_m[list(fast.segment_ids)] / esm[list(fast.segment_ids)]
                )
            ),
        )
        paper = route(snapshot, start, goal, 55.0, "two_layer_paper")
        if paper.status.name == "OK":
            assert paper.trip_duration_s >= fast.trip_duration_s * (1 - REL)
            assert walk_is_cc_feasible(network, cells, paper.intersection_ids, paper.segment_ids)
        if not paper.enumeration_truncated and len(set(fast.cell_sequence)) == len(
            fast.cell_sequence
        ):
            assert paper.status.name == "OK" and same_time(
                paper.trip_duration_s, fast.trip_duration_s
            )
        for algorithm in ("greedy", "greedy_cc"):
            greedy = route(snapshot, start, goal, 55.0, algorithm, seed=start)
            if greedy.status.name == "OK" and walk_is_cc_feasible(
                network, cells, greedy.intersection_ids, greedy.segment_ids
            ):
                assert fast.trip_duration_s <= greedy.trip_duration_s * (1 + REL)


@pytest.fixture(scope="module")
def model_snapshot():
    return offline.model_snapshot(load_scenario(), (40.0, 55.0))


def test_two_layer_equals_the_oracle_on_model_cells(model_snapshot):
    rng = np.random.default_rng(7)
    for prepared in model_snapshot.maps:
        layered, cells = prepared.layered, prepared.cell_map
        graph = oracle_graph(layered)
        covered = np.array(sorted(set().union(*(c.intersections for c in cells.cells))))
        found = 0
        for start, goal in rng.choice(covered, size=(60, 2)).tolist():
            fast = route(model_snapshot, start, goal, prepared.gamma_mbps)
            best = oracle_route(graph, layered, start, goal)
            if start == goal or best is None:
                assert fast.status.name == "OK" if start == goal else fast.status.name == "NO_ROUTE"
                continue
            found += 1
            assert same_time(fast.trip_duration_s, best.trip_duration_s)
            assert walk_is_cc_feasible(
                layered.network, cells, fast.intersection_ids, fast.segment_ids
            )
        assert found > 10


def test_paper_mode_on_model_cells(model_snapshot):
    rng = np.random.default_rng(3)
    for start, goal in rng.integers(
        0, model_snapshot.network.n_intersections, size=(15, 2)
    ).tolist():
        fast = route(model_snapshot, start, goal, 55.0)
        paper = route(
            model_snapshot, start, goal, 55.0, "two_layer_paper", max_top_layer_paths=2000
        )
        if fast.status.name != "OK" or start == goal:
            assert paper.status == fast.status
            continue
        if not paper.enumeration_truncated and len(set(fast.cell_sequence)) == len(
            fast.cell_sequence
        ):
            assert same_time(paper.trip_duration_s, fast.trip_duration_s)
        elif paper.status.name == "OK":
            assert paper.trip_duration_s >= fast.trip_duration_s * (1 - REL)


def test_paper_enumeration_bound_is_reported():
    # on one channel (every BS interferes): G_BS at 40 Mbit/s is connected but sparse enough to
    # enumerate all its simple paths (under the default reuse 3 there are more than 10^6)
    scenario = load_scenario()
    radio = scenario.radio_model().with_channels(np.zeros(len(scenario.bs_xy_m), dtype=int))
    model_snapshot = build_snapshot(
        scenario.network,
        scenario.esm_speeds_mps,
        [
            cells_from_model(
                scenario.network,
                radio,
                scenario.bs_xy_m,
                scenario.esm_speeds_mps,
                40.0,
                scenario.epsilon,
                scenario.bin_length_m,
                cell_rule="paper",
            )
        ],
    )
    cells = model_snapshot.maps[0].cell_map.cells
    start, goal = next(
        (s, g)
        for s in sorted(cells[0].intersections)
        for g in sorted(cells[-1].intersections)
        if route(model_snapshot, s, g, 40.0).status.name == "OK"
    )
    cut = route(model_snapshot, start, goal, 40.0, "two_layer_paper", max_top_layer_paths=3)
    assert cut.enumeration_truncated and cut.top_layer_paths <= 3
    full = route(model_snapshot, start, goal, 40.0, "two_layer_paper", max_top_layer_paths=10**6)
    assert not full.enumeration_truncated and full.top_layer_paths > 3 and full.status.name == "OK"
    assert same_time(full.trip_duration_s, route(model_snapshot, start, goal, 40.0).trip_duration_s)


def _assert_same_index(updated, rebuilt) -> None:
    for new, ref in zip(updated.maps, rebuilt.maps):
        for t1, t2 in zip(new.index.tables, ref.index.tables):
            g1, g2 = t1.graph, t2.graph
            for f in dataclasses.fields(g1):
                assert np.array_equal(getattr(g1, f.name), getattr(g2, f.name), equal_nan=True), (
                    f.name
                )
            for name in (
                "cores",
                "from_core_s",
                "from_core_pred",
                "from_core_piece",
                "to_core_s",
                "to_core_next",
                "to_core_piece",
                "overlay_pairs",
                "overlay_pair_s",
            ):
                assert np.array_equal(getattr(t1, name), getattr(t2, name)), name
        for m1, m2 in zip(new.layered.transitions, ref.layered.transitions):
            assert np.array_equal(m1, m2)
        o1, o2 = new.index.overlay, ref.index.overlay
        assert np.array_equal(o1.row_count, o2.row_count)
        for got, want in zip(_overlay_edges(o1), _overlay_edges(o2)):
            assert np.array_equal(got, want)
        # Every potential kept active by the update is feasible on the new overlay.
        tail, head, time_s = o1.live_edges()
        for p in o1.potential_s[o1.active]:
            assert (time_s - p[tail] + p[head] >= -1e-9 * (1 + np.abs(p[tail]))).all()


def _overlay_edges(overlay):
    """The overlay's edges as (tail cell, tail core row, head cell, head core row) and times,
    sorted: independent of how rows are numbered."""
    tail, head, time_s = overlay.live_edges()
    cell, local = overlay.rows.cell, overlay.rows.local
    keys = np.column_stack([cell[tail], local[tail], cell[head], local[head]])
    order = np.lexsort((time_s, *keys.T[::-1]))
    return keys[order], time_s[order]


@pytest.mark.parametrize("chunk_bits", [chunked.CHUNK_BITS, 1])
def test_incremental_update_equals_rebuild(monkeypatch, chunk_bits):
    monkeypatch.setattr(chunked, "CHUNK_BITS", chunk_bits)  # 1: the 6 cells in 3 chunks
    network = manhattan_grid(avenues=6, streets=8, block_length_m=150.0, block_width_m=100.0)
    rng = np.random.default_rng(11)
    bs_xy = rng.uniform((0, 0), (750, 700), size=(6, 2))
    radius = np.full(6, 200.0)
    esm = rng.choice([10.0, 20.0, 30.0], network.n_segments)
    snapshot = build_snapshot(network, esm, [disc_cell_map(network, bs_xy, radius)])
    # One cell's coverage changes (its neighbours' core nodes change with it).
    radius[2] = 140.0
    changed = disc_cell_map(network, bs_xy, radius)
    updated = update_snapshot(snapshot, cell_maps=[changed])
    rebuilt = build_snapshot(network, esm, [changed])
    _assert_same_index(updated, rebuilt)
    old_tables, new_tables = snapshot.maps[0].index.tables, updated.maps[0].index.tables
    reused = [c for c in range(6) if new_tables[c] is old_tables[c]]
    assert 2 not in reused and reused == [
        c for c in range(6) if changed.cells[c] == snapshot.maps[0].cell_map.cells[c]
    ]
    # The ESM of a few segments changes: only cells holding them are recomputed.
    esm2 = esm.copy()
    touched = sorted(updated.maps[0].cell_map.cells[4].full_segments)[:3]
    esm2[touched] = 5.0
    updated2 = update_snapshot(updated, esm_speeds_mps=esm2, esm_revision=1)
    _assert_same_index(updated2, build_snapshot(network, esm2, [changed], esm_revision=1))
    assert updated2.maps[0].index.tables[4] is not new_tables[4]
    for start, goal in rng.integers(0, network.n_intersections, size=(30, 2)).tolist():
        a, b = (
            route(updated2, start, goal, 55.0),
            route(build_snapshot(network, esm2, [changed]), start, goal, 55.0),
        )
        assert a.status == b.status and a.segment_ids == b.segment_ids
