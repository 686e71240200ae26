"""Remark 3's profile as Shortest Time's objective: the pair costs (``routing.move_cost``), a
lower bound of the time as driven, and the exact search on them (``routing.driven_search``)."""

import itertools
import math

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import dijkstra
from test_routing_turns import restricted

from ccav_core.model.roadnet import RoadNetwork, manhattan_grid
from ccav_core.model.speed_profile import REMARK3_ACCELERATION_MPS2, SpeedProfile
from ccav_core.routing.baselines import RoadGraph, shortest_time_route
from ccav_core.routing.driven_search import fastest_driven_route
from ccav_core.routing.move_cost import driven_duration_s, move_pair_graph, planned_duration_s

A = REMARK3_ACCELERATION_MPS2


def straight_segments(xy_m, segment_from, segment_to, lengths_m) -> RoadNetwork:
    """One-way straight segments between RIs at ``xy_m``, of ``lengths_m``."""
    xy = np.asarray(xy_m, dtype=np.float64)
    tail, head = np.asarray(segment_from), np.asarray(segment_to)
    m = len(lengths_m)
    return RoadNetwork(
        intersection_xy_m=xy,
        segment_from=tail,
        segment_to=head,
        segment_length_m=np.asarray(lengths_m, dtype=np.float64),
        segment_lanes=np.ones(m, np.int32),
        segment_speed_limit_mps=np.full(m, 30.0),
        segment_reverse=np.full(m, -1),
        shape_xy_m=np.stack([xy[tail], xy[head]], axis=1).reshape(-1, 2),
        shape_offsets=np.arange(0, 2 * m + 1, 2),
    )


def line(lengths_m) -> RoadNetwork:
    """A one-way line of segments 0 -> 1 -> ... (segment k from RI k to RI k + 1)."""
    x = np.concatenate([[0.0], np.cumsum(lengths_m)])
    m = len(lengths_m)
    xy = np.column_stack([x, np.zeros(m + 1)])
    return straight_segments(xy, np.arange(m), np.arange(1, m + 1), lengths_m)


def two_ways() -> tuple[RoadNetwork, np.ndarray]:
    """RI 0 to RI 3 along 400 m at 30 m/s, 20 m at 30 m/s, 400 m at 10 m/s (planned 55.04 s:
    the braking to 10 m/s crosses the 20 m segment, driven 57.33 s) or along one segment of
    56.2 s: the least planned time is not the fastest as driven."""
    lengths = [400.0, 20.0, 400.0, 820.0]
    xy = [[0.0, 0.0], [400.0, 0.0], [420.0, 0.0], [820.0, 0.0]]
    network = straight_segments(xy, [0, 1, 2, 0], [1, 2, 3, 3], lengths)
    return network, np.array([30.0, 30.0, 10.0, 820.0 / 56.2])


def test_the_planned_time_is_exact_where_each_boundary_is_set_by_its_two_segments():
    network = line([400.0, 400.0])
    for speeds in ([30.0, 10.0], [10.0, 30.0], [20.0, 20.0]):
        assert math.isclose(
            planned_duration_s(network, [0, 1], np.array(speeds)),
            driven_duration_s(network, [0, 1], np.array(speeds)),
            rel_tol=1e-12,
        )
    # a segment too short to reach its cap between two slow ones: its peak, still exact
    network = line([400.0, 30.0, 400.0])
    speeds = np.array([10.0, 30.0, 10.0])
    assert math.isclose(
        planned_duration_s(network, [0, 1, 2], speeds),
        driven_duration_s(network, [0, 1, 2], speeds),
        rel_tol=1e-12,
    )
    assert driven_duration_s(network, [], speeds) == planned_duration_s(network, [], speeds) == 0.0


def test_a_ramp_across_a_whole_segment_makes_the_planned_time_a_strict_lower_bound():
    network = line([400.0, 20.0, 400.0])  # braking from 30 to 10 m/s takes 200 m: past segment 1
    speeds = np.array([30.0, 30.0, 10.0])
    assert planned_duration_s(network, [0, 1, 2], speeds) < driven_duration_s(
        network, [0, 1, 2], speeds
    )


@settings(max_examples=100, deadline=None)
@given(
    st.lists(st.sampled_from([10.0, 40.0, 100.0, 250.0, 600.0]), min_size=1, max_size=12),
    st.lists(st.sampled_from([5.0, 10.0, 20.0, 30.0]), min_size=12, max_size=12),
)
def test_the_planned_time_is_a_lower_bound_exact_where_no_ramp_crosses_a_segment(lengths, caps):
    network = line(lengths)
    speeds = np.array(caps[: len(lengths)])
    route = np.arange(len(lengths))
    planned = planned_duration_s(network, route, speeds)
    driven = driven_duration_s(network, route, speeds)
    assert planned <= driven * (1 + 1e-12)
    boundary_mps = SpeedProfile.of(lengths, speeds, A).entry_mps[1:]
    if np.allclose(boundary_mps, np.minimum(speeds[:-1], speeds[1:]), rtol=1e-12):
        assert math.isclose(planned, driven, rel_tol=1e-9)


def routes_between(network: RoadNetwork, start: int, goal: int, drivable) -> list[list[int]]:
    """Every route from ``start`` to ``goal`` that drives no segment twice (allowed moves)."""
    graph = nx.DiGraph()
    for s, t in zip(*(m.tolist() for m in network.allowed_moves())):
        if drivable[s] and drivable[t]:
            graph.add_edge(s, t)
    graph.add_nodes_from(np.flatnonzero(drivable).tolist())
    found = []
    for first in np.flatnonzero((network.segment_from == start) & drivable).tolist():
        for last in np.flatnonzero((network.segment_to == goal) & drivable).tolist():
            if first == last:
                found.append([first])
            else:
                found += [list(p) for p in nx.all_simple_paths(graph, first, last)]
    return found


def small_grids():
    """Small grids of 60 m blocks (ramps of up to 200 m cross whole segments) with random caps
    and 10 % of the segments undrivable: two 2 x 2 grids with every move, six 3 x 2 grids with
    20 % of the moves removed (every route of a 3 x 2 grid with every move: ~30 s); then the
    same with 12 m x 6 m blocks (a ramp crosses up to 30 segments: long windows)."""
    rng = np.random.default_rng(7)
    for avenues, block_m in itertools.product((2, 2, 3, 3, 3, 3, 3, 3), (60.0, 12.0)):
        network = manhattan_grid(avenues, 2, block_length_m=block_m, block_width_m=block_m / 2)
        if avenues == 3:
            network = restricted(network, rng, keep=0.8, keep_u_turn=0.3)
        speeds = rng.choice([10.0, 20.0, 30.0], network.n_segments)
        speeds[rng.random(network.n_segments) < 0.1] = 0.0  # undrivable
        yield network, speeds


def test_shortest_time_is_the_fastest_route_as_driven():
    """On small grids against every route (independent enumeration): the move-pair graph's
    distance is the least planned time, and Shortest Time's route is the fastest as driven."""
    exact = answered = 0
    for network, speeds in small_grids():
        road = RoadGraph(network, speeds)
        graph = road.move_pairs
        for start, goal in itertools.permutations(range(network.n_intersections), 2):
            every = routes_between(network, start, goal, speeds > 0)
            answer = shortest_time_route(road, start, goal)
            assert (answer.path is None) == (not every)
            if answer.path is None:
                continue
            assert not answer.truncated
            to_goal_s = dijkstra(graph.reverse, indices=graph.arrival_node(goal))
            least_planned = min(planned_duration_s(network, r, speeds) for r in every)
            first = graph.first_nodes(road.options(start))
            assert math.isclose(to_goal_s[first].min(), least_planned, rel_tol=1e-12)
            fastest = min(driven_duration_s(network, r, speeds) for r in every)
            answer_s = driven_duration_s(network, answer.path.segment_ids, speeds)
            assert math.isclose(answer_s, fastest, rel_tol=1e-12)
            exact += math.isclose(least_planned, fastest, rel_tol=1e-12)
            answered += 1
    assert exact < answered  # some bounds are inexact (two_ways: one where it changes the route)


CAPS_MPS = [10.0, 20.0, 30.0]
LENGTHS_M = [0.2, 3.0, 15.0, 40.0, 120.0]
sequences = st.lists(
    st.tuples(st.sampled_from(LENGTHS_M), st.sampled_from(CAPS_MPS)), min_size=1, max_size=12
)


def duration_s(*parts) -> float:
    """Remark 3's time of the segments of ``parts`` (lists of (length, cap)) driven in order."""
    lengths, caps = zip(*itertools.chain(*parts))
    return SpeedProfile.of(lengths, caps, A).duration_s


@settings(max_examples=150, deadline=None)
@given(
    sequences,
    st.tuples(st.sampled_from(LENGTHS_M), st.sampled_from(CAPS_MPS)),
    sequences,
    sequences,
)
def test_a_route_driving_a_segment_twice_is_never_faster_than_without_the_cycle(
    before, twice, cycle, after
):
    """The search drops a window that drives a segment twice: A s C s B is never faster as
    driven than A s B (the speed change across s C takes at least |u1 - u2| / a)."""
    assert duration_s(before, [twice], after) <= duration_s(
        before, [twice], cycle, [twice], after
    ) * (1 + 1e-12)


@settings(max_examples=150, deadline=None)
@given(sequences, sequences, sequences)
def test_the_profile_before_a_prefix_cut_does_not_depend_on_what_follows(prefix, one, other):
    """The search's cut: the time to the end of the prefix's last segment capped at the
    slowest cap, and to the point D = (v_max^2 - v_min^2) / 2a before the prefix's end, is the
    same whatever follows."""
    lengths, caps = map(np.array, zip(*prefix))
    ends_m = np.cumsum(lengths)
    cuts_m = [ends_m[-1] - (max(CAPS_MPS) ** 2 - min(CAPS_MPS) ** 2) / (2 * A)]
    slowest = np.flatnonzero(caps == min(CAPS_MPS))
    if len(slowest):
        cuts_m.append(ends_m[slowest[-1]])
    for cut_m in cuts_m:
        if cut_m <= 0:
            continue
        k = int(np.searchsorted(ends_m, cut_m))  # the segment the cut is in (or ends)
        offset_m = cut_m - (ends_m[k] - lengths[k])
        times = [
            float(SpeedProfile.of(*zip(*prefix, *rest), A).time_s(k, offset_m))
            for rest in (one, other)
        ]
        assert math.isclose(*times, rel_tol=1e-12, abs_tol=1e-12)


@settings(max_examples=150, deadline=None)
@given(
    sequences,
    sequences,
    st.lists(
        st.tuples(st.sampled_from([40.0, 120.0]), st.sampled_from([20.0, 30.0])),
        min_size=5,
        max_size=8,
    ),
    sequences,
)
def test_past_a_window_of_d_a_prefix_acts_on_the_rest_only_through_psi(one, other, window, rest):
    """The dominance: behind a window at least D long, the time after a prefix H (its part of
    the route's time taken off) depends on H only through psi, and falls as psi rises."""
    after_s, psi_sq = [], []
    for prefix in (one, other):
        lengths, caps = zip(*prefix, *window, *rest)
        profile = SpeedProfile.of(lengths, caps, A)
        k = len(prefix) - 1
        after_s.append(profile.duration_s - float(profile.time_s(k, lengths[k])))
        psi_sq.append(SpeedProfile.of(*zip(*prefix, (1e3, max(CAPS_MPS))), A).entry_mps[-1] ** 2)
    (low_s, _), (high_s, _) = sorted(zip(after_s, psi_sq), key=lambda pair: pair[1])
    assert high_s <= low_s * (1 + 1e-12)
    if math.isclose(*psi_sq, rel_tol=1e-12):
        assert math.isclose(*after_s, rel_tol=1e-9)


def test_the_search_re_times_past_a_planned_fastest_route_that_is_slower_as_driven():
    network, speeds = two_ways()
    assert (
        planned_duration_s(network, [0, 1, 2], speeds)
        < 56.2
        < driven_duration_s(network, [0, 1, 2], speeds)
    )
    answer = shortest_time_route(RoadGraph(network, speeds), 0, 3)
    assert answer.path.segment_ids == (3,) and answer.top_layer_paths == 2
    assert not answer.truncated


def test_a_search_cut_short_says_so_and_still_answers():
    """One expansion allowed once a route is found (the direct segment, found first): that
    route, flagged as not proven the fastest."""
    network, speeds = two_ways()
    road = RoadGraph(network, speeds)
    found = fastest_driven_route(road.move_pairs, road.options(0), 3, max_expansions=1)
    assert found == ([3], 1, True)


def test_the_move_pair_graph_leaves_out_undrivable_segments():
    network = line([100.0, 100.0, 100.0])
    graph = move_pair_graph(network, np.array([10.0, 0.0, 10.0]))
    assert graph.node_segment.tolist() == [0, 2] and graph.first_node[1] == -1
    to_goal_s = dijkstra(graph.reverse, indices=graph.arrival_node(3))
    assert np.isinf(to_goal_s[graph.first_nodes([0])]).all()
    assert to_goal_s[graph.first_nodes([2])][0] == pytest.approx(10.0)
