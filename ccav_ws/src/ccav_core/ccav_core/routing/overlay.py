"""The overlay graph of the two-layer router, its goal-directed search and its update per cell.

Nodes are *core rows*, one per (cell, core node): cell c's rows are ``row_first[c] + i`` for
row i of its ``IntraCellTables``. Edges are a cell's unsplit core-to-core times (Step 2,
``IntraCellTables.overlay_pairs``) and the zero-cost transitions between cells (paper,
section III-A). Row v's edges are the range ``row_start[v]:row_end[v]`` of an append-only
``EdgePool`` shared by an overlay and its updates: a changed cell appends its new block and
those of the neighbours whose transitions changed, and the new overlay points those rows at
them (``update_overlay``); the edge arrays and the potentials are not copied. A rebuilt cell
whose core nodes moved gets fresh rows (appended to the ``RowPool``); its old rows fall out
of the graph. When a pool is full, the next update copies the live part into a larger one.

Search: A* with landmarks (ALT; Goldberg & Harrison 2005; ``alt_search``): potentials
pi = d(., L) (to landmark L) and -d(L, .) (from L), the landmarks picked farthest-first; the
heuristic is the largest bound over the active potentials. A potential only needs to be
feasible (w - pi(u) + pi(v) >= 0 on every edge) for the search to be exact. After an update,
a potential stays active if it is still feasible on every changed edge (coverage losses and
slower ESM keep it so), else it is deactivated until the next full build. A moved cell's new
rows get derived potentials, feasible but weaker than a landmark's distances (the search then
settles more rows), and a deactivated potential no longer guides it (after ~100 live map updates
on Manhattan, every potential was inactive: 4x the time per query). So a small overlay whose
derived rows pass half of its live rows, or with half of its potentials inactive, is built
afresh (``needs_rebuild``).
"""

from __future__ import annotations

import os
import threading
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ccav_core.kernels import kernel
from ccav_core.routing.alt_search import ScratchArrays, alt_search, scratch_arrays, warm_up

if TYPE_CHECKING:
    from scipy.sparse import csr_array

    from ccav_core.routing.layered import LayeredCells
    from ccav_core.routing.two_layer import IntraCellTables

N_LANDMARKS = 16  # landmarks, each giving a "to" and a "from" potential
POOL_SLACK = 0.25  # spare share of a pool for the blocks and rows of later updates ...
POOL_MARGIN = 1024  # ... plus this many edges or rows
FEASIBLE_TOLERANCE = 1e-9  # relative: a reduced cost above -this (1 + |pi|) is feasible
SEARCH_THREADS = max(1, min(4, len(os.sched_getaffinity(0))))  # a batch's parallel searches
REBUILD_MAX_ROWS = 10_000  # overlays up to this many live rows are rebuilt when degraded (~10 ms
# per 1,000 rows on Manhattan); larger ones keep their derived potentials until a full build


class EdgePool:
    """Append-only edge arrays (head row, time) shared by an overlay and its updates: an
    update writes only past ``used`` (under ``lock``), so older overlays stay valid."""

    def __init__(self, head: NDArray[np.int64], time_s: NDArray[np.float64], used: int):
        self.head, self.time_s, self.used = head, time_s, used
        self.lock = threading.Lock()

    def __getstate__(self) -> dict:  # pickled (the CLI's snapshot cache) without its lock
        return {k: v for k, v in self.__dict__.items() if k != "lock"}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state, lock=threading.Lock())

    def append(self, head: NDArray[np.int64], time_s: NDArray[np.float64]) -> int | None:
        """Start of the appended edges, None when they do not fit."""
        with self.lock:
            start = self.used
            if start + len(head) > len(self.head):
                return None
            self.head[start : start + len(head)] = head
            self.time_s[start : start + len(head)] = time_s
            self.used = start + len(head)
            return start


class SearchScratch:
    """A search's per-row scratch arrays (made on first use) and its epochs; one search at a
    time holds ``lock``."""

    def __init__(self, n_rows: int) -> None:
        self.lock = threading.Lock()
        self._n_rows, self._epoch = n_rows, 0
        self._arrays: ScratchArrays | None = None

    def __getstate__(self) -> dict:  # pickled as new: no lock, scratch made on first use
        return {"_n_rows": self._n_rows}

    def __setstate__(self, state: dict) -> None:
        self.__init__(state["_n_rows"])

    def next_epoch(self, count: int = 1) -> tuple[ScratchArrays, int]:
        """The scratch arrays and the first of ``count`` fresh epochs, one per search (call
        under ``lock``)."""
        if self._arrays is None:
            self._arrays = scratch_arrays(self._n_rows)
        if self._epoch + count >= 2**31 - 1:
            self._arrays.stamp[:], self._arrays.goal_stamp[:], self._epoch = 0, 0, 0
        self._epoch += count
        return self._arrays, self._epoch - count + 1


class RowPool:
    """Append-only per-row arrays (cell, row in the cell, potentials: (rows, K), a row's K
    values side by side for the search) shared like EdgePool."""

    def __init__(self, cell: NDArray[np.int64], local: NDArray[np.int64], potential_s, used: int):
        self.cell, self.local, self.potential_s, self.used = cell, local, potential_s, used
        # (K,) above every value of each potential: the value of rows that cannot reach it
        high = np.maximum(
            potential_s.max(axis=0, initial=0.0), -potential_s.min(axis=0, initial=0.0)
        )
        self.top_s = 2 * np.maximum(high, 1.0)  # (max |potential|, without a copy of them all)
        self.lock = threading.Lock()
        # Scratch for searches on every overlay of this pool, one set per concurrent search:
        # single searches take the first, a batch's parallel searches one each.
        self.scratches = tuple(SearchScratch(len(cell)) for _ in range(SEARCH_THREADS))

    def __getstate__(self) -> dict:  # pickled without its lock
        return {k: v for k, v in self.__dict__.items() if k != "lock"}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state, lock=threading.Lock())

    def reserve(self, count: int) -> int | None:
        """First of ``count`` new rows (the caller fills them), None when they do not fit."""
        with self.lock:
            start = self.used
            if start + count > len(self.cell):
                return None
            self.used = start + count
            return start


def _grown(length: int) -> int:
    return int(length * (1 + POOL_SLACK)) + POOL_MARGIN


@dataclass(frozen=True, eq=False)
class Overlay:
    """The overlay over rows ``0..n-1`` (some of them dead: rows of cells that got new ones)."""

    row_first: NDArray[np.int64]  # (k,) first row of each cell ...
    row_count: NDArray[np.int64]  # (k,) ... and its number of rows (its core nodes)
    row_start: NDArray[np.int64]  # (n,) row v's edges: pool[row_start[v]:row_end[v]]
    row_end: NDArray[np.int64]
    edges: EdgePool
    rows: RowPool
    n: int
    active: NDArray[np.bool_]  # (K,) potentials still feasible
    derived_rows: int = 0  # rows given derived potentials since the landmarks were chosen

    @property
    def live_rows(self) -> int:
        """Rows of the current cells (the others are dead)."""
        return int(self.row_count.sum())

    @property
    def potential_s(self) -> NDArray[np.float64]:
        """(K, n) potentials (inactive ones included)."""
        return self.rows.potential_s[: self.n].T

    @property
    def n_edges(self) -> int:
        """Live edges."""
        return int((self.row_end - self.row_start).sum())

    @property
    def nbytes(self) -> int:
        """Memory of this overlay's arrays and of the pools it shares with its updates."""
        pools = (self.edges.head, self.edges.time_s, self.rows.cell, self.rows.local)
        own = (self.row_first, self.row_count, self.row_start, self.row_end)
        return sum(a.nbytes for a in (*pools, *own, self.rows.potential_s))

    @cached_property
    def row_ranges(self) -> tuple[list[int], list[int]]:
        """``row_first`` and ``row_count`` as lists (per-query look-ups without numpy)."""
        return self.row_first.tolist(), self.row_count.tolist()

    def cell_rows(self, c: int) -> NDArray[np.int64]:
        return np.arange(self.row_first[c], self.row_first[c] + self.row_count[c])

    def live_edges(self) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
        """(tail, head, time) of every edge, sorted by tail."""
        count = self.row_end - self.row_start
        tail = np.repeat(np.arange(self.n), count)
        index = np.repeat(self.row_start - np.cumsum(count) + count, count) + np.arange(count.sum())
        return tail, self.edges.head[index], self.edges.time_s[index]

    def graph(self) -> csr_array:
        """The overlay as a scipy CSR array of times (n x n)."""
        from scipy.sparse import csr_array

        tail, head, time_s = self.live_edges()
        indptr = np.searchsorted(tail, np.arange(self.n + 1))
        return csr_array((time_s, head, indptr), shape=(self.n, self.n))

    def search(
        self,
        src: NDArray[np.int64],
        src_s: NDArray[np.float64],
        dst: NDArray[np.int64],
        dst_s: NDArray[np.float64],
        bound_s: float,
    ) -> tuple[int, int, list[int]] | None:
        """Fastest path src[i] (start cost src_s[i]) -> ... -> dst[j] (+ dst_s[j]) faster
        than ``bound_s``: (i, j, overlay rows), else None."""
        if not len(src) or not len(dst):
            return None
        # Unreachable ends (inf) need no filtering: the search never starts or ends at them.
        potential = self.rows.potential_s
        const = goal_constants(potential, dst, dst_s)
        search = self.rows.scratches[0]
        with search.lock:
            scratch, epoch = search.next_epoch()
            _, j, rows = alt_search(
                self.row_start,
                self.row_end,
                self.edges.head,
                self.edges.time_s,
                potential,
                self.active,
                const,
                src,
                src_s,
                dst,
                dst_s,
                float(bound_s),
                *scratch,
                epoch,
            )
        if j < 0:
            return None
        rows = rows.tolist()
        first, ids, times = rows[0], src.tolist(), src_s.tolist()
        i = min((k for k, v in enumerate(ids) if v == first), key=times.__getitem__)
        return i, int(j), rows


@kernel
def goal_constants(potential, dst, dst_s):
    """(K,) the goal side of the ALT bounds: min over the reachable ends j (dst_s[j] finite) of
    dst_s[j] - potential[dst[j], k] (inf when there is none); a loop, as a gather of every
    end's K values is the costly part of a query with many end rows."""
    count = potential.shape[1]
    const = np.full(count, np.inf)
    for j in range(len(dst)):
        end_s = dst_s[j]
        if end_s < np.inf:
            row = dst[j]
            for k in range(count):
                value = end_s - potential[row, k]
                if value < const[k]:
                    const[k] = value
    return const


def cell_block(
    c: int,
    table: IntraCellTables,
    transitions: NDArray[np.int64],
    tables: Sequence[IntraCellTables],
    row_first: NDArray[np.int64],
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
    """(tail, head, time) of the edges leaving cell c's rows, sorted by (tail, head): its
    unsplit core pairs and its transitions (zero cost) to the rows of neighbour cells."""
    base = row_first[c]
    pairs = table.overlay_pairs
    t_tail = table.core_position[transitions[:, 0]]
    t_head = np.array(
        [tables[b].core_position[v] for b, v in transitions[:, 1:].tolist()], dtype=np.int64
    ).reshape(-1)
    tail = np.concatenate([base + pairs[:, 0], base + t_tail])
    head = np.concatenate([base + pairs[:, 1], row_first[transitions[:, 1]] + t_head])
    time_s = np.concatenate([table.overlay_pair_s, np.zeros(len(transitions))])
    order = np.lexsort((head, tail))
    return tail[order], head[order], time_s[order]


def build_overlay(layered: LayeredCells, tables: Sequence[IntraCellTables]) -> Overlay:
    """The overlay of all cells, with freshly chosen landmarks."""
    warm_up()
    goal_constants(np.zeros((1, 1)), np.zeros(1, np.int64), np.zeros(1))  # compile / load it
    k = len(tables)
    row_count = np.array([len(t.cores) for t in tables], dtype=np.int64)
    row_first = np.cumsum(row_count) - row_count
    n = int(row_count.sum())
    blocks = [cell_block(c, tables[c], layered.transitions[c], tables, row_first) for c in range(k)]
    tail, head, time_s = (
        np.concatenate([np.zeros(0, dtype), *(b[i] for b in blocks)])
        for i, dtype in ((0, np.int64), (1, np.int64), (2, np.float64))
    )
    row_start = np.searchsorted(tail, np.arange(n))
    row_end = np.searchsorted(tail, np.arange(n), side="right")
    indptr = np.append(row_start, len(tail))
    from scipy.sparse import csr_array

    potential = np.zeros((_grown(n), 2 * N_LANDMARKS))  # the pool's rows, filled in place
    if n:
        _landmark_potentials(csr_array((time_s, head, indptr), shape=(n, n)), potential[:n])
    cell = np.repeat(np.arange(k), row_count)
    local = np.arange(n) - np.repeat(row_first, row_count)
    return Overlay(
        row_first,
        row_count,
        row_start,
        row_end,
        EdgePool(_padded(head, _grown(len(head))), _padded(time_s, _grown(len(head))), len(head)),
        RowPool(_padded(cell, _grown(n)), _padded(local, _grown(n)), potential, n),
        n,
        np.ones(2 * N_LANDMARKS, dtype=bool),
    )


def _padded(a: NDArray, length: int) -> NDArray:
    """``a`` with rows of zeros appended up to ``length`` rows."""
    out = np.empty((length, *a.shape[1:]), dtype=a.dtype)
    out[: len(a)] = a
    out[len(a) :] = 0
    return out


def _landmark_potentials(graph: csr_array, out: NDArray[np.float64]) -> None:
    """Fill ``out`` (n, 2 L) with the potentials d(., L) and -d(L, .) of L landmarks chosen
    farthest-first by the round-trip time, side by side per row (unreachable rows get a value
    beyond every finite one, which keeps them feasible)."""
    from scipy.sparse.csgraph import dijkstra

    reverse = graph.T.tocsr()
    spread = np.full(graph.shape[0], np.inf)
    landmark = 0  # the first core row; then each next is the farthest from those chosen
    for i in range(N_LANDMARKS):
        d_from = dijkstra(graph, indices=landmark)
        d_to = dijkstra(reverse, indices=landmark)
        out[:, 2 * i], out[:, 2 * i + 1] = _finite(d_to), -_finite(d_from)
        round_trip = d_from + d_to
        np.minimum(spread, np.where(np.isfinite(round_trip), round_trip, 0.0), out=spread)
        landmark = int(np.argmax(spread))


def _finite(d: NDArray[np.float64]) -> NDArray[np.float64]:
    finite = np.isfinite(d)
    return np.where(finite, d, (d[finite].max(initial=0.0) + 1.0) * 2)


def update_overlay(
    previous: Overlay,
    previous_tables: Sequence[IntraCellTables],
    layered: LayeredCells,
    tables: Sequence[IntraCellTables],
    rebuilt: tuple[int, ...],
    affected: tuple[int, ...],
) -> Overlay:
    """``previous`` with the edges of the ``affected`` cells (``rebuilt`` ones: new tables,
    the others: new transitions) replaced by new blocks appended to the pool. A rebuilt cell
    whose core nodes moved gets new rows, with the largest potentials that keep its outgoing
    edges feasible; a potential infeasible on a new edge is deactivated."""
    moved = [
        c for c in rebuilt if _core_locations(tables[c]) != _core_locations(previous_tables[c])
    ]
    row_first, row_count = previous.row_first.copy(), previous.row_count.copy()
    rows = previous.rows
    fresh = sum(len(tables[c].cores) for c in moved)
    first = rows.reserve(fresh)
    if first is None:
        rows = _larger_rows(rows, previous.n, fresh)
        first = rows.reserve(fresh)
    n = first + fresh  # rows between previous.n and first (another update's) stay unused
    for c in moved:
        row_first[c], row_count[c] = first, len(tables[c].cores)
        first += row_count[c]
        rows.cell[row_first[c] : first] = c
        rows.local[row_first[c] : first] = np.arange(row_count[c])
    blocks = [cell_block(c, tables[c], layered.transitions[c], tables, row_first) for c in affected]
    potential = rows.potential_s
    for c, block in zip(affected, blocks):
        if c in moved:
            _potential_of_cell(rows, tables[c], block, row_first[c], row_count[c])
    tail, head, time_s = (
        np.concatenate([np.zeros(0, dtype), *(b[i] for b in blocks)])
        for i, dtype in ((0, np.int64), (1, np.int64), (2, np.float64))
    )
    active = previous.active.copy()
    if len(tail):
        p_tail = potential[tail].T
        raw = time_s[None, :] - p_tail + potential[head].T
        active &= (raw >= -FEASIBLE_TOLERANCE * (1.0 + np.abs(p_tail))).all(axis=1)
    edges, row_start, row_end = previous.edges, previous.row_start, previous.row_end
    offset = edges.append(head, time_s)
    if offset is None:
        edges, row_start, row_end = _larger_edges(previous, len(head))
        offset = edges.append(head, time_s)
    row_start = _padded(row_start, n)
    row_end = _padded(row_end, n)
    for c in moved:
        old = previous.cell_rows(c)
        row_end[old] = row_start[old]  # the old rows lose their edges
    cursor = offset
    for c, (tail_c, _, _) in zip(affected, blocks):
        cell_rows = np.arange(row_first[c], row_first[c] + row_count[c])
        row_start[cell_rows] = cursor + np.searchsorted(tail_c, cell_rows)
        row_end[cell_rows] = cursor + np.searchsorted(tail_c, cell_rows, side="right")
        cursor += len(tail_c)
    return Overlay(
        row_first,
        row_count,
        row_start,
        row_end,
        edges,
        rows,
        n,
        active,
        previous.derived_rows + fresh,
    )


def needs_rebuild(overlay: Overlay) -> bool:
    """Whether an updated overlay is small enough and degraded enough to be built afresh: more
    than half of its live rows with derived potentials, or half of the potentials inactive."""
    live = overlay.live_rows
    degraded = 2 * overlay.derived_rows > live or 2 * overlay.active.sum() < len(overlay.active)
    return live <= REBUILD_MAX_ROWS and bool(degraded)


def _larger_rows(rows: RowPool, n: int, extra: int) -> RowPool:
    """A new row pool with ``rows``' first n rows and room for more."""
    size = _grown(n + extra)
    return RowPool(
        _padded(rows.cell[:n], size),
        _padded(rows.local[:n], size),
        _padded(rows.potential_s[:n], size),
        n,
    )


def _larger_edges(overlay: Overlay, extra: int) -> tuple[EdgePool, NDArray, NDArray]:
    """A new edge pool with the overlay's live edges and room for more, and its row ranges."""
    tail, head, time_s = overlay.live_edges()
    size = _grown(len(head) + extra)
    rows = np.arange(overlay.n)
    return (
        EdgePool(_padded(head, size), _padded(time_s, size), len(head)),
        np.searchsorted(tail, rows),
        np.searchsorted(tail, rows, side="right"),
    )


def _core_locations(table: IntraCellTables) -> list:
    return [table.graph.location(u) for u in table.cores.tolist()]


def _potential_of_cell(pool: RowPool, table, block, first: int, count: int) -> None:
    """Values on a cell's new rows first..first+count-1: min over its cores y of T[x, y] + the
    potential of y's transition heads (the largest that keeps every edge leaving the cell
    feasible), rows without a way out of the cell ``pool.top_s`` (above every other value)."""
    tail, head, time_s = block
    rows = np.arange(first, first + count)
    out = (head < first) | (head >= first + count)
    for k, p in enumerate(pool.potential_s.T):
        exit_s = np.full(count, np.inf)
        np.minimum.at(exit_s, tail[out] - first, p[head[out]] + time_s[out])
        value = (table.core_table_s + exit_s[None, :]).min(axis=1) if count else exit_s
        finite = np.isfinite(value)
        if finite.any():
            pool.top_s[k] = max(pool.top_s[k], 2 * float(np.abs(value[finite]).max()))
        p[rows] = np.where(finite, value, pool.top_s[k])
