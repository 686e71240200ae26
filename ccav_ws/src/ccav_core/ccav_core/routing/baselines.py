"""The paper's baselines (section III-B) on G_road with ESM travel times, turn-aware.

Every baseline moves on the turn states of ``RoadNetwork.turn_states`` (the exact compact
form of the segment line graph): at an RI it may only take the RSs the move rules allow after
the RS it arrived on (at the start, every RS leaving the start RI).

- Shortest Time: no communication constraint; the route fastest as driven with Remark 3's
  speed profile, as the fleet drives it (``driven_search``: a label search with dominance,
  keyed by the pair-cost bound of ``move_cost``; ``shortest_time_route``).
- Greedy without CC: at each RI, a uniformly random choice among the allowed RSs whose end RI
  is closer (straight-line distance) to the destination than the current RI. When none is closer
  (possible off grids), the least-bad allowed RS: the one ending nearest to the destination,
  RIs not yet visited first. Off grids two rules keep the walk going where a grid needs neither
  (so on the paper's grid nothing changes: every RS there leads on to the goal, and every step
  is a closer one, never repeated): an RS after which the goal cannot be reached any more (a
  dead end, a one-way exit; ``RoadGraph.leads_to``) is taken only if nothing else is allowed,
  and RSs already driven are chosen only when no other is allowed.
- Greedy subject to CC (the paper's "Greedy s.t. CC"): the AV moves only onto CC-drivable RSs
  (``LayeredCells.segment_cc_drivable``: inside the gamma-rate cells of the map the router
  uses), each at most once from a given RI, and onto an RS after which the goal is out of
  reach only when nothing else is allowed (as Greedy without CC). At each RI, in this order:
  (1) a uniformly random choice among the allowed CC-drivable RSs not yet tried there that
  end closer to the destination (the paper's rule); (2) the paper's backtracking: a U-turn
  onto the reverse of the RS it arrived on, where that U-turn is allowed and CC-drivable, back
  to the previous RI of the branch; (3) a local detour where no such U-turn exists (most RIs
  of real networks): among the allowed CC-drivable RSs not yet tried there, the one ending
  nearest to the destination (RIs not yet visited first, then the lower RS id); (4) where every
  CC-drivable RS of the RI has been tried, the backtracking of a network without U-turns: the
  fastest drive on CC-drivable RSs to the nearest RI (one already visited) where an allowed
  CC-drivable RS is still untried. Only when no CC-drivable move is left at all, or after
  ``max_cc_segments`` RSs, it switches to Greedy without CC for the rest of the trip, as the
  paper does; that rest may leave the cells, so the algorithm is not CC (``is_cc`` False). On
  the paper's grid, where every U-turn is allowed, (3) and (4) are taken only where the
  U-turn is not CC-drivable or the branch is back at its start.

Greedy routes are seeded (numpy Generator) and stop after ``max_segments`` RSs in total
(None: no route), so they always terminate.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ccav_core.model.road_path import RoadPath, road_path_from_segments
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.algorithm import PlotStyle, RouteQuery, Solution
from ccav_core.routing.driven_search import fastest_driven_route
from ccav_core.routing.move_cost import MovePairGraph, move_pair_graph

if TYPE_CHECKING:
    from scipy.sparse import csr_array

    from ccav_core.routing.facade import MapRouting, RoutingSnapshot


@dataclass(frozen=True, eq=False)
class RoadGraph:
    """G_road with ESM travel times; RSs with ESM speed 0 are not drivable."""

    network: RoadNetwork
    esm_speeds_mps: NDArray[np.float64]

    @cached_property
    def _allowed(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """Drivable RSs allowed from each turn state q: segments[ptr[q]:ptr[q + 1]]."""
        states = self.network.turn_states
        tail, _, seg = states.edges(self.esm_speeds_mps > 0)
        return np.searchsorted(tail, np.arange(states.n_states + 1)), seg

    def options(self, state: int) -> NDArray[np.int64]:
        """Drivable RSs a vehicle in turn state ``state`` may take (at the start of a trip from
        RI r: state r, every drivable RS leaving r)."""
        ptr, seg = self._allowed
        return seg[ptr[state] : ptr[state + 1]]

    def leads_to(self, goal: int) -> NDArray[np.bool_]:
        """(m,) True where a vehicle arriving on the RS can still reach RI ``goal`` (drivable
        RSs, allowed moves), read-only: one breadth-first search on the reversed turn-state
        graph, kept for the last goal asked (a trial's greedy walks, at every point, ask one)."""
        memo = self._leads_to_memo
        leads = memo.get(goal)
        if leads is None:
            leads = self._search_leads_to(goal)
            memo.clear()
            memo[goal] = leads
        return leads

    @cached_property
    def _leads_to_memo(self) -> dict[int, NDArray[np.bool_]]:
        return {}

    def _search_leads_to(self, goal: int) -> NDArray[np.bool_]:
        from scipy.sparse.csgraph import dijkstra

        graph, _ = self.fastest
        ptr, by_ri = self.network.turn_states.by_intersection
        reach = dijkstra(
            graph.T.tocsr(),
            indices=by_ri[ptr[goal] : ptr[goal + 1]],
            min_only=True,
            unweighted=True,
        )
        leads = np.isfinite(reach)[self.network.turn_states.segment_arrival_state]
        leads.flags.writeable = False
        return leads

    @cached_property
    def fastest(self) -> tuple[csr_array, NDArray[np.int64]]:
        """Travel-time CSR over turn states (fastest RS per state pair) and the RS of each entry."""
        from scipy.sparse import csr_array

        net, speed = self.network, self.esm_speeds_mps
        tail, head, seg = net.turn_states.edges(speed > 0)
        time_s = net.segment_length_m[seg] / speed[seg]
        order = np.lexsort((time_s, head, tail))
        seg, time_s, tail, head = seg[order], time_s[order], tail[order], head[order]
        first = np.ones(len(seg), dtype=bool)
        first[1:] = (tail[1:] != tail[:-1]) | (head[1:] != head[:-1])
        seg, time_s, tail, head = seg[first], time_s[first], tail[first], head[first]
        n = net.turn_states.n_states
        return csr_array((time_s, head, np.searchsorted(tail, np.arange(n + 1))), shape=(n, n)), seg

    @cached_property
    def move_pairs(self) -> MovePairGraph:
        """The lower bounds of the time as driven, per move pair (``move_cost``)."""
        return move_pair_graph(self.network, self.esm_speeds_mps)

    @cached_property
    def components(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """``RoadNetwork.strong_components`` over the drivable RSs (ESM speed > 0; the network's
        cached ones when every RS is drivable)."""
        drivable = self.esm_speeds_mps > 0
        return (
            self.network.components if drivable.all() else self.network.strong_components(drivable)
        )

    def reachable(self, start: int, goal: int) -> bool:
        """True when some trip from RI ``start`` arrives at RI ``goal`` on drivable RSs, by
        allowed moves (a component look-up, else ``leads_to``)."""
        label, _ = self.components
        if start == goal or (label[start] >= 0 and label[start] == label[goal]):
            return True
        return bool(self.leads_to(goal)[self.options(start)].any())

    def distance_to_m(self, goal: int, intersection_ids: NDArray[np.int64]) -> NDArray[np.float64]:
        xy = self.network.intersection_xy_m
        return np.hypot(*(xy[intersection_ids] - xy[goal]).T)


def shortest_time_route(road: RoadGraph, start: int, goal: int) -> Solution:
    """Shortest Time, no communication constraint: the route from RI ``start`` to RI ``goal``
    fastest as driven with Remark 3's profile (``driven_search.fastest_driven_route``; its
    ``top_layer_paths`` the complete routes timed, ``truncated`` when its bound cut the search
    short), no path when none exists."""
    net, speed = road.network, road.esm_speeds_mps
    if start == goal:
        return Solution(road_path_from_segments(net, speed, start, []))
    found = fastest_driven_route(road.move_pairs, road.options(start), goal)
    path = (
        None
        if found.segment_ids is None
        else road_path_from_segments(net, speed, start, found.segment_ids)
    )
    return Solution(path, found.routes_timed, found.truncated)


def cruise_route(road: RoadGraph, start: int, goal: int) -> list[int]:
    """The RSs of the route from RI ``start`` to reachable RI ``goal`` least in cruise time
    (length / ESM speed; edge-based Dijkstra on the turn states, ``RoadGraph.fastest``)."""
    from scipy.sparse.csgraph import dijkstra

    graph, segment_of = road.fastest
    time_s, pred = dijkstra(graph, indices=start, return_predecessors=True)
    ptr, by_ri = road.network.turn_states.by_intersection
    goals = by_ri[ptr[goal] : ptr[goal + 1]]
    nodes = [int(goals[np.argmin(time_s[goals])])]
    while nodes[-1] != start:
        nodes.append(int(pred[nodes[-1]]))
    nodes.reverse()
    entry = [
        graph.indptr[u] + np.searchsorted(graph.indices[graph.indptr[u] : graph.indptr[u + 1]], v)
        for u, v in zip(nodes[:-1], nodes[1:])
    ]
    return segment_of[entry].tolist()


def default_max_segments(road: RoadGraph) -> int:
    """Hard bound on the RSs of a greedy route."""
    return 2 * road.network.n_intersections + 16


def default_max_cc_segments(road: RoadGraph, start: int, goal: int) -> int:
    """Bound on the RSs travelled subject to CC before switching to Greedy without CC: three
    times the straight-line distance in shortest RS lengths, plus 10, and at most half of
    ``default_max_segments`` (real networks hold RSs of a metre)."""
    shortest_m = float(road.network.segment_length_m.min())
    straight = 3 * math.ceil(float(road.distance_to_m(goal, np.array([start]))[0]) / shortest_m)
    return min(straight + 10, default_max_segments(road) // 2)


def _greedy_walk(
    road: RoadGraph, start: int, state: int, goal: int, rng: np.random.Generator, max_segments: int
) -> list[int] | None:
    """Greedy without CC from RI ``start`` in turn state ``state``: RS ids, None when the bound
    is hit or the AV is stuck."""
    net = road.network
    arrival = net.turn_states.segment_arrival_state
    route, visited, here = [], {start}, start
    traversed: set[int] = set()
    useful = road.leads_to(goal)
    here_m = float(road.distance_to_m(goal, np.array([start]))[0])
    while here != goal:
        options = road.options(state)
        if len(route) >= max_segments or not len(options):
            return None
        if useful[options].any():  # never where the goal is out of reach (e.g. a dead end)
            options = options[useful[options]]
        fresh = np.fromiter((s not in traversed for s in options.tolist()), bool, len(options))
        if fresh.any():  # RSs already driven come last (a closer RS is never one of them on a grid)
            options = options[fresh]
        heads = net.segment_to[options]
        head_m = road.distance_to_m(goal, heads)
        closer = np.flatnonzero(head_m < here_m)
        if len(closer):
            pick = int(closer[rng.integers(len(closer))])
        else:  # least bad: nearest to the goal, unvisited RIs first
            seen = np.fromiter((h in visited for h in heads.tolist()), bool, len(heads))
            pick = int(np.lexsort((head_m, seen))[0])
        route.append(int(options[pick]))
        traversed.add(route[-1])
        here, here_m, state = int(heads[pick]), float(head_m[pick]), int(arrival[options[pick]])
        visited.add(here)
    return route


def greedy_route(
    road: RoadGraph,
    start: int,
    goal: int,
    rng: np.random.Generator,
    max_segments: int | None = None,
) -> RoadPath | None:
    """Greedy routing without communication constraints."""
    bound = default_max_segments(road) if max_segments is None else max_segments
    route = _greedy_walk(road, start, start, goal, rng, bound)
    return (
        None
        if route is None
        else road_path_from_segments(road.network, road.esm_speeds_mps, start, route)
    )


class LookedUpMask:
    """A CC-drivable mask (m,) that records the RSs looked up in it (``looked_up``): Greedy s.t.
    CC's route depends on its mask only through them, so a mask equal to this one there gives
    the same route (the routing experiment's points reuse it)."""

    def __init__(self, mask: NDArray[np.bool_]) -> None:
        self.mask = mask
        self.looked_up: set[int] = set()

    def __getitem__(self, segment: int) -> bool:
        self.looked_up.add(segment)
        return bool(self.mask[segment])


def greedy_cc_route(
    road: RoadGraph,
    cc_drivable: NDArray[np.bool_] | LookedUpMask,
    start: int,
    goal: int,
    rng: np.random.Generator,
    max_cc_segments: int | None = None,
    max_segments: int | None = None,
) -> RoadPath | None:
    """Greedy routing subject to communication constraints (module docstring): its walk on
    CC-drivable RSs (``greedy_cc_walk``, at most ``max_cc_segments`` RSs, default
    ``default_max_cc_segments``), then Greedy without CC for the rest; None when the total
    bound ``max_segments`` is hit (None: the rest may take ``default_max_segments`` RSs)."""
    cc_bound = (
        default_max_cc_segments(road, start, goal) if max_cc_segments is None else max_cc_segments
    )
    if max_segments is not None:
        cc_bound = min(cc_bound, max_segments)
    route, here, state = greedy_cc_walk(road, cc_drivable, start, goal, rng, cc_bound)
    if here != goal:
        rest_bound = (
            default_max_segments(road) if max_segments is None else max_segments - len(route)
        )
        rest = _greedy_walk(road, here, state, goal, rng, rest_bound)
        if rest is None:
            return None
        route += rest
    return road_path_from_segments(road.network, road.esm_speeds_mps, start, route)


def greedy_cc_walk(
    road: RoadGraph,
    cc_drivable: NDArray[np.bool_] | LookedUpMask,
    start: int,
    goal: int,
    rng: np.random.Generator,
    max_cc_segments: int,
) -> tuple[list[int], int, int]:
    """Greedy s.t. CC's walk on CC-drivable RSs only, rules (1)-(4) of the module docstring:
    (its RS ids, the RI and the turn state where it ended: ``goal``, or where no CC-drivable
    move was left, or after ``max_cc_segments`` RSs). Every forward move takes an RS not yet
    tried from its RI, and every U-turn or drive back leads to one, so the walk ends whatever
    the bound."""
    net = road.network
    route: list[int] = []
    arrived_by: list[int] = []  # RS that led to each RI on the current branch
    tried: dict[int, set[int]] = {}
    visited = {start}
    arrival = net.turn_states.segment_arrival_state
    # Every RI's distance to the goal, once (the walk looks up ~80 of them).
    ri_m = road.distance_to_m(goal, np.arange(net.n_intersections))
    head_m = ri_m[net.segment_to]
    useful = road.leads_to(goal)  # RSs after which the goal can still be reached
    here = state = start
    while here != goal and len(route) < max_cc_segments:
        options = road.options(state).tolist()
        used = tried.setdefault(here, set())
        fresh = [s for s in options if cc_drivable[s] and s not in used]
        if any(useful[s] for s in fresh):  # never into a dead end while another move exists
            fresh = [s for s in fresh if useful[s]]
        closer = [s for s in fresh if head_m[s] < ri_m[here]]
        back = int(net.segment_reverse[arrived_by[-1]]) if arrived_by else -1
        backtrack = not closer and back >= 0 and bool(cc_drivable[back]) and back in options
        if closer:  # (1) the paper's choice
            step = closer[int(rng.integers(len(closer)))]
        elif backtrack:  # (2) the paper's backtracking
            step = back
        elif fresh:  # (3) a local detour inside the cells
            step = min(fresh, key=lambda s: (int(net.segment_to[s]) in visited, head_m[s], s))
        else:  # (4) back, inside the cells, to where an untried CC-drivable RS is left
            way = _way_back(road, cc_drivable, state, tried)
            if way is None or len(route) + len(way) > max_cc_segments:
                break
            route += way
            here, state = int(net.segment_to[way[-1]]), int(arrival[way[-1]])
            visited.update(net.segment_to[way].tolist())
            arrived_by.clear()  # a new branch starts here
            continue
        if backtrack:
            arrived_by.pop()
        else:
            used.add(step)
            arrived_by.append(step)
        route.append(step)
        here, state = int(net.segment_to[step]), int(arrival[step])
        visited.add(here)
    return route, here, state


def _way_back(
    road: RoadGraph,
    cc_drivable: NDArray[np.bool_] | LookedUpMask,
    state: int,
    tried: dict[int, set[int]],
) -> list[int] | None:
    """Greedy s.t. CC's rule (4): the fastest drive (RS ids) on allowed CC-drivable RSs from
    turn state ``state`` to another turn state that may take a CC-drivable RS not yet tried
    from its RI (``tried``: RI -> RSs taken from it); None when no such state is reachable."""
    net = road.network
    arrival, at_ri = net.turn_states.segment_arrival_state, net.turn_states.state_intersection
    length_m, speed_mps = net.segment_length_m, road.esm_speeds_mps  # options: speed > 0
    best_s, came = {state: 0.0}, {}  # turn state -> (previous state, RS)
    heap = [(0.0, state)]
    while heap:
        t_s, q = heapq.heappop(heap)
        if t_s > best_s[q]:
            continue
        options = road.options(q).tolist()
        used = tried.get(int(at_ri[q]), set())
        if q != state and any(cc_drivable[s] and s not in used for s in options):
            way = []
            while q != state:
                q, s = came[q]
                way.append(s)
            return way[::-1]
        for s in options:
            head, arrive_s = int(arrival[s]), t_s + float(length_m[s] / speed_mps[s])
            if cc_drivable[s] and arrive_s < best_s.get(head, math.inf):
                best_s[head], came[head] = arrive_s, (q, s)
                heapq.heappush(heap, (arrive_s, head))
    return None


GREEDY_BOUND_REASON = "greedy routing did not reach the goal within its segment bound"


class ShortestTime:
    """Registry entry ``shortest_time``: the fastest route on G_road, cells ignored."""

    name = "shortest_time"
    label = "Shortest Time"
    plot_style = PlotStyle("#9467bd", "-.", "^")  # purple, dash-dot
    is_cc = False
    uses_cells = False
    in_paper_comparison = True
    no_route_reason = "no route"  # never used: it fails only when the goal is unreachable

    def solve(self, snapshot: RoutingSnapshot, prepared: MapRouting, query: RouteQuery) -> Solution:
        return shortest_time_route(snapshot.road, query.start, query.goal)


class Greedy:
    """Registry entry ``greedy``: the randomised greedy walk without the constraint."""

    name = "greedy"
    label = "Greedy w/o CC"
    plot_style = PlotStyle("#d62728", ":", "v")  # red, dotted
    is_cc = False
    uses_cells = False
    in_paper_comparison = True
    no_route_reason = GREEDY_BOUND_REASON

    def solve(self, snapshot: RoutingSnapshot, prepared: MapRouting, query: RouteQuery) -> Solution:
        rng = np.random.default_rng(query.seed % 2**64)
        return Solution(greedy_route(snapshot.road, query.start, query.goal, rng))


class GreedyCc:
    """Registry entry ``greedy_cc``: the paper's Greedy s.t. CC (module docstring)."""

    description = (
        "the paper's greedy walk on CC-drivable RSs only (a random closer RS, else a U-turn "
        "back, a detour or a drive back inside the cells); where no CC-drivable move is left "
        "or at its bound it switches to Greedy w/o CC, and that rest of the trip may leave the "
        "cells: not CC"
    )

    name = "greedy_cc"
    label = "Greedy s.t. CC"
    plot_style = PlotStyle("#b8860b", (0, (6, 2, 1, 2)), "D")  # dark gold, dash-dot-dot
    is_cc = False  # after its switch to Greedy without CC (module docstring) it leaves the cells
    uses_cells = True
    in_paper_comparison = True
    no_route_reason = GREEDY_BOUND_REASON

    def solve(self, snapshot: RoutingSnapshot, prepared: MapRouting, query: RouteQuery) -> Solution:
        return Solution(self.route(snapshot.road, prepared.layered.segment_cc_drivable, query))

    @staticmethod
    def route(
        road: RoadGraph, cc_drivable: NDArray[np.bool_] | LookedUpMask, query: RouteQuery
    ) -> RoadPath | None:
        """The query's route on the CC-drivable RSs ``cc_drivable``."""
        rng = np.random.default_rng(query.seed % 2**64)
        return greedy_cc_route(road, cc_drivable, query.start, query.goal, rng)


SHORTEST_TIME, GREEDY, GREEDY_CC = ShortestTime(), Greedy(), GreedyCc()
