"""Two-layer CCR, fast (the default router mode ``two_layer``; paper, section III-A).

Step 2 (intra-cell routing) does not depend on the query, so it is done once per cell and
cached, as the paper's Remark 3 suggests: a cell's ``IntraCellTables`` hold the shortest travel
times inside G_cell^m from each core node of the cell to every node and from every node to each
core node.
The core-to-core times of all cells form the *overlay* graph (``overlay.Overlay``). Its nodes
are core rows, one per (cell, core node); its edges are the finite core-to-core times of each
cell, except those a third core node of the same cell already splits (T[i,k] + T[k,j] = T[i,j],
to 1e-12 relative), which change no distance, and the zero-cost transitions between cells. A
query attaches the source to the core rows of its cells and the destination to those of its
cells (table look-ups), then searches the overlay (A* with landmarks, ``alt_search``); the
direct route inside a cell holding both ends is the other candidate. This replaces Steps 1
and 3 (enumerating top-layer paths, DP along each) by one shortest-path search, exact also for
routes that enter a cell more than once.

Turn rules need nothing extra here: the cell graphs are turn-expanded (``cell_graph``), so a
core RI is one core node per turn state (the direction a vehicle arrived from and hence the
moves it may make next), a handover at such an RI keeps that state, and a core point inside a
segment has its segment's one direction. The source attaches at the start RI's free state, the
destination at every state of the goal RI. Every table, overlay edge and route is therefore a
walk of allowed moves, and the optimum is the turn-aware one (checked against the oracle).

When a cell or the ESM of its segments changes, only that cell's table is recomputed and only
its overlay block and its neighbours' are replaced (``build_two_layer(layered, previous)``;
the new overlay shares the unchanged edges and rows with the previous one, no array of
edges is copied).
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ccav_core.chunked import Chunked
from ccav_core.kernels import kernel
from ccav_core.model.road_path import RoadPath
from ccav_core.routing.algorithm import PlotStyle, RouteQuery, Solution
from ccav_core.routing.alt_search import warm_up as search_warm_up
from ccav_core.routing.cell_graph import CellGraph, Leg
from ccav_core.routing.layered import LayeredCells
from ccav_core.routing.overlay import (
    Overlay,
    build_overlay,
    goal_constants,
    needs_rebuild,
    update_overlay,
)
from ccav_core.routing.two_layer_batch import FlatTables, TablePool
from ccav_core.routing.two_layer_batch import warm_up as batch_warm_up

if TYPE_CHECKING:
    from ccav_core.routing.facade import MapRouting, RoutingSnapshot

SPLIT_TOLERANCE = 1e-12  # relative: T[i,k] + T[k,j] <= T[i,j] (1 + this) splits edge i -> j


@dataclass(frozen=True, eq=False)
class IntraCellTables:
    """Step 2 for one cell, cached: Dijkstra in G_cell^m from and to each core node.

    Row i is core node ``cores[i]``: ``from_core_s[i, v]`` is the time from it to local node v
    (``from_core_pred``: predecessor of v on that path, ``from_core_piece``: the piece into v),
    ``to_core_s[i, v]`` the time from v to it (``to_core_next``: successor of v,
    ``to_core_piece``: the piece out of v); -9999 / -1 mark none."""

    graph: CellGraph
    cores: NDArray[np.int64]
    core_position: NDArray[np.int64]  # (n_nodes,) row of a core node, -1 for other nodes
    from_core_s: NDArray[np.float64]
    from_core_pred: NDArray[np.int32]
    from_core_piece: NDArray[np.int32]
    to_core_s: NDArray[np.float64]
    to_core_next: NDArray[np.int32]
    to_core_piece: NDArray[np.int32]
    overlay_pairs: NDArray[np.int64]  # (E, 2) core rows (i, j) kept as overlay edges ...
    overlay_pair_s: NDArray[np.float64]  # ... and their times T[i, j]

    @property
    def core_table_s(self) -> NDArray[np.float64]:
        """T_{n,m}: (C, C) core-to-core travel times inside the cell."""
        return self.from_core_s[:, self.cores]

    @property
    def nbytes(self) -> int:
        return sum(
            a.nbytes
            for a in (
                self.cores,
                self.core_position,
                self.from_core_s,
                self.from_core_pred,
                self.from_core_piece,
                self.to_core_s,
                self.to_core_next,
                self.to_core_piece,
                self.overlay_pairs,
                self.overlay_pair_s,
            )
        )


def build_intra_cell_tables(graph: CellGraph) -> IntraCellTables:
    """Step 2 (intra-cell Dijkstra) for one cell, and the core pairs that become overlay edges."""
    cores, n = graph.core_nodes, graph.n_nodes
    position = np.full(n, -1, dtype=np.int64)
    position[cores] = np.arange(len(cores))
    if len(cores) == 0:
        empty_s, empty_p = np.zeros((0, n)), np.zeros((0, n), dtype=np.int32)
        return IntraCellTables(
            graph,
            cores,
            position,
            empty_s,
            empty_p,
            empty_p,
            empty_s,
            empty_p,
            empty_p,
            np.zeros((0, 2), np.int64),
            np.zeros(0),
        )
    from scipy.sparse.csgraph import dijkstra

    csr = graph.csr
    from_s, from_pred = dijkstra(csr, indices=cores, return_predecessors=True)
    to_s, to_next = dijkstra(csr.T.tocsr(), indices=cores, return_predecessors=True)
    core_s = from_s[:, cores]
    pairs = _unsplit_pairs(core_s)
    return IntraCellTables(
        graph,
        cores,
        position,
        from_s,
        from_pred,
        _tree_pieces(graph, from_pred, into=True),
        to_s,
        to_next,
        _tree_pieces(graph, to_next, into=False),
        pairs,
        core_s[pairs[:, 0], pairs[:, 1]],
    )


def _tree_pieces(graph: CellGraph, tree: NDArray[np.int32], into: bool) -> NDArray[np.int32]:
    """Piece between each node and its tree neighbour (predecessor -> v if ``into``, else
    v -> successor), -1 where there is none."""
    has = tree >= 0
    _, node = np.nonzero(has)
    other = tree[has]
    pieces = np.full(tree.shape, -1, dtype=np.int32)
    pieces[has] = graph.piece_index(other, node) if into else graph.piece_index(node, other)
    return pieces


def _unsplit_pairs(core_s: NDArray[np.float64]) -> NDArray[np.int64]:
    """Core pairs (i, j), i != j, with a finite time that no third core k splits: min_k
    T[i,k] + T[k,j] > T[i,j] over k != i, j with both legs > 0 (no zero cycles)."""
    legs = np.where(core_s > 0, core_s, np.inf)
    np.fill_diagonal(legs, np.inf)
    via = np.full(core_s.shape, np.inf)
    for k in range(len(core_s)):
        np.minimum(via, legs[:, k, None] + legs[None, k, :], out=via)
    keep = np.isfinite(core_s) & (via > core_s * (1 + SPLIT_TOLERANCE))
    np.fill_diagonal(keep, False)
    return np.argwhere(keep)


def path_from_core(table: IntraCellTables, row: int, node: int) -> NDArray[np.int64]:
    """Pieces of the fastest path in the cell from core ``table.cores[row]`` to ``node``."""
    return _tree_path(
        table.from_core_pred, table.from_core_piece, row, table.cores[row], node, True
    )


def path_to_core(table: IntraCellTables, node: int, row: int) -> NDArray[np.int64]:
    """Pieces of the fastest path in the cell from ``node`` to core ``table.cores[row]``."""
    return _tree_path(table.to_core_next, table.to_core_piece, row, table.cores[row], node, False)


@kernel
def _tree_path(tree, piece, row, root, node, towards_node):
    """The pieces between ``node`` and the ``root`` of shortest-path tree ``row`` (``tree``: each
    node's neighbour towards the root, ``piece``: the piece between them), in driving order:
    root -> node when ``towards_node`` (a predecessor tree), else node -> root."""
    pieces = np.empty(tree.shape[1], np.int64)
    count = 0
    while node != root:
        if node < 0 or count == len(pieces):
            raise ValueError("the node is not in the shortest-path tree of the row")
        pieces[count] = piece[row, node]
        count += 1
        node = tree[row, node]
    return pieces[:count][::-1].copy() if towards_node else pieces[:count]


def path_in_cell(
    table: IntraCellTables, start: int, goal: int
) -> tuple[float, Sequence[int] | None]:
    """Fastest time and pieces from ``start`` to ``goal`` staying in the cell (inf, None)."""
    row = table.core_position[start]
    if row >= 0 and np.isfinite(table.from_core_s[row, goal]):
        return float(table.from_core_s[row, goal]), path_from_core(table, row, goal)
    row = table.core_position[goal]
    if row >= 0 and np.isfinite(table.to_core_s[row, start]):
        return float(table.to_core_s[row, start]), path_to_core(table, start, row)
    if table.core_position[start] >= 0 or row >= 0:
        return np.inf, None
    from scipy.sparse.csgraph import dijkstra

    time_s, pred = dijkstra(table.graph.csr, indices=start, return_predecessors=True)
    if not np.isfinite(time_s[goal]):
        return np.inf, None
    nodes = [goal]
    while nodes[-1] != start:
        nodes.append(int(pred[nodes[-1]]))
    return float(time_s[goal]), table.graph.pieces_along(nodes[::-1])


@dataclass(frozen=True, eq=False)
class TwoLayerIndex:
    """The precomputed two-layer structure of one cell map: an IntraCellTables per cell and the
    overlay on their core rows (``overlay.Overlay``: row ``row_first[c] + i`` is core row i of
    cell c)."""

    layered: LayeredCells
    tables: Chunked[IntraCellTables]
    overlay: Overlay
    table_pool: TablePool  # shared with the indexes updated from this one

    @property
    def nbytes(self) -> int:
        """Memory of the precomputed tables and the overlay."""
        return sum(t.nbytes for t in self.tables) + self.overlay.nbytes

    @cached_property
    def flat(self) -> FlatTables:
        """The tables in the pool's flat arrays, for ``two_layer_batch.route_many``."""
        return self.table_pool.flat(self.tables)

    @cached_property
    def cell_pairs(self) -> dict[tuple[int, int], tuple[NDArray[np.int64], NDArray[np.int64]]]:
        """G_BS with its core nodes: (cell A, cell B) -> (core rows in A, core rows in B) of the
        core nodes shared by A and B (the set K between consecutive cells of a top-layer path)."""
        pairs: dict[tuple[int, int], tuple[NDArray[np.int64], NDArray[np.int64]]] = {}
        for a, moves in enumerate(self.layered.transitions):
            for b in np.unique(moves[:, 1]).tolist():
                rows = moves[moves[:, 1] == b]
                pairs[a, b] = (
                    self.tables[a].core_position[rows[:, 0]],
                    self.tables[b].core_position[rows[:, 2]],
                )
        return pairs

    def route(self, start: int, goal: int) -> RoadPath | None:
        """The fastest CC-feasible route between two RIs (None when there is none)."""
        s_cells, s_local = self.layered.cells_at(start)
        g_cells, g_local = self.layered.arrivals_at(goal)
        if not len(s_cells) or not len(g_cells):
            return None
        best_s, best_legs = np.inf, None
        for c, ls in zip(s_cells.tolist(), s_local.tolist()):  # the direct route inside one cell
            for c2, lg in zip(g_cells.tolist(), g_local.tolist()):
                if c2 == c:
                    time_s, pieces = path_in_cell(self.tables[c], ls, lg)
                    if time_s < best_s:
                        best_s, best_legs = time_s, [(c, pieces)]
        src, src_s, src_at = self._attach(s_cells, s_local, to_core=True)
        dst, dst_s, dst_at = self._attach(g_cells, g_local, to_core=False)
        found = (
            self.overlay.search(src, src_s, dst, dst_s, best_s) if len(src) and len(dst) else None
        )
        if found is not None:
            i, j, rows = found
            start_at, goal_at = bisect_right(src_at, i) - 1, bisect_right(dst_at, j) - 1
            best_legs = self._unroll(rows, s_local[start_at], g_local[goal_at])
        return None if best_legs is None else self.layered.describe(start, best_legs)

    def _attach(self, cells: NDArray[np.int64], local: NDArray[np.int64], to_core: bool):
        """Overlay rows of the cores of ``cells``, the times from (to) the RI to (from) them
        (inf where unreachable: such attachments never win) and where each cell's rows begin
        (the cell of entry i is number ``bisect_right(begins, i) - 1``)."""
        row_first, row_count = self.overlay.row_ranges
        ids, times, begins = [], [], [0]
        for c, u in zip(cells.tolist(), local.tolist()):
            table = self.tables[c]
            ids.append(np.arange(row_first[c], row_first[c] + row_count[c]))
            times.append((table.to_core_s if to_core else table.from_core_s)[:, u])
            begins.append(begins[-1] + row_count[c])
        if len(ids) == 1:
            return ids[0], np.ascontiguousarray(times[0]), begins
        return np.concatenate(ids), np.concatenate(times), begins

    def _unroll(self, rows: list[int], start: int, goal: int) -> list[Leg]:
        """Road legs of an overlay path, one per run of rows in one cell (consecutive runs
        meet at a transition): start -> the first run's last core, each middle run from its
        first core to its last, the last run's first core -> goal. A run is driven as the
        cell's Step 2 path between its ends, by the triangle inequality in the cell no slower
        than its edges, so as fast (the overlay path is optimal)."""
        tables, pool = self.tables, self.overlay.rows
        cells, local = pool.cell[rows].tolist(), pool.local[rows].tolist()
        ends = [i for i in range(1, len(rows)) if cells[i] != cells[i - 1]]
        runs = list(zip([0, *ends], [e - 1 for e in ends] + [len(rows) - 1]))
        legs: list[Leg] = []
        for k, (first, last) in enumerate(runs):
            table = tables[cells[first]]
            if k == 0:
                pieces = path_to_core(table, int(start), local[last])
                if len(runs) == 1:
                    pieces = np.concatenate([pieces, path_from_core(table, local[last], int(goal))])
            elif k == len(runs) - 1:
                pieces = path_from_core(table, local[first], int(goal))
            else:
                pieces = path_from_core(table, local[first], int(table.cores[local[last]]))
            legs.append((cells[first], pieces))
        return legs


def build_two_layer(layered: LayeredCells, previous: TwoLayerIndex | None = None) -> TwoLayerIndex:
    """Tables and overlay for ``layered``. With ``previous`` (the index of the LayeredCells
    ``layered`` was updated from), only the tables of the cells it rebuilt are recomputed and
    only their overlay blocks and those of cells whose transitions changed are replaced."""
    update = layered.update
    if previous is None or update is None or update.parent is not previous.layered.serial:
        one = np.zeros((1, 1), np.int32)
        _tree_path(one, one, 0, 0, 0, True)  # compile (or load from numba's cache) before a query
        tables = Chunked(build_intra_cell_tables(g) for g in layered.graphs)
        overlay = build_overlay(layered, tables)
        batch_warm_up()
        pool = TablePool()
    elif not update.affected:  # nothing changed on this map
        tables, overlay, pool = previous.tables, previous.overlay, previous.table_pool
    else:
        tables = previous.tables.replaced(
            {c: build_intra_cell_tables(layered.graphs[c]) for c in update.rebuilt}
        )
        overlay = update_overlay(
            previous.overlay, previous.tables, layered, tables, update.rebuilt, update.affected
        )
        if needs_rebuild(overlay):  # landmarks chosen afresh (overlay module docstring)
            overlay = build_overlay(layered, tables)
        pool = previous.table_pool
    return TwoLayerIndex(layered, tables, overlay, pool)


def warm_up_queries(index: TwoLayerIndex) -> None:
    """Load the compiled kernels a ``TwoLayerIndex.route`` runs (from numba's cache), as
    building an index does, for an index built elsewhere (the CLI's snapshot cache): the first
    query's planning time then counts no loading."""
    none, one = np.zeros(0, np.int64), np.zeros(1, np.int64)
    index.layered.query_index.walk(0, none, none, none)
    tree = np.zeros((1, 1), np.int32)
    _tree_path(tree, tree, 0, 0, 0, True)
    goal_constants(np.zeros((1, 1)), one, np.zeros(1))
    search_warm_up()


class TwoLayer:
    """Registry entry ``two_layer``: the scheme's fastest route on the cached Step 2 tables."""

    name = "two_layer"
    label = "Two Layer"
    plot_style = PlotStyle("#1f77b4", "-", "o")  # blue, solid
    is_cc = True
    uses_cells = True
    in_paper_comparison = True
    no_route_reason = "no CC-feasible route"

    def solve(self, snapshot: RoutingSnapshot, prepared: MapRouting, query: RouteQuery) -> Solution:
        return Solution(prepared.index.route(query.start, query.goal))


TWO_LAYER = TwoLayer()
