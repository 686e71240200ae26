"""Routes when full coverage is impossible: the best-effort route and the Pareto front of duration
vs uncovered time (issue 22 item 4; no ROS imports).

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
- ``pareto_paths`` (Aneja and Nair's dichotomic weighted-sum search): the two ends are the
  lexicographic optima (fastest then least uncovered; least uncovered then fastest), and every
  route between minimises w_t * duration + w_u * uncovered for some w_t, w_u > 0, so no route
  returned is dominated by any route. The routes returned are the *extreme supported* points of
  the front (the corners of its convex hull), found breadth first until ``k`` are found or none
  is left; non-dominated routes inside a non-convex dent of the front are not returned.
"""

from __future__ import annotations

import heapq
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ccav_core.cells.types import END_TOLERANCE_M, CellMap
from ccav_core.errors import CcavError
from ccav_core.model.road_path import RoadPath, road_path_from_segments
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.result import UncoveredStretch

MAX_PARETO_ROUTES = 16  # a request for more Pareto routes is refused (INVALID_PARETO_ROUTES)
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


@njit(cache=True, nogil=True)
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


def _fastest(t_us: int, u_us: int) -> tuple[int, int]:
    return (t_us, u_us)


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


def pareto_paths(road: UncoveredRoad, start: int, goal: int, k: int) -> tuple[RoadPath, ...]:
    """Up to ``k`` (1 .. MAX_PARETO_ROUTES) routes on the Pareto front of duration vs uncovered
    time, fastest first (module docstring: the extreme supported points, breadth first; with
    k = 1 the best-effort route alone); () when the goal cannot be reached."""
    k = check_pareto_routes(k)
    least = [] if start == goal else _search(road, start, goal, _least_uncovered)
    if least is None or k == 0:
        return ()
    if k == 1 or not least:
        return (_path(road, start, least),)
    fastest = _search(road, start, goal, _fastest)
    costs = {}  # (time_us, uncovered_us) -> segments

    def cost_of(segments: list[int]) -> tuple[int, int]:
        state, time_us, uncovered_us = start, 0, 0
        for s in segments:
            move = next(m for m in road._adjacency[state] if m[0] == s)
            state, time_us, uncovered_us = move[1], time_us + move[2], uncovered_us + move[3]
        return time_us, uncovered_us

    ends = cost_of(fastest), cost_of(least)
    costs |= {ends[0]: fastest, ends[1]: least}
    pending = [ends] if ends[0] != ends[1] else []
    while pending and len(costs) < k:
        (t_a, u_a), (t_b, u_b) = pending.pop(0)
        w_t, w_u = u_a - u_b, t_b - t_a  # > 0: the normal of the segment from a to b

        def weighted(t_us: int, u_us: int, w_t: int = w_t, w_u: int = w_u) -> tuple[int, int]:
            return (w_t * t_us + w_u * u_us, t_us)

        found = _search(road, start, goal, weighted)
        point = cost_of(found)
        if weighted(*point)[0] < w_t * t_a + w_u * u_a and point not in costs:
            costs[point] = found
            pending += [((t_a, u_a), point), (point, (t_b, u_b))]
    return tuple(_path(road, start, costs[c]) for c in sorted(costs))
