"""The compiled kernels (numba) of the cell graphs and their layered expansion: building the
graphs G_cell^m of many cells in one call (``graph_arrays``, behind
``cell_graph.cell_graph_arrays``), walking a sequence of pieces (``walk_pieces``, behind
``LayeredCells.describe`` and the batch router), reachability on a small graph
(``reached_from``, behind the CC-drivable segments) and the sort helpers they share.

Each is compiled into numba's cache ahead of the nodes (``ccav_core.precompile``), for the
argument types the callers pass (contiguous int64 / float64 arrays).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ccav_core.cells.types import END_TOLERANCE_M
from ccav_core.kernels import kernel
from ccav_core.model.cell_rule import MAX_HANDOVER_TOLERANCE_M

# A core point in a handover gap lies at most half the tolerance from each of its two runs.
HANDOVER_REACH_M = 0.5 * MAX_HANDOVER_TOLERANCE_M + END_TOLERANCE_M


@kernel
def walk_pieces(
    start,
    cells,
    sizes,
    local,
    piece_start,
    patched,
    base_ids,
    base_numbers,
    patch_ids,
    patch_numbers,
):
    """The RIs passed and the segments traversed by a sequence of pieces (a traversal split
    between cells is one: the same segment, the next piece starting where the last ended),
    and each piece's time and length (summed by the caller, with numpy's summation like every
    other route's); piece rows as in ``PieceTable``."""
    count = len(local)
    intersections = np.empty(count + 1, np.int64)
    segments = np.empty(count, np.int64)
    time_s, length_m = np.empty(count), np.empty(count)
    intersections[0], n_ris, n_segments = start, 1, 0
    last_segment, last_end_m, p = -1, 0.0, 0
    for leg in range(len(cells)):
        c = cells[leg]
        ids, numbers = (patch_ids, patch_numbers) if patched[c] else (base_ids, base_numbers)
        for _ in range(sizes[leg]):
            row = piece_start[c] + local[p]
            segment, head = ids[row, 0], ids[row, 1]
            start_m, end_m = numbers[row, 0], numbers[row, 1]
            if segment != last_segment or abs(start_m - last_end_m) > END_TOLERANCE_M:
                segments[n_segments] = segment
                n_segments += 1
            last_segment, last_end_m = segment, end_m
            if head >= 0:
                intersections[n_ris] = head
                n_ris += 1
            time_s[p], length_m[p] = numbers[row, 2], end_m - start_m
            p += 1
    return intersections[:n_ris], segments[:n_segments], time_s, length_m


@kernel
def reached_from(
    size: int, tail: NDArray[np.int64], head: NDArray[np.int64], sources: NDArray[np.int64]
) -> NDArray[np.bool_]:
    """(size,) whether each node of the directed graph tail[i] -> head[i] is reachable from
    some source (sources included): a depth-first search on its CSR (compiled: one small graph
    per cell map)."""
    start = np.zeros(size + 1, np.int64)
    for t in tail:
        start[t + 1] += 1
    start = np.cumsum(start)
    fill = start[:-1].copy()
    adjacent = np.empty(len(tail), np.int64)
    for e in range(len(tail)):
        adjacent[fill[tail[e]]] = head[e]
        fill[tail[e]] += 1
    reached = np.zeros(size, np.bool_)
    stack = np.empty(size + len(sources), np.int64)
    top = 0
    for s in sources:
        if not reached[s]:
            reached[s] = True
            stack[top] = s
            top += 1
    while top:
        top -= 1
        u = stack[top]
        for e in range(start[u], start[u + 1]):
            v = adjacent[e]
            if not reached[v]:
                reached[v] = True
                stack[top] = v
                top += 1
    return reached


@kernel
def state_node(keys: NDArray[np.int64], key_node: NDArray[np.int64], key: int) -> int:
    """The node of (cell, state) ``key`` (``graph_arrays``' sorted keys), -1 when none."""
    j = np.searchsorted(keys, key)
    return key_node[j] if j < len(keys) and keys[j] == key else -1


@kernel
def stable_order(primary: NDArray[np.int64], secondary: NDArray[np.float64]) -> NDArray[np.int64]:
    """``np.lexsort((secondary, primary))``: by primary, then secondary, then position."""
    order = np.argsort(secondary, kind="mergesort")
    return order[np.argsort(primary[order], kind="mergesort")]


@kernel
def insertion_sort(order, primary, secondary, lo, hi):  # fmt: skip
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


class CellNodes(NamedTuple):
    """The nodes of every cell graph, cell after cell (cell c's from ``start[c]``): each one's
    cell, kind (0: a turn state of an RI, 1: a core point inside a segment), id (the state or
    the segment) and offset on the segment [m] (0 for states)."""

    start: NDArray[np.int64]
    cell: NDArray[np.int64]
    kind: NDArray[np.int64]
    id: NDArray[np.int64]
    off: NDArray[np.float64]


@kernel
def graph_arrays(
    k, ri_cell, ri_id, run_cell, run_seg, run_a, run_b, core_cell, core_neighbour, core_ri,
    core_seg, core_off, esm_speeds_mps, length_m, segment_from, arrival_state, departure_ptr,
    departure_state, state_ptr, by_ri, n_states,
):  # fmt: skip
    """``cell_graph_arrays`` as one compiled call: nodes in (cell, kind, id, offset) order,
    pieces sorted by (tail, head), the fastest of parallel ones kept."""
    keys, n_core = _state_keys(ri_cell, ri_id, core_cell, core_ri, state_ptr, by_ri, n_states)
    nodes, key_node, point_node = _cell_nodes(
        k, keys, core_cell, core_ri, core_seg, core_off, len(length_m), n_states
    )
    entry_cell, entry_node, entry_neighbour = _core_entries(
        n_core, core_cell, core_neighbour, core_ri, point_node, keys, key_node, state_ptr, by_ri,
        n_states,
    )  # fmt: skip
    point_run, node_gap = _runs_of_points(nodes, run_cell, run_seg, run_a, run_b)
    at_off, at_node, at_run = _run_locations(
        nodes, point_run, keys, key_node, n_states, run_cell, run_seg, run_a, run_b, length_m,
        segment_from, arrival_state,
    )  # fmt: skip
    tail, head, seg_of, start_m, end_m, time_s = _pieces(
        nodes, at_off, at_node, at_run, keys, key_node, n_states, run_seg, esm_speeds_mps,
        segment_from, departure_ptr, departure_state,
    )  # fmt: skip
    keep = _fastest_per_pair(tail, head, time_s, len(nodes.kind))
    return (
        nodes.start,
        nodes.kind,
        nodes.id,
        nodes.off,
        node_gap,
        tail[keep],
        head[keep],
        seg_of[keep],
        start_m[keep],
        end_m[keep],
        time_s[keep],
        entry_cell,
        entry_node,
        entry_neighbour,
    )


@kernel
def _state_keys(ri_cell, ri_id, core_cell, core_ri, state_ptr, by_ri, n_states):
    """The (cell, turn state) pairs that exist, as the sorted keys cell * n_states + state (the
    states of each cell's RIs and core RIs; memory grows with them, not with cells x states),
    and the number of core entries (a core RI once per turn state)."""
    n_keys, n_core = 0, 0
    for i in range(len(ri_id)):
        n_keys += state_ptr[ri_id[i] + 1] - state_ptr[ri_id[i]]
    for i in range(len(core_ri)):
        if core_ri[i] < 0:
            n_core += 1
        else:
            n_core += state_ptr[core_ri[i] + 1] - state_ptr[core_ri[i]]
    keys = np.empty(n_keys + n_core, dtype=np.int64)
    n_keys = 0
    for i in range(len(ri_id)):
        for p in range(state_ptr[ri_id[i]], state_ptr[ri_id[i] + 1]):
            keys[n_keys] = ri_cell[i] * n_states + by_ri[p]
            n_keys += 1
    for i in range(len(core_ri)):
        if core_ri[i] >= 0:
            for p in range(state_ptr[core_ri[i]], state_ptr[core_ri[i] + 1]):
                keys[n_keys] = core_cell[i] * n_states + by_ri[p]
                n_keys += 1
    return np.unique(keys[:n_keys]), n_core


@kernel
def _cell_nodes(k, keys, core_cell, core_ri, core_seg, core_off, n_segments, n_states):
    """The nodes (``CellNodes``): per cell its (cell, state) keys, then its core points by
    (segment, offset), unique; and the node of each key and of each core point."""
    key_node = np.empty(len(keys), dtype=np.int64)
    points = np.flatnonzero(core_ri < 0)
    point_order = points[stable_order(core_cell[points] * n_segments + core_seg[points],
                                       core_off[points])]  # fmt: skip
    n_nodes_max = len(keys) + len(points)
    node_cell = np.empty(n_nodes_max, dtype=np.int64)
    node_kind = np.empty(n_nodes_max, dtype=np.int64)
    node_id = np.empty(n_nodes_max, dtype=np.int64)
    node_off = np.zeros(n_nodes_max, dtype=np.float64)
    point_node = np.empty(len(core_ri), dtype=np.int64)
    node_start = np.empty(k + 1, dtype=np.int64)
    n_nodes, q, j = 0, 0, 0
    for c in range(k):
        node_start[c] = n_nodes
        while j < len(keys) and keys[j] // n_states == c:
            node_cell[n_nodes], node_kind[n_nodes], node_id[n_nodes] = c, 0, keys[j] % n_states
            key_node[j] = n_nodes
            n_nodes += 1
            j += 1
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
    nodes = CellNodes(
        node_start, node_cell[:n_nodes], node_kind[:n_nodes], node_id[:n_nodes],
        node_off[:n_nodes],
    )  # fmt: skip
    return nodes, key_node, point_node


@kernel
def _core_entries(
    n_core, core_cell, core_neighbour, core_ri, point_node, keys, key_node, state_ptr, by_ri,
    n_states,
):  # fmt: skip
    """The core entries (cell, node, neighbour cell), a core RI once per turn state, in place,
    in the cells' order."""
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
                out_core_node[e] = state_node(keys, key_node, core_cell[i] * n_states + by_ri[p])
                out_core_neighbour[e] = core_neighbour[i]
                e += 1
    return out_core_cell, out_core_node, out_core_neighbour


@kernel
def _runs_of_points(nodes, run_cell, run_seg, run_a, run_b):
    """The run of each core point (-1 for the other nodes and for points on no run), and
    whether the point lies in a handover gap next to it (``handover_tolerance_m``)."""
    n_nodes, n_runs = len(nodes.kind), len(run_seg)
    point_run = np.full(n_nodes, -1, dtype=np.int64)
    node_gap = np.zeros(n_nodes, dtype=np.bool_)
    for u in range(n_nodes):
        if nodes.kind[u] != 1:
            continue
        cell, seg, off = nodes.cell[u], nodes.id[u], nodes.off[u]
        lo, hi = 0, n_runs  # the last run at or before (cell, segment, offset + tolerance)
        while lo < hi:
            middle = (lo + hi) // 2
            before = run_cell[middle] < cell or (
                run_cell[middle] == cell
                and (
                    run_seg[middle] < seg
                    or (run_seg[middle] == seg and run_a[middle] - END_TOLERANCE_M <= off)
                )
            )
            if before:
                lo = middle + 1
            else:
                hi = middle
        r = lo - 1
        if not (
            r >= 0
            and run_cell[r] == cell
            and run_seg[r] == seg
            and off <= run_b[r] + END_TOLERANCE_M
        ):
            # In a handover gap: the nearest run of its cell on its segment, within half the
            # largest tolerance.
            r, reach = -1, HANDOVER_REACH_M
            for near in (lo - 1, lo):
                if 0 <= near < n_runs and run_cell[near] == cell and run_seg[near] == seg:
                    gap = max(run_a[near] - off, off - run_b[near])
                    if gap <= reach:
                        r, reach = near, gap
            node_gap[u] = r >= 0
        point_run[u] = r
    return point_run, node_gap


@kernel
def _run_locations(
    nodes, point_run, keys, key_node, n_states, run_cell, run_seg, run_a, run_b, length_m,
    segment_from, arrival_state,
):  # fmt: skip
    """The locations on each run, run after run, by offset (ties: starts, points by node,
    ends): the RI ends it reaches and the core points on it, as (offset, node, run)."""
    n_nodes, n_runs = len(nodes.kind), len(run_seg)
    run_points = np.zeros(n_runs + 1, dtype=np.int64)
    for u in range(n_nodes):
        if point_run[u] >= 0:
            run_points[point_run[u] + 1] += 1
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
        node = state_node(keys, key_node, run_cell[r] * n_states + segment_from[s])
        if run_a[r] <= END_TOLERANCE_M and node >= 0:
            at_off[n_at], at_node[n_at], at_kind[n_at], at_run[n_at] = 0.0, node, 0, r
            n_at += 1
        for j in range(run_points[r], run_points[r + 1]):
            u = point_at[j]
            at_off[n_at], at_node[n_at], at_kind[n_at], at_run[n_at] = nodes.off[u], u, 1, r
            n_at += 1
        node = state_node(keys, key_node, run_cell[r] * n_states + arrival_state[s])
        if run_b[r] >= length_m[s] - END_TOLERANCE_M and node >= 0:
            at_off[n_at], at_node[n_at], at_kind[n_at], at_run[n_at] = length_m[s], node, 2, r
            n_at += 1
    at_start[n_runs] = n_at
    order = np.arange(n_at)
    tie = at_kind * n_nodes + at_node
    for r in range(n_runs):
        insertion_sort(order, at_off, tie, at_start[r], at_start[r + 1])
    return at_off[order], at_node[order], at_run[order]


@kernel
def _pieces(
    nodes, at_off, at_node, at_run, keys, key_node, n_states, run_seg, esm_speeds_mps,
    segment_from, departure_ptr, departure_state,
):  # fmt: skip
    """The pieces (tail, head, segment, start_m, end_m, time_s) between consecutive locations
    of a run at its segment's ESM speed, then their copies leaving an RI from its other turn
    states allowing the segment (tail -1 where such a state is in no cell)."""
    n_at = len(at_off)
    n_max = n_at
    for j in range(n_at - 1):
        if nodes.kind[at_node[j]] == 0:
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
        if nodes.kind[tail[q]] != 0:
            continue
        s = seg_of[q]
        for p in range(departure_ptr[s], departure_ptr[s + 1]):
            if departure_state[p] == segment_from[s]:
                continue
            key = nodes.cell[tail[q]] * n_states + departure_state[p]
            tail[n_pieces] = state_node(keys, key_node, key)
            head[n_pieces], seg_of[n_pieces] = head[q], s
            start_m[n_pieces], end_m[n_pieces], time_s[n_pieces] = start_m[q], end_m[q], time_s[q]
            n_pieces += 1
    n = n_pieces
    return tail[:n], head[:n], seg_of[:n], start_m[:n], end_m[:n], time_s[:n]


@kernel
def _fastest_per_pair(tail, head, time_s, n_nodes):
    """The fastest piece per node pair, sorted by (tail, head): by tail (a stable counting
    sort; a tail is -1 where a state is in no cell), then by (head, time) within a tail."""
    n_pieces = len(tail)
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
        insertion_sort(order, head, time_s, by_tail[t], by_tail[t + 1])
    keep = np.empty(n_pieces, dtype=np.int64)
    n_keep = 0
    for j in range(n_pieces):
        q = order[j]
        if j == 0 or tail[q] != tail[order[j - 1]] or head[q] != head[order[j - 1]]:
            keep[n_keep] = q
            n_keep += 1
    return keep[:n_keep]
