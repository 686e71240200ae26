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
from numba import njit
from numpy.typing import NDArray

from ccav_core.cells.builder import CellTable
from ccav_core.cells.types import END_TOLERANCE_M
from ccav_core.model.road_path import RoadPath
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.cell_graph import (
    CellGraphArrays,
    _reached_from,
    check_cell_ids,
    csr_terminal_walk,
    road_path_of_pieces,
)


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
        """The expansion of ``table``'s cells (cell c is BS c) at ``esm_speeds_mps``."""
        k = len(table.member_ris)
        ri_cell, ri_id = np.nonzero(table.member_ris)
        graphs = fused_cell_graph_arrays(
            network,
            esm_speeds_mps,
            k,
            (ri_cell, ri_id),
            (table.bs, table.segment, table.start_m, table.end_m),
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
        csr = _search_csr(g.tail, g.head, g.time_s, *self.transitions, g.node_kind, g.node_id,
                          g.node_intersection, n)  # fmt: skip
        walk = csr_terminal_walk(*csr, total, n, start, goal)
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


def fused_cell_graph_arrays(
    network: RoadNetwork,
    esm_speeds_mps: NDArray[np.float64],
    k: int,
    intersections: tuple[NDArray[np.int64], NDArray[np.int64]],
    runs: tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]],
    core: tuple[NDArray[np.int64], ...],
) -> CellGraphArrays:
    """``cell_graph_arrays`` compiled into one call (the experiment builds one per ESM and
    point; equal array for array, tested), for runs sorted by (cell, segment, start_m) as a
    ``CellTable``'s are (sorted by BS and first bin)."""
    run_cell, run_seg, run_a, run_b = runs
    check_cell_ids(network, intersections[1], run_seg, core[2], core[3])
    states = network.turn_states
    ptr, by_ri = states.by_intersection
    arrays = _fused_graph(
        k,
        *(np.asarray(a, dtype=np.int64) for a in intersections),
        *(np.asarray(a, dtype=np.int64) for a in (run_cell, run_seg)),
        np.asarray(run_a, dtype=np.float64),
        np.asarray(run_b, dtype=np.float64),
        *(np.asarray(a, dtype=np.int64) for a in core[:4]),
        np.asarray(core[4], dtype=np.float64),
        np.asarray(esm_speeds_mps, dtype=np.float64),
        network.segment_length_m,
        network.segment_from,
        states.segment_arrival_state,
        states.departure_ptr,
        states.departure_state,
        ptr,
        by_ri,
        states.n_states,
    )
    return CellGraphArrays(network, *arrays, run_cell, run_seg)


@njit(cache=True, nogil=True)
def _stable_order(primary: NDArray[np.int64], secondary: NDArray[np.float64]) -> NDArray[np.int64]:
    """``np.lexsort((secondary, primary))``: by primary, then secondary, then position."""
    order = np.argsort(secondary, kind="mergesort")
    return order[np.argsort(primary[order], kind="mergesort")]


@njit(cache=True, nogil=True)
def _insertion_sort(order, primary, secondary, lo, hi):  # fmt: skip
    """Sort ``order[lo:hi]`` stably by (primary, secondary) of its items (short ranges)."""
    for i in range(lo + 1, hi):
        item = order[i]
        j = i - 1
        while j >= lo and (
            primary[order[j]] > primary[item]
            or (primary[order[j]] == primary[item] and secondary[order[j]] > secondary[item])
        ):
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = item


@njit(cache=True, nogil=True)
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


@njit(cache=True, nogil=True)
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
        _insertion_sort(order, head, time_s, indptr[row], indptr[row + 1])
    return time_s[order], head[order], indptr


@njit(cache=True, nogil=True)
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
    reached = _reached_from(
        n_vertices, edge_tail[:n_edges], edge_head[:n_edges], sources[:n_sources]
    )
    drivable = np.zeros(len(length_m), dtype=np.bool_)
    for q in range(n_pieces):
        if end_m[q] >= length_m[seg[q]] - END_TOLERANCE_M and reached[edge_head[q]]:
            drivable[seg[q]] = True
    return drivable


@njit(cache=True, nogil=True)
def _fused_graph(
    k, ri_cell, ri_id, run_cell, run_seg, run_a, run_b, core_cell, core_neighbour, core_ri,
    core_seg, core_off, esm_speeds_mps, length_m, segment_from, arrival_state, departure_ptr,
    departure_state, state_ptr, by_ri, n_states,
):  # fmt: skip
    """The steps of ``cell_graph_arrays`` as loops giving the same arrays: the same node order
    (cell, kind, id, offset), pieces in the order its sorts give (ties by position)."""
    # Nodes: the turn states of each cell's RIs and core RIs (a dense table), then its core
    # points by (segment, offset), unique.
    has_state = np.zeros(k * n_states, dtype=np.bool_)
    for i in range(len(ri_id)):
        for p in range(state_ptr[ri_id[i]], state_ptr[ri_id[i] + 1]):
            has_state[ri_cell[i] * n_states + by_ri[p]] = True
    n_core = 0
    for i in range(len(core_ri)):
        if core_ri[i] < 0:
            n_core += 1
        else:
            n_core += state_ptr[core_ri[i] + 1] - state_ptr[core_ri[i]]
            for p in range(state_ptr[core_ri[i]], state_ptr[core_ri[i] + 1]):
                has_state[core_cell[i] * n_states + by_ri[p]] = True
    points = np.flatnonzero(core_ri < 0)
    point_order = points[_stable_order(core_cell[points] * len(length_m) + core_seg[points],
                                       core_off[points])]  # fmt: skip
    n_nodes_max = int(has_state.sum()) + len(points)
    node_cell = np.empty(n_nodes_max, dtype=np.int64)
    node_kind = np.empty(n_nodes_max, dtype=np.int64)
    node_id = np.empty(n_nodes_max, dtype=np.int64)
    node_off = np.zeros(n_nodes_max, dtype=np.float64)
    state_node = np.full(k * n_states, -1, dtype=np.int64)  # node of (cell, turn state)
    point_node = np.empty(len(core_ri), dtype=np.int64)  # node of each core point
    node_start = np.empty(k + 1, dtype=np.int64)
    n_nodes, q = 0, 0
    for c in range(k):
        node_start[c] = n_nodes
        for state in range(n_states):
            if has_state[c * n_states + state]:
                node_cell[n_nodes], node_kind[n_nodes], node_id[n_nodes] = c, 0, state
                state_node[c * n_states + state] = n_nodes
                n_nodes += 1
        while q < len(point_order) and core_cell[point_order[q]] == c:
            i = point_order[q]
            if not (
                n_nodes > node_start[c]
                and node_kind[n_nodes - 1] == 1
                and node_id[n_nodes - 1] == core_seg[i]
                and node_off[n_nodes - 1] == core_off[i]
            ):
                node_cell[n_nodes], node_kind[n_nodes], node_id[n_nodes] = c, 1, core_seg[i]
                node_off[n_nodes] = core_off[i]
                n_nodes += 1
            point_node[i] = n_nodes - 1
            q += 1
    node_start[k] = n_nodes
    node_cell, node_kind = node_cell[:n_nodes], node_kind[:n_nodes]
    node_id, node_off = node_id[:n_nodes], node_off[:n_nodes]
    # Core entries (a core RI once per turn state, in place), in the cells' order.
    out_core_cell = np.empty(n_core, dtype=np.int64)
    out_core_node = np.empty(n_core, dtype=np.int64)
    out_core_neighbour = np.empty(n_core, dtype=np.int64)
    e = 0
    for i in range(len(core_ri)):
        if core_ri[i] < 0:
            out_core_cell[e], out_core_node[e] = core_cell[i], point_node[i]
            out_core_neighbour[e] = core_neighbour[i]
            e += 1
        else:
            for p in range(state_ptr[core_ri[i]], state_ptr[core_ri[i] + 1]):
                out_core_cell[e] = core_cell[i]
                out_core_node[e] = state_node[core_cell[i] * n_states + by_ri[p]]
                out_core_neighbour[e] = core_neighbour[i]
                e += 1
    # Locations on each run: the RI ends it reaches and the points inside it, by offset.
    n_runs = len(run_seg)
    point_run = np.full(n_nodes, -1, dtype=np.int64)
    run_points = np.zeros(n_runs + 1, dtype=np.int64)
    for u in range(n_nodes):
        if node_kind[u] != 1:
            continue
        lo, hi = 0, n_runs  # the last run at or before (cell, segment, offset + tolerance)
        while lo < hi:
            middle = (lo + hi) // 2
            before = run_cell[middle] < node_cell[u] or (
                run_cell[middle] == node_cell[u]
                and (
                    run_seg[middle] < node_id[u]
                    or (
                        run_seg[middle] == node_id[u]
                        and run_a[middle] - END_TOLERANCE_M <= node_off[u]
                    )
                )
            )
            if before:
                lo = middle + 1
            else:
                hi = middle
        r = lo - 1
        if (
            r >= 0
            and run_cell[r] == node_cell[u]
            and run_seg[r] == node_id[u]
            and node_off[u] <= run_b[r] + END_TOLERANCE_M
        ):
            point_run[u] = r
            run_points[r + 1] += 1
    run_points = np.cumsum(run_points)
    n_at_max = 2 * n_runs + run_points[n_runs]
    at_off = np.empty(n_at_max, dtype=np.float64)
    at_node = np.empty(n_at_max, dtype=np.int64)
    at_kind = np.empty(n_at_max, dtype=np.int64)  # 0 start, 1 point, 2 end: the tie order
    at_run = np.empty(n_at_max, dtype=np.int64)
    at_start = np.empty(n_runs + 1, dtype=np.int64)
    fill = run_points.copy()  # point entries are written run by run below
    point_at = np.empty(run_points[n_runs], dtype=np.int64)
    for u in range(n_nodes):
        if point_run[u] >= 0:
            point_at[fill[point_run[u]]] = u
            fill[point_run[u]] += 1
    n_at = 0
    for r in range(n_runs):
        at_start[r] = n_at
        s = run_seg[r]
        node = state_node[run_cell[r] * n_states + segment_from[s]]
        if run_a[r] <= END_TOLERANCE_M and node >= 0:
            at_off[n_at], at_node[n_at], at_kind[n_at], at_run[n_at] = 0.0, node, 0, r
            n_at += 1
        for j in range(run_points[r], run_points[r + 1]):
            u = point_at[j]
            at_off[n_at], at_node[n_at], at_kind[n_at], at_run[n_at] = node_off[u], u, 1, r
            n_at += 1
        node = state_node[run_cell[r] * n_states + arrival_state[s]]
        if run_b[r] >= length_m[s] - END_TOLERANCE_M and node >= 0:
            at_off[n_at], at_node[n_at], at_kind[n_at], at_run[n_at] = length_m[s], node, 2, r
            n_at += 1
    at_start[n_runs] = n_at
    order = np.arange(n_at)
    tie = at_kind * n_nodes + at_node  # ties: starts, points (by node), ends
    for r in range(n_runs):
        _insertion_sort(order, at_off, tie, at_start[r], at_start[r + 1])
    at_off, at_node, at_run = at_off[order], at_node[order], at_run[order]
    # Pieces between consecutive locations of a run, then their copies leaving an RI from its
    # other turn states allowing the segment.
    n_max = n_at
    for j in range(n_at - 1):
        if node_kind[at_node[j]] == 0:
            s = run_seg[at_run[j]]
            n_max += departure_ptr[s + 1] - departure_ptr[s]
    tail = np.empty(n_max, dtype=np.int64)
    head = np.empty(n_max, dtype=np.int64)
    seg_of = np.empty(n_max, dtype=np.int64)
    start_m = np.empty(n_max, dtype=np.float64)
    end_m = np.empty(n_max, dtype=np.float64)
    time_s = np.empty(n_max, dtype=np.float64)
    n_pieces = 0
    for j in range(n_at - 1):
        if at_run[j + 1] != at_run[j] or at_node[j + 1] == at_node[j]:
            continue
        s = run_seg[at_run[j]]
        speed = esm_speeds_mps[s]
        if not speed > 0:
            continue
        tail[n_pieces], head[n_pieces], seg_of[n_pieces] = at_node[j], at_node[j + 1], s
        start_m[n_pieces], end_m[n_pieces] = at_off[j], at_off[j + 1]
        time_s[n_pieces] = (at_off[j + 1] - at_off[j]) / speed
        n_pieces += 1
    n_own = n_pieces
    for q in range(n_own):
        if node_kind[tail[q]] != 0:
            continue
        s = seg_of[q]
        for p in range(departure_ptr[s], departure_ptr[s + 1]):
            if departure_state[p] == segment_from[s]:
                continue
            tail[n_pieces] = state_node[node_cell[tail[q]] * n_states + departure_state[p]]
            head[n_pieces], seg_of[n_pieces] = head[q], s
            start_m[n_pieces], end_m[n_pieces], time_s[n_pieces] = start_m[q], end_m[q], time_s[q]
            n_pieces += 1
    # The fastest piece per node pair, sorted by (tail, head): by tail (a stable counting
    # sort; a tail is -1 where a state is in no cell), then by (head, time) within a tail.
    by_tail = np.zeros(n_nodes + 2, dtype=np.int64)
    for q in range(n_pieces):
        by_tail[tail[q] + 2] += 1
    by_tail = np.cumsum(by_tail)
    order = np.empty(n_pieces, dtype=np.int64)
    fill = by_tail.copy()
    for q in range(n_pieces):
        order[fill[tail[q] + 1]] = q
        fill[tail[q] + 1] += 1
    for t in range(n_nodes + 1):
        _insertion_sort(order, head, time_s, by_tail[t], by_tail[t + 1])
    keep = np.empty(n_pieces, dtype=np.int64)
    n_keep = 0
    for j in range(n_pieces):
        q = order[j]
        if j == 0 or tail[q] != tail[order[j - 1]] or head[q] != head[order[j - 1]]:
            keep[n_keep] = q
            n_keep += 1
    keep = keep[:n_keep]
    return (
        node_start,
        node_kind,
        node_id,
        node_off,
        tail[keep],
        head[keep],
        seg_of[keep],
        start_m[keep],
        end_m[keep],
        time_s[keep],
        out_core_cell,
        out_core_node,
        out_core_neighbour,
    )
