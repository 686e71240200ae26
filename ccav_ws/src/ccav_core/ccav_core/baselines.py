"""The paper's baselines (section III-B) on G_road with ESM travel times.

- Shortest Time: Dijkstra without the communication constraint (scipy.sparse.csgraph).
- Greedy without CC: at each RI, a uniformly random choice among the RSs whose end RI is
  closer (straight-line distance) to the destination than the current RI. When none is closer
  (possible off grids), the least-bad RS: the one ending nearest to the destination, RIs not
  yet visited first.
- Greedy subject to CC: the same choice restricted to RSs inside gamma-rate cells (CC-drivable,
  ``LayeredCells.segment_cc_drivable``) and not yet tried from that RI; when none is left the AV
  backtracks with a U-turn (the reverse RS) to the previous RI. After ``max_cc_segments`` RSs
  travelled, or when it cannot backtrack, it switches to Greedy without CC, as the paper does.

Greedy routes are seeded (numpy Generator) and stop after ``max_segments`` RSs in total
(None: no route), so they always terminate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra

from .roadnet import RoadNetwork
from .route_path import RoadPath, road_path_from_segments


@dataclass(frozen=True, eq=False)
class RoadGraph:
    """G_road with ESM travel times; RSs with ESM speed 0 are not drivable."""

    network: RoadNetwork
    esm_speeds_mps: NDArray[np.float64]

    @cached_property
    def _out(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """Drivable RSs by start RI: RI u leaves by out_segments[out_ptr[u]:out_ptr[u + 1]]."""
        drivable = np.flatnonzero(self.esm_speeds_mps > 0)
        order = drivable[np.argsort(self.network.segment_from[drivable], kind="stable")]
        ptr = np.searchsorted(self.network.segment_from[order], np.arange(self.network.n_intersections + 1))
        return ptr, order

    def out_segments(self, intersection_id: int) -> NDArray[np.int64]:
        ptr, order = self._out
        return order[ptr[intersection_id]:ptr[intersection_id + 1]]

    @cached_property
    def fastest(self) -> tuple[csr_array, NDArray[np.int64]]:
        """Travel-time CSR (fastest RS per RI pair) and the RS of each CSR entry."""
        net, speed = self.network, self.esm_speeds_mps
        seg = np.flatnonzero(speed > 0)
        time_s = net.segment_length_m[seg] / speed[seg]
        tail, head = net.segment_from[seg], net.segment_to[seg]
        order = np.lexsort((time_s, head, tail))
        seg, time_s, tail, head = seg[order], time_s[order], tail[order], head[order]
        first = np.ones(len(seg), dtype=bool)
        first[1:] = (tail[1:] != tail[:-1]) | (head[1:] != head[:-1])
        seg, time_s, tail, head = seg[first], time_s[first], tail[first], head[first]
        n = net.n_intersections
        return csr_array((time_s, head, np.searchsorted(tail, np.arange(n + 1))), shape=(n, n)), seg

    def distance_to_m(self, goal: int, intersection_ids: NDArray[np.int64]) -> NDArray[np.float64]:
        xy = self.network.intersection_xy_m
        return np.hypot(*(xy[intersection_ids] - xy[goal]).T)


def shortest_time_route(road: RoadGraph, start: int, goal: int) -> RoadPath | None:
    """Shortest Time: Dijkstra on G_road, no communication constraint."""
    graph, segment_of = road.fastest
    _, pred = dijkstra(graph, indices=start, return_predecessors=True)
    if pred[goal] < 0:
        return None
    nodes = [goal]
    while nodes[-1] != start:
        nodes.append(int(pred[nodes[-1]]))
    nodes.reverse()
    entry = [graph.indptr[u] + np.searchsorted(graph.indices[graph.indptr[u]:graph.indptr[u + 1]], v)
             for u, v in zip(nodes[:-1], nodes[1:])]
    return road_path_from_segments(road.network, road.esm_speeds_mps, start, segment_of[entry].tolist())


def default_max_segments(road: RoadGraph) -> int:
    """Hard bound on the RSs of a greedy route."""
    return 2 * road.network.n_intersections + 16


def default_max_cc_segments(road: RoadGraph, start: int, goal: int) -> int:
    """Bound on the RSs travelled subject to CC before switching to Greedy without CC: three
    times the straight-line distance in shortest RS lengths, plus 10."""
    shortest_m = float(road.network.segment_length_m.min())
    return 3 * math.ceil(float(road.distance_to_m(goal, np.array([start]))[0]) / shortest_m) + 10


def _greedy_walk(road: RoadGraph, start: int, goal: int, rng: np.random.Generator,
                 max_segments: int) -> list[int] | None:
    """Greedy without CC from ``start``: RS ids, None when the bound is hit or the AV is stuck."""
    segment_to = road.network.segment_to
    route, visited, here = [], {start}, start
    here_m = float(road.distance_to_m(goal, np.array([start]))[0])
    while here != goal:
        options = road.out_segments(here)
        if len(route) >= max_segments or not len(options):
            return None
        heads = segment_to[options]
        head_m = road.distance_to_m(goal, heads)
        closer = np.flatnonzero(head_m < here_m)
        if len(closer):
            pick = int(closer[rng.integers(len(closer))])
        else:  # least bad: nearest to the goal, unvisited RIs first
            seen = np.fromiter((h in visited for h in heads.tolist()), bool, len(heads))
            pick = int(np.lexsort((head_m, seen))[0])
        route.append(int(options[pick]))
        here, here_m = int(heads[pick]), float(head_m[pick])
        visited.add(here)
    return route


def greedy_route(road: RoadGraph, start: int, goal: int, rng: np.random.Generator,
                 max_segments: int | None = None) -> RoadPath | None:
    """Greedy routing without communication constraints."""
    bound = default_max_segments(road) if max_segments is None else max_segments
    route = _greedy_walk(road, start, goal, rng, bound)
    return None if route is None else road_path_from_segments(road.network, road.esm_speeds_mps, start, route)


def greedy_cc_route(road: RoadGraph, cc_drivable: NDArray[np.bool_], start: int, goal: int,
                    rng: np.random.Generator, max_cc_segments: int | None = None,
                    max_segments: int | None = None) -> RoadPath | None:
    """Greedy routing subject to communication constraints, with U-turn backtracking."""
    net = road.network
    cc_bound = default_max_cc_segments(road, start, goal) if max_cc_segments is None else max_cc_segments
    bound = default_max_segments(road) if max_segments is None else max_segments
    route: list[int] = []
    arrived_by: list[int] = []  # RS that led to each RI on the current branch
    tried: dict[int, set[int]] = {}
    here = start
    while here != goal and len(route) < min(cc_bound, bound):
        here_m = float(road.distance_to_m(goal, np.array([here]))[0])
        options = road.out_segments(here)
        used = tried.setdefault(here, set())
        ok = [s for s, d in zip(options.tolist(), road.distance_to_m(goal, net.segment_to[options]).tolist())
              if cc_drivable[s] and d < here_m and s not in used]
        if ok:
            step = ok[int(rng.integers(len(ok)))]
            used.add(step)
            arrived_by.append(step)
        elif arrived_by and net.segment_reverse[arrived_by[-1]] >= 0 \
                and road.esm_speeds_mps[net.segment_reverse[arrived_by[-1]]] > 0:
            step = int(net.segment_reverse[arrived_by.pop()])  # backtrack: U-turn
        else:
            break
        route.append(step)
        here = int(net.segment_to[step])
    if here != goal:
        rest = _greedy_walk(road, here, goal, rng, bound - len(route))
        if rest is None:
            return None
        route += rest
    return road_path_from_segments(net, road.esm_speeds_mps, start, route)
