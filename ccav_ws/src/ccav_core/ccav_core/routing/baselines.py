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

from ccav_core.kernels import kernel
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
    """A CC-drivable mask (m,) that records the RSs looked up in it (``looked``, set by
    ``greedy_cc_walk``): Greedy s.t. CC's route depends on its mask only through them, so a
    mask equal to this one there gives the same route (the routing experiment's points reuse
    it)."""

    def __init__(self, mask: NDArray[np.bool_]) -> None:
        self.mask = mask
        self.looked = np.zeros(len(mask), dtype=np.bool_)

    @property
    def looked_up(self) -> NDArray[np.int64]:
        """The RSs looked up so far, ascending."""
        return np.flatnonzero(self.looked)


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
    the bound. One compiled call (``_greedy_cc_steps``), drawing from ``rng`` as numpy does."""
    net = road.network
    if isinstance(cc_drivable, LookedUpMask):
        mask, looked = cc_drivable.mask, cc_drivable.looked
    else:
        mask, looked = cc_drivable, np.zeros(net.n_segments, dtype=np.bool_)
    if len(mask) != net.n_segments or len(looked) != net.n_segments:
        raise ValueError(f"cc_drivable: must hold one flag per RS ({net.n_segments})")
    ptr, seg = road._allowed
    # Every RI's distance to the goal, once (the walk looks up ~80 of them).
    ri_m = road.distance_to_m(goal, np.arange(net.n_intersections))
    route, here, state = _greedy_cc_steps(
        ptr, seg, np.asarray(mask, dtype=np.bool_), looked, road.leads_to(goal), ri_m,
        net.segment_to, net.segment_reverse, net.turn_states.segment_arrival_state,
        net.segment_length_m, road.esm_speeds_mps, start, goal, rng, max_cc_segments,
    )  # fmt: skip
    return route.tolist(), int(here), int(state)


@kernel
def _greedy_cc_steps(ptr, seg, cc, looked, useful, ri_m, segment_to, segment_reverse, arrival,
                     length_m, speed_mps, start, goal, rng, max_cc_segments):  # fmt: skip
    """``greedy_cc_walk`` compiled: RSs allowed from turn state q are seg[ptr[q]:ptr[q + 1]],
    ``looked`` marks every RS whose ``cc`` value the walk read, ``useful`` is
    ``leads_to(goal)``. A RS leaves one RI, so the RSs tried from each RI are one flag per RS."""
    head_m = ri_m[segment_to]
    tried = np.zeros(len(cc), dtype=np.bool_)
    visited = np.zeros(len(ri_m), dtype=np.bool_)
    visited[start] = True
    arrived_by = np.empty(len(cc) + 1, dtype=np.int64)  # RS that led to each RI of the branch
    n_arrived = 0
    route = [np.int64(0)][:0]
    fresh = np.empty(len(seg), dtype=np.int64)
    here = state = start
    step = np.int64(-1)
    while here != goal and len(route) < max_cc_segments:
        lo, hi = ptr[state], ptr[state + 1]
        n_fresh, any_useful = 0, False
        for k in range(lo, hi):
            s = seg[k]
            looked[s] = True
            if cc[s] and not tried[s]:
                fresh[n_fresh] = s
                n_fresh += 1
                any_useful = any_useful or useful[s]
        if any_useful:  # never into a dead end while another move exists
            kept = 0
            for x in range(n_fresh):
                if useful[fresh[x]]:
                    fresh[kept] = fresh[x]
                    kept += 1
            n_fresh = kept
        n_closer = 0
        for x in range(n_fresh):
            n_closer += head_m[fresh[x]] < ri_m[here]
        back = segment_reverse[arrived_by[n_arrived - 1]] if n_arrived else -1
        backtrack = False
        if n_closer == 0 and back >= 0:
            looked[back] = True
            if cc[back]:
                for k in range(lo, hi):
                    backtrack = backtrack or seg[k] == back
        if n_closer:  # (1) the paper's choice
            pick = rng.integers(0, n_closer)
            for x in range(n_fresh):
                if head_m[fresh[x]] < ri_m[here]:
                    if pick == 0:
                        step = fresh[x]
                        break
                    pick -= 1
        elif backtrack:  # (2) the paper's backtracking
            step = back
        elif n_fresh:  # (3) a local detour inside the cells: unvisited end, nearest, lower id
            step = fresh[0]
            for x in range(1, n_fresh):
                s = fresh[x]
                key = (visited[segment_to[s]], head_m[s], s)
                if key < (visited[segment_to[step]], head_m[step], step):
                    step = s
        else:  # (4) back, inside the cells, to where an untried CC-drivable RS is left
            way = _way_back(ptr, seg, cc, looked, tried, arrival, length_m, speed_mps, state)
            if len(way) == 0 or len(route) + len(way) > max_cc_segments:
                break
            for s in way:
                route.append(s)
                visited[segment_to[s]] = True
            here, state = segment_to[way[-1]], arrival[way[-1]]
            n_arrived = 0  # a new branch starts here
            continue
        if backtrack:
            n_arrived -= 1
        else:
            tried[step] = True
            arrived_by[n_arrived] = step
            n_arrived += 1
        route.append(step)
        here, state = segment_to[step], arrival[step]
        visited[here] = True
    return np.array(route, dtype=np.int64), here, state


@kernel
def _way_back(ptr, seg, cc, looked, tried, arrival, length_m, speed_mps, state):  # fmt: skip
    """Greedy s.t. CC's rule (4): the fastest drive (RS ids) on allowed CC-drivable RSs from
    turn state ``state`` to another turn state that may take a CC-drivable RS not yet tried
    (Dijkstra, ties by state id); empty when no such state is reachable."""
    best_s = np.full(len(ptr) - 1, np.inf)
    came_state = np.full(len(ptr) - 1, -1, dtype=np.int64)
    came_segment = np.full(len(ptr) - 1, -1, dtype=np.int64)
    best_s[state] = 0.0
    heap = [(0.0, state)]
    while heap:
        t_s, q = heapq.heappop(heap)
        if t_s > best_s[q]:
            continue
        if q != state:
            for k in range(ptr[q], ptr[q + 1]):
                s = seg[k]
                looked[s] = True
                if cc[s] and not tried[s]:
                    way = []
                    while q != state:
                        way.append(came_segment[q])
                        q = came_state[q]
                    return np.array(way, dtype=np.int64)[::-1].copy()
        for k in range(ptr[q], ptr[q + 1]):
            s = seg[k]
            looked[s] = True
            head, arrive_s = arrival[s], t_s + length_m[s] / speed_mps[s]
            if cc[s] and arrive_s < best_s[head]:
                best_s[head], came_state[head], came_segment[head] = arrive_s, q, s
                heapq.heappush(heap, (arrive_s, head))
    return np.empty(0, dtype=np.int64)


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
