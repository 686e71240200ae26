"""The move cost of Remark 3's profile (``routing.move_cost``) and Shortest Time planned on it."""

import itertools
import math

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_routing_turns import restricted

from ccav_core.model.roadnet import RoadNetwork, manhattan_grid
from ccav_core.model.speed_profile import REMARK3_ACCELERATION_MPS2
from ccav_core.routing.baselines import RoadGraph, cruise_route, planned_route, shortest_time_route
from ccav_core.routing.move_cost import (
    driven_duration_s,
    move_ramp_s,
    planned_duration_s,
    ramp_fits,
)

A = REMARK3_ACCELERATION_MPS2


def line(lengths_m) -> RoadNetwork:
    """A one-way line of straight segments 0 -> 1 -> ... (segment k from RI k to RI k + 1)."""
    x = np.concatenate([[0.0], np.cumsum(lengths_m)])
    xy = np.column_stack([x, np.zeros(len(x))])
    m = len(lengths_m)
    return RoadNetwork(
        intersection_xy_m=xy,
        segment_from=np.arange(m),
        segment_to=np.arange(1, m + 1),
        segment_length_m=np.asarray(lengths_m, dtype=np.float64),
        segment_lanes=np.ones(m, np.int32),
        segment_speed_limit_mps=np.full(m, 30.0),
        segment_reverse=np.full(m, -1),
        shape_xy_m=np.stack([xy[:-1], xy[1:]], axis=1).reshape(-1, 2),
        shape_offsets=np.arange(0, 2 * m + 1, 2),
    )


def test_a_ramp_that_fits_costs_the_closed_form_on_either_side():
    network = line([400.0, 400.0])
    for speeds in ([30.0, 10.0], [10.0, 30.0]):
        cost = move_ramp_s(network, np.array(speeds), [0], [1])[0]
        assert math.isclose(cost, (30.0 - 10.0) ** 2 / (2 * A * 30.0), rel_tol=1e-12)
        assert ramp_fits(network, np.array(speeds), [0], [1])[0]
        assert math.isclose(
            planned_duration_s(network, [0, 1], np.array(speeds)),
            driven_duration_s(network, [0, 1], np.array(speeds)),
            rel_tol=1e-12,
        )  # exact when the ramp fits
    assert move_ramp_s(network, np.array([20.0, 20.0]), [0], [1])[0] == 0.0
    assert driven_duration_s(network, [], np.array([20.0, 20.0])) == 0.0
    assert planned_duration_s(network, [], np.array([20.0, 20.0])) == 0.0


def test_a_ramp_longer_than_the_half_segment_counts_that_half_only():
    network = line([100.0, 400.0])  # the 30 m/s ramp is 200 m; the half segment 50 m
    speeds = np.array([30.0, 10.0])
    assert not ramp_fits(network, speeds, [0], [1])[0]
    half_s = (math.sqrt(10.0**2 + 2 * A * 50.0) - 10.0) / A - 50.0 / 30.0
    assert math.isclose(move_ramp_s(network, speeds, [0], [1])[0], half_s, rel_tol=1e-12)
    assert planned_duration_s(network, [0, 1], speeds) < driven_duration_s(network, [0, 1], speeds)


@settings(max_examples=100, deadline=None)
@given(
    st.lists(st.sampled_from([10.0, 40.0, 100.0, 250.0, 600.0]), min_size=1, max_size=12),
    st.lists(st.sampled_from([5.0, 10.0, 20.0, 30.0]), min_size=12, max_size=12),
)
def test_the_planned_time_is_a_lower_bound_exact_where_every_ramp_fits(lengths, caps):
    network = line(lengths)
    speeds = np.array(caps[: len(lengths)])
    route = np.arange(len(lengths))
    planned = planned_duration_s(network, route, speeds)
    driven = driven_duration_s(network, route, speeds)
    assert planned <= driven * (1 + 1e-12)
    if ramp_fits(network, speeds, route[:-1], route[1:]).all():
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


@pytest.mark.slow  # ~30 s at a load of 11: every route of 72 pairs, 8 networks
@pytest.mark.parametrize("restricted_moves", [False, True])
def test_shortest_time_is_the_fastest_as_driven_up_to_its_certified_gap(restricted_moves):
    """On small grids against every route (independent enumeration): the planned route is least
    in planned time; Shortest Time is never slower as driven than it or the cruise-time route,
    and slower than the fastest route as driven by at most the planned route's gap (driven -
    planned), so exactly the fastest where that bound is exact."""
    rng = np.random.default_rng(7)
    exact = 0
    for _ in range(4):
        network = manhattan_grid(avenues=3, streets=2, block_length_m=120.0, block_width_m=60.0)
        if restricted_moves:
            network = restricted(network, rng, keep=0.8, keep_u_turn=0.3)
        speeds = rng.choice([10.0, 20.0, 30.0], network.n_segments)
        speeds[rng.random(network.n_segments) < 0.1] = 0.0  # undrivable
        road = RoadGraph(network, speeds)
        for start, goal in itertools.permutations(range(network.n_intersections), 2):
            every = routes_between(network, start, goal, speeds > 0)
            answer = shortest_time_route(road, start, goal)
            assert (answer is None) == (not every)
            if answer is None:
                continue
            planned = planned_route(road, start, goal)
            least_planned = min(planned_duration_s(network, r, speeds) for r in every)
            assert math.isclose(planned_duration_s(network, planned, speeds), least_planned)
            fastest = min(driven_duration_s(network, r, speeds) for r in every)
            driven = driven_duration_s(network, answer.segment_ids, speeds)
            assert driven <= driven_duration_s(network, planned, speeds) + 1e-9
            assert driven <= driven_duration_s(network, cruise_route(road, start, goal), speeds)
            gap = driven_duration_s(network, planned, speeds) - least_planned
            assert fastest - 1e-9 <= driven <= fastest + gap + 1e-9
            exact += gap < 1e-9
    assert exact  # the exact case is exercised
