"""Two-layer routes for many queries in one compiled pass (``route_many``; the batch service).

``TwoLayerIndex.route`` answers one query with a few compiled calls glued by Python (the
look-ups of the ends' cells, the attachments, the overlay search, the unrolling of the overlay
path into Step 2 tree paths, the walk that describes the route); here the same steps run for a
whole batch inside one compiled kernel (``_route_many``, one helper kernel per step), so a
route costs the search and not the glue. The kernel reads typed structs of arrays (named
tuples, which numba passes as one argument each): the ends' look-ups (``EndCells``), the
pieces (``PieceRows``), the Step 2 tables (``FlatTables``), the overlay (``OverlayArrays``)
and the search's scratch (``alt_search.ScratchArrays``), and answers ``KernelRoutes``. For
the kernel, every cell's Step 2 tables live in the flat arrays of a ``TablePool``: an
append-only store shared by an index and its updates, which appends the tables of the cells
an update rebuilt, the first time a batch is routed on it, and copies the live ones into
larger arrays when it is full (older indexes keep the arrays they were given). The answers
are ``TwoLayerIndex.route``'s, field for field (tested): the same candidates in the same
order, the same search (``alt_search``) and the same walk (``cell_graph_kernels.walk_pieces``),
durations summed as numpy sums them. The kernel leaves to ``TwoLayerIndex.route`` a query
whose best candidate may be the direct route inside a cell where neither end is a core node
(a Dijkstra in the cell).
"""

from __future__ import annotations

import threading
import weakref
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.kernels import kernel
from ccav_core.routing.alt_search import ScratchArrays, alt_search
from ccav_core.routing.cell_graph_kernels import walk_pieces
from ccav_core.routing.overlay import SEARCH_THREADS, goal_constants

if TYPE_CHECKING:
    from ccav_core.routing.two_layer import IntraCellTables, TwoLayerIndex

POOL_SLACK = 0.25  # spare share of a grown pool ...
POOL_MARGIN = 1 << 16  # ... plus this many values
ROUTED, NOT_FOUND, PER_QUERY = 0, 1, 2  # the kernel's outcome of a query
MIN_CHUNK = 128  # queries per thread of a batch, at least
_THREADS = ThreadPoolExecutor(max(1, SEARCH_THREADS - 1), thread_name_prefix="route_many")


class FlatTables(NamedTuple):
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


class EndCells(NamedTuple):
    """Where a query's ends lie: ``QueryIndex``'s turn state -> (cell, local node) entries
    (base and patch) and the turn states of each RI (``TurnStates.by_intersection``)."""

    base_ptr: NDArray[np.int64]
    base_cell: NDArray[np.int64]
    base_local: NDArray[np.int64]
    patched: NDArray[np.bool_]
    patch_state: NDArray[np.int64]
    patch_cell: NDArray[np.int64]
    patch_local: NDArray[np.int64]
    ri_state_ptr: NDArray[np.int64]
    ri_states: NDArray[np.int64]


class PieceRows(NamedTuple):
    """The pieces of every cell graph as ``walk_pieces`` reads them (``QueryIndex``)."""

    piece_start: NDArray[np.int64]
    patched: NDArray[np.bool_]
    base_ids: NDArray[np.int64]
    base_numbers: NDArray[np.float64]
    patch_ids: NDArray[np.int64]
    patch_numbers: NDArray[np.float64]


class OverlayArrays(NamedTuple):
    """The overlay as ``alt_search`` and the unrolling read it (``overlay.Overlay``)."""

    row_first: NDArray[np.int64]  # (k,) per cell
    row_count: NDArray[np.int64]
    row_start: NDArray[np.int64]  # (rows,) per row
    row_end: NDArray[np.int64]
    head: NDArray[np.int64]  # per edge
    time_s: NDArray[np.float64]
    potential_s: NDArray[np.float64]  # (rows, K)
    active: NDArray[np.bool_]  # (K,)
    row_cell: NDArray[np.int64]  # (rows,) per row
    row_local: NDArray[np.int64]


class Legs(NamedTuple):
    """A candidate route's legs: each one's cell and piece count, and their pieces one leg
    after another (buffers with room to spare, grown as needed)."""

    cells: NDArray[np.int64]
    sizes: NDArray[np.int64]
    pieces: NDArray[np.int64]


class KernelRoutes(NamedTuple):
    """The kernel's answers for a chunk of queries: ``outcome`` (ROUTED, NOT_FOUND, PER_QUERY)
    per query, the routed ones' CSR columns (offsets, values with spare room past the last
    offset) and their durations and lengths (NaN for the others)."""

    outcome: NDArray[np.int8]
    ri_at: NDArray[np.int64]
    ris: NDArray[np.int64]
    segment_at: NDArray[np.int64]
    segments: NDArray[np.int64]
    cell_at: NDArray[np.int64]
    cells: NDArray[np.int64]
    duration_s: NDArray[np.float64]
    length_m: NDArray[np.float64]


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
    ends, piece_rows, overlay = _kernel_inputs(index)
    scratches = index.overlay.rows.scratches
    count = max(1, min(len(scratches), len(starts) // MIN_CHUNK))
    bounds = np.linspace(0, len(starts), count + 1).astype(np.int64).tolist()

    def chunk(i: int) -> KernelRoutes:
        lo, hi, search = bounds[i], bounds[i + 1], scratches[i]
        with search.lock:
            scratch, epoch = search.next_epoch(max(hi - lo, 1))
            return _route_many(
                starts[lo:hi], goals[lo:hi], ends, piece_rows, index.flat, overlay, scratch, epoch
            )

    others = [_THREADS.submit(chunk, i) for i in range(1, count)]
    parts = [chunk(0), *(f.result() for f in others)]
    outcome = np.concatenate([p.outcome for p in parts])
    ri_at, ris = _joined([(p.ri_at, p.ris) for p in parts])
    segment_at, segments = _joined([(p.segment_at, p.segments) for p in parts])
    cell_at, cells = _joined([(p.cell_at, p.cells) for p in parts])
    return ManyRoutes(
        outcome == ROUTED,
        outcome == NOT_FOUND,
        ris,
        ri_at,
        segments,
        segment_at,
        cells,
        cell_at,
        np.concatenate([p.duration_s for p in parts]),
        np.concatenate([p.length_m for p in parts]),
    )


def _kernel_inputs(index: TwoLayerIndex) -> tuple[EndCells, PieceRows, OverlayArrays]:
    """The index's arrays the kernel reads besides its flat tables, grouped as it reads them."""
    query, overlay = index.layered.query_index, index.overlay
    ri_state_ptr, ri_states = index.layered.network.turn_states.by_intersection
    ends = EndCells(
        query.base_ptr,
        query.base_cell,
        query.base_local,
        query.patched,
        query.patch_state,
        query.patch_cell,
        query.patch_local,
        ri_state_ptr,
        ri_states,
    )
    base, patch = query.base_pieces, query.patch_pieces
    piece_rows = PieceRows(
        query.piece_start, query.patched, base.ids, base.numbers, patch.ids, patch.numbers
    )
    arrays = OverlayArrays(
        overlay.row_first,
        overlay.row_count,
        overlay.row_start,
        overlay.row_end,
        overlay.edges.head,
        overlay.edges.time_s,
        overlay.rows.potential_s,
        overlay.active,
        overlay.rows.cell,
        overlay.rows.local,
    )
    return ends, piece_rows, arrays


def _joined(parts: list[tuple[NDArray[np.int64], NDArray]]) -> tuple[NDArray[np.int64], NDArray]:
    """One CSR column (offsets, values) from consecutive ones (the kernel's values arrays have
    spare room past their last offset)."""
    shifts = np.cumsum([0] + [int(at[-1]) for at, _ in parts])
    offsets = np.concatenate([[0]] + [at[1:] + shift for (at, _), shift in zip(parts, shifts)])
    return offsets.astype(np.int64), np.concatenate([v[: at[-1]] for at, v in parts])


def warm_up() -> None:
    """Compile (or load from numba's cache) the kernel before the first batch: an empty one,
    on arrays of the types an index's have."""
    none, one = np.zeros(0, np.int64), np.zeros(1, np.int64)
    f, b, i32 = np.zeros(0), np.zeros(0, np.bool_), np.zeros(0, np.int32)
    ends = EndCells(one, none, none, b, none, none, none, one, none)
    ids, numbers = np.zeros((0, 2), np.int64), np.zeros((0, 3))
    piece_rows = PieceRows(none, b, ids, numbers, ids, numbers)
    tables = FlatTables(f, i32, none, none, none, none, none, none)
    overlay = OverlayArrays(none, none, none, none, none, f, np.zeros((0, 1)), b, none, none)
    scratch = ScratchArrays(f, none, f, i32, f, none, i32)
    _route_many(none, none, ends, piece_rows, tables, overlay, scratch, 1)


@kernel
def _route_many(starts, goals, ends, piece_rows, tables, overlay, scratch, epoch):
    """``TwoLayerIndex.route`` for each query (see the module docstring), as ``KernelRoutes``:
    the ends' cells, the direct route inside a cell holding both, the attachments and the
    overlay search bounded by it, the overlay path unrolled, the route described. ``epoch``:
    the first of len(starts) fresh epochs of ``scratch`` (one per search)."""
    out = _no_routes(len(starts))
    legs = Legs(np.empty(64, np.int64), np.empty(64, np.int64), np.empty(1024, np.int64))
    for q in range(len(starts)):
        out.ri_at[q + 1], out.segment_at[q + 1] = out.ri_at[q], out.segment_at[q]
        out.cell_at[q + 1] = out.cell_at[q]
        s_cells, s_local = _at_state(starts[q], ends)
        g_cells, g_local = _arrivals(goals[q], ends)
        if not len(s_cells) or not len(g_cells):
            continue
        best_s, n_legs, n_pieces, legs = _direct_route(
            tables, s_cells, s_local, g_cells, g_local, legs
        )
        if n_legs >= 0:
            src, src_s, src_cell = _attachments(tables, overlay, s_cells, s_local, True)
            dst, dst_s, dst_cell = _attachments(tables, overlay, g_cells, g_local, False)
            if len(src) and len(dst):
                i, j, path = _search(overlay, scratch, epoch, src, src_s, dst, dst_s, best_s)
                epoch += 1
                if j >= 0:
                    start, goal = s_local[src_cell[i]], g_local[dst_cell[j]]
                    n_legs, n_pieces, legs = _unroll(tables, overlay, path, start, goal, legs)
        if n_legs < 0:
            out.outcome[q] = PER_QUERY
        elif n_legs > 0:
            out = _described(out, q, starts[q], legs, n_legs, n_pieces, piece_rows)
    return out


@kernel
def _no_routes(count):
    """``KernelRoutes`` of ``count`` queries, none routed yet (all NOT_FOUND)."""
    return KernelRoutes(
        np.full(count, NOT_FOUND, np.int8),
        np.zeros(count + 1, np.int64),
        np.empty(1024, np.int64),
        np.zeros(count + 1, np.int64),
        np.empty(1024, np.int64),
        np.zeros(count + 1, np.int64),
        np.empty(1024, np.int64),
        np.full(count, np.nan),
        np.full(count, np.nan),
    )


@kernel
def _at_state(state, ends):
    """``QueryIndex.at_state``: (cells, local nodes) of a turn state, by cell id (base entries of
    unpatched cells and patch entries merged; a cell holds a state once)."""
    lo, hi = ends.base_ptr[state], ends.base_ptr[state + 1]
    p_lo = np.searchsorted(ends.patch_state, state)
    p_hi = np.searchsorted(ends.patch_state, state, side="right")
    cells = np.empty(hi - lo + p_hi - p_lo, np.int64)
    local = np.empty(len(cells), np.int64)
    n, b, p = 0, lo, p_lo
    while b < hi or p < p_hi:
        if b < hi and ends.patched[ends.base_cell[b]]:
            b += 1
        elif p >= p_hi or (b < hi and ends.base_cell[b] <= ends.patch_cell[p]):
            cells[n], local[n] = ends.base_cell[b], ends.base_local[b]
            n, b = n + 1, b + 1
        else:
            cells[n], local[n] = ends.patch_cell[p], ends.patch_local[p]
            n, p = n + 1, p + 1
    return cells[:n], local[:n]


@kernel
def _arrivals(goal, ends):
    """``LayeredCells.arrivals_at``: (cells, local nodes) of every turn state of RI ``goal``."""
    first, last = ends.ri_state_ptr[goal], ends.ri_state_ptr[goal + 1]
    if last - first == 1:
        return _at_state(goal, ends)
    cells, local = np.empty(0, np.int64), np.empty(0, np.int64)
    for k in range(first, last):
        state_cells, state_local = _at_state(ends.ri_states[k], ends)
        cells, local = np.concatenate((cells, state_cells)), np.concatenate((local, state_local))
    return cells, local


@kernel
def _direct_route(tables, s_cells, s_local, g_cells, g_local, legs):
    """The direct route inside one cell holding both ends (``path_in_cell``): (its time, legs,
    pieces, the buffers), 0 legs when there is none, -1 when the query is left to
    ``TwoLayerIndex.route`` (neither end a core node of the cell: a Dijkstra in it)."""
    cells, sizes, pieces = legs
    ints, floats, longs = tables.ints, tables.floats, tables.longs
    best_s, n_legs, n_pieces = np.inf, 0, 0
    for a in range(len(s_cells)):
        for b in range(len(g_cells)):
            c = s_cells[a]
            if g_cells[b] != c:
                continue
            u, v, n, cores = s_local[a], g_local[b], tables.n_nodes[c], tables.n_cores[c]
            fa, ia, la = tables.float_at[c], tables.int_at[c], tables.long_at[c]
            pieces = _grown(pieces, n)
            row = longs[la + cores + u]
            if row >= 0 and floats[fa + row * n + v] < np.inf:
                time_in, root, node, towards = floats[fa + row * n + v], u, v, True
                tree, piece = ia, ia + cores * n
            else:
                row = longs[la + cores + v]
                if row >= 0 and floats[fa + (cores + row) * n + u] < np.inf:
                    time_in, root, node, towards = floats[fa + (cores + row) * n + u], v, u, False
                    tree, piece = ia + 2 * cores * n, ia + 3 * cores * n
                elif longs[la + cores + u] >= 0 or row >= 0:
                    continue
                else:
                    return best_s, -1, 0, Legs(cells, sizes, pieces)
            if time_in < best_s:
                walked = _tree_walk(ints, tree, piece, n, row, root, node, towards, pieces, 0)
                if walked < 0:
                    return best_s, -1, 0, Legs(cells, sizes, pieces)
                best_s, n_legs, n_pieces = time_in, 1, walked
                cells[0], sizes[0] = c, walked
    return best_s, n_legs, n_pieces, Legs(cells, sizes, pieces)


@kernel
def _attachments(tables, overlay, cells, local, to_core):
    """``TwoLayerIndex._attach``: the overlay rows of the core nodes of ``cells``, the times
    from (``to_core``) or to node ``local[a]`` of each cell a to them, and each entry's a."""
    count = 0
    for a in range(len(cells)):
        count += overlay.row_count[cells[a]]
    rows, times_s, which = np.empty(count, np.int64), np.empty(count), np.empty(count, np.int64)
    k = 0
    for a in range(len(cells)):
        c = cells[a]
        n = tables.n_nodes[c]
        block = tables.float_at[c] + (tables.n_cores[c] * n if to_core else 0)
        for r in range(overlay.row_count[c]):
            rows[k], times_s[k] = overlay.row_first[c] + r, tables.floats[block + r * n + local[a]]
            which[k] = a
            k += 1
    return rows, times_s, which


@kernel
def _search(overlay, scratch, epoch, src, src_s, dst, dst_s, bound_s):
    """``Overlay.search``: (i, j, rows) of the fastest overlay path from src[i] to dst[j]
    faster than ``bound_s`` (j = -1 when there is none)."""
    const = goal_constants(overlay.potential_s, dst, dst_s)
    _, j, path = alt_search(
        overlay.row_start, overlay.row_end, overlay.head, overlay.time_s, overlay.potential_s,
        overlay.active, const, src, src_s, dst, dst_s, bound_s, scratch.dist, scratch.pred,
        scratch.heuristic, scratch.stamp, scratch.goal_s, scratch.goal_j, scratch.goal_stamp,
        epoch,
    )  # fmt: skip
    i = -1
    if j >= 0:
        for k in range(len(src)):
            if src[k] == path[0] and (i < 0 or src_s[k] < src_s[i]):
                i = k
    return i, j, path


@kernel
def _unroll(tables, overlay, path, start, goal, legs):
    """``TwoLayerIndex._unroll``: the legs of overlay path ``path`` from local node ``start``
    of its first cell to ``goal`` of its last, one per run of rows in one cell: (legs, pieces,
    the buffers), -1 legs when a node is not in a tree (the query is left to the single route)."""
    cells, sizes, pieces = legs
    ints, longs = tables.ints, tables.longs
    n_legs, n_pieces, run_first = 0, 0, 0
    for e in range(1, len(path) + 1):
        if e < len(path) and overlay.row_cell[path[e]] == overlay.row_cell[path[run_first]]:
            continue
        c, run_last = overlay.row_cell[path[run_first]], e - 1
        n, cores = tables.n_nodes[c], tables.n_cores[c]
        ia, la = tables.int_at[c], tables.long_at[c]
        pieces = _grown(pieces, n_pieces + 2 * n)
        cells, sizes = _grown(cells, n_legs + 1), _grown(sizes, n_legs + 1)
        before = n_pieces
        if run_first == 0:  # start -> the run's last core
            row = overlay.row_local[path[run_last]]
            n_pieces = _tree_walk(
                ints, ia + 2 * cores * n, ia + 3 * cores * n, n, row, longs[la + row], start,
                False, pieces, n_pieces,
            )  # fmt: skip
            if e == len(path) and n_pieces >= 0:  # one run: then on to the goal
                n_pieces = _tree_walk(
                    ints, ia, ia + cores * n, n, row, longs[la + row], goal, True, pieces, n_pieces
                )
        else:
            row = overlay.row_local[path[run_first]]
            node = goal if e == len(path) else longs[la + overlay.row_local[path[run_last]]]
            n_pieces = _tree_walk(
                ints, ia, ia + cores * n, n, row, longs[la + row], node, True, pieces, n_pieces
            )
        if n_pieces < 0:
            return -1, 0, Legs(cells, sizes, pieces)
        cells[n_legs], sizes[n_legs] = c, n_pieces - before
        n_legs += 1
        run_first = e
    return n_legs, n_pieces, Legs(cells, sizes, pieces)


@kernel
def _described(out, q, start, legs, n_legs, n_pieces, piece_rows):
    """``LayeredCells.describe``: ``out`` with query q routed along its legs (the RIs, segments
    and cells of the route appended, the columns grown as needed, its duration and length)."""
    walked_ris, walked_segments, walked_s, walked_m = walk_pieces(
        start, legs.cells[:n_legs], legs.sizes[:n_legs], legs.pieces[:n_pieces],
        piece_rows.piece_start, piece_rows.patched, piece_rows.base_ids, piece_rows.base_numbers,
        piece_rows.patch_ids, piece_rows.patch_numbers,
    )  # fmt: skip
    out.outcome[q] = ROUTED
    ris = _appended(out.ris, out.ri_at, q, walked_ris)
    segments = _appended(out.segments, out.segment_at, q, walked_segments)
    out.duration_s[q] = 0.0 + _pairwise_sum(walked_s, 0, len(walked_s))
    out.length_m[q] = 0.0 + _pairwise_sum(walked_m, 0, len(walked_m))
    cells = _grown(out.cells, out.cell_at[q] + n_legs)
    b = out.cell_at[q]
    for e in range(n_legs):
        if e == 0 or legs.cells[e] != legs.cells[e - 1]:
            cells[b] = legs.cells[e]
            b += 1
    out.cell_at[q + 1] = b
    return KernelRoutes(
        out.outcome, out.ri_at, ris, out.segment_at, segments, out.cell_at, cells,
        out.duration_s, out.length_m,
    )  # fmt: skip


@kernel
def _appended(values, at, q, row):
    """``values`` (grown as needed) with ``row`` as CSR row q (``at[q + 1]`` set)."""
    a, b = at[q], at[q] + len(row)
    values = _grown(values, b)
    values[a:b] = row
    at[q + 1] = b
    return values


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
