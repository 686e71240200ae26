"""The compiled ALT search (``routing.alt_search``) returns the optimum of a multi-source,
multi-destination query (scipy's Dijkstra from a virtual source as the reference) for any
feasible potentials, also with some of them inactive and with rows of dead ranges; the
overlay's edge and row pools grow without changing an answer, and two updates of the same
snapshot (sharing its pools) are both exact while the snapshot itself stays valid."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra
from test_routing_overlay import assert_oracle
from test_routing_two_layer import _assert_same_index

from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing import overlay as overlay_module
from ccav_core.routing.alt_search import alt_search, scratch_arrays
from ccav_core.routing.facade import build_snapshot, update_snapshot


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2**32 - 1))
def test_alt_search_is_the_optimum(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 40))
    m = int(rng.integers(0, 4 * n))
    tail, head = rng.integers(0, n, m), rng.integers(0, n, m)
    time_s = rng.choice([0.0, 1.0, 2.5, 7.0], m) * rng.uniform(0.5, 1.5, m)
    order = np.lexsort((time_s, head, tail))
    tail, head, time_s = tail[order], head[order], time_s[order]
    first = np.ones(m, bool)  # the fastest of parallel edges (as in the overlay's blocks)
    first[1:] = (tail[1:] != tail[:-1]) | (head[1:] != head[:-1])
    tail, head, time_s = tail[first], head[first], time_s[first]
    # The edges sit in a pool after a block of dead edges, as after an update.
    dead = int(rng.integers(0, 5))
    pool_head = np.concatenate([rng.integers(0, n, dead), head])
    pool_time = np.concatenate([rng.uniform(0, 1, dead), time_s])
    row_start = dead + np.searchsorted(tail, np.arange(n))
    row_end = dead + np.searchsorted(tail, np.arange(n), side="right")
    graph = csr_array((time_s, head, np.searchsorted(tail, np.arange(n + 1))), shape=(n, n))
    landmarks = rng.integers(0, n, 2)
    from_landmark = dijkstra(graph, indices=landmarks)  # d(L, v)
    to_landmark = dijkstra(graph.T.tocsr(), indices=landmarks)  # d(v, L)
    big = 1e6  # unreachable: beyond every finite value, which keeps the potential feasible
    potential = np.vstack(
        [
            np.where(np.isfinite(to_landmark), to_landmark, big),
            -np.where(np.isfinite(from_landmark), from_landmark, big),
        ]
    )
    active = rng.random(len(potential)) < 0.7
    src = rng.choice(n, int(rng.integers(1, min(n, 3) + 1)), replace=False)
    src_s = rng.uniform(0, 3, len(src))
    dst = rng.integers(0, n, int(rng.integers(1, 5)))
    dst_s = rng.uniform(0, 3, len(dst))
    bound_s = float(rng.choice([np.inf, 5.0, 20.0]))
    potential = np.ascontiguousarray(potential.T)  # (rows, K)
    const = (dst_s[None, :] - potential[dst].T).min(axis=1)
    scratch = scratch_arrays(n)
    for epoch in (1, 2):  # a second query on the same scratch arrays gives the same answer
        best, j, rows = alt_search(
            row_start, row_end, pool_head, pool_time, potential, active, const,
            src, src_s, dst, dst_s, bound_s, *scratch, epoch,
        )  # fmt: skip
        from_src = dijkstra(graph, indices=src)  # (len(src), n)
        total = (src_s[:, None] + from_src[:, dst]).min(axis=0) + dst_s
        want = total.min()
        if not want < bound_s:
            assert j == -1
            continue
        assert j >= 0 and abs(best - want) <= 1e-9 * max(1.0, want)
        assert rows[-1] == dst[j] and rows[0] in src
        # The rows are a walk of edges whose time adds up to the answer.
        walk = src_s[np.flatnonzero(src == rows[0])].min() + dst_s[j]
        for a, b in zip(rows[:-1], rows[1:]):
            on = np.flatnonzero((tail == a) & (head == b))
            assert len(on) == 1
            walk += time_s[on[0]]
        assert abs(walk - want) <= 1e-9 * max(1.0, want)


def _grid_case(seed: int):
    rng = np.random.default_rng(seed)
    network = manhattan_grid(avenues=7, streets=8, block_length_m=150.0, block_width_m=100.0)
    bs_xy = rng.uniform((0, 0), (900, 700), size=(7, 2))
    radius = rng.uniform(150.0, 260.0, 7)
    esm = rng.choice([10.0, 20.0, 30.0], network.n_segments)
    return rng, network, bs_xy, radius, esm


@pytest.mark.slow
@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2**32 - 1))
def test_pools_grow_and_updates_of_one_snapshot_share_them(seed):
    rng, network, bs_xy, radius, esm = _grid_case(seed)
    saved = overlay_module.POOL_SLACK, overlay_module.POOL_MARGIN
    overlay_module.POOL_SLACK, overlay_module.POOL_MARGIN = 0.0, 0  # every update overflows
    try:
        base = build_snapshot(network, esm, [disc_cell_map(network, bs_xy, radius)])
        queries = rng.integers(0, network.n_intersections, size=(25, 2)).tolist()
        snapshot = base
        for _ in range(3):  # a chain of updates, each one growing the pools
            radius[int(rng.integers(7))] *= rng.choice([0.75, 1.3])
            snapshot = update_snapshot(snapshot, cell_maps=[disc_cell_map(network, bs_xy, radius)])
            _assert_same_index(
                snapshot, build_snapshot(network, esm, [disc_cell_map(network, bs_xy, radius)])
            )
            assert_oracle(snapshot, queries)
        overlay_module.POOL_SLACK, overlay_module.POOL_MARGIN = saved
        # Two updates of one snapshot append to the same pools: both exact, the base unchanged.
        grown = update_snapshot(base, cell_maps=[base.maps[0].cell_map])
        branches = []
        for factor in (0.7, 1.4):
            changed = radius.copy()
            changed[int(rng.integers(7))] *= factor
            cells = disc_cell_map(network, bs_xy, changed)
            branches.append((update_snapshot(grown, cell_maps=[cells]), cells))
        for branch, cells in branches:
            _assert_same_index(branch, build_snapshot(network, esm, [cells]))
            assert_oracle(branch, queries)
        assert_oracle(grown, queries)
        assert_oracle(base, queries)
    finally:
        overlay_module.POOL_SLACK, overlay_module.POOL_MARGIN = saved


def test_the_heap_pops_in_heapqs_order():
    """The search's array heap pops (key, row) pairs in the order heapq pops such tuples (ties
    in the key broken by the row), also when pushes and pops interleave."""
    import heapq

    from ccav_core.routing.alt_search import _pop, _push

    rng = np.random.default_rng(1)
    keys, rows, size, reference = np.empty(600), np.empty(600, np.int64), 0, []
    for step in range(2000):
        if size < 600 and (size == 0 or rng.random() < 0.6):
            key, row = float(rng.integers(0, 20)), int(rng.integers(0, 50))  # many ties
            _push(keys, rows, size, key, row)
            size += 1
            heapq.heappush(reference, (key, row))
        else:
            assert _pop(keys, rows, size) == heapq.heappop(reference), step
            size -= 1
