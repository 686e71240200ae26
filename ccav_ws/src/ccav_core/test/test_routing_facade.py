"""The query façade: statuses for bad requests, gamma selection and Remark 1 relaxation,
the baselines (seeded, terminating), zero-length routes."""

import math
import time

import numpy as np
import pytest
from test_routing_helpers import STRIP, cell_map, make_cell, split_segment_cells

from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.roadnet import RoadNetwork, manhattan_grid
from ccav_core.routing.baselines import RoadGraph, greedy_cc_route, greedy_route
from ccav_core.routing.facade import RouteStatus, build_snapshot, route, update_snapshot
from ccav_core.routing.move_cost import driven_duration_s
from ccav_core.routing.registry import ALGORITHMS


@pytest.fixture(scope="module")
def grid_snapshot():
    """A 6 x 10 grid with nested disc cells for 40 / 55 / 70 Mbit/s (smaller discs for higher
    gamma): at 70 the two ends of the map are not connected, at 55 they are."""
    network = manhattan_grid(avenues=6, streets=10, block_length_m=200.0, block_width_m=100.0)
    bs_xy = [(500.0, 100.0), (500.0, 450.0), (500.0, 800.0)]
    maps = [
        disc_cell_map(network, bs_xy, radius, gamma_mbps=gamma)
        for gamma, radius in ((40.0, 320.0), (55.0, 240.0), (70.0, 160.0))
    ]
    esm = np.random.default_rng(5).choice([10.0, 20.0, 30.0], network.n_segments)
    return build_snapshot(network, esm, maps, esm_revision=4)


def ends(snapshot):
    """An RI in the first and one in the last cell of the 70 Mbit/s map."""
    cells = snapshot.maps[-1].cell_map.cells
    return min(cells[0].intersections), max(cells[-1].intersections)


def test_bad_requests_return_a_status(grid_snapshot):
    n = grid_snapshot.network.n_intersections
    s, g = ends(grid_snapshot)
    cases = [
        (dict(algorithm="dijkstra"), RouteStatus.UNKNOWN_ALGORITHM),
        *[(dict(start=bad), RouteStatus.UNKNOWN_START) for bad in (-1, n, 1.5, "3", None, True)],
        *[(dict(goal=bad), RouteStatus.UNKNOWN_GOAL) for bad in (-1, n, 2.0, "x")],
        *[
            (dict(gamma_mbps=bad), RouteStatus.INVALID_GAMMA)
            for bad in (math.nan, math.inf, -math.inf, 0.0, -5.0, "fast", None, True)
        ],
        (dict(gamma_mbps=70.5), RouteStatus.GAMMA_UNAVAILABLE),
    ]
    for override, status in cases:
        request = dict(start=s, goal=g, gamma_mbps=55.0) | override
        result = route(grid_snapshot, **request)
        assert result.status == status, (override, result)
        assert result.message and not result.intersection_ids and math.isnan(result.trip_duration_s)
    empty = build_snapshot(grid_snapshot.network, grid_snapshot.esm_speeds_mps, [])
    assert route(empty, s, g, 55.0).status == RouteStatus.NO_CELL_MAP


def test_gamma_uses_the_smallest_map_at_or_above_it(grid_snapshot):
    s, g = ends(grid_snapshot)
    assert route(grid_snapshot, s, g, 50.0).gamma_used_mbps == 55.0
    assert route(grid_snapshot, s, g, 55.0).gamma_used_mbps == 55.0
    assert route(grid_snapshot, s, g, 1.0).gamma_used_mbps == 40.0
    result = route(grid_snapshot, s, g, 60.0)
    assert result.status == RouteStatus.NO_ROUTE and result.gamma_used_mbps == 70.0
    assert result.esm_revision == 4


def test_remark_1_relaxation_picks_the_highest_feasible_gamma(grid_snapshot):
    s, g = ends(grid_snapshot)
    for algorithm in ("two_layer", "two_layer_paper"):
        result = route(grid_snapshot, s, g, 70.0, algorithm, allow_gamma_relaxation=True)
        assert result.status == RouteStatus.OK and result.gamma_used_mbps == 55.0, result
        assert "relaxed from 70" in result.message and result.covered_fraction == 1.0
    direct = route(grid_snapshot, s, g, 55.0)
    assert (
        direct.trip_duration_s
        == route(grid_snapshot, s, g, 70.0, allow_gamma_relaxation=True).trip_duration_s
    )
    # Nothing to relax to: the lowest map is tried once.
    isolated = grid_snapshot.network.n_intersections - 1
    assert (
        route(grid_snapshot, isolated, s, 40.0, allow_gamma_relaxation=True).status
        == RouteStatus.NO_ROUTE
    )


def test_start_equal_goal_is_a_zero_length_route(grid_snapshot):
    s, _ = ends(grid_snapshot)
    for algorithm in (*ALGORITHMS, ""):
        result = route(grid_snapshot, s, s, 55.0, algorithm)
        assert (
            result.status == RouteStatus.OK
            and result.intersection_ids == (s,)
            and result.segment_ids == ()
        )
        assert (
            result.trip_duration_s == 0.0
            and result.length_m == 0.0
            and result.covered_fraction == 1.0
        )
    assert route(grid_snapshot, s, s, 55.0, "").algorithm == "two_layer"


def test_every_algorithm_answers_consistently(grid_snapshot):
    s, g = ends(grid_snapshot)
    network, esm = grid_snapshot.network, grid_snapshot.esm_speeds_mps
    results = {a: route(grid_snapshot, s, g, 40.0, a, seed=1) for a in ALGORITHMS}
    for name, result in results.items():
        assert result.status == RouteStatus.OK and result.algorithm == name
        seg = np.array(result.segment_ids)
        assert np.array_equal(network.segment_from[seg], result.intersection_ids[:-1])
        assert np.array_equal(network.segment_to[seg], result.intersection_ids[1:])
        assert result.trip_duration_s == pytest.approx(
            float(np.sum(network.segment_length_m[seg] / esm[seg]))
        )
        assert result.length_m == pytest.approx(float(network.segment_length_m[seg].sum()))
        assert 0.0 <= result.covered_fraction <= 1.0 and result.planning_time_s > 0
    driven_s = {a: driven_duration_s(network, r.segment_ids, esm) for a, r in results.items()}
    assert driven_s["shortest_time"] <= min(driven_s.values())  # the fastest as driven
    assert results["two_layer"].trip_duration_s <= results["two_layer_paper"].trip_duration_s + 1e-9
    assert results["two_layer"].cell_sequence and not results["greedy"].cell_sequence


def test_greedy_is_reproducible_per_seed(grid_snapshot):
    s, g = ends(grid_snapshot)
    for algorithm in ("greedy", "greedy_cc"):
        runs = [
            route(grid_snapshot, s, g, 55.0, algorithm, seed=seed)
            for seed in (0, 0, 1, 2, 3, 2**40, -1)
        ]
        assert runs[0].segment_ids == runs[1].segment_ids
        assert (
            runs[3].segment_ids == route(grid_snapshot, s, g, 55.0, algorithm, seed=2).segment_ids
        )
        assert len({r.segment_ids for r in runs}) > 1
        assert all(r.status == RouteStatus.OK for r in runs)


def test_greedy_cc_backtracks_then_falls_back():
    strip = STRIP
    # Only RIs 0-1 and 1-5 are covered; the goal 3 is east: greedy s.t. CC goes 0 -> 1, finds
    # no covered RS leading closer, U-turns... then switches to Greedy without CC.
    a = make_cell(strip, 0, {0, 1, 5}, [(0, 1), (1, 0), (1, 5), (5, 1)])
    snapshot = build_snapshot(strip, np.full(strip.n_segments, 10.0), [cell_map(a)])
    road = RoadGraph(strip, snapshot.esm_speeds_mps)
    drivable = snapshot.maps[0].layered.segment_cc_drivable
    path = greedy_cc_route(road, drivable, 0, 3, np.random.default_rng(0))
    assert path.intersection_ids[:3] == (0, 1, 0) and path.intersection_ids[-1] == 3
    stuck = greedy_cc_route(road, drivable, 0, 3, np.random.default_rng(0), max_cc_segments=0)
    assert stuck.intersection_ids == (0, 1, 2, 3)  # Greedy without CC straight away
    with pytest.raises(ValueError, match="one flag per RS"):  # the compiled walk reads no further
        greedy_cc_route(road, drivable[:-1], 0, 3, np.random.default_rng(0))


def test_greedy_cc_detours_inside_the_cells_where_greedy_leaves_them():
    """The cells hold only the northern street of the strip (0 -> 4 -> ... -> 7 -> 3): the
    straight-line greedy move 0 -> 1 is not CC-drivable, no closer RS is, and no U-turn can
    help at the start, so Greedy s.t. CC takes the local detour 0 -> 4 and stays in the cells
    to the goal, while Greedy w/o CC drives the uncovered southern street."""
    strip = STRIP
    north = [(0, 4), (4, 5), (5, 6), (6, 7), (7, 3)]
    cell = make_cell(strip, 0, {0, 3, 4, 5, 6, 7}, north + [(v, u) for u, v in north])
    snapshot = build_snapshot(strip, np.full(strip.n_segments, 10.0), [cell_map(cell)])
    drivable = snapshot.maps[0].layered.segment_cc_drivable
    for seed in range(8):
        cc = route(snapshot, 0, 3, 55.0, "greedy_cc", seed=seed)
        free = route(snapshot, 0, 3, 55.0, "greedy", seed=seed)
        assert cc.status == free.status == RouteStatus.OK
        assert free.intersection_ids == (0, 1, 2, 3) and cc.segment_ids != free.segment_ids
        assert cc.intersection_ids[:2] == (0, 4) and cc.intersection_ids[-4:] == (5, 6, 7, 3)
        assert drivable[list(cc.segment_ids)].all() and cc.covered_fraction == 1.0
        assert cc.segment_ids == route(snapshot, 0, 3, 55.0, "greedy_cc", seed=seed).segment_ids
    # A bound of 0 RSs subject to CC is Greedy w/o CC from the start.
    road = RoadGraph(strip, snapshot.esm_speeds_mps)
    zero = greedy_cc_route(road, drivable, 0, 3, np.random.default_rng(0), max_cc_segments=0)
    assert zero.intersection_ids == (0, 1, 2, 3)


def _network(xy, pairs) -> RoadNetwork:
    xy = np.array(xy, dtype=np.float64)
    pairs = np.array(pairs)
    length = np.hypot(*(xy[pairs[:, 1]] - xy[pairs[:, 0]]).T)
    m = len(pairs)
    return RoadNetwork(
        intersection_xy_m=xy,
        segment_from=pairs[:, 0],
        segment_to=pairs[:, 1],
        segment_length_m=length,
        segment_lanes=np.ones(m, np.int32),
        segment_speed_limit_mps=np.full(m, 20.0),
        segment_reverse=np.full(m, -1),
        shape_xy_m=np.stack([xy[pairs[:, 0]], xy[pairs[:, 1]]], axis=1).reshape(-1, 2),
        shape_offsets=np.arange(0, 2 * m + 1, 2),
    )


def test_greedy_takes_the_least_bad_rs_when_none_leads_closer():
    # A U: from 0 the only RS goes away from the goal 3 first.
    net = _network([(0, 0), (0, 100), (100, 100), (100, 0)], [(0, 1), (1, 2), (2, 3)])
    road = RoadGraph(net, np.full(3, 10.0))
    assert greedy_route(road, 0, 3, np.random.default_rng(0)).intersection_ids == (0, 1, 2, 3)


def test_greedy_terminates_when_the_goal_is_unreachable():
    net = _network([(0, 0), (100, 0), (50, 500)], [(0, 1), (1, 0)])  # RI 2 has no RS at all
    road = RoadGraph(net, np.full(2, 10.0))
    assert greedy_route(road, 0, 2, np.random.default_rng(0), max_segments=50) is None
    assert greedy_route(road, 0, 2, np.random.default_rng(0)) is None  # the default bound
    snapshot = build_snapshot(
        net, np.full(2, 10.0), [cell_map(make_cell(net, 0, {0, 1}, [(0, 1), (1, 0)]))]
    )
    for algorithm in ("greedy", "greedy_cc", "shortest_time", "two_layer", "two_layer_paper"):
        answer = route(snapshot, 0, 2, 55.0, algorithm)
        assert answer.status == RouteStatus.UNREACHABLE and "road network" in answer.message
    # Reachable on the road but not inside the cells: NO_ROUTE for the CC router.
    assert route(snapshot, 0, 1, 55.0, "two_layer").status == RouteStatus.OK
    uncovered = build_snapshot(net, np.full(2, 10.0), [cell_map(make_cell(net, 0, {0}, []))])
    assert route(uncovered, 0, 1, 55.0, "two_layer").status == RouteStatus.NO_ROUTE


def test_update_snapshot_keeps_unchanged_parts():
    strip = STRIP
    snapshot = build_snapshot(strip, np.full(strip.n_segments, 10.0), [split_segment_cells(strip)])
    same = update_snapshot(snapshot)
    assert all(t1 is t2 for t1, t2 in zip(same.maps[0].index.tables, snapshot.maps[0].index.tables))
    faster = update_snapshot(
        snapshot, esm_speeds_mps=np.full(strip.n_segments, 20.0), esm_revision=2
    )
    assert (
        route(faster, 0, 3, 55.0).trip_duration_s == pytest.approx(15.0)
        and faster.esm_revision == 2
    )
    with pytest.raises(ValueError):
        build_snapshot(
            strip, snapshot.esm_speeds_mps, [split_segment_cells(strip)] * 2
        )  # same gamma twice


def test_maps_without_usable_cells():
    network = manhattan_grid(avenues=3, streets=3)
    esm = np.full(network.n_segments, 10.0)
    for cells in (
        cell_map(),
        disc_cell_map(network, [(1e6, 1e6)], 10.0),
    ):  # no cells; one empty cell
        snapshot = update_snapshot(build_snapshot(network, esm, [cells]), esm_speeds_mps=2 * esm)
        for algorithm in ALGORITHMS:
            result = route(snapshot, 0, 8, 55.0, algorithm, allow_gamma_relaxation=True)
            assert result.status == (
                RouteStatus.NO_ROUTE if algorithm.startswith("two_layer") else RouteStatus.OK
            )
            assert result.status == RouteStatus.NO_ROUTE or result.covered_fraction == 0.0


def test_no_route_says_which_end_lies_in_no_cell(grid_snapshot):
    """A CC NO_ROUTE names the end outside every cell of the map (with Remark 1: the lowest one
    tried); the baselines never add it; a query whose ends both lie in cells does not get it."""
    s, g = ends(grid_snapshot)
    layered = {m.gamma_mbps: m.layered for m in grid_snapshot.maps}
    outside, other = [
        ri
        for ri in range(grid_snapshot.network.n_intersections)
        if not len(layered[40.0].cells_at(ri)[0]) and not len(layered[40.0].arrivals_at(ri)[0])
    ][:2]
    for algorithm in ("two_layer", "two_layer_paper"):
        for relax in (False, True):
            from_outside = route(
                grid_snapshot, outside, g, 55.0, algorithm, allow_gamma_relaxation=relax
            )
            assert from_outside.status == RouteStatus.NO_ROUTE
            assert from_outside.message.endswith("; start is in no γ-rate cell"), (
                from_outside.message
            )
            to_outside = route(
                grid_snapshot, s, outside, 55.0, algorithm, allow_gamma_relaxation=relax
            )
            assert to_outside.message.endswith("; goal is in no γ-rate cell"), to_outside.message
        both = route(grid_snapshot, outside, other, 40.0, algorithm)
        assert both.message.endswith("; start is in no γ-rate cell; goal is in no γ-rate cell"), (
            both.message
        )
    across = route(grid_snapshot, s, g, 70.0)  # both ends in 70 Mbit/s cells that do not connect
    assert across.status == RouteStatus.NO_ROUTE and "no γ-rate cell" not in across.message
    assert (
        "no γ-rate cell" not in route(grid_snapshot, outside, g, 55.0, "greedy_cc", seed=1).message
    )


def test_planning_time_counts_from_started_s(grid_snapshot):
    """A service passes when it got the request: the answer's planning time includes the wait
    before route() (here 100 s ago), answered or refused; the route is the same."""
    s, g = ends(grid_snapshot)
    plain = route(grid_snapshot, s, g, 40.0)
    for gamma, status in ((40.0, RouteStatus.OK), (-1.0, RouteStatus.INVALID_GAMMA)):
        result = route(grid_snapshot, s, g, gamma, started_s=time.perf_counter() - 100.0)
        assert result.status == status and result.planning_time_s >= 100.0
    again = route(grid_snapshot, s, g, 40.0, started_s=time.perf_counter() - 100.0)
    assert again.segment_ids == plain.segment_ids and again.trip_duration_s == plain.trip_duration_s
