"""Best effort where full coverage is impossible (docs/cells.md), against independent oracles:

- the best-effort route against networkx on the turn-expanded line graph weighted by
  uncovered_us * BIG + time_us (Python ints: lexicographic and exact), the uncovered length of
  each segment read from the radio model's covered bins (not the cells), on the Manhattan grid
  at 70 Mbit/s, the packaged city and SUMO's DRT with 30 % of its moves removed;
- the Pareto front against every simple route of small restricted grids with random coverage
  (brute force): it is exactly the front (its non-convex dents included), a bounded search
  keeps an exact part of it, and k routes of it are the k that dominate the largest area
  (hypervolume, against every subset);
- the facade's request handling: OK answers unchanged, UNREACHABLE kept, k of 0, 17, 10^6.
"""

import dataclasses
import itertools

import networkx as nx
import numpy as np
import pytest
from test_routing_turns import restricted, same_time, sumo_file

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.model_cells import model_covered_bins
from ccav_core.cells.types import CellMap, GammaCell, SegmentCoverage
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.model.scenario import load_scenario
from ccav_core.offline import model_snapshot
from ccav_core.routing.baselines import RoadGraph, cruise_route
from ccav_core.routing.batch import columns_of
from ccav_core.routing.best_effort import (
    MAX_PARETO_ROUTES,
    MICROSECONDS_PER_S,
    UncoveredRoad,
    pareto_front,
    pareto_paths,
    representative_points,
    supported_points,
)
from ccav_core.routing.facade import RouteStatus, build_snapshot, route, route_many

BIG = 10**15  # more microseconds than any trip lasts: uncovered first, then time


def micro(seconds: np.ndarray) -> list[int]:
    return np.rint(seconds * MICROSECONDS_PER_S).astype(np.int64).tolist()


def oracle_costs(network, esm, uncovered_length_m) -> tuple[list[int], list[int]]:
    """Per segment (time_us, uncovered_us), the search's cost model."""
    return micro(network.segment_length_m / esm), micro(uncovered_length_m / esm)


def line_graph(network, esm, time_us, uncovered_us, start: int) -> nx.DiGraph:
    """Turn-expanded line graph from RI ``start`` (terminals "start", ("goal", ri)), weight
    ``lex`` = uncovered_us * BIG + time_us of the segment entered."""
    drivable = esm > 0
    graph = nx.DiGraph()

    def enter(tail, s: int) -> None:
        graph.add_edge(tail, s, lex=uncovered_us[s] * BIG + time_us[s])

    for s in np.flatnonzero((network.segment_from == start) & drivable).tolist():
        enter("start", s)
    for e, f in zip(*(m.tolist() for m in network.allowed_moves())):
        if drivable[e] and drivable[f]:
            enter(e, f)
    for s in np.flatnonzero(drivable).tolist():
        graph.add_edge(s, ("goal", int(network.segment_to[s])), lex=0)
    return graph


@pytest.fixture(
    scope="module",
    params=[("manhattan", 70.0, None), ("city", 70.0, None), ("DRT", 70.0, 0.7)],
    ids=lambda p: p[0],
)
def case(request, tmp_path_factory):
    name, gamma, keep = request.param
    if name == "DRT":
        scenario_file = tmp_path_factory.mktemp("best_effort") / "scenario.yaml"
        scenario_file.write_text(
            f"network: {{kind: sumo, path: '{sumo_file('tools/game/DRT/osm.net.xml')}'}}\n"
            "base_stations: {count: 9}\nesm: {kind: random}\n"
        )
        scenario = load_scenario(str(scenario_file))
    else:
        scenario = load_scenario(name)
    if keep is not None:
        network = restricted(scenario.network, np.random.default_rng(3), keep=keep, keep_u_turn=0.2)
        scenario = dataclasses.replace(scenario, network=network)
    gamma = gamma or scenario.gamma_mbps
    layout = BinLayout(scenario.network, scenario.bin_length_m)
    covered = model_covered_bins(
        layout, scenario.radio_model(), scenario.esm_speeds_mps, gamma, scenario.epsilon
    ).any(axis=1)
    uncovered_m = np.bincount(
        layout.bin_segment,
        weights=(layout.bin_end_m - layout.bin_start_m) * ~covered,
        minlength=scenario.network.n_segments,
    )
    costs = oracle_costs(scenario.network, scenario.esm_speeds_mps, uncovered_m)
    return scenario, gamma, model_snapshot(scenario, [gamma]), costs


def cost_of(segment_ids, costs) -> tuple[int, int]:
    time_us, uncovered_us = costs
    return sum(time_us[s] for s in segment_ids), sum(uncovered_us[s] for s in segment_ids)


def test_best_effort_is_the_lexicographic_optimum_of_the_oracle(case):
    scenario, gamma, snapshot, costs = case
    network, esm = scenario.network, scenario.esm_speeds_mps
    rng = np.random.default_rng(5)
    counts = {"best effort": 0, "ok": 0}
    uncovered_seconds = []
    for start in rng.choice(network.n_intersections, size=8, replace=False).tolist():
        graph = line_graph(network, esm, *costs, start)
        lex = nx.single_source_dijkstra_path_length(graph, "start", weight="lex")
        goals = rng.choice(network.n_intersections, size=25).tolist()
        for goal in sorted(set(goals) - {start}):
            plain = route(snapshot, start, goal, gamma)
            answer = route(snapshot, start, goal, gamma, best_effort=True)
            if ("goal", goal) not in lex:
                assert answer.status is plain.status is RouteStatus.UNREACHABLE
                assert not answer.segment_ids
                continue
            optimum = divmod(lex[("goal", goal)], BIG)  # (uncovered_us, time_us)
            time_us, uncovered_us = cost_of(answer.segment_ids, costs)
            assert network.forbidden_moves(list(answer.segment_ids)) == 0
            assert answer.intersection_ids[0] == start and answer.intersection_ids[-1] == goal
            assert (uncovered_us, time_us) == optimum, (start, goal)
            if plain.status is RouteStatus.OK:
                counts["ok"] += 1
                assert optimum[0] == 0
                assert answer == dataclasses.replace(plain, planning_time_s=answer.planning_time_s)
                assert answer.uncovered_s == 0 and answer.uncovered_stretches == ()
                continue
            counts["best effort"] += 1
            assert plain.status is RouteStatus.NO_ROUTE and optimum[0] > 0
            assert answer.status is RouteStatus.BEST_EFFORT
            stretches = answer.uncovered_stretches
            assert stretches and all(s.segment_id in answer.segment_ids for s in stretches)
            assert all(0 <= s.start_m < s.end_m <= network.segment_length_m[s.segment_id]
                       for s in stretches)  # fmt: skip
            assert answer.uncovered_s == pytest.approx(sum(s.duration_s for s in stretches))
            assert answer.uncovered_s == pytest.approx(optimum[0] / MICROSECONDS_PER_S, abs=1e-5)
            assert answer.covered_fraction == pytest.approx(
                1 - answer.uncovered_s / answer.trip_duration_s
            )
            uncovered_seconds.append(answer.uncovered_s)
    assert counts["best effort"] >= 3 and counts["ok"] >= 3, counts


def test_pareto_front_ends_are_the_fastest_and_the_best_effort_route(case):
    scenario, gamma, snapshot, costs = case
    network = scenario.network
    rng = np.random.default_rng(7)
    checked = 0
    for _ in range(400):
        if checked == 10:
            break
        start, goal = rng.choice(network.n_intersections, size=2, replace=False).tolist()
        answer = route(snapshot, start, goal, gamma, best_effort=True, pareto_routes=8)
        if answer.status is not RouteStatus.BEST_EFFORT:
            continue
        checked += 1
        front = answer.pareto_front
        assert 1 <= len(front) <= 8
        points = [cost_of(r.segment_ids, costs) for r in front]
        assert all(a[0] < b[0] and a[1] > b[1] for a, b in itertools.pairwise(points))
        fastest = cruise_route(RoadGraph(network, snapshot.esm_speeds_mps), start, goal)
        fastest_s = float(
            np.sum(network.segment_length_m[fastest] / snapshot.esm_speeds_mps[fastest])
        )
        assert same_time(front[0].trip_duration_s, fastest_s)  # the front is on cruise times
        assert front[-1].segment_ids == answer.segment_ids
        assert all(r.status is RouteStatus.BEST_EFFORT for r in front)  # no covered route
        assert all(network.forbidden_moves(list(r.segment_ids)) == 0 for r in front)
    assert checked >= 3


def random_coverage(network, rng) -> CellMap:
    """A cell map whose one cell covers a random run of each segment (some whole, some none)."""
    length = network.segment_length_m
    runs, full = [], set()
    for s in range(network.n_segments):
        kind = rng.integers(4)
        if kind == 0:
            full.add(s)
        elif kind < 3:
            a, b = sorted(rng.uniform(0, length[s], size=2).tolist())
            runs.append(SegmentCoverage(s, a, b))
    cell = GammaCell(0, (0.0, 0.0), 1.0, 0.1, frozenset(), tuple(runs), frozenset(full), ())
    return CellMap(1.0, 0.1, (cell,), 0, 0)


def brute_force(seed: int):
    """A small restricted grid with random coverage, and the costs of every simple route from
    its first RI to its last, with their Pareto front (brute force)."""
    rng = np.random.default_rng(seed)
    base = manhattan_grid(avenues=3, streets=3, block_length_m=80.0, block_width_m=100.0)
    network = restricted(base, rng, keep=0.85 if seed % 2 else 1.0, keep_u_turn=0.3 * (seed % 2))
    cells = random_coverage(network, rng)
    covered_m = (
        network.segment_length_m - UncoveredRoad(network, np.ones(1), cells).uncovered_length_m
    )
    # Covered roads slow, uncovered ones fast: the two criteria conflict.
    esm = 20.0 - 14.0 * covered_m / network.segment_length_m + rng.uniform(0, 2, network.n_segments)
    road = UncoveredRoad(network, esm, cells)
    costs = oracle_costs(network, esm, road.uncovered_length_m)
    start, goal = 0, network.n_intersections - 1
    graph = line_graph(network, esm, *costs, start)
    every = [
        cost_of(path[1:-1], costs)
        for path in nx.all_simple_paths(graph, "start", ("goal", goal))
        if isinstance(path[-2], int)
    ]
    front, least_uncovered = set(), None  # scan by time, then uncovered: strict new minima
    for p in sorted(set(every)):
        if least_uncovered is None or p[1] < least_uncovered:
            front.add(p)
            least_uncovered = p[1]
    return network, road, costs, start, goal, every, front


SEEDS = range(16)


def area(points) -> int:
    """The area these front points (by duration) dominate up to (slowest, most uncovered)."""
    points = sorted(points)
    top = points[0][1]
    return sum((b[0] - a[0]) * (top - a[1]) for a, b in itertools.pairwise(points))


def subsets_with_ends(points, k: int):
    """Every choice of min(k, n) of the points that keeps both ends (brute force)."""
    if len(points) <= k:
        return [points]
    inner = itertools.combinations(points[1:-1], k - 2)
    return [(points[0], *middle, points[-1]) for middle in inner]


def test_k_of_a_front_are_those_that_cover_the_most_of_the_trade_off():
    knee = ((0, 10), (1, 9), (2, 1), (10, 0))
    assert representative_points(knee, 3) == [0, 2, 3]  # the knee, not the near neighbour
    assert representative_points(knee, 4) == [0, 1, 2, 3] == representative_points(knee, 16)
    rng = np.random.default_rng(11)
    for _ in range(200):
        n, k = int(rng.integers(3, 11)), int(rng.integers(2, 8))
        time_us = np.cumsum(rng.integers(1, 1_000_000, n)).tolist()
        uncovered_us = np.cumsum(rng.integers(1, 1_000_000, n))[::-1].tolist()
        points = tuple(zip(time_us, uncovered_us))
        chosen = [points[i] for i in representative_points(points, k)]
        assert chosen[0] == points[0] and chosen[-1] == points[-1] and chosen == sorted(chosen)
        assert area(chosen) == max(area(c) for c in subsets_with_ends(points, k))


def test_the_random_fronts_have_points_the_convex_hull_misses():
    """The exactness test below means something: some fronts have non-convex dents."""
    assert (
        sum(
            len(front - set(supported_points(tuple(front))))
            for *_, front in map(brute_force, SEEDS)
        )
        > 0
    )


@pytest.mark.parametrize("seed", SEEDS)
def test_pareto_front_against_every_simple_route(seed):
    network, road, costs, start, goal, every, front = brute_force(seed)
    if not every:
        assert pareto_paths(road, start, goal, 4) == ()
        assert pareto_front(road, start, goal).points == ()
        return
    exact = pareto_front(road, start, goal)
    assert exact.complete and list(exact.points) == sorted(front)  # the whole front, dents too
    assert [cost_of(r, costs) for r in exact.segments] == list(exact.points)
    budget = pareto_front(road, start, goal, max_labels=3)  # a bounded search: exact points
    assert set(budget.points) <= front and budget.points[-1] == exact.points[-1]
    for k in (1, 2, 3, MAX_PARETO_ROUTES):
        paths = pareto_paths(road, start, goal, k)
        points = [cost_of(p.segment_ids, costs) for p in paths]
        assert 1 <= len(points) <= k and len(set(points)) == len(points)
        assert set(points) <= front  # no route returned is dominated by any route
        assert points[-1] == min(every, key=lambda p: (p[1], p[0]))  # least uncovered
        if k > 1:
            assert points[0] == min(every)  # fastest, then least uncovered
            assert area(points) == max(  # the k covering the most of the trade-off
                area(chosen) for chosen in subsets_with_ends(exact.points, k)
            )
        for p in paths:
            assert network.forbidden_moves(list(p.segment_ids)) == 0


def test_requests_for_a_pareto_front_are_bounded_and_typed(case):
    scenario, gamma, snapshot, _ = case
    ok = route(snapshot, 0, 1, gamma)
    assert route(snapshot, 0, 1, gamma, pareto_routes=0).pareto_front == ()
    for k in (MAX_PARETO_ROUTES + 1, 10**6, 2**32 - 1, -1, True, 2.5):
        refused = route(snapshot, 0, 1, gamma, pareto_routes=k)
        assert refused.status is RouteStatus.INVALID_PARETO_ROUTES, k
        assert "pareto_routes" in refused.message and not refused.segment_ids
        assert refused.planning_time_s < 0.5
    same = route(snapshot, 3, 3, gamma, best_effort=True, pareto_routes=4)
    assert same.status is RouteStatus.OK and len(same.pareto_front) == 1
    assert same.pareto_front[0].segment_ids == () and same.pareto_front[0].trip_duration_s == 0
    assert ok.status in (RouteStatus.OK, RouteStatus.NO_ROUTE, RouteStatus.UNREACHABLE)


def test_unreachable_stays_unreachable_with_best_effort():
    scenario = load_scenario("city")
    network, esm = scenario.network, scenario.esm_speeds_mps.copy()
    cut = 5  # every segment into RI 5 undrivable
    esm[network.segment_to == cut] = 0.0
    cells = model_snapshot(scenario, [scenario.gamma_mbps]).maps[0].cell_map
    snapshot = build_snapshot(network, esm, [cells])
    for start in range(0, network.n_intersections, 17):
        if start == cut:
            continue
        answer = route(snapshot, start, cut, scenario.gamma_mbps, best_effort=True, pareto_routes=3)
        assert answer.status is RouteStatus.UNREACHABLE, answer.message
        assert answer.segment_ids == () and answer.pareto_front == ()


def test_route_many_answers_best_effort_queries_as_route(case):
    scenario, gamma, snapshot, _ = case
    rng = np.random.default_rng(9)
    pairs = rng.integers(scenario.network.n_intersections, size=(40, 2)).tolist()
    queries = [(s, g, gamma, "", False, 0, 0, True, 0) for s, g in pairs]
    many = route_many(snapshot, queries).results()
    one = [route(snapshot, *q[:7], None, *q[7:]) for q in queries]
    strip = dict(planning_time_s=0.0, pareto_front=())
    assert [repr(dataclasses.replace(r, **strip)) for r in many] == [
        repr(dataclasses.replace(r, **strip)) for r in one
    ]  # repr: NaN fields compare equal
    assert columns_of(one).results()[0].uncovered_stretches == one[0].uncovered_stretches
    assert any(r.status is RouteStatus.BEST_EFFORT for r in many)
