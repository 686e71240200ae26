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
it returns the fastest route found so far, flagged as cut short. It runs as one compiled
kernel (``_label_search``): labels in growing arrays, windows in an append-only pool, the
labels of a window chained from a dict of its hash (rivals compared by content), heap entries
ordered as (key, label, move).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ccav_core.kernels import kernel
from ccav_core.routing.alt_search import _doubled, _pop, _push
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
    caps = graph.speed_mps[graph.speed_mps > 0]
    if not len(caps):
        return DrivenSearch(None, 0, False)
    to_goal_s = graph.time_to(goal)
    onward_s = np.full(len(graph.length_m), np.inf)  # the least bound from a segment's end on
    leaving = np.flatnonzero(np.diff(graph.move_ptr) > 0)
    onward_s[leaving] = np.minimum.reduceat(to_goal_s[graph.move_node], graph.move_ptr[leaving])
    a2 = 2 * graph.acceleration_mps2
    slowest_sq, fastest_sq = float(caps.min()) ** 2, float(caps.max()) ** 2
    route, routes, truncated = _label_search(
        graph.length_m,
        graph.speed_mps**2,
        graph.segment_to,
        graph.move_ptr,
        graph.move_to,
        graph.move_node,
        onward_s,
        to_goal_s,
        np.asarray(first_segments, dtype=np.int64),
        int(goal),
        slowest_sq,
        (fastest_sq - slowest_sq) / a2,
        a2,
        int(max_expansions),
        TIE_S,
    )
    return DrivenSearch(route.tolist() if route[0] >= 0 else None, int(routes), bool(truncated))


@kernel
def _label_search(
    length, cap_sq, ends, move_ptr, move_to, move_node, onward, to_goal, firsts, goal,
    slowest_sq, reach_m, a2, max_expansions, tie_s,
):  # fmt: skip
    """The search of the module docstring: (the route's segments, or [-1] for none; the
    complete routes timed; whether ``max_expansions`` cut it short). Labels live in growing
    arrays, windows in an append-only pool; labels of one window are chained from a dict of
    the window's hash (rivals compared by content); heap entries are (key, label x moves +
    move + 1), a move of -1 the label itself, ordered as (key, label, move)."""
    n_moves = len(move_to) + 1
    size = 64
    segment = np.empty(size, np.int64)
    parent = np.empty(size, np.int64)
    win_at = np.empty(size, np.int64)
    win_len = np.empty(size, np.int64)
    committed_s = np.empty(size)
    psi_sq = np.empty(size)
    free_s = np.empty(size)
    alive = np.empty(size, np.bool_)
    chained = np.empty(size, np.int64)  # the next label of the same window hash
    pool = np.empty(256, np.int64)
    pool_used, labels = 0, 0
    bucket = dict()
    bucket[-1 - len(length)] = -1  # typed (no window hashes so)
    heap_key, heap_row, heap_size = np.empty(64), np.empty(64, np.int64), 0
    best_label, best_s, routes, expansions = -1, np.inf, 0, 0
    queue_label, queue_next, key = -1, -1, 0.0
    k_first = 0
    while True:
        # the next extension: the first segments, then moves popped off the heap
        if k_first < len(firsts):
            queue_label, queue_next = -1, firsts[k_first]
            k_first += 1
            if cap_sq[queue_next] <= 0:
                continue
        else:
            if heap_size == 0 or not heap_key[0] < best_s - tie_s:
                break
            if best_label >= 0 and expansions >= max_expansions:
                return _route(segment, parent, best_label), routes, True
            _, row = _pop(heap_key, heap_row, heap_size)
            heap_size -= 1
            label, move = row // n_moves, row % n_moves - 1
            if not alive[label]:  # dropped: the label dominating it has its moves
                continue
            if move >= 0:
                queue_label, queue_next = label, move_to[move]
            else:
                expansions += 1
                last, base_s = segment[label], free_s[label]
                for k in range(move_ptr[last], move_ptr[last + 1]):
                    bound_s = base_s + to_goal[move_node[k]]
                    if bound_s < best_s - tie_s:
                        if heap_size == len(heap_key):
                            heap_key, heap_row = _doubled(heap_key), _doubled(heap_row)
                        _push(heap_key, heap_row, heap_size, bound_s, label * n_moves + k + 1)
                        heap_size += 1
                continue
        label, nxt = queue_label, queue_next
        # extend(label, nxt)
        if label < 0:
            n, start_sq, before_s = 1, cap_sq[nxt], 0.0
            seq = np.empty(1, np.int64)
        else:
            w0, wn = win_at[label], win_len[label]
            cycle = False
            for i in range(wn):
                if pool[w0 + i] == nxt:
                    cycle = True
            if cycle:  # a cycle inside the window: never faster (module docstring)
                continue
            n, start_sq, before_s = wn + 1, psi_sq[label], committed_s[label]
            seq = np.empty(n, np.int64)
            seq[:wn] = pool[w0 : w0 + wn]
        seq[n - 1] = nxt
        # Remark 3's boundary speeds^2 over seq (entered at most at psi, left at the last cap)
        forward = np.empty(n + 1)
        forward[0] = min(start_sq, cap_sq[seq[0]])
        for k in range(1, n):
            bound = min(cap_sq[seq[k - 1]], cap_sq[seq[k]])
            forward[k] = min(bound, forward[k - 1] + a2 * length[seq[k - 1]])
        forward[n] = min(cap_sq[nxt], forward[n - 1] + a2 * length[nxt])
        speed_sq = forward.copy()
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
        is_route = ends[nxt] == goal  # a route: driving on past its goal is never faster
        if is_route:
            routes += 1
            if not driven_s < best_s:
                continue
        else:
            key = driven_s + onward[nxt]
            if not key < best_s - tie_s:
                continue
        tail_n = 0 if is_route else n - cut
        state = _window_hash(seq, cut, n, nxt)
        head = bucket[state] if state in bucket else -1  # noqa: SIM401  (numba: get is Optional)
        start = forward[cut]
        if not is_route:
            dominated = False
            r = head
            while r >= 0:
                if (
                    alive[r]
                    and committed_s[r] <= c_s
                    and psi_sq[r] >= start
                    and _same_window(pool, win_at[r], win_len[r], segment[r], seq, cut, n)
                ):
                    dominated = True
                    break
                r = chained[r]
            if dominated:
                continue
            r = head
            while r >= 0:
                if (
                    alive[r]
                    and c_s <= committed_s[r]
                    and start >= psi_sq[r]
                    and _same_window(pool, win_at[r], win_len[r], segment[r], seq, cut, n)
                ):
                    alive[r] = False
                r = chained[r]
        # a new label (the route's last one when is_route)
        if labels == len(segment):
            segment, parent, win_at, win_len = (
                _doubled(segment), _doubled(parent), _doubled(win_at), _doubled(win_len)
            )  # fmt: skip
            committed_s, psi_sq, free_s = _doubled(committed_s), _doubled(psi_sq), _doubled(free_s)
            alive, chained = _doubled(alive), _doubled(chained)
        while pool_used + tail_n > len(pool):
            pool = _doubled(pool)
        pool[pool_used : pool_used + tail_n] = seq[cut : cut + tail_n]
        new = labels
        labels += 1
        segment[new], parent[new], win_at[new], win_len[new] = nxt, label, pool_used, tail_n
        committed_s[new], free_s[new], alive[new] = c_s, driven_s, True
        psi_sq[new] = 0.0 if is_route else start
        pool_used += tail_n
        if is_route:
            alive[new] = False  # never expanded, nobody's rival
            chained[new] = -1
            best_s, best_label = driven_s, new
            continue
        chained[new] = head
        bucket[state] = new
        if heap_size == len(heap_key):
            heap_key, heap_row = _doubled(heap_key), _doubled(heap_row)
        _push(heap_key, heap_row, heap_size, key, new * n_moves)
        heap_size += 1
    if best_label < 0:
        return np.full(1, -1, np.int64), routes, False
    return _route(segment, parent, best_label), routes, False


@kernel
def _window_hash(seq, cut, n, last):
    """A hash of the window seq[cut:n] (of ``last`` alone when it is empty)."""
    if cut == n:
        return -1 - last
    h = 0
    for k in range(cut, n):
        h = (h * 48271 + seq[k] + 1) % 2147483647
    return h


@kernel
def _same_window(pool, at, count, last, seq, cut, n):
    """Whether a label's window (``pool[at:at + count]``, its last segment ``last`` when
    empty) is seq[cut:n] (seq[n - 1] when that is empty)."""
    if count != n - cut:
        return False
    if count == 0:
        return last == seq[n - 1]
    for k in range(count):  # noqa: SIM110  (numba compiles no all() of a generator)
        if pool[at + k] != seq[cut + k]:
            return False
    return True


@kernel
def _route(segment, parent, label):
    """The segments of ``label``'s prefix, first to last."""
    count, v = 0, label
    while v >= 0:
        count += 1
        v = parent[v]
    route = np.empty(count, np.int64)
    v = label
    for i in range(count - 1, -1, -1):
        route[i] = segment[v]
        v = parent[v]
    return route


@kernel
def _segment_s(length_m, cap_sq, entry_sq, exit_sq, a2):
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
