"""One query's cell-layered expansion built straight from the cells' arrays (no CellMap).

The routing experiment asks one query of every cell map it builds (one per ESM and sweep
point), so building the map's Python objects (``GammaCell``, ``SegmentCoverage``, ``CoreNode``)
and then the per-cell ``CellGraph`` objects and transition dictionaries of ``LayeredCells``
costs far more than the query. ``RunLayered`` builds the same expansion from a
``CellTable`` (``CellBuilder.cell_table``) with one call of ``cell_graph_arrays`` (the core of
``build_cell_graphs``), vectorised transitions and the expansion's global node ids, which are
``LayeredCells``'s expanded node ids. So its search graph is the one ``fastest_cc_route``
builds, edge for edge, and the route it returns is the same (tested), as is
``segment_cc_drivable`` (Greedy s.t. CC's input; ``cc_drivable_segments``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from ccav_core.cells.builder import CellTable
from ccav_core.cells.types import END_TOLERANCE_M
from ccav_core.kernels import kernel
from ccav_core.model.road_path import RoadPath
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.cell_graph import CellGraphArrays, cell_graph_arrays
from ccav_core.routing.cell_graph_kernels import insertion_sort, reached_from
from ccav_core.routing.layered import csr_terminal_walk, road_path_of_pieces


@dataclass(frozen=True, eq=False)
class RunLayered:
    """The cell-layered expansion of a CellTable's cells at an ESM, as arrays over the global
    node ids of ``CellGraphArrays`` (cell after cell)."""

    network: RoadNetwork
    graphs: CellGraphArrays

    @classmethod
    def of(
        cls, network: RoadNetwork, esm_speeds_mps: NDArray[np.float64], table: CellTable
    ) -> RunLayered:
        """The expansion of ``table``'s cells (cell c of the table is cell c) at
        ``esm_speeds_mps``."""
        graphs = cell_graph_arrays(
            network,
            esm_speeds_mps,
            table.n_cells,
            (table.ri_cell, table.ri_id),
            (table.cell, table.segment, table.start_m, table.end_m),
            table.core,
        )
        return cls(network, graphs)

    @property
    def n_nodes(self) -> int:
        return int(self.graphs.node_start[-1])

    @cached_property
    def transitions(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """(tail, head) node ids of every transition (``cell_transitions`` of every cell): core
        entries of cell A towards B and of B towards A at the same location, B != A."""
        g = self.graphs
        return _transition_pairs(
            g.n_cells,
            g.core_cell,
            g.core_node,
            g.core_neighbour,
            g.node_kind,
            g.node_id,
            g.node_off,
            max(self.network.turn_states.n_states, self.network.n_segments),
        )

    @cached_property
    def segment_cc_drivable(self) -> NDArray[np.bool_]:
        """``LayeredCells.segment_cc_drivable`` of the same cells (``cc_drivable_segments``,
        compiled)."""
        g = self.graphs
        drivable = _cc_drivable(
            g.seg,
            g.tail,
            g.head,
            g.start_m,
            g.end_m,
            g.node_kind,
            *self.transitions,
            self.network.segment_length_m,
        )
        drivable.flags.writeable = False
        return drivable

    @cached_property
    def search_csr(self) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]:
        """The CSR (time_s, heads, row pointers) of ``fastest_route``'s search graph: the
        pieces, the transitions, and the start and goal terminals of every RI."""
        g = self.graphs
        return _search_csr(g.tail, g.head, g.time_s, *self.transitions, g.node_kind, g.node_id,
                           g.node_intersection, self.network.n_intersections)  # fmt: skip

    def starts_in_cells(self, intersection_id: int) -> bool:
        """Whether some cell holds the RI's free state (``LayeredCells.cells_at``)."""
        g = self.graphs
        return bool(((g.node_kind == 0) & (g.node_id == intersection_id)).any())

    def ends_in_cells(self, intersection_id: int) -> bool:
        """Whether some cell holds a turn state of the RI (``LayeredCells.arrivals_at``)."""
        return bool((self.graphs.node_intersection == intersection_id).any())

    def fastest_route(self, start: int, goal: int) -> RoadPath | None:
        """``fastest_cc_route`` on these cells: one Dijkstra on the same graph (pieces,
        transitions, start terminals N + r and goal terminals N + n + r), None when no
        CC-feasible route exists."""
        if start == goal:
            return None
        g, n, total = self.graphs, self.network.n_intersections, self.n_nodes
        walk = csr_terminal_walk(*self.search_csr, total, n, start, goal)
        if walk is None:
            return None
        cell = np.searchsorted(g.node_start, walk, side="right") - 1
        stay_cells = cell[np.r_[True, cell[1:] != cell[:-1]]]
        inside = cell[1:] == cell[:-1]  # consecutive nodes of one cell: a piece
        piece = np.searchsorted(
            g.tail * total + g.head, walk[:-1][inside] * total + walk[1:][inside]
        )
        pieces = {
            "segment": g.seg[piece],
            "start_m": g.start_m[piece],
            "end_m": g.end_m[piece],
            "time_s": g.time_s[piece],
            "head_intersection": g.node_intersection[g.head[piece]],
        }
        return road_path_of_pieces(start, stay_cells.tolist(), pieces)


@kernel
def _transition_pairs(k, core_cell, core_node, core_neighbour, node_kind, node_id, node_off,
                      id_range):  # fmt: skip
    """``RunLayered.transitions`` compiled: the core entries grouped by location (kind, id, then
    offset: a counting sort by kind and id), each entry (A, u, towards B) matched with every
    entry (B, v, towards A) of its location, the (u, v) pairs sorted by (u, v), unique."""
    n_entries, n_nodes = len(core_node), len(node_kind)
    slot = np.empty(n_entries, dtype=np.int64)
    for e in range(n_entries):
        slot[e] = node_kind[core_node[e]] * id_range + node_id[core_node[e]]
    bucket = np.zeros(2 * id_range + 1, dtype=np.int64)
    for e in range(n_entries):
        bucket[slot[e] + 1] += 1
    bucket = np.cumsum(bucket)
    fill = bucket.copy()
    by_slot = np.empty(n_entries, dtype=np.int64)
    for e in range(n_entries):
        by_slot[fill[slot[e]]] = e
        fill[slot[e]] += 1
    pairs = [(0, 0)]  # a typed list; the first item is dropped
    for x in range(n_entries):
        e = by_slot[x]
        a, b = core_cell[e], core_neighbour[e]
        if b < 0 or b >= k or b == a:
            continue
        u = core_node[e]
        for y in range(bucket[slot[e]], bucket[slot[e] + 1]):
            f = by_slot[y]
            v = core_node[f]
            if core_cell[f] == b and core_neighbour[f] == a and node_off[v] == node_off[u]:
                pairs.append((u, v))
    tail = np.empty(len(pairs) - 1, dtype=np.int64)
    head = np.empty(len(pairs) - 1, dtype=np.int64)
    for p in range(1, len(pairs)):
        tail[p - 1], head[p - 1] = pairs[p]
    order = np.argsort(tail * n_nodes + head)
    n_unique = 0
    for j in range(len(order)):
        q = order[j]
        if j == 0 or tail[q] != tail[order[j - 1]] or head[q] != head[order[j - 1]]:
            order[n_unique] = q
            n_unique += 1
    order = order[:n_unique]
    return tail[order], head[order]


@kernel
def _search_csr(piece_tail, piece_head, piece_time_s, trans_tail, trans_head, node_kind, node_id,
                node_intersection, n):  # fmt: skip
    """The CSR (time_s, heads, row pointers; rows by tail, each by head) of the one-query graph
    of ``fastest_route``: the pieces, the transitions (zero cost), start terminal N + r -> RI
    r's free state and each turn state of RI r -> goal terminal N + n + r (N nodes)."""
    total = len(node_kind)
    size = total + 2 * n
    n_ri = 0
    for u in range(total):
        n_ri += node_kind[u] == 0
    n_edges = len(piece_tail) + len(trans_tail) + 2 * n_ri
    tail = np.empty(n_edges, dtype=np.int64)
    head = np.empty(n_edges, dtype=np.int64)
    time_s = np.zeros(n_edges, dtype=np.float64)
    e = 0
    for p in range(len(piece_tail)):
        tail[e], head[e], time_s[e] = piece_tail[p], piece_head[p], piece_time_s[p]
        e += 1
    for p in range(len(trans_tail)):
        tail[e], head[e] = trans_tail[p], trans_head[p]
        e += 1
    for u in range(total):
        if node_kind[u] == 0:
            if node_id[u] < n:  # a free state
                tail[e], head[e] = total + node_id[u], u
                e += 1
            tail[e], head[e] = u, total + n + node_intersection[u]
            e += 1
    tail, head, time_s = tail[:e], head[:e], time_s[:e]
    indptr = np.zeros(size + 1, dtype=np.int64)
    for q in range(e):
        indptr[tail[q] + 1] += 1
    indptr = np.cumsum(indptr)
    fill = indptr[:-1].copy()
    order = np.empty(e, dtype=np.int64)
    for q in range(e):
        order[fill[tail[q]]] = q
        fill[tail[q]] += 1
    for row in range(size):  # (tail, head) pairs are unique
        insertion_sort(order, head, time_s, indptr[row], indptr[row + 1])
    return time_s[order], head[order], indptr


@kernel
def _cc_drivable(seg, tail, head, start_m, end_m, node_kind, trans_tail, trans_head,
                 length_m):  # fmt: skip
    """``cc_drivable_segments`` as one compiled call: pieces on one node copy per segment for
    an RI node (a point is its own copy), the transitions between points, the copies reached
    from the pieces starting their segment; a segment is drivable where a reached piece ends
    it."""
    n_nodes, n_pieces, n_trans = len(node_kind), len(seg), len(trans_tail)
    # The pieces by segment (a counting sort), each RI node's copy on a segment numbered as met.
    by_seg = np.zeros(len(length_m) + 1, dtype=np.int64)
    for q in range(n_pieces):
        by_seg[seg[q] + 1] += 1
    by_seg = np.cumsum(by_seg)
    fill = by_seg[:-1].copy()
    pieces = np.empty(n_pieces, dtype=np.int64)
    for q in range(n_pieces):
        pieces[fill[seg[q]]] = q
        fill[seg[q]] += 1
    edge_tail = np.empty(n_pieces + n_trans, dtype=np.int64)
    edge_head = np.empty(n_pieces + n_trans, dtype=np.int64)
    copy_node = np.empty(2 * n_pieces, dtype=np.int64)  # the RI nodes met on this segment
    n_vertices = n_nodes
    for s in range(len(length_m)):
        met = 0
        for x in range(by_seg[s], by_seg[s + 1]):
            q = pieces[x]
            for end, node in enumerate((tail[q], head[q])):
                vertex = node
                if node_kind[node] == 0:
                    found = -1
                    for y in range(met):
                        if copy_node[y] == node:
                            found = y
                    if found < 0:
                        copy_node[met] = node
                        found = met
                        met += 1
                    vertex = n_vertices + found
                if end == 0:
                    edge_tail[q] = vertex
                else:
                    edge_head[q] = vertex
        n_vertices += met
    n_edges = n_pieces
    for t in range(n_trans):
        if node_kind[trans_tail[t]] == 1:  # a transition at a point
            edge_tail[n_edges], edge_head[n_edges] = trans_tail[t], trans_head[t]
            n_edges += 1
    sources = np.empty(n_pieces, dtype=np.int64)
    n_sources = 0
    for q in range(n_pieces):
        if start_m[q] <= END_TOLERANCE_M:
            sources[n_sources] = edge_tail[q]
            n_sources += 1
    reached = reached_from(
        n_vertices, edge_tail[:n_edges], edge_head[:n_edges], sources[:n_sources]
    )
    drivable = np.zeros(len(length_m), dtype=np.bool_)
    for q in range(n_pieces):
        if end_m[q] >= length_m[seg[q]] - END_TOLERANCE_M and reached[edge_head[q]]:
            drivable[seg[q]] = True
    return drivable
