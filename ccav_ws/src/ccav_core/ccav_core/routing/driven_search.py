"""The fastest route as driven with Remark 3's profile: exact, by bounded enumeration.

The profile's time of a route is global (a ramp may cross several short segments), so no cost
per move is exact. Its planned time (``move_cost``: a sum of pair costs) is a lower bound
that is mostly exact, so the search enumerates routes in increasing planned time and re-times
each with the profile: best-first on ``move_cost.MovePairGraph`` from the start RI's first
segments (A*: a prefix's key is its planned time plus the exact planned time from its end to
the goal, one reverse Dijkstra; on a tie the deeper prefix first), each complete route re-timed
(``move_cost.driven_duration_s``), until the least key left reaches the best time as driven.
Every route not yet enumerated then has a planned time, hence a driven time, at least that:
the best one is the fastest as driven (to ``TIE_S``). Where the planned time is exact on the
planned-fastest route the search ends at that route.

The enumeration is bounded: after ``max_expansions`` prefixes expanded with a route already
found, it returns the fastest as driven found so far, flagged as cut short.
"""

from __future__ import annotations

import heapq
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.move_cost import MovePairGraph, driven_duration_s

TIE_S = 1e-9  # a prefix whose bound is within this of the best time is not expanded
DEFAULT_MAX_EXPANSIONS = 50_000  # ~1 s of search: far above the most measured (docs/models.md)


class DrivenSearch(NamedTuple):
    """The fastest route as driven (segment ids, None: no route), the routes re-timed and
    whether ``max_expansions`` cut the enumeration short (then the route is the fastest of
    those re-timed, not necessarily the fastest)."""

    segment_ids: list[int] | None
    routes_timed: int
    truncated: bool


def fastest_driven_route(
    network: RoadNetwork,
    speed_mps: ArrayLike,
    graph: MovePairGraph,
    first_segments: ArrayLike,
    goal: int,
    max_expansions: int = DEFAULT_MAX_EXPANSIONS,
) -> DrivenSearch:
    """The route starting on one of ``first_segments`` and ending at RI ``goal`` fastest as
    driven at the segment caps ``speed_mps`` (module docstring); ``graph`` is their
    ``move_pair_graph``."""
    from scipy.sparse.csgraph import dijkstra

    goal_node = graph.arrival_node(goal)
    to_goal_s = dijkstra(graph.reverse, indices=goal_node)
    ptr, head, cost_s = graph.forward.indptr, graph.forward.indices, graph.forward.data
    node_segment = graph.node_segment
    heap = [(to_goal_s[q], 0.0, int(q), -1) for q in graph.first_nodes(first_segments)]
    heap = [entry for entry in heap if np.isfinite(entry[0])]
    heapq.heapify(heap)
    segment, parent = [], []  # the prefix tree: a prefix's last segment and its prefix
    best: list[int] | None = None
    best_s, routes, expansions = np.inf, 0, 0
    while heap and heap[0][0] < best_s - TIE_S:
        if best is not None and expansions >= max_expansions:
            return DrivenSearch(best, routes, True)
        _, negative_s, node, prefix = heapq.heappop(heap)
        expansions += 1
        if node == goal_node:
            route = []
            while prefix >= 0:
                route.append(segment[prefix])
                prefix = parent[prefix]
            route.reverse()
            routes += 1
            driven_s = driven_duration_s(network, route, speed_mps)
            if driven_s < best_s:
                best, best_s = route, driven_s
            continue
        here = len(segment)
        segment.append(node_segment[node])
        parent.append(prefix)
        for k in range(ptr[node], ptr[node + 1]):
            nxt = int(head[k])
            if np.isfinite(to_goal_s[nxt]):
                planned_s = cost_s[k] - negative_s
                heapq.heappush(heap, (planned_s + to_goal_s[nxt], -planned_s, nxt, here))
    return DrivenSearch(best, routes, False)
