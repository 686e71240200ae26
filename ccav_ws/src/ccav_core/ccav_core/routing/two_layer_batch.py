"""Two-layer routes for many queries in one compiled pass (``route_many``; the batch service).

``TwoLayerIndex.route`` answers one query with a few compiled calls glued by Python (the
look-ups of the ends' cells, the attachments, the overlay search, the unrolling of the overlay
path into Step 2 tree paths, the walk that describes the route); here the same steps run for a
whole batch inside one numba function, so a route costs the search and not the glue. For the
kernel, every cell's Step 2 table lives in the flat arrays of a ``TablePool``: an append-only
store shared by an index and its updates, which appends the tables of the cells an update
rebuilt, the first time a batch is routed on it, and copies the live ones into larger arrays
when it is full (older indexes keep the arrays they were given). The answers are
``TwoLayerIndex.route``'s, field for field (tested): the same candidates in the same order,
the same search (``alt_search``) and the same walk (``cell_graph_kernels.walk_pieces``), durations summed as
numpy sums them. The kernel leaves to ``TwoLayerIndex.route`` a query whose best candidate may be the
direct route inside a cell where neither end is a core node (a Dijkstra in the cell).
"""

from __future__ import annotations

import threading
import weakref
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.kernels import kernel
from ccav_core.routing.alt_search import alt_search
from ccav_core.routing.cell_graph_kernels import walk_pieces
from ccav_core.routing.overlay import SEARCH_THREADS, goal_constants

if TYPE_CHECKING:
    from ccav_core.routing.two_layer import IntraCellTables, TwoLayerIndex

POOL_SLACK = 0.25  # spare share of a grown pool ...
POOL_MARGIN = 1 << 16  # ... plus this many values
ROUTED, NOT_FOUND, PER_QUERY = 0, 1, 2  # the kernel's outcome of a query
MIN_CHUNK = 128  # queries per thread of a batch, at least
_THREADS = ThreadPoolExecutor(max(1, SEARCH_THREADS - 1), thread_name_prefix="route_many")


@dataclass(frozen=True, eq=False)
class FlatTables:
    """The Step 2 tables of one index's cells in a pool's arrays. Cell c's block: ``floats``
    from ``float_at[c]``: from_core_s then to_core_s (C x n each, C core rows, n nodes);
    ``ints`` from ``int_at[c]``: from_core_pred, from_core_piece, to_core_next,
    to_core_piece (C x n each); ``longs`` from ``long_at[c]``: cores (C), core_position (n)."""

    floats: NDArray[np.float64]
    ints: NDArray[np.int32]
    longs: NDArray[np.int64]
    float_at: NDArray[np.int64]
    int_at: NDArray[np.int64]
    long_at: NDArray[np.int64]
    n_nodes: NDArray[np.int64]
    n_cores: NDArray[np.int64]


class TablePool:
    """Append-only flat arrays of IntraCellTables (see the module docstring), thread-safe."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._arrays = (np.empty(0), np.empty(0, np.int32), np.empty(0, np.int64))
        self._used = [0, 0, 0]
        self._where: weakref.WeakKeyDictionary[IntraCellTables, tuple[int, int, int]] = (
            weakref.WeakKeyDictionary()
        )

    def __getstate__(self) -> dict:  # pickled empty: the tables are appended again on first use
        return {}

    def __setstate__(self, state: dict) -> None:
        self.__init__()

    def flat(self, tables: Sequence[IntraCellTables]) -> FlatTables:
        """The tables' blocks, appending those not in the pool yet."""
        with self._lock:
            missing = [t for t in tables if t not in self._where]
            needed = [sum(_sizes(t)[i] for t in missing) for i in range(3)]
            if any(u + n > len(a) for u, n, a in zip(self._used, needed, self._arrays)):
                self._grow(tables)
                missing = list(tables)
            for table in missing:
                self._where[table] = tuple(self._append(table))
            at = np.array([self._where[t] for t in tables], np.int64).reshape(-1, 3)
        return FlatTables(
            *self._arrays,
            at[:, 0].copy(),
            at[:, 1].copy(),
            at[:, 2].copy(),
            np.array([t.graph.n_nodes for t in tables], np.int64),
            np.array([len(t.cores) for t in tables], np.int64),
        )

    def _grow(self, live: Sequence[IntraCellTables]) -> None:
        """New arrays with room for ``live`` (which the caller appends) and more."""
        total = [sum(_sizes(t)[i] for t in live) for i in range(3)]
        self._arrays = tuple(
            np.empty(int(n * (1 + POOL_SLACK)) + POOL_MARGIN, a.dtype)
            for n, a in zip(total, self._arrays)
        )
        self._used = [0, 0, 0]
        self._where = weakref.WeakKeyDictionary()

    def _append(self, table: IntraCellTables):
        parts = (
            (table.from_core_s, table.to_core_s),
            (table.from_core_pred, table.from_core_piece, table.to_core_next, table.to_core_piece),
            (table.cores, table.core_position),
        )
        for i, (array, arrays) in enumerate(zip(self._arrays, parts)):
            start = self._used[i]
            for part in arrays:
                array[self._used[i] : self._used[i] + part.size] = part.reshape(-1)
                self._used[i] += part.size
            yield start


def _sizes(table: IntraCellTables) -> tuple[int, int, int]:
    block = len(table.cores) * table.graph.n_nodes
    return 2 * block, 4 * block, len(table.cores) + table.graph.n_nodes


@dataclass(frozen=True, eq=False)
class ManyRoutes:
    """The routes of a batch as CSR columns (``batch.RouteColumns``' layout): ``routed[q]`` says
    whether query q got a route here (the columns are empty for the others), ``not_found[q]``
    that it has none."""

    routed: NDArray[np.bool_]
    not_found: NDArray[np.bool_]  # searched, no route (the others are left to index.route)
    intersection_ids: NDArray[np.int64]
    intersection_ids_offsets: NDArray[np.int64]
    segment_ids: NDArray[np.int64]
    segment_ids_offsets: NDArray[np.int64]
    cell_sequence: NDArray[np.int64]
    cell_sequence_offsets: NDArray[np.int64]
    trip_duration_s: NDArray[np.float64]  # NaN where not routed
    length_m: NDArray[np.float64]


def route_many(index: TwoLayerIndex, starts: ArrayLike, goals: ArrayLike) -> ManyRoutes:
    """``index.route(s, g)`` for every pair (valid RI ids, s != g): a route or none, except for
    the queries left to ``index.route`` (neither routed nor not_found). A batch of at least
    2 x MIN_CHUNK queries is split between up to SEARCH_THREADS threads (the kernel runs
    without the GIL), each with its own search scratch."""
    starts = np.ascontiguousarray(starts, np.int64)
    goals = np.ascontiguousarray(goals, np.int64)
    layered, overlay, flat = index.layered, index.overlay, index.flat
    query, (states_ptr, by_ri) = layered.query_index, layered.network.turn_states.by_intersection
    rows = overlay.rows
    count = max(1, min(len(rows.scratches), len(starts) // MIN_CHUNK))
    bounds = np.linspace(0, len(starts), count + 1).astype(np.int64).tolist()

    def chunk(i: int) -> tuple:
        lo, hi, search = bounds[i], bounds[i + 1], rows.scratches[i]
        with search.lock:
            scratch, epoch = search.next_epoch(max(hi - lo, 1))
            return _route_many(
                starts[lo:hi], goals[lo:hi],
                query.base_ptr, query.base_cell, query.base_local, query.patched,
                query.patch_state, query.patch_cell, query.patch_local, query.piece_start,
                query.base_pieces.ids, query.base_pieces.numbers,
                query.patch_pieces.ids, query.patch_pieces.numbers,
                states_ptr, by_ri,
                flat.floats, flat.ints, flat.longs, flat.float_at, flat.int_at, flat.long_at,
                flat.n_nodes, flat.n_cores,
                overlay.row_first, overlay.row_count, overlay.row_start, overlay.row_end,
                overlay.edges.head, overlay.edges.time_s, rows.potential_s, overlay.active,
                rows.cell, rows.local,
                *scratch, epoch,
            )  # fmt: skip

    others = [_THREADS.submit(chunk, i) for i in range(1, count)]
    parts = [chunk(0), *(f.result() for f in others)]
    outcome = np.concatenate([p[0] for p in parts])
    columns = [_joined([(p[k], p[k + 1]) for p in parts]) for k in (1, 3, 5)]
    (ri_at, ris), (segment_at, segments), (cell_at, cells) = columns
    return ManyRoutes(
        outcome == ROUTED,
        outcome == NOT_FOUND,
        ris,
        ri_at,
        segments,
        segment_at,
        cells,
        cell_at,
        np.concatenate([p[7] for p in parts]),
        np.concatenate([p[8] for p in parts]),
    )


def _joined(parts: list[tuple[NDArray[np.int64], NDArray]]) -> tuple[NDArray[np.int64], NDArray]:
    """One CSR column (offsets, values) from consecutive ones (the kernel's values arrays have
    spare room past their last offset)."""
    shifts = np.cumsum([0] + [int(at[-1]) for at, _ in parts])
    offsets = np.concatenate([[0]] + [at[1:] + shift for (at, _), shift in zip(parts, shifts)])
    return offsets.astype(np.int64), np.concatenate([v[: at[-1]] for at, v in parts])


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernel before the first batch: an empty one."""
    none, one = np.zeros(0, np.int64), np.zeros(1, np.int64)
    f, b, i32 = np.zeros(0), np.zeros(0, np.bool_), np.zeros(0, np.int32)
    _route_many(
        none, none, one, none, none, b, none, none, none, none,
        np.zeros((0, 2), np.int64), np.zeros((0, 3)), np.zeros((0, 2), np.int64), np.zeros((0, 3)),
        one, none, f, i32, none, none, none, none, none, none,
        none, none, none, none, none, f, np.zeros((0, 1)), b, none, none,
        f, none, f, i32, f, none, i32, 1,
    )  # fmt: skip


@kernel
def _at_state(
    state, base_ptr, base_cell, base_local, patched, patch_state, patch_cell, patch_local
):
    """``QueryIndex.at_state``: (cells, local nodes) of a turn state, by cell id (base entries of
    unpatched cells and patch entries merged; a cell holds a state once)."""
    lo, hi = base_ptr[state], base_ptr[state + 1]
    p_lo = np.searchsorted(patch_state, state)
    p_hi = np.searchsorted(patch_state, state, side="right")
    cells = np.empty(hi - lo + p_hi - p_lo, np.int64)
    local = np.empty(len(cells), np.int64)
    n, b, p = 0, lo, p_lo
    while b < hi or p < p_hi:
        if b < hi and patched[base_cell[b]]:
            b += 1
        elif p >= p_hi or (b < hi and base_cell[b] <= patch_cell[p]):
            cells[n], local[n] = base_cell[b], base_local[b]
            n, b = n + 1, b + 1
        else:
            cells[n], local[n] = patch_cell[p], patch_local[p]
            n, p = n + 1, p + 1
    return cells[:n], local[:n]


@kernel
def _tree_walk(ints, tree_at, piece_at, n, row, root, node, towards_node, out, count):
    """``two_layer._tree_path`` on a flat table: appends the pieces between ``node`` and the
    root of tree ``row`` to ``out`` from ``count``; returns the new count, -1 when the node is
    not in the tree."""
    first = count
    while node != root:
        if node < 0 or count - first == n:
            return -1
        out[count] = ints[piece_at + row * n + node]
        count += 1
        node = ints[tree_at + row * n + node]
    if towards_node:
        out[first:count] = out[first:count][::-1].copy()
    return count


@kernel
def _pairwise_sum(values, first, n):
    """numpy's float64 ``sum`` of ``values[first:first + n]``, bit for bit, so the durations
    equal a single route's: its pairwise summation (a range of up to 128 in 8 accumulators, a
    longer one as the sum of its halves, split at a multiple of 8), with an explicit stack (a
    recursive function does not survive numba's cache)."""
    todo_first, todo_n = np.empty(128, np.int64), np.empty(128, np.int64)  # n -1: add two
    done = np.empty(128)
    todo_first[0], todo_n[0], n_todo, n_done = first, n, 1, 0
    while n_todo:
        n_todo -= 1
        f, m = todo_first[n_todo], todo_n[n_todo]
        if m < 0:
            done[n_done - 2] += done[n_done - 1]
            n_done -= 1
        elif m <= 128:
            done[n_done] = _block_sum(values, f, m)
            n_done += 1
        else:
            half = m // 2 - (m // 2) % 8
            todo_first[n_todo], todo_n[n_todo] = 0, -1
            todo_first[n_todo + 1], todo_n[n_todo + 1] = f + half, m - half
            todo_first[n_todo + 2], todo_n[n_todo + 2] = f, half
            n_todo += 3
    return done[0]


@kernel
def _block_sum(values, first, n):
    """numpy's pairwise sum of at most 128 values: sequential below 8, else 8 accumulators."""
    if n < 8:
        total = 0.0
        for i in range(first, first + n):
            total += values[i]
        return total
    r = values[first : first + 8].copy()
    i = 8
    while i < n - n % 8:
        for k in range(8):
            r[k] += values[first + i + k]
        i += 8
    total = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
    for k in range(i, n):
        total += values[first + k]
    return total


@kernel
def _grown(array, needed):
    if needed <= len(array):
        return array
    bigger = np.empty(max(needed, 2 * len(array)), array.dtype)
    bigger[: len(array)] = array
    return bigger


@kernel
def _route_many(
    starts, goals,
    base_ptr, base_cell, base_local, patched, patch_state, patch_cell, patch_local, piece_start,
    base_ids, base_numbers, patch_ids, patch_numbers, states_ptr, by_ri,
    floats, ints, longs, float_at, int_at, long_at, n_nodes, n_cores,
    row_first, row_count, row_start, row_end, head, time_s, potential, active, row_cell, row_local,
    dist, pred, heuristic, stamp, goal_s, goal_j, goal_stamp, epoch,
):  # fmt: skip
    """``TwoLayerIndex.route`` for each query (see the module docstring): the outcome per query,
    CSR columns (offsets, values) of the routed ones' RIs, segments and cells, and their
    durations and lengths."""
    count = len(starts)
    outcome = np.full(count, NOT_FOUND, np.int8)
    ri_at, segment_at = np.zeros(count + 1, np.int64), np.zeros(count + 1, np.int64)
    cell_at = np.zeros(count + 1, np.int64)
    ris, segments = np.empty(1024, np.int64), np.empty(1024, np.int64)
    cells_out = np.empty(1024, np.int64)
    duration_s, length_m = np.full(count, np.nan), np.full(count, np.nan)
    pieces = np.empty(1024, np.int64)  # the best candidate's pieces, leg after leg
    legs = np.empty(64, np.int64)  # its legs' cells ...
    sizes = np.empty(64, np.int64)  # ... and piece counts
    for q in range(count):
        ri_at[q + 1], segment_at[q + 1], cell_at[q + 1] = ri_at[q], segment_at[q], cell_at[q]
        start, goal = starts[q], goals[q]
        s_cells, s_local = _at_state(
            start, base_ptr, base_cell, base_local, patched, patch_state, patch_cell, patch_local
        )
        first, last = states_ptr[goal], states_ptr[goal + 1]
        if last - first == 1:
            g_cells, g_local = _at_state(
                goal, base_ptr, base_cell, base_local, patched, patch_state, patch_cell, patch_local
            )
        else:
            g_cells, g_local = np.empty(0, np.int64), np.empty(0, np.int64)
            for k in range(first, last):
                c_k, l_k = _at_state(
                    by_ri[k], base_ptr, base_cell, base_local, patched, patch_state, patch_cell,
                    patch_local,
                )  # fmt: skip
                g_cells, g_local = np.concatenate((g_cells, c_k)), np.concatenate((g_local, l_k))
        if not len(s_cells) or not len(g_cells):
            continue
        # The direct route inside one cell holding both ends (``path_in_cell``).
        best_s, n_legs, n_pieces, per_query = np.inf, 0, 0, False
        for a in range(len(s_cells)):
            for b in range(len(g_cells)):
                c = s_cells[a]
                if g_cells[b] != c:
                    continue
                u, v, n, cores = s_local[a], g_local[b], n_nodes[c], n_cores[c]
                fa, ia, la = float_at[c], int_at[c], long_at[c]
                pieces = _grown(pieces, n)
                row = longs[la + cores + u]
                if row >= 0 and floats[fa + row * n + v] < np.inf:
                    time_in, root, node, towards = floats[fa + row * n + v], u, v, True
                    tree, piece = ia, ia + cores * n
                else:
                    row = longs[la + cores + v]
                    if row >= 0 and floats[fa + cores * n + row * n + u] < np.inf:
                        time_in, root, node, towards = (
                            floats[fa + (cores + row) * n + u],
                            v,
                            u,
                            False,
                        )
                        tree, piece = ia + 2 * cores * n, ia + 3 * cores * n
                    elif longs[la + cores + u] >= 0 or row >= 0:
                        continue
                    else:
                        per_query = True
                        break
                if time_in < best_s:
                    walked = _tree_walk(ints, tree, piece, n, row, root, node, towards, pieces, 0)
                    if walked < 0:
                        per_query = True
                        break
                    best_s, n_legs, n_pieces = time_in, 1, walked
                    legs[0], sizes[0] = c, walked
            if per_query:
                break
        if per_query:
            outcome[q] = PER_QUERY
            continue
        # The attachments (``TwoLayerIndex._attach``) and the overlay search.
        n_src, n_dst = 0, 0
        for a in range(len(s_cells)):
            n_src += row_count[s_cells[a]]
        for b in range(len(g_cells)):
            n_dst += row_count[g_cells[b]]
        if n_src and n_dst:
            src, src_s, src_cell = (
                np.empty(n_src, np.int64),
                np.empty(n_src),
                np.empty(n_src, np.int64),
            )
            dst, dst_s, dst_cell = (
                np.empty(n_dst, np.int64),
                np.empty(n_dst),
                np.empty(n_dst, np.int64),
            )
            k = 0
            for a in range(len(s_cells)):
                c = s_cells[a]
                n, base = n_nodes[c], float_at[c] + n_cores[c] * n_nodes[c]
                for r in range(row_count[c]):
                    src[k], src_s[k], src_cell[k] = (
                        row_first[c] + r,
                        floats[base + r * n + s_local[a]],
                        a,
                    )
                    k += 1
            k = 0
            for b in range(len(g_cells)):
                c = g_cells[b]
                n, base = n_nodes[c], float_at[c]
                for r in range(row_count[c]):
                    dst[k], dst_s[k], dst_cell[k] = (
                        row_first[c] + r,
                        floats[base + r * n + g_local[b]],
                        b,
                    )
                    k += 1
            const = goal_constants(potential, dst, dst_s)
            _, j, path = alt_search(
                row_start, row_end, head, time_s, potential, active, const, src, src_s, dst,
                dst_s, best_s, dist, pred, heuristic, stamp, goal_s, goal_j, goal_stamp, epoch,
            )  # fmt: skip
            epoch += 1
            if j >= 0:
                i = -1
                for k in range(n_src):
                    if src[k] == path[0] and (i < 0 or src_s[k] < src_s[i]):
                        i = k
                # The overlay path unrolled into Step 2 paths (``TwoLayerIndex._unroll``).
                n_legs, n_pieces, run_first = 0, 0, 0
                for e in range(1, len(path) + 1):
                    if e < len(path) and row_cell[path[e]] == row_cell[path[run_first]]:
                        continue
                    c, run_last = row_cell[path[run_first]], e - 1
                    n, cores = n_nodes[c], n_cores[c]
                    ia, la = int_at[c], long_at[c]
                    pieces = _grown(pieces, n_pieces + 2 * n)
                    legs, sizes = _grown(legs, n_legs + 1), _grown(sizes, n_legs + 1)
                    before = n_pieces
                    if run_first == 0:  # start -> the run's last core
                        row = row_local[path[run_last]]
                        n_pieces = _tree_walk(
                            ints, ia + 2 * cores * n, ia + 3 * cores * n, n, row,
                            longs[la + row], s_local[src_cell[i]], False, pieces, n_pieces,
                        )  # fmt: skip
                        if e == len(path) and n_pieces >= 0:  # one run: then on to the goal
                            n_pieces = _tree_walk(
                                ints, ia, ia + cores * n, n, row, longs[la + row],
                                g_local[dst_cell[j]], True, pieces, n_pieces,
                            )  # fmt: skip
                    else:
                        row = row_local[path[run_first]]
                        node = (
                            g_local[dst_cell[j]]
                            if e == len(path)
                            else longs[la + row_local[path[run_last]]]
                        )
                        n_pieces = _tree_walk(
                            ints, ia, ia + cores * n, n, row, longs[la + row], node, True,
                            pieces, n_pieces,
                        )  # fmt: skip
                    if n_pieces < 0:
                        per_query = True
                        break
                    legs[n_legs], sizes[n_legs] = c, n_pieces - before
                    n_legs += 1
                    run_first = e
                if per_query:
                    outcome[q] = PER_QUERY
                    continue
        if n_legs == 0:
            continue
        # The route's description (``LayeredCells.describe``).
        walked_ris, walked_segments, walked_s, walked_m = walk_pieces(
            start, legs[:n_legs], sizes[:n_legs], pieces[:n_pieces], piece_start, patched,
            base_ids, base_numbers, patch_ids, patch_numbers,
        )  # fmt: skip
        outcome[q] = ROUTED
        a, b = ri_at[q], ri_at[q] + len(walked_ris)
        ris = _grown(ris, b)
        ris[a:b] = walked_ris
        ri_at[q + 1] = b
        a, b = segment_at[q], segment_at[q] + len(walked_segments)
        segments = _grown(segments, b)
        segments[a:b] = walked_segments
        segment_at[q + 1] = b
        duration_s[q] = 0.0 + _pairwise_sum(walked_s, 0, len(walked_s))
        length_m[q] = 0.0 + _pairwise_sum(walked_m, 0, len(walked_m))
        cells_out = _grown(cells_out, cell_at[q] + n_legs)
        b = cell_at[q]
        for e in range(n_legs):
            if e == 0 or legs[e] != legs[e - 1]:
                cells_out[b] = legs[e]
                b += 1
        cell_at[q + 1] = b
    return outcome, ri_at, ris, segment_at, segments, cell_at, cells_out, duration_s, length_m
