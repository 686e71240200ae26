"""The overlay graph of the two-layer router, its goal-directed search and its update per cell.

Nodes are *core rows*: the (cell, core node) pairs, numbered cell by cell (``row_base[c] + i``
is row i of cell c's CellTable). Edges are a cell's unsplit core-to-core times (Step 2,
``CellTable.overlay_pairs``) and the zero-cost transitions between cells (paper, section
III-A). Since every edge leaves a row of one cell, the edges of cell c's rows form one
contiguous block of the CSR arrays, so a changed cell replaces its block and those of the
neighbours whose transitions changed (``update_overlay``); nothing else is recomputed.

Search: A* with landmarks (ALT; Goldberg & Harrison 2005) run as Dijkstra
(scipy.sparse.csgraph) on reduced costs w - pi(u) + pi(v) >= 0, precomputed for each
potential pi: pi = d(., L) (to landmark L) or -d(L, .) (from L), the landmarks picked
farthest-first. A potential only needs to be feasible (every reduced cost >= 0) for the search
to be exact; the bound pi(s) - pi(t) it gives makes Dijkstra's ``limit`` stop the search
near the optimum. The limit grows until the best route found is provably optimal. After an
update, a potential stays if it is still feasible on every changed edge (coverage losses and
slower ESM keep it so), else it is dropped to 0 (plain Dijkstra) until the next full build.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra

if TYPE_CHECKING:
    from ccav_core.routing.cell_graph import LayeredCells
    from ccav_core.routing.two_layer import CellTable

N_LANDMARKS = 4  # landmarks, each giving a "to" and a "from" potential
FIRST_LIMIT = 0.05  # first reduced-cost limit, times the landmark lower bound
LIMIT_SLACK = 1e-9  # relative slack on the limit that proves a route optimal


@dataclass(frozen=True, eq=False)
class Overlay:
    """CSR overlay over ``n`` core rows plus a virtual source row ``n`` whose ``capacity``
    slots a query fills with its attachments (under ``lock``); ``reduced(k)`` is the edge
    data reduced by ``potential_s[k]`` (same CSR structure; after an update, spliced from
    the previous overlay's on first use, so the update itself copies no potential's data)."""

    row_base: NDArray[np.int64]  # (k + 1,)
    edge_base: NDArray[np.int64]  # (k + 1,) cell c's edges: edge_base[c]:edge_base[c + 1]
    indptr: NDArray[np.int32]  # (n + 2,)
    indices: NDArray[np.int32]  # (E + capacity,)
    time_s: NDArray[np.float64]  # (E + capacity,)
    potential_s: NDArray[np.float64]  # (K, n) feasible potentials (rows of 0: none)
    reduced_s: list  # K arrays (E + capacity,), or callables that make them
    capacity: int
    lock: threading.Lock = field(default_factory=threading.Lock, repr=False)

    def reduced(self, k: int) -> NDArray[np.float64]:
        """Edge data reduced by potential k."""
        value = self.reduced_s[k]
        if callable(value):
            value = self.reduced_s[k] = value()
        return value

    @property
    def n(self) -> int:
        return int(self.row_base[-1])

    @property
    def n_edges(self) -> int:
        return int(self.edge_base[-1])

    @property
    def nbytes(self) -> int:
        return sum(
            a.nbytes
            for a in (
                self.row_base,
                self.edge_base,
                self.indptr,
                self.indices,
                self.time_s,
                self.potential_s,
                *(r for r in self.reduced_s if not callable(r)),
            )
        )

    def graph(self, data: NDArray[np.float64] | None = None) -> csr_array:
        """The overlay (with the virtual row) as a scipy CSR array on ``data`` (default: times)."""
        n = self.n + 1
        return csr_array(
            (self.time_s if data is None else data, self.indices, self.indptr), shape=(n, n)
        )

    def cell_of(self, rows: NDArray[np.int64]) -> NDArray[np.int64]:
        return np.searchsorted(self.row_base, rows, side="right") - 1

    def search(
        self,
        src: NDArray[np.int64],
        src_s: NDArray[np.float64],
        dst: NDArray[np.int64],
        dst_s: NDArray[np.float64],
        bound_s: float,
    ) -> tuple[int, int, list[int]] | None:
        """Fastest path virtual source -> src[i] (cost src_s[i]) -> ... -> dst[j] (+ dst_s[j])
        faster than ``bound_s``: (i, j, overlay rows), else None."""
        ok = np.isfinite(src_s)
        src_i, src, src_s = np.flatnonzero(ok), src[ok], src_s[ok]
        ok = np.isfinite(dst_s)
        dst_j, dst, dst_s = np.flatnonzero(ok), dst[ok], dst_s[ok]
        if not len(src) or not len(dst):
            return None
        n = self.n
        # The potential with the best lower bound c_k = pi(n) + min_j (dst_s - pi(dst_j)).
        pot_src = src_s[None, :] + self.potential_s[:, src]
        pot_n = pot_src.min(axis=1)
        lower = pot_n + (dst_s[None, :] - self.potential_s[:, dst]).min(axis=1)
        k = int(np.argmax(lower))
        base, c = float(pot_n[k]), float(lower[k])
        if not c < bound_s:
            return None
        with self.lock:
            if len(src) > self.capacity:
                graph = self._with_source(src, pot_src[k] - base, self.reduced(k))
            else:
                graph = self._fill_source(src, pot_src[k] - base, self.reduced(k))
            shift = base - self.potential_s[k, dst] + dst_s  # total_j = D'_j + shift_j
            limit = bound_s - c if np.isfinite(bound_s) else max(FIRST_LIMIT * c, 1.0)
            while True:
                reduced, pred = dijkstra(
                    graph, indices=n, return_predecessors=True, limit=limit * (1 + LIMIT_SLACK)
                )
                total = reduced[dst] + shift
                j = int(np.argmin(total))
                best = min(float(total[j]), bound_s)
                if best - c <= limit:  # no unreached destination can beat it
                    break
                if np.isfinite(best):
                    limit = best - c
                elif self._exhausted(graph, reduced):
                    return None
                else:
                    limit *= 2
        if not total[j] < bound_s:
            return None
        rows = [int(dst[j])]
        while pred[rows[-1]] != n:
            rows.append(int(pred[rows[-1]]))
        return int(src_i[np.flatnonzero(src == rows[-1])[0]]), int(dst_j[j]), rows[::-1]

    def _fill_source(self, src, cost_s, data) -> csr_array:
        """The graph on ``data`` with the virtual row's slots set to edges n -> src."""
        start, n = self.n_edges, self.n
        end = start + self.capacity
        self.indices[start : start + len(src)] = src
        self.indices[start + len(src) : end] = n  # unused slots: loops on the virtual source
        data[start : start + len(src)] = cost_s
        data[start + len(src) : end] = 0.0
        return self.graph(data)

    def _with_source(self, src, cost_s, data) -> csr_array:
        """Like ``_fill_source`` for more attachments than slots (a copy of the overlay)."""
        start, n = self.n_edges, self.n
        indptr = np.append(self.indptr[:-1], start + len(src)).astype(np.int32)
        return csr_array(
            (
                np.concatenate([data[:start], cost_s]),
                np.concatenate([self.indices[:start], src]).astype(np.int32),
                indptr,
            ),
            shape=(n + 1, n + 1),
        )

    def _exhausted(self, graph: csr_array, reduced: NDArray[np.float64]) -> bool:
        """True when no edge leaves the rows reached (the search found all it can)."""
        reached = np.isfinite(reduced)
        rows = np.flatnonzero(reached)
        lo, hi = graph.indptr[rows], graph.indptr[rows + 1]
        count = hi - lo
        edges = np.repeat(lo - np.cumsum(count) + count, count) + np.arange(count.sum())
        return bool(reached[graph.indices[edges]].all())


def cell_block(
    c: int,
    table: CellTable,
    transitions: NDArray[np.int64],
    tables: tuple[CellTable, ...],
    row_base: NDArray[np.int64],
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
    """(tail, head, time) of the edges leaving cell c's rows, sorted by (tail, head): its
    unsplit core pairs and its transitions (zero cost) to the rows of neighbour cells."""
    base = row_base[c]
    pairs = table.overlay_pairs
    t_tail = table.core_position[transitions[:, 0]]
    t_head = np.array(
        [tables[b].core_position[v] for b, v in transitions[:, 1:].tolist()], dtype=np.int64
    ).reshape(-1)
    tail = np.concatenate([base + pairs[:, 0], base + t_tail])
    head = np.concatenate([base + pairs[:, 1], row_base[transitions[:, 1]] + t_head])
    time_s = np.concatenate([table.overlay_pair_s, np.zeros(len(transitions))])
    order = np.lexsort((head, tail))
    return tail[order], head[order], time_s[order]


def _capacity(layered: LayeredCells, tables: tuple[CellTable, ...]) -> int:
    """Slots for one query's source attachments: most cells at one RI x most core rows."""
    cells_per_ri = layered.query_index.max_cells_per_state
    cores = max((len(t.cores) for t in tables), default=0)
    return max(1, cells_per_ri * cores)


def _assemble(
    row_base: NDArray[np.int64],
    edge_base: NDArray[np.int64],
    tail: NDArray[np.int64],
    head: NDArray[np.int64],
    time_s: NDArray[np.float64],
    capacity: int,
) -> tuple[NDArray[np.int32], NDArray[np.int32], NDArray[np.float64]]:
    """CSR arrays (with the virtual row's slots) from edges sorted by tail."""
    n, e = int(row_base[-1]), len(tail)
    indptr = np.append(np.searchsorted(tail, np.arange(n + 1)), e + capacity).astype(np.int32)
    indices = np.concatenate([head, np.full(capacity, n)]).astype(np.int32)
    return indptr, indices, np.concatenate([time_s, np.zeros(capacity)])


def _reduce(potential_s, tail, head, time_s) -> NDArray[np.float64]:
    return np.maximum(time_s - potential_s[tail] + potential_s[head], 0.0)


def build_overlay(layered: LayeredCells, tables: tuple[CellTable, ...]) -> Overlay:
    """The overlay of all cells, with freshly chosen landmarks."""
    k = len(tables)
    row_base = np.concatenate([[0], np.cumsum([len(t.cores) for t in tables], dtype=np.int64)])
    blocks = [cell_block(c, tables[c], layered.transitions[c], tables, row_base) for c in range(k)]
    edge_base = np.concatenate([[0], np.cumsum([len(b[0]) for b in blocks], dtype=np.int64)])
    tail, head, time_s = (
        np.concatenate([np.zeros(0, dtype), *(b[i] for b in blocks)])
        for i, dtype in ((0, np.int64), (1, np.int64), (2, np.float64))
    )
    capacity = _capacity(layered, tables)
    indptr, indices, data = _assemble(row_base, edge_base, tail, head, time_s, capacity)
    n = int(row_base[-1])
    potential = _landmark_potentials(
        csr_array((time_s, head, indptr[:-1].astype(np.int64)), shape=(n, n)) if n else None, n
    )
    reduced = [
        np.concatenate([_reduce(p, tail, head, time_s), np.zeros(capacity)]) for p in potential
    ]
    return Overlay(row_base, edge_base, indptr, indices, data, potential, reduced, capacity)


def _landmark_potentials(graph: csr_array | None, n: int) -> NDArray[np.float64]:
    """(2 L, n) potentials d(., L) and -d(L, .) of L landmarks chosen farthest-first by the
    round-trip time (unreachable rows get a value beyond every finite one, which keeps them
    feasible)."""
    if graph is None:
        return np.zeros((2 * N_LANDMARKS, 0))
    reverse = graph.T.tocsr()
    potentials, spread = [], np.full(n, np.inf)
    landmark = 0  # the first core row; then each next is the farthest from those chosen
    for _ in range(N_LANDMARKS):
        d_from = dijkstra(graph, indices=landmark)
        d_to = dijkstra(reverse, indices=landmark)
        potentials += [_finite(d_to), -_finite(d_from)]
        round_trip = d_from + d_to
        np.minimum(spread, np.where(np.isfinite(round_trip), round_trip, 0.0), out=spread)
        landmark = int(np.argmax(spread))
    return np.array(potentials)


def _finite(d: NDArray[np.float64]) -> NDArray[np.float64]:
    finite = np.isfinite(d)
    return np.where(finite, d, (d[finite].max(initial=0.0) + 1.0) * 2)


def update_overlay(
    previous: Overlay,
    previous_tables: tuple[CellTable, ...],
    layered: LayeredCells,
    tables: tuple[CellTable, ...],
    rebuilt: tuple[int, ...],
    affected: tuple[int, ...],
) -> Overlay:
    """``previous`` with the blocks of the ``affected`` cells (``rebuilt`` ones: new tables,
    the others: new transitions) replaced; rows of later cells are renumbered when a rebuilt
    cell's core count changed. Potentials keep their values on unchanged rows, get the
    largest feasible values leaving the cell on rebuilt ones, and are dropped (set to 0) when
    a changed edge makes them infeasible."""
    old_rows = np.diff(previous.row_base)
    new_rows = old_rows.copy()
    new_rows[list(rebuilt)] = [len(tables[c].cores) for c in rebuilt]
    row_base = np.concatenate([[0], np.cumsum(new_rows)])
    old_e, n_old = previous.n_edges, previous.n
    heads = previous.indices[:old_e].astype(np.int64)
    if (new_rows != old_rows).any():  # renumber heads in later cells (unaffected blocks)
        heads = heads + np.repeat(row_base[:-1] - previous.row_base[:-1], old_rows)[heads]
    old_degree = np.diff(previous.indptr[: n_old + 1])
    blocks = {
        c: cell_block(c, tables[c], layered.transitions[c], tables, row_base) for c in affected
    }
    # Potentials on the new rows (rebuilt cells: from their neighbours', see the docstring).
    moved = [
        c for c in rebuilt if _core_locations(tables[c]) != _core_locations(previous_tables[c])
    ]
    kept = np.ones(len(tables), bool)
    kept[moved] = False
    potential = np.zeros((len(previous.potential_s), int(row_base[-1])))
    potential[:, np.repeat(kept, new_rows)] = previous.potential_s[:, np.repeat(kept, old_rows)]
    for c in moved:
        _potential_of_cell(potential, c, tables[c], blocks[c], row_base)
    # Splice: unaffected runs of cells keep their edges, affected cells get their new block.
    parts_head, parts_time, parts_degree, chunks = [], [], [], []
    e_counts = np.diff(previous.edge_base)
    cursor = 0
    for c in [*sorted(affected), len(tables)]:
        lo, hi = previous.edge_base[cursor], previous.edge_base[c]
        parts_head.append(heads[lo:hi])
        parts_time.append(previous.time_s[lo:hi])
        parts_degree.append(old_degree[previous.row_base[cursor] : previous.row_base[c]])
        chunks.append((lo, hi))
        if c == len(tables):
            break
        tail, head, time_s = blocks[c]
        parts_head.append(head)
        parts_time.append(time_s)
        parts_degree.append(np.bincount(tail - row_base[c], minlength=new_rows[c]))
        e_counts[c] = len(tail)
        cursor = c + 1
    edge_base = np.concatenate([[0], np.cumsum(e_counts)])
    capacity, n = previous.capacity, int(row_base[-1])
    head = np.concatenate([*parts_head, np.full(capacity, n)]).astype(np.int32)
    time_s = np.concatenate([*parts_time, np.zeros(capacity)])
    degree = np.concatenate([np.zeros(0, np.int64), *parts_degree])
    indptr = np.concatenate([[0], np.cumsum(degree), [edge_base[-1] + capacity]]).astype(np.int32)
    reduced_s = []
    for k, p in enumerate(potential):
        blocks_k = []
        for c in sorted(affected):
            tail, head_c, time_c = blocks[c]
            raw = time_c - p[tail] + p[head_c]
            if (raw < -1e-9 * (1.0 + np.abs(p[tail]))).any():
                potential[k] = (
                    0.0  # infeasible after this change: plain Dijkstra until a full build
                )
                reduced_s.append(time_s.copy())
                break
            blocks_k.append(np.maximum(raw, 0.0))
        else:  # previous.reduced(k) is made now if pending: makers chain one level at most
            reduced_s.append(_splice(previous.reduced(k), chunks, blocks_k, capacity))
    return Overlay(row_base, edge_base, indptr, head, time_s, potential, reduced_s, capacity)


def _splice(old, chunks, blocks, capacity: int):
    """A maker of reduced data: ``old``'s chunks with the new blocks between them."""

    def make() -> NDArray[np.float64]:
        parts = [old[lo:hi] for lo, hi in chunks]
        merged = [x for pair in zip(parts, [*blocks, None]) for x in pair if x is not None]
        return np.concatenate([*merged, np.zeros(capacity)])

    return make


def _core_locations(table: CellTable) -> list:
    return [table.graph.location(u) for u in table.cores.tolist()]


def _potential_of_cell(potential, c, table, block, row_base) -> None:
    """Values on cell c's rows: min over its cores y of T[x, y] + the potential of y's
    transition heads (the largest that keeps every edge leaving the cell feasible), rows
    without a way out of the cell above every other value."""
    tail, head, time_s = block
    rows = np.arange(row_base[c], row_base[c + 1])
    out = (head < row_base[c]) | (head >= row_base[c + 1])
    for p in potential:
        exit_s = np.full(len(rows), np.inf)
        np.minimum.at(exit_s, tail[out] - row_base[c], p[head[out]] + time_s[out])
        value = (table.core_table_s + exit_s[None, :]).min(axis=1) if len(rows) else exit_s
        top = max(float(np.abs(p).max(initial=0.0)), 1.0) * 2
        p[rows] = np.where(np.isfinite(value), value, top)
