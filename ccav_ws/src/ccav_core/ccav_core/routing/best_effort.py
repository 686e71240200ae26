"""Routes when full coverage is impossible: the best-effort route and the Pareto front of duration
vs uncovered time (no ROS imports).

A road point is *uncovered* on a cell map when it lies outside every cell of the map (outside
the union of the cells' covered runs, ``GammaCell.segments`` and ``full_segments``); a segment's
*uncovered time* is its uncovered length / its ESM speed. Routes drive whole segments from a
start RI (or turn state) to a goal RI with allowed moves only (the turn states of
``RoadNetwork.turn_states``, as ``RoadGraph``), so a route's duration and uncovered time are sums
over its segments.

Costs are compared in whole microseconds: each segment's time and uncovered time is rounded to
an integer number of microseconds once, and every search adds and compares those integers
exactly (Python ints), so float noise cannot flip an order. Exactness claims, on those costs:

- ``best_effort_path`` (lexicographic Dijkstra on (uncovered, duration) pairs): no route has less
  uncovered time, and none with as little is faster. With zero uncovered time it is the fastest
  fully covered route (the coverage oracle's answer).
- ``pareto_front`` (bi-objective Dijkstra: BOA* of Hernandez et al., 2020, with zero
  heuristics): the whole Pareto front of (duration, uncovered time), one route per
  non-dominated cost pair, fastest first, its non-convex dents included. Labels are taken in
  lexicographic (time, uncovered) order and a label is pruned when a label taken earlier at its
  turn state, or a route found earlier to the goal, has no more uncovered time: each route found
  is non-dominated, and none is missed. At most ``MAX_PARETO_LABELS`` labels are taken; beyond
  that the front found so far (its fastest part, exact) is kept and the least uncovered route
  added (``ParetoFront.complete`` False).
- ``pareto_paths``: ``k`` routes of that front, fastest first: all of them when the front has
  at most ``k``, else the ``k`` that dominate the largest area of the (duration, uncovered)
  plane up to the front's worst point (hypervolume subset selection, exact by dynamic
  programming over the front sorted by duration; both ends always included).
"""

from __future__ import annotations

import heapq
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from ccav_core.cells.types import END_TOLERANCE_M, CellMap
from ccav_core.errors import CcavError
from ccav_core.kernels import kernel
from ccav_core.model.road_path import RoadPath, road_path_from_segments
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.result import UncoveredStretch

MAX_PARETO_ROUTES = 16  # a request for more Pareto routes is refused (INVALID_PARETO_ROUTES)
MAX_PARETO_LABELS = 1_000_000  # labels a Pareto front search takes at most (module docstring)
MICROSECONDS_PER_S = 1_000_000


class ParetoRoutesError(CcavError):
    """A Pareto route count that is not an integer in [0, MAX_PARETO_ROUTES]."""


def check_pareto_routes(value: object) -> int:
    """``value`` as a Pareto route count (0: off); ParetoRoutesError when it is not an integer
    in [0, MAX_PARETO_ROUTES] (nothing is allocated for it)."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ParetoRoutesError(f"pareto_routes {value!r} must be an integer")
    if not 0 <= value <= MAX_PARETO_ROUTES:
        raise ParetoRoutesError(
            f"pareto_routes {value} must lie in [0, {MAX_PARETO_ROUTES}] (0: no Pareto front)"
        )
    return int(value)


def uncovered_intervals(
    network: RoadNetwork, cell_map: CellMap
) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]:
    """(segment, start_m, end_m) of every maximal stretch outside all the cells' covered runs,
    sorted by segment then start; stretches shorter than ``END_TOLERANCE_M`` are dropped (runs
    that touch up to rounding leave no stretch)."""
    length = network.segment_length_m
    runs = [(s.segment_id, s.start_m, s.end_m) for c in cell_map.cells for s in c.segments]
    runs += [(s, 0.0, float(length[s])) for c in cell_map.cells for s in c.full_segments]
    run_seg, run_a, run_b = (np.array(column, dtype) for column, dtype in zip(
        zip(*runs) if runs else ((), (), ()), (np.int64, np.float64, np.float64)
    ))  # fmt: skip
    order = np.lexsort((run_a, run_seg))
    return _gaps(run_seg[order], run_a[order], run_b[order], length)


@kernel
def _gaps(run_seg, run_a, run_b, length_m):  # fmt: skip
    """``uncovered_intervals`` of runs sorted by (segment, start): per segment, the stretches
    before each run not reached by the runs before it, and after the last."""
    n_segments = len(length_m)
    seg = np.empty(len(run_seg) + n_segments, dtype=np.int64)
    start = np.empty(len(seg), dtype=np.float64)
    end = np.empty(len(seg), dtype=np.float64)
    n, r = 0, 0
    for s in range(n_segments):
        reached = 0.0  # covered from 0 up to here, run by run
        while r < len(run_seg) and run_seg[r] == s:
            if min(run_a[r], length_m[s]) - reached > END_TOLERANCE_M:
                seg[n], start[n], end[n] = s, reached, min(run_a[r], length_m[s])
                n += 1
            reached = max(reached, run_b[r])
            r += 1
        if length_m[s] - reached > END_TOLERANCE_M:
            seg[n], start[n], end[n] = s, reached, length_m[s]
            n += 1
    return seg[:n], start[:n], end[:n]


@dataclass(frozen=True, eq=False)
class UncoveredRoad:
    """The uncovered stretches of one cell map and the integer costs the searches use."""

    network: RoadNetwork
    esm_speeds_mps: NDArray[np.float64]
    cell_map: CellMap

    @cached_property
    def stretches(self) -> tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]:
        """``uncovered_intervals`` of the map."""
        return uncovered_intervals(self.network, self.cell_map)

    @cached_property
    def segment_stretches(self) -> NDArray[np.int64]:
        """Segment s holds stretches ptr[s]:ptr[s + 1] of ``stretches``."""
        return np.searchsorted(self.stretches[0], np.arange(self.network.n_segments + 1))

    @cached_property
    def uncovered_length_m(self) -> NDArray[np.float64]:
        """(m,) uncovered length of each segment."""
        segment, start_m, end_m = self.stretches
        return np.bincount(segment, weights=end_m - start_m, minlength=self.network.n_segments)

    @cached_property
    def _adjacency(self) -> list[list[tuple[int, int, int, int]]]:
        """Per turn state: (segment, head state, time_us, uncovered_us) of each drivable move."""
        speed = self.esm_speeds_mps
        states = self.network.turn_states
        tail, head, segment = states.edges(speed > 0)
        time_s = self.network.segment_length_m[segment] / speed[segment]
        uncovered_s = self.uncovered_length_m[segment] / speed[segment]
        adjacency: list[list[tuple[int, int, int, int]]] = [[] for _ in range(states.n_states)]
        for row in zip(
            tail.tolist(),
            segment.tolist(),
            head.tolist(),
            np.rint(time_s * MICROSECONDS_PER_S).astype(np.int64).tolist(),
            np.rint(uncovered_s * MICROSECONDS_PER_S).astype(np.int64).tolist(),
        ):
            adjacency[row[0]].append(row[1:])
        return adjacency

    def along(self, segment_ids: tuple[int, ...]) -> tuple[UncoveredStretch, ...]:
        """The uncovered stretches of a route driving these segments, in driving order."""
        segment, start_m, end_m = self.stretches
        ptr, speed = self.segment_stretches, self.esm_speeds_mps
        return tuple(
            UncoveredStretch(s, a, b, (b - a) / float(speed[s]))
            for s in segment_ids
            for a, b in zip(
                start_m[ptr[s] : ptr[s + 1]].tolist(), end_m[ptr[s] : ptr[s + 1]].tolist()
            )
        )

    def uncovered_s(self, segment_ids: tuple[int, ...]) -> float:
        """Uncovered driving time of these segments (a sum in driving order)."""
        seg = np.asarray(segment_ids, np.int64)
        return float(np.sum(self.uncovered_length_m[seg] / self.esm_speeds_mps[seg]))


Key = Callable[[int, int], tuple[int, int]]  # (time_us, uncovered_us) -> order, additive


def _search(road: UncoveredRoad, source_state: int, goal: int, key: Key) -> list[int] | None:
    """Dijkstra over turn states from ``source_state`` to the first settled state at RI
    ``goal`` (not the source), minimising ``key`` of the (time_us, uncovered_us) sums: the
    segments of the route, None when the goal cannot be reached. ``key`` must be an order
    that addition preserves (lexicographic, positive weighted sums), so Dijkstra is exact."""
    at_ri = road.network.turn_states.state_intersection
    adjacency = road._adjacency
    best = {source_state: (0, 0)}
    came: dict[int, tuple[int, int]] = {}  # state -> (previous state, segment)
    heap = [(key(0, 0), source_state, 0, 0)]
    done = set()
    while heap:
        _, q, time_us, uncovered_us = heapq.heappop(heap)
        if q in done:
            continue
        done.add(q)
        if q != source_state and at_ri[q] == goal:
            segments = []
            while q != source_state:
                q, s = came[q]
                segments.append(s)
            return segments[::-1]
        for s, head, t_us, u_us in adjacency[q]:
            cost = (time_us + t_us, uncovered_us + u_us)
            if head not in done and (head not in best or key(*cost) < key(*best[head])):
                best[head], came[head] = cost, (q, s)
                heapq.heappush(heap, (key(*cost), head, *cost))
    return None


def _path(road: UncoveredRoad, start: int, segments: list[int]) -> RoadPath:
    return road_path_from_segments(road.network, road.esm_speeds_mps, start, segments)


def _least_uncovered(t_us: int, u_us: int) -> tuple[int, int]:
    return (u_us, t_us)


def best_effort_path(
    road: UncoveredRoad, start: int, goal: int, source_state: int | None = None
) -> RoadPath | None:
    """The route from RI ``start`` to RI ``goal`` with the least uncovered time, the fastest of
    those (module docstring); None when the goal cannot be reached. ``source_state``: leave in
    this turn state of ``start`` (default: its free state, every move allowed)."""
    if start == goal and source_state is None:
        return _path(road, start, [])
    state = start if source_state is None else source_state
    segments = _search(road, state, goal, _least_uncovered)
    return None if segments is None else _path(road, start, segments)


@dataclass(frozen=True)
class ParetoFront:
    """The Pareto front of duration vs uncovered time from one RI to another: (time_us,
    uncovered_us) and segments of each point, fastest first; ``complete`` False when the label
    budget ran out (module docstring)."""

    points: tuple[tuple[int, int], ...]
    segments: tuple[tuple[int, ...], ...]
    complete: bool


def pareto_front(
    road: UncoveredRoad, start: int, goal: int, max_labels: int = MAX_PARETO_LABELS
) -> ParetoFront:
    """The Pareto front from RI ``start`` to RI ``goal`` (start != goal; module docstring);
    no points when the goal cannot be reached."""
    at_ri = road.network.turn_states.state_intersection
    adjacency = road._adjacency
    parent: list[tuple[int, int]] = [(-1, -1)]  # label -> (its parent label, segment entered)
    heap = [(0, 0, 0, start)]  # (time_us, uncovered_us, label, turn state)
    least_uncovered_at: dict[int, int] = {}  # turn state -> the least uncovered taken there
    goal_uncovered = None  # the least uncovered of the routes found so far
    found: list[tuple[int, int, int]] = []  # (time_us, uncovered_us, label)
    taken = 0
    while heap:
        time_us, uncovered_us, label, q = heapq.heappop(heap)
        if uncovered_us >= least_uncovered_at.get(q, uncovered_us + 1) or (
            goal_uncovered is not None and uncovered_us >= goal_uncovered
        ):
            continue  # dominated by a label taken earlier, or by a route found earlier
        taken += 1
        if taken > max_labels:
            break
        least_uncovered_at[q] = uncovered_us
        if q != start and at_ri[q] == goal:
            found.append((time_us, uncovered_us, label))
            goal_uncovered = uncovered_us
            continue
        for s, head, t_us, u_us in adjacency[q]:
            cost = uncovered_us + u_us
            if cost < least_uncovered_at.get(head, cost + 1) and (
                goal_uncovered is None or cost < goal_uncovered
            ):
                parent.append((label, s))
                heapq.heappush(heap, (time_us + t_us, cost, len(parent) - 1, head))
    complete = not heap or taken <= max_labels

    def segments_of(label: int) -> tuple[int, ...]:
        segments = []
        while label > 0:
            label, s = parent[label]
            segments.append(s)
        return tuple(segments[::-1])

    points = [(t, u) for t, u, _ in found]
    routes = [segments_of(label) for _, _, label in found]
    if not complete:  # the fastest part of the front is exact; add its least uncovered end
        least = _search(road, start, goal, _least_uncovered)
        cost = _cost_of(road, start, least)
        if not points or cost[1] < points[-1][1]:
            points.append(cost)
            routes.append(tuple(least))
    return ParetoFront(tuple(points), tuple(routes), complete)


def _cost_of(road: UncoveredRoad, start: int, segments: list[int]) -> tuple[int, int]:
    """(time_us, uncovered_us) of a route leaving RI ``start`` by these segments."""
    state, time_us, uncovered_us = start, 0, 0
    for s in segments:
        move = next(m for m in road._adjacency[state] if m[0] == s)
        state, time_us, uncovered_us = move[1], time_us + move[2], uncovered_us + move[3]
    return time_us, uncovered_us


def supported_points(points: tuple[tuple[int, int], ...]) -> tuple[tuple[int, int], ...]:
    """The corners of a front's lower convex hull (exact on the integer costs; collinear points
    are not corners): the points a weighted sum of duration and uncovered time can single out.
    The rest of the front lies in its non-convex dents."""
    hull: list[tuple[int, int]] = []
    for p in sorted(points):
        while len(hull) >= 2:
            (x1, y1), (x2, y2) = hull[-2], hull[-1]
            if (x2 - x1) * (p[1] - y1) - (y2 - y1) * (p[0] - x1) > 0:
                break
            hull.pop()
        hull.append(p)
    return tuple(hull)


def pareto_paths(road: UncoveredRoad, start: int, goal: int, k: int) -> tuple[RoadPath, ...]:
    """Up to ``k`` (0 .. MAX_PARETO_ROUTES) routes of the Pareto front of duration vs uncovered
    time, fastest first (module docstring); with k = 1 the best-effort route alone; () when the
    goal cannot be reached."""
    k = check_pareto_routes(k)
    if k == 0:
        return ()
    if start == goal:
        return (_path(road, start, []),)
    if k == 1:
        least = _search(road, start, goal, _least_uncovered)
        return () if least is None else (_path(road, start, least),)
    front = pareto_front(road, start, goal)
    chosen = representative_points(front.points, k)
    return tuple(_path(road, start, list(front.segments[i])) for i in chosen)


def representative_points(points: tuple[tuple[int, int], ...], k: int) -> list[int]:
    """Indices of the ``k`` points of a Pareto front (sorted by duration, so by decreasing
    uncovered time) whose dominated area up to the reference point (the slowest duration, the
    most uncovered time) is largest; both ends included (module docstring). All points when
    there are at most ``k``."""
    n = len(points)
    if n <= k:
        return list(range(n))
    time_s, uncovered_s = (np.array(c, dtype=np.float64) / MICROSECONDS_PER_S for c in zip(*points))
    height_s = uncovered_s[0] - uncovered_s  # of point i's rectangle, up to the reference
    # area[c][j]: the largest area of a chain of c + 1 points from the fastest to point j; a
    # chain i -> j adds the rectangle (time_j - time_i) x height_i
    area = np.full((k, n), -np.inf)
    came = np.zeros((k, n), dtype=np.int64)
    area[0, 0] = 0.0
    for c in range(1, k):
        for j in range(c, n):
            gain = area[c - 1, :j] + (time_s[j] - time_s[:j]) * height_s[:j]
            came[c, j] = int(np.argmax(gain))
            area[c, j] = gain[came[c, j]]
    chain, j = [n - 1], n - 1
    for c in range(k - 1, 0, -1):
        j = int(came[c, j])
        chain.append(j)
    return chain[::-1]
