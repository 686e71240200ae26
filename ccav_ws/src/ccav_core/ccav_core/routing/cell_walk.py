"""A route's cell walk: the cells a given segment route is driven in, with the fewest handovers.

Two-Layer under the ``coverage`` cell rule plans the segment route as driven
(``driven_search`` on the segments it can drive whole) and then assigns the walk in the
cell-layered expansion (``layered``) that drives exactly that route: each piece in a cell whose
run holds it, a change of cell only along an existing transition (the handover rules of
``cell_graph.cell_transitions``). A 0-1 breadth-first search over (cell, local node, position
on the route): a piece on the route's next segment costs 0, a transition 1, so the walk found
has the fewest handovers. None when no walk drives the route. It runs as one compiled kernel
(``_walk``) on the expansion's pieces and transitions by tail node (``WalkArrays``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ccav_core.cells.types import END_TOLERANCE_M
from ccav_core.kernels import kernel
from ccav_core.routing.alt_search import _doubled
from ccav_core.routing.cell_graph import Leg
from ccav_core.routing.layered import LayeredCells


class WalkArrays(NamedTuple):
    """The expansion's pieces and transitions grouped by tail node, in expanded node ids
    (``LayeredCells.node_offset``); within a node, in the cell's piece and transition order."""

    node_offset: NDArray[np.int64]  # (cells + 1,) a cell's first expanded node
    node_cell: NDArray[np.int64]  # (N,) the cell of an expanded node
    piece_first: NDArray[np.int64]  # (N + 1,) a node's pieces: piece_first[u]:piece_first[u + 1]
    piece_local: NDArray[np.int64]  # the piece's id in its cell
    piece_segment: NDArray[np.int64]
    piece_head: NDArray[np.int64]  # expanded node
    piece_ends: NDArray[np.bool_]  # the piece ends its segment at an RI
    move_first: NDArray[np.int64]  # (N + 1,) a node's transitions
    move_head: NDArray[np.int64]  # expanded node in the other cell


class CellWalkLookup:
    """``WalkArrays`` of one expansion, made on first use and kept. Pickled empty."""

    def __init__(self, layered: LayeredCells) -> None:
        self._layered = layered
        self._arrays: WalkArrays | None = None

    def __getstate__(self) -> dict:
        return {"_layered": self._layered, "_arrays": None}

    @property
    def arrays(self) -> WalkArrays:
        if self._arrays is None:
            self._arrays = _walk_arrays(self._layered)
        return self._arrays


def _walk_arrays(layered: LayeredCells) -> WalkArrays:
    offset = np.asarray(layered.node_offset, np.int64)
    length_m = layered.network.segment_length_m
    tails, local, segment, heads, ends = [], [], [], [], []
    move_tails, move_heads = [], []
    for c, (g, t) in enumerate(zip(layered.graphs, layered.transitions)):
        tails.append(offset[c] + g.piece_tail)
        local.append(np.arange(len(g.piece_tail), dtype=np.int64))
        segment.append(g.piece_segment)
        heads.append(offset[c] + g.piece_head)
        ends.append(
            (g.node_intersection[g.piece_head] >= 0)
            & (g.piece_end_m >= length_m[g.piece_segment] - END_TOLERANCE_M)
        )
        move_tails.append(offset[c] + t[:, 0])
        move_heads.append(offset[t[:, 1]] + t[:, 2])
    n_nodes = int(offset[-1])

    def grouped(tail: list, *columns: list) -> tuple[NDArray[np.int64], ...]:
        tail = np.concatenate([np.zeros(0, np.int64), *tail]).astype(np.int64)
        order = np.argsort(tail, kind="stable")
        first = np.searchsorted(tail[order], np.arange(n_nodes + 1)).astype(np.int64)
        return first, *(np.concatenate(column)[order] for column in columns)

    piece_first, piece_local, piece_segment, piece_head, piece_ends = grouped(
        tails, local, segment, heads, ends
    )
    move_first, move_head = grouped(move_tails, move_heads)
    return WalkArrays(
        offset,
        np.repeat(np.arange(len(offset) - 1, dtype=np.int64), np.diff(offset)),
        piece_first,
        piece_local.astype(np.int64),
        piece_segment.astype(np.int64),
        piece_head.astype(np.int64),
        piece_ends.astype(np.bool_),
        move_first,
        move_head.astype(np.int64),
    )


def cell_walk(
    layered: LayeredCells, lookup: CellWalkLookup, start: int, segment_ids: Sequence[int]
) -> list[Leg] | None:
    """The legs (cell, local pieces) of the walk from RI ``start`` driving ``segment_ids`` with
    the fewest handovers, or None when no walk of the expansion drives them (``lookup``:
    ``layered``'s)."""
    route = np.asarray(segment_ids, np.int64)
    if not len(route):
        return None
    a = lookup.arrays
    cells, local = layered.cells_at(start)
    starts = a.node_offset[np.asarray(cells, np.int64)] + np.asarray(local, np.int64)
    step_cell, step_piece, found = _walk(
        starts, route, a.node_cell, a.piece_first, a.piece_local, a.piece_segment,
        a.piece_head, a.piece_ends, a.move_first, a.move_head,
    )  # fmt: skip
    if not found:
        return None
    legs: list[Leg] = []  # the walk's pieces, split where it changes cell
    for cell, piece in zip(step_cell.tolist(), step_piece.tolist()):
        if piece < 0:
            continue
        if legs and legs[-1][0] == cell:
            legs[-1][1].append(piece)
        else:
            legs.append((cell, [piece]))
    return legs


@kernel
def _walk(
    starts, route, node_cell, piece_first, piece_local, piece_segment, piece_head, piece_ends,
    move_first, move_head,
):  # fmt: skip
    """The 0-1 BFS of the module docstring over states node x (len(route) + 1) + k (k: the
    index of the route's segment driven next), the deque a growing ring of (state, cost): the steps
    (cell, local piece or -1 for a handover) of the walk in driving order, and whether one
    drives the route."""
    width = len(route) + 1
    best = dict()
    came, came_piece = dict(), dict()  # state -> its parent state, the piece (-1: a handover)
    ring, head, count = np.empty((max(64, 2 * len(starts)), 2), np.int64), 0, 0  # state, cost
    for u in starts:
        best[u * width] = 0
        ring[count, 0], ring[count, 1] = u * width, 0
        count += 1
    came[-1], came_piece[-1] = -1, -1  # typed (no state is negative)
    final = -1
    while count > 0:
        state, cost = ring[head, 0], ring[head, 1]
        head = (head + 1) % len(ring)
        count -= 1
        if best[state] != cost:
            continue
        u, k = state // width, state % width
        if k == len(route):  # a walk driving the whole route: the fewest handovers (0-1 BFS)
            final = state
            break
        for p in range(piece_first[u], piece_first[u + 1]):
            if piece_segment[p] != route[k]:
                continue
            nxt = piece_head[p] * width + (k + 1 if piece_ends[p] else k)
            if (best[nxt] if nxt in best else cost + 1) > cost:
                best[nxt], came[nxt], came_piece[nxt] = cost, state, piece_local[p]
                if count == len(ring):
                    ring, head = _unrolled(ring, head), 0
                head = (head - 1) % len(ring)  # appendleft
                ring[head, 0], ring[head, 1] = nxt, cost
                count += 1
        for m in range(move_first[u], move_first[u + 1]):
            nxt = move_head[m] * width + k
            if (best[nxt] if nxt in best else cost + 2) > cost + 1:
                best[nxt], came[nxt], came_piece[nxt] = cost + 1, state, -1
                if count == len(ring):
                    ring, head = _unrolled(ring, head), 0
                at = (head + count) % len(ring)  # append
                ring[at, 0], ring[at, 1] = nxt, cost + 1
                count += 1
    if final < 0:
        return np.empty(0, np.int64), np.empty(0, np.int64), False
    n = 0
    state = final
    while state in came:
        state = came[state]
        n += 1
    step_cell, step_piece = np.empty(n, np.int64), np.empty(n, np.int64)
    state = final
    for i in range(n - 1, -1, -1):
        step_piece[i] = came_piece[state]
        state = came[state]
        step_cell[i] = node_cell[state // width]
    return step_cell, step_piece, True


@kernel
def _unrolled(ring, head):
    """A full ring's rows from ``head`` on, in order, in an array of twice its rows."""
    grown = _doubled(ring)
    n = len(ring)
    for i in range(n):
        grown[i, 0], grown[i, 1] = ring[(head + i) % n, 0], ring[(head + i) % n, 1]
    return grown
