"""A route's cell walk: the cells a given segment route is driven in, with the fewest handovers.

Two-Layer under the ``coverage`` cell rule plans the segment route as driven
(``driven_search`` on the segments it can drive whole) and then assigns the walk in the
cell-layered expansion (``layered``) that drives exactly that route: each piece in a cell whose
run holds it, a change of cell only along an existing transition (the handover rules of
``cell_graph.cell_transitions``). A 0-1 breadth-first search over (cell, local node, position
on the route): a piece on the route's next segment costs 0, a transition 1, so the walk found
has the fewest handovers. None when no walk drives the route.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence

from ccav_core.cells.types import END_TOLERANCE_M
from ccav_core.routing.cell_graph import Leg
from ccav_core.routing.layered import LayeredCells


class CellWalkLookup:
    """Per cell of one expansion, made on first use and kept: its pieces by (segment, tail)
    with each piece's head and whether it ends its segment at an RI, and its transitions by
    tail (the walk's look-ups as dicts, not array scans per state). Pickled empty."""

    def __init__(self, layered: LayeredCells) -> None:
        self._layered = layered
        self._pieces: dict[int, dict[tuple[int, int], list[tuple[int, int, bool]]]] = {}
        self._moves: dict[int, dict[int, list[tuple[int, int]]]] = {}

    def __getstate__(self) -> dict:
        return {"_layered": self._layered, "_pieces": {}, "_moves": {}}

    def pieces(self, cell: int) -> dict[tuple[int, int], list[tuple[int, int, bool]]]:
        """(segment, tail) -> [(piece, head, whether it ends the segment at an RI)]."""
        found = self._pieces.get(cell)
        if found is None:
            g = self._layered.graphs[cell]
            length_m = self._layered.network.segment_length_m
            segment = g.piece_segment
            ends = (g.node_intersection[g.piece_head] >= 0) & (
                g.piece_end_m >= length_m[segment] - END_TOLERANCE_M
            )
            found = {}
            for p, (s, t, h, e) in enumerate(
                zip(segment.tolist(), g.piece_tail.tolist(), g.piece_head.tolist(), ends.tolist())
            ):
                found.setdefault((s, t), []).append((p, h, e))
            self._pieces[cell] = found
        return found

    def moves(self, cell: int) -> dict[int, list[tuple[int, int]]]:
        """Local node -> [(cell, local node)] of the transitions out of ``cell``."""
        found = self._moves.get(cell)
        if found is None:
            found = {}
            for u, b, v in self._layered.transitions[cell].tolist():
                found.setdefault(u, []).append((b, v))
            self._moves[cell] = found
        return found


def cell_walk(
    layered: LayeredCells, lookup: CellWalkLookup, start: int, segment_ids: Sequence[int]
) -> list[Leg] | None:
    """The legs (cell, local pieces) of the walk from RI ``start`` driving ``segment_ids`` with
    the fewest handovers, or None when no walk of the expansion drives them (``lookup``:
    ``layered``'s)."""
    route = list(segment_ids)
    if not route:
        return None
    # state (cell, local node, k: the index of the route's segment driven next)
    best: dict[tuple[int, int, int], int] = {}
    came: dict[tuple[int, int, int], tuple[tuple[int, int, int], int]] = {}  # parent, piece or -1
    queue: deque[tuple[int, tuple[int, int, int]]] = deque()
    cells, local = layered.cells_at(start)
    for c, u in zip(cells.tolist(), local.tolist()):
        best[c, u, 0] = 0
        queue.append((0, (c, u, 0)))
    while queue:
        cost, state = queue.popleft()
        if best.get(state, -1) != cost:
            continue
        c, u, k = state
        if k == len(route):  # a walk driving the whole route: the fewest handovers (0-1 BFS)
            return _legs(came, state)
        for p, h, ends in lookup.pieces(c).get((route[k], u), ()):
            nxt = (c, h, k + 1 if ends else k)
            if best.get(nxt, cost + 1) > cost:
                best[nxt], came[nxt] = cost, (state, p)
                queue.appendleft((cost, nxt))
        for b, v in lookup.moves(c).get(u, ()):
            nxt = (b, v, k)
            if best.get(nxt, cost + 2) > cost + 1:
                best[nxt], came[nxt] = cost + 1, (state, -1)
                queue.append((cost + 1, nxt))
    return None


def _legs(came: dict, state: tuple[int, int, int]) -> list[Leg]:
    """The legs of the walk ending in ``state``: its pieces, split where it changes cell."""
    steps: list[tuple[int, int]] = []  # (cell, piece) in reverse driving order, -1: handover
    while state in came:
        state, piece = came[state]
        steps.append((state[0], piece))
    legs: list[Leg] = []
    for cell, piece in reversed(steps):
        if piece < 0:
            continue
        if legs and legs[-1][0] == cell:
            legs[-1][1].append(piece)
        else:
            legs.append((cell, [piece]))
    return legs
