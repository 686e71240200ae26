"""The fastest route as driven with Remark 3's profile: exact, by a label search with dominance.

Along a route the profile is v(x)^2 = min_j (v_j^2 + 2a dist(x, segment j))
(``model.speed_profile``). Cut a route at a boundary X into a prefix P and a suffix S. The
terms of P's segments reach a point of S only through phi = their minimum at X, as
phi + 2a (x - X); those of S reach a point of P only through beta = theirs at X. So the time
is T_P(beta) + T_S(phi): the prefix's time falls as beta rises, the suffix's as phi rises.

A term of S reaches back from X at most D = (v_max^2 - v_min^2) / 2a (the caps' extremes;
beta >= v_min^2 and no speed exceeds v_max), and not past a segment capped at v_min
(v^2 <= v_min^2 + 2a dist there already). So P's profile is final up to its *cut*: the end of
its last segment capped at v_min, or the boundary of the shortest tail of P at least D long,
or P's start. A label is a prefix summarised by its *window* (the segments after the cut),
the time C of the part before the cut and psi, the terms before the cut at the cut (psi +
2a dist reaches into the window): the route's time is C + W(window, psi, beta) + T_S(phi),
phi a function of the window and psi, every part non-increasing in psi. Hence the dominance
(exact): of two labels with the same window, one with C no larger and psi no smaller is no
slower with every suffix, and the other is dropped (a window is a function of the window
before and the segment added, so a label and the one dominating it keep equal windows).

A window that drives a segment s twice is dropped too: A s C s B is never faster than A s B.
Drive A s B with the lower of A s C s B's profile on A, ramped (2a) from the speed u2 at the
second s, and its profile on s B, ramped from the speed u1 at the first s: a speed under
every cap with |d(v^2)/dx| <= 2a, so no faster than A s B's profile. Where u1 > u2 it only
brakes earlier on A, by at most (u1 - u2) / a (u1 < u2: on s B, likewise); the part s C it
skips took at least |u1 - u2| / a, as |dv/dt| <= a.

The search is best-first (A*) over labels: a label's key is its time driven with a free end
(beta at the last cap) plus the least pair-cost time from its last segment to the goal
(``move_cost.MovePairGraph``, one reverse Dijkstra), a lower bound of every completion. A move
out of an expanded label is timed only when it comes first: until then it waits keyed by the
label's free-end time plus the pair-cost time from the move on, a lower bound too. A
label ending at the goal is a route timed exactly; the search stops when the least key left
reaches the best route's time: that route is the fastest as driven (to ``TIE_S``).

The search is bounded: after ``max_expansions`` labels expanded with a route already found,
it returns the fastest route found so far, flagged as cut short.
"""

from __future__ import annotations

import heapq
import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ccav_core.routing.move_cost import MovePairGraph

TIE_S = 1e-9  # a label whose bound is within this of the best time is not expanded
DEFAULT_MAX_EXPANSIONS = 50_000  # far above the most measured (docs/models.md)


class DrivenSearch(NamedTuple):
    """The fastest route as driven (segment ids, None: no route), the complete routes timed
    and whether ``max_expansions`` cut the search short (then the route is the fastest of
    those timed, not necessarily the fastest)."""

    segment_ids: list[int] | None
    routes_timed: int
    truncated: bool


def fastest_driven_route(
    graph: MovePairGraph,
    first_segments: ArrayLike,
    goal: int,
    max_expansions: int = DEFAULT_MAX_EXPANSIONS,
) -> DrivenSearch:
    """The route starting on one of ``first_segments`` (the undrivable ones ignored) and ending
    at RI ``goal`` fastest as driven at ``graph``'s segment caps (module docstring)."""
    from scipy.sparse.csgraph import dijkstra

    to_goal_s = dijkstra(graph.reverse, indices=graph.arrival_node(goal))
    onward_s = np.full(len(graph.length_m), np.inf)  # the least bound from a segment's end on
    leaving = np.flatnonzero(np.diff(graph.move_ptr) > 0)
    onward_s[leaving] = np.minimum.reduceat(to_goal_s[graph.move_node], graph.move_ptr[leaving])
    onward, to_goal = onward_s.tolist(), to_goal_s.tolist()
    length, cap_sq, ends, move_ptr, move_to, move_node = graph.lists
    caps = graph.speed_mps[graph.speed_mps > 0]
    if not len(caps):
        return DrivenSearch(None, 0, False)
    a2 = 2 * graph.acceleration_mps2
    slowest_sq, fastest_sq = float(caps.min()) ** 2, float(caps.max()) ** 2
    reach_m = (fastest_sq - slowest_sq) / a2

    # labels by id: last segment, parent label, window, committed time (C), psi, time with a
    # free end; alive
    segment: list[int] = []
    parent: list[int] = []
    window: list[tuple[int, ...]] = []
    committed_s: list[float] = []
    psi_sq: list[float] = []
    free_s: list[float] = []
    alive: list[bool] = []
    by_state: dict[object, list[int]] = {}  # window (the last segment if empty): its labels
    heap: list[tuple[float, int, int]] = []  # (key, label, -1) or a move not timed yet:
    # (the label's free-end time + the move's pair-cost bound to the goal, label, move)
    best_label, best_s, routes, expansions = -1, math.inf, 0, 0

    def new_label(
        last: int, prev: int, tail: tuple[int, ...], c_s: float, start: float, driven_s: float
    ) -> int:
        segment.append(last)
        parent.append(prev)
        window.append(tail)
        committed_s.append(c_s)
        psi_sq.append(start)
        free_s.append(driven_s)
        alive.append(True)
        return len(segment) - 1

    def extend(label: int, nxt: int) -> None:
        nonlocal best_label, best_s, routes
        if label < 0:
            seq, start_sq, before_s = (nxt,), cap_sq[nxt], 0.0
        elif nxt in window[label]:  # a cycle inside the window: never faster (module docstring)
            return
        else:
            seq, start_sq, before_s = window[label] + (nxt,), psi_sq[label], committed_s[label]
        n = len(seq)
        # Remark 3's boundary speeds^2 over seq (entered at most at psi, left at the last cap)
        forward = [min(start_sq, cap_sq[seq[0]])]
        for k in range(1, n):
            bound = min(cap_sq[seq[k - 1]], cap_sq[seq[k]])
            forward.append(min(bound, forward[k - 1] + a2 * length[seq[k - 1]]))
        forward.append(min(cap_sq[nxt], forward[n - 1] + a2 * length[nxt]))
        speed_sq = forward[:]
        for k in range(n - 1, -1, -1):
            speed_sq[k] = min(speed_sq[k], speed_sq[k + 1] + a2 * length[seq[k]])
        cut, tail_m = n, 0.0
        while cut > 0 and cap_sq[seq[cut - 1]] > slowest_sq and tail_m < reach_m:
            cut -= 1
            tail_m += length[seq[cut]]
        c_s, driven_s = before_s, 0.0
        for k in range(n):
            s = seq[k]
            t = _segment_s(length[s], cap_sq[s], speed_sq[k], speed_sq[k + 1], a2)
            if k < cut:
                c_s += t
            else:
                driven_s += t
        driven_s += c_s
        if ends[nxt] == goal:  # a route: driving on past its goal is never faster
            routes += 1
            if driven_s < best_s:
                best_s, best_label = driven_s, new_label(nxt, label, (), c_s, 0.0, driven_s)
            return
        key = driven_s + onward[nxt]
        if not key < best_s - TIE_S:
            return
        tail, start = seq[cut:], forward[cut]
        state = tail if tail else nxt
        rivals = by_state.get(state, [])
        for r in rivals:
            if committed_s[r] <= c_s and psi_sq[r] >= start:  # dominated
                return
        kept = []
        for r in rivals:
            if c_s <= committed_s[r] and start >= psi_sq[r]:
                alive[r] = False
            else:
                kept.append(r)
        new = new_label(nxt, label, tail, c_s, start, driven_s)
        kept.append(new)
        by_state[state] = kept
        heapq.heappush(heap, (key, new, -1))

    for first in np.asarray(first_segments, dtype=np.int64).tolist():
        if cap_sq[first] > 0:
            extend(-1, first)
    while heap and heap[0][0] < best_s - TIE_S:
        if best_label >= 0 and expansions >= max_expansions:
            return DrivenSearch(_route(segment, parent, best_label), routes, True)
        _, label, move = heapq.heappop(heap)
        if not alive[label]:  # dropped: the label dominating it has its moves
            continue
        if move >= 0:
            extend(label, move_to[move])
            continue
        expansions += 1
        last, base_s = segment[label], free_s[label]
        for k in range(move_ptr[last], move_ptr[last + 1]):
            bound_s = base_s + to_goal[move_node[k]]
            if bound_s < best_s - TIE_S:
                heapq.heappush(heap, (bound_s, label, k))
    if best_label < 0:
        return DrivenSearch(None, routes, False)
    return DrivenSearch(_route(segment, parent, best_label), routes, False)


def _route(segment: list[int], parent: list[int], label: int) -> list[int]:
    """The segments of ``label``'s prefix, first to last."""
    route = []
    while label >= 0:
        route.append(segment[label])
        label = parent[label]
    route.reverse()
    return route


def _segment_s(length_m: float, cap_sq: float, entry_sq: float, exit_sq: float, a2: float) -> float:
    """One segment's time between consistent boundary speeds^2 (``speed_profile``'s shape;
    ``a2`` = 2a)."""
    rise_m = (cap_sq - entry_sq) / a2
    fall_m = length_m - (cap_sq - exit_sq) / a2
    entry, exit_ = math.sqrt(entry_sq), math.sqrt(exit_sq)
    if rise_m > fall_m:  # too short to reach the cap: a peak
        peak_m = min(max(0.5 * length_m + (exit_sq - entry_sq) / (2 * a2), 0.0), length_m)
        top = math.sqrt(min(entry_sq + a2 * peak_m, cap_sq))
        return 2 * (2 * top - entry - exit_) / a2
    cap = math.sqrt(cap_sq)
    return 2 * (2 * cap - entry - exit_) / a2 + (fall_m - rise_m) / cap
