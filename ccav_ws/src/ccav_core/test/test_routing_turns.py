"""Turn restrictions: every router uses allowed moves only and stays exact on the turn-aware
graph (random restricted grids, a hand-built handover at a restricted RI, OSM-imported SUMO
networks with the radio model's cells)."""

import dataclasses
from pathlib import Path

import networkx as nx
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_routing_helpers import cell_map, draw_disc_case, make_cell, walk_is_cc_feasible

from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.roadnet import RoadNetwork, manhattan_grid
from ccav_core.routing.baselines import RoadGraph, cruise_route
from ccav_core.routing.facade import RouteStatus, build_snapshot, route
from ccav_core.routing.move_cost import driven_duration_s
from ccav_core.routing.oracle import oracle_graph, oracle_route
from ccav_core.routing.registry import ALGORITHMS

REL = 1e-9


def same_time(a: float, b: float) -> bool:
    return abs(a - b) <= REL * max(1.0, abs(a), abs(b))


def line_graph_time(network: RoadNetwork, esm: np.ndarray, start: int, goal: int) -> float:
    """Reference: fastest trip on the segment line graph (networkx), inf when none."""
    graph = nx.DiGraph()
    time_s = network.segment_length_m / esm
    for t in np.flatnonzero(network.segment_from == start).tolist():
        graph.add_edge("start", t, weight=time_s[t])
    for s, t in zip(*(a.tolist() for a in network.allowed_moves())):
        graph.add_edge(s, t, weight=time_s[t])
    if "start" not in graph:
        return np.inf
    reached = nx.single_source_dijkstra_path_length(graph, "start")
    return min(
        (d for s, d in reached.items() if s != "start" and network.segment_to[s] == goal),
        default=np.inf,
    )


def restricted(
    network: RoadNetwork, rng: np.random.Generator, keep: float, keep_u_turn: float
) -> RoadNetwork:
    """The network with a random subset of its moves allowed."""
    a, b = network.allowed_moves()
    u_turn = network.segment_from[a] == network.segment_to[b]
    chosen = rng.random(len(a)) < np.where(u_turn, keep_u_turn, keep)
    return dataclasses.replace(network, move_from_segment=a[chosen], move_to_segment=b[chosen])


def check_every_algorithm(snapshot, start: int, goal: int, gamma: float) -> dict:
    """Answers of all algorithms; asserts each route uses allowed moves and is consistent."""
    network = snapshot.network
    answers = {}
    for algorithm in ALGORITHMS:
        answer = route(snapshot, start, goal, gamma, algorithm, seed=start)
        if answer.status is RouteStatus.OK:
            seg = list(answer.segment_ids)
            assert network.forbidden_moves(seg) == 0, algorithm
            assert answer.intersection_ids == (start, *network.segment_to[seg].tolist()), algorithm
            assert answer.intersection_ids[-1] == goal
        answers[algorithm] = answer
    return answers


def assert_shortest_time_turn_exact(
    network: RoadNetwork, esm: np.ndarray, start: int, goal: int, answer, reference_s: float
) -> None:
    """Shortest Time's cruise-time candidate is the line graph's optimum (``reference_s``) and
    its answer is no slower than that candidate as driven (Remark 3's profile)."""
    cruise = cruise_route(RoadGraph(network, esm), start, goal)
    assert same_time(float(np.sum(network.segment_length_m[cruise] / esm[cruise])), reference_s)
    driven_s = driven_duration_s(network, answer.segment_ids, esm)
    assert driven_s <= driven_duration_s(network, cruise, esm) * (1 + REL)


@st.composite
def restricted_cases(draw):
    base = manhattan_grid(
        avenues=draw(st.integers(2, 4)),
        streets=draw(st.integers(2, 4)),
        block_length_m=draw(st.sampled_from([60.0, 100.0])),
        block_width_m=100.0,
        two_way=draw(st.booleans()),
    )
    network = restricted(
        base,
        np.random.default_rng(draw(st.integers(0, 2**31))),
        keep=draw(st.sampled_from([0.5, 0.8, 1.0])),
        keep_u_turn=draw(st.sampled_from([0.0, 0.3])),
    )
    return draw_disc_case(draw, network, max_bs=5, max_queries=6)


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(restricted_cases())
def test_restricted_grids_two_layer_equals_the_turn_aware_oracle(case):
    network, cells, esm, queries = case
    snapshot = build_snapshot(network, esm, [cells])
    layered = snapshot.maps[0].layered
    graph = oracle_graph(layered)
    for start, goal in queries:
        answers = check_every_algorithm(snapshot, start, goal, 55.0)
        if start == goal:
            continue
        fast, paper, free = (
            answers["two_layer"],
            answers["two_layer_paper"],
            answers["shortest_time"],
        )
        reference = line_graph_time(network, esm, start, goal)
        assert (free.status is RouteStatus.OK) == np.isfinite(reference)
        if np.isfinite(reference):
            assert_shortest_time_turn_exact(network, esm, start, goal, free, reference)
        else:
            assert all(a.status is RouteStatus.UNREACHABLE for a in answers.values())
        best = oracle_route(graph, layered, start, goal)
        assert (fast.status is RouteStatus.OK) == (best is not None)
        if best is None:
            assert paper.status is not RouteStatus.OK
            continue
        assert network.forbidden_moves(best.segment_ids) == 0
        assert same_time(fast.trip_duration_s, best.trip_duration_s)
        assert fast.trip_duration_s >= reference * (1 - REL)  # no faster than the free optimum
        assert walk_is_cc_feasible(network, cells, fast.intersection_ids, fast.segment_ids)
        if not paper.enumeration_truncated and len(set(fast.cell_sequence)) == len(
            fast.cell_sequence
        ):
            assert paper.status is RouteStatus.OK and same_time(
                paper.trip_duration_s, fast.trip_duration_s
            )
        elif paper.status is RouteStatus.OK:
            assert paper.trip_duration_s >= fast.trip_duration_s * (1 - REL)


def test_one_cell_covering_everything_gives_the_line_graph_optimum():
    """Independent check of the turn-expanded cell graphs: with one cell over the whole map the
    CC optimum is the fastest trip on the segment line graph."""
    rng = np.random.default_rng(4)
    network = restricted(
        manhattan_grid(avenues=5, streets=5, block_length_m=100.0, block_width_m=80.0),
        rng,
        keep=0.7,
        keep_u_turn=0.0,
    )
    esm = rng.choice([10.0, 20.0, 30.0], network.n_segments)
    snapshot = build_snapshot(network, esm, [disc_cell_map(network, [(200.0, 160.0)], [10_000.0])])
    checked = 0
    for start, goal in rng.integers(0, network.n_intersections, size=(80, 2)).tolist():
        if start == goal:
            continue
        reference = line_graph_time(network, esm, start, goal)
        answers = check_every_algorithm(snapshot, start, goal, 55.0)
        for algorithm in ("two_layer", "two_layer_paper", "shortest_time"):
            answer = answers[algorithm]
            assert (answer.status is RouteStatus.OK) == np.isfinite(reference), algorithm
            if not np.isfinite(reference):
                continue
            if algorithm == "shortest_time":
                assert_shortest_time_turn_exact(network, esm, start, goal, answer, reference)
            else:
                assert same_time(answer.trip_duration_s, reference), algorithm
            checked += 1
    assert checked > 100


# A handover RI with a forbidden left turn: RI 0 -> 1 lies in cell A, the rest in cell B, both
# share RI 1. From 0 the direct 0 -> 1 -> 2 (200 m) is forbidden at 1; the legal route goes
# 0 -> 1 -> 3 -> 4 -> 2 (400 m).
#
#      2 <--- 4
#      ^      ^
#  0 -> 1 ---> 3
TINY_XY = [(0.0, 0.0), (100.0, 0.0), (100.0, 100.0), (200.0, 0.0), (200.0, 100.0)]
TINY_PAIRS = [(0, 1), (1, 2), (1, 3), (3, 4), (4, 2)]


def tiny_network(moves) -> RoadNetwork:
    xy = np.array(TINY_XY)
    pairs = np.array(TINY_PAIRS)
    m = len(pairs)
    move = np.array(moves, dtype=np.int64).reshape(-1, 2)
    return RoadNetwork(
        intersection_xy_m=xy,
        segment_from=pairs[:, 0],
        segment_to=pairs[:, 1],
        segment_length_m=np.hypot(*(xy[pairs[:, 1]] - xy[pairs[:, 0]]).T),
        segment_lanes=np.ones(m, np.int32),
        segment_speed_limit_mps=np.full(m, 20.0),
        segment_reverse=np.full(m, -1),
        shape_xy_m=np.stack([xy[pairs[:, 0]], xy[pairs[:, 1]]], axis=1).reshape(-1, 2),
        shape_offsets=np.arange(0, 2 * m + 1, 2),
        move_from_segment=move[:, 0],
        move_to_segment=move[:, 1],
    )


def tiny_snapshot(network: RoadNetwork):
    a = make_cell(network, 0, {0, 1}, [(0, 1)], cores=[(1, 1)])
    b = make_cell(network, 1, {1, 2, 3, 4}, [(1, 2), (1, 3), (3, 4), (4, 2)], cores=[(0, 1)])
    return build_snapshot(network, np.full(network.n_segments, 10.0), [cell_map(a, b)])


def test_forbidden_turn_at_a_handover_ri():
    unrestricted = tiny_snapshot(tiny_network([(0, 1), (0, 2), (2, 3), (3, 4)]))
    for algorithm in ("two_layer", "two_layer_paper", "shortest_time"):
        assert route(unrestricted, 0, 2, 55.0, algorithm).segment_ids == (
            0,
            1,
        )  # the left turn is allowed
    network = tiny_network([(0, 2), (2, 3), (3, 4)])  # 0 -> 1 -> 2 forbidden
    assert network.turn_states.n_states == network.n_intersections + 1  # arriving on RS 0 at RI 1
    snapshot = tiny_snapshot(network)
    layered = snapshot.maps[0].layered
    best = oracle_route(oracle_graph(layered), layered, 0, 2)
    assert best.segment_ids == (0, 2, 3, 4) and best.trip_duration_s == pytest.approx(40.0)
    answers = check_every_algorithm(snapshot, 0, 2, 55.0)
    for algorithm in ALGORITHMS:
        assert answers[algorithm].segment_ids == (0, 2, 3, 4), algorithm
    assert answers["two_layer"].cell_sequence == (0, 1)
    # Starting at the handover RI itself, every move is open: the short way.
    assert route(snapshot, 1, 2, 55.0).segment_ids == (1,)


def test_unreachable_because_of_a_forbidden_turn():
    snapshot = tiny_snapshot(tiny_network([(0, 2), (2, 3)]))  # 3 -> 4 -> 2 closed too
    for algorithm in ALGORITHMS:
        answer = route(snapshot, 0, 2, 55.0, algorithm)
        assert answer.status is RouteStatus.UNREACHABLE, algorithm
    assert route(snapshot, 0, 4, 55.0).status is RouteStatus.OK
    label, sizes = snapshot.network.strong_components()
    assert (label == -1).all() and len(sizes) == 0  # no cycle: no two RIs reach each other


def test_strong_components_of_a_grid_and_of_a_restricted_grid():
    grid = manhattan_grid(avenues=4, streets=3)
    label, sizes = grid.strong_components()
    assert (label == 0).all() and sizes.tolist() == [12]
    rng = np.random.default_rng(2)
    network = restricted(manhattan_grid(avenues=5, streets=4), rng, keep=0.6, keep_u_turn=0.0)
    esm = np.full(network.n_segments, 10.0)
    label, sizes = network.strong_components()
    assert (np.diff(sizes) <= 0).all() and sizes.sum() == (label >= 0).sum()
    for a, b in rng.integers(0, network.n_intersections, size=(200, 2)).tolist():
        both = np.isfinite(line_graph_time(network, esm, a, b)) and np.isfinite(
            line_graph_time(network, esm, b, a)
        )
        if label[a] >= 0 and label[a] == label[b] and a != b:
            assert both


def test_allowed_moves_without_restrictions_are_every_pair():
    grid = manhattan_grid(avenues=3, streets=2)
    a, b = grid.allowed_moves()
    assert (grid.segment_to[a] == grid.segment_from[b]).all()
    expected = sum(
        int((grid.segment_from == grid.segment_to[s]).sum()) for s in range(grid.n_segments)
    )
    assert len(a) == expected and len(set(zip(a.tolist(), b.tolist()))) == expected
    assert not grid.has_move_restrictions and grid.turn_states.n_states == grid.n_intersections
    assert grid.forbidden_moves([0, 1]) == 0  # a U-turn is allowed on the grid


def test_invalid_moves_are_rejected():
    with pytest.raises(ValueError, match="move_to_segment"):
        tiny_network([(0, 3)])  # RS 0 ends at RI 1, RS 3 starts at RI 3
    with pytest.raises(ValueError, match="move_from_segment"):
        tiny_network([(0, 9)])


# ---------------------------------------------------------------- OSM-imported SUMO networks
# OSM imports shipped with SUMO (their own connections), and DRT with a random 30 % of its moves
# and 80 % of its U-turns removed as well (real geometry, many restricted handover RIs).
SUMO_NETS = (
    ("city", None),  # the packaged OSM city (ccav_core/scenarios/city.net.xml)
    ("tools/game/DRT/osm.net.xml", None),
    ("tools/game/bs3d/bs.net.xml", None),
    ("tools/game/A10KW/osm.net.xml", None),
    ("tools/game/fokr_bs_demo/fokr_bs.net.xml.gz", None),
    ("tools/game/DRT/osm.net.xml", 0.7),
)


def sumo_file(relative: str) -> Path:
    if relative == "city":
        return Path(__file__).resolve().parents[1] / "ccav_core" / "scenarios" / "city.net.xml"
    sumo = pytest.importorskip("sumo")
    path = Path(sumo.SUMO_HOME) / relative
    if not path.is_file():
        pytest.skip(f"{relative} is not in this SUMO package")
    return path


@pytest.fixture(
    scope="module",
    params=SUMO_NETS,
    ids=lambda p: f"{Path(p[0]).parent.name or p[0]}-{p[1] or 'file'}",
)
def sumo_snapshot(request, tmp_path_factory):
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_snapshot

    relative, keep = request.param
    scenario_file = tmp_path_factory.mktemp("turns") / "scenario.yaml"
    scenario_file.write_text(
        f"network: {{kind: sumo, path: '{sumo_file(relative)}'}}\n"
        "base_stations: {count: 9}\nesm: {kind: random}\n"
    )
    scenario = load_scenario(str(scenario_file))
    assert scenario.network.has_move_restrictions
    if keep is not None:
        network = restricted(scenario.network, np.random.default_rng(3), keep=keep, keep_u_turn=0.2)
        assert network.turn_states.n_states > 1.5 * network.n_intersections
        scenario = dataclasses.replace(scenario, network=network)
    return model_snapshot(scenario, [40.0, 55.0])


@pytest.mark.slow
def test_sumo_nets_every_route_is_legal_and_two_layer_is_the_oracle(sumo_snapshot):
    network = sumo_snapshot.network
    rng = np.random.default_rng(9)
    outcomes = {"OK": 0, "NO_ROUTE": 0, "UNREACHABLE": 0}
    for prepared in sumo_snapshot.maps:
        layered, gamma = prepared.layered, prepared.gamma_mbps
        graph = oracle_graph(layered)
        covered = np.unique(
            np.concatenate(
                [np.fromiter(c.intersections, np.int64) for c in prepared.cell_map.cells]
            )
        )
        largest = covered[network.strong_components()[0][covered] == 0]  # reachable both ways
        pairs = np.concatenate(
            [rng.choice(largest, size=(35, 2)), rng.choice(covered, size=(15, 2))]
        )
        for start, goal in pairs.tolist():
            answers = check_every_algorithm(sumo_snapshot, start, goal, gamma)
            if start == goal:
                continue
            fast, paper = answers["two_layer"], answers["two_layer_paper"]
            best = oracle_route(graph, layered, start, goal)
            outcomes[fast.status.name] += 1
            reachable = answers["shortest_time"].status is RouteStatus.OK
            assert reachable == np.isfinite(
                line_graph_time(network, prepared.layered.esm_speeds_mps, start, goal)
            )
            if best is None:
                assert fast.status is (
                    RouteStatus.NO_ROUTE if reachable else RouteStatus.UNREACHABLE
                )
                assert paper.status is fast.status
                continue
            assert fast.status is RouteStatus.OK and same_time(
                fast.trip_duration_s, best.trip_duration_s
            )
            assert walk_is_cc_feasible(
                network, prepared.cell_map, fast.intersection_ids, fast.segment_ids
            )
            if not paper.enumeration_truncated and len(set(fast.cell_sequence)) == len(
                fast.cell_sequence
            ):
                assert paper.status is RouteStatus.OK and same_time(
                    paper.trip_duration_s, fast.trip_duration_s
                )
            elif paper.status is RouteStatus.OK:
                assert paper.trip_duration_s >= fast.trip_duration_s * (1 - REL)
    assert outcomes["OK"] >= 10 and outcomes["NO_ROUTE"] >= 1, outcomes


def test_export_connections_are_the_moves_batch_routes_use(tmp_path):
    import json

    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import answer_batch, export_document, model_cell_maps

    scenario_file = tmp_path / "scenario.yaml"
    scenario_file.write_text(
        f"network: {{kind: sumo, path: '{sumo_file('tools/game/fokr_bs_demo/fokr_bs.net.xml.gz')}'}}\n"
        "base_stations: {count: 6}\n"
    )
    scenario = load_scenario(str(scenario_file))
    (cells,) = model_cell_maps(scenario, [40.0])
    document = json.loads(json.dumps(export_document(scenario, cells)))
    connections = {tuple(pair) for pair in document["connections"]}
    network = scenario.network
    assert connections == set(
        zip(network.move_from_segment.tolist(), network.move_to_segment.tolist())
    )
    every_pair = dataclasses.replace(
        network, move_from_segment=None, move_to_segment=None
    ).allowed_moves()
    assert connections < set(zip(*(a.tolist() for a in every_pair)))  # some turns are forbidden
    component = network.largest_component.tolist()
    queries = [
        json.dumps({"start": a, "goal": b, "gamma_mbps": 40.0, "algorithm": algorithm, "seed": a})
        for a in component[:6]
        for b in component[-6:]
        for algorithm in ALGORITHMS
    ]
    routes = 0
    for answer in answer_batch(scenario, queries):
        segments = answer["segments"]
        routes += answer["status"] == "OK" and len(segments) > 1
        assert all(pair in connections for pair in zip(segments, segments[1:]))
    assert routes > 50


def test_experiment_pairs_lie_in_the_largest_component(tmp_path):
    from ccav_core.experiments.trial_plan import random_trial
    from ccav_core.model.scenario import load_scenario

    scenario_file = tmp_path / "scenario.yaml"
    scenario_file.write_text(
        f"network: {{kind: sumo, path: '{sumo_file('tools/game/A10KW/osm.net.xml')}'}}\n"
    )
    network = load_scenario(str(scenario_file)).network
    largest = set(network.largest_component.tolist())
    assert len(largest) < network.n_intersections  # the net has several components
    esm = np.full(network.n_segments, 10.0)
    for trial in range(40):
        t = random_trial(network, (10.0, 20.0, 30.0), 2020, trial)
        assert {t.start, t.goal} <= largest and t.start != t.goal
        assert np.isfinite(line_graph_time(network, esm, t.start, t.goal))


CITY_RECIPE_NETS = {  # net: least share of the pairs where Greedy w/o CC leaves the cells on
    # which Greedy s.t. CC drives another route (coverage cells; seed 5, 80 pairs)
    "tools/game/DRT/osm.net.xml": 0.7,  # measured 26 of 33 (79 %)
    "tools/game/bs3d/bs.net.xml": 0.7,  # measured 16 of 16
}


@pytest.mark.parametrize("relative", list(CITY_RECIPE_NETS), ids=lambda r: Path(r).parent.name)
def test_greedy_cc_differs_from_greedy_on_osm_nets_and_keeps_to_the_cells(relative, tmp_path):
    """The recipe of docs/networks.md (the city's radio and speed limits, a 9-BS lattice): over random
    pairs inside the cells and the largest component, where Greedy w/o CC leaves the cells,
    Greedy s.t. CC drives another route on the stated share, its walk before the switch (``greedy_cc_walk``) is on
    CC-drivable RSs only, and a route whose walk reached the goal is CC-drivable throughout."""
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_snapshot
    from ccav_core.routing.baselines import default_max_cc_segments, greedy_cc_walk

    city = (
        Path(__file__).resolve().parents[1] / "ccav_core" / "scenarios" / "city.yaml"
    ).read_text()
    text = city.replace("path: city.net.xml", f"path: '{sumo_file(relative)}'")
    text = text.replace("placement: explicit", "placement: lattice\n  count: 9")
    text = "\n".join(line for line in text.splitlines() if "sites_file" not in line)
    (tmp_path / "net.yaml").write_text(text)
    scenario = load_scenario(str(tmp_path / "net.yaml"))
    snapshot = model_snapshot(scenario, [scenario.gamma_mbps])
    prepared = snapshot.maps[0]
    drivable = prepared.layered.segment_cc_drivable
    covered = set().union(*(c.intersections for c in prepared.cell_map.cells))
    ends = np.array(sorted(covered & set(scenario.network.largest_component.tolist())))
    rng = np.random.default_rng(5)
    forced = differ = reached = 0
    pairs = [tuple(int(i) for i in rng.choice(ends, 2, replace=False)) for _ in range(80)]
    for start, goal in pairs:
        cc = route(snapshot, start, goal, scenario.gamma_mbps, "greedy_cc", seed=start)
        free = route(snapshot, start, goal, scenario.gamma_mbps, "greedy", seed=start)
        if free.status is RouteStatus.OK and not drivable[list(free.segment_ids)].all():
            forced += 1  # Greedy w/o CC leaves the cells: the cells force another walk
            differ += cc.segment_ids != free.segment_ids
        bound = default_max_cc_segments(snapshot.road, start, goal)
        walk, here, _ = greedy_cc_walk(
            snapshot.road, drivable, start, goal, np.random.default_rng(start), bound
        )
        assert drivable[walk].all() and len(walk) <= bound
        if cc.status is RouteStatus.OK:
            assert list(cc.segment_ids[: len(walk)]) == walk
        if here == goal:
            reached += 1
            assert cc.status is RouteStatus.OK and drivable[list(cc.segment_ids)].all()
    assert forced >= 5 and differ >= CITY_RECIPE_NETS[relative] * forced, (differ, forced)
    assert reached >= 0.1 * len(pairs), reached
