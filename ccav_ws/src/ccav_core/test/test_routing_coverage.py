"""The routing guarantee under the ``coverage`` cell rule, against its definition: for every
start and goal, if a route exists whose every bin some BS covers at the ESM speed (pointwise
union coverage, P_c = 100 %), the CC router returns the fastest such route as driven (Remark 3's
profile), and NO_ROUTE (or UNREACHABLE) only when none exists. The oracles read the radio
model's covered bins, not the cells: ``routing.coverage_oracle`` (which goals have a fully
covered route, the least cruise time) and the as-driven search on the fully covered segments
(``driven_search`` with the other segments undrivable). Checked on the Manhattan grid, the packaged city, SUMO's
OSM imports DRT and bs3d, and DRT with 30 % of its moves removed, for the fast two-layer router
and the paper-derived one (where its G_BS enumeration is complete); the ``paper`` rule keeps its
own tests (test_routing_turns, test_routing_two_layer)."""

import dataclasses

import numpy as np
import pytest
from test_routing_helpers import walk_is_cc_feasible
from test_routing_turns import REL, restricted, same_time, sumo_file

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.model_cells import model_covered_bins
from ccav_core.model.scenario import load_scenario
from ccav_core.offline import model_snapshot
from ccav_core.routing.coverage_oracle import (
    coverage_graph,
    covered_segments,
    fully_covered_times,
)
from ccav_core.routing.driven_search import fastest_driven_route
from ccav_core.routing.facade import RouteStatus, route, route_many
from ccav_core.routing.move_cost import driven_duration_s, move_pair_graph

NETS = (
    ("manhattan", None),
    ("city", None),
    ("tools/game/DRT/osm.net.xml", None),
    ("tools/game/bs3d/bs.net.xml", None),
    ("tools/game/DRT/osm.net.xml", 0.7),
)


@pytest.fixture(scope="module", params=NETS, ids=lambda p: f"{p[0].split('/')[-2:][0]}-{p[1]}")
def case(request, tmp_path_factory):
    relative, keep = request.param
    if relative in ("manhattan", "city"):
        scenario = load_scenario(relative)
    else:
        scenario_file = tmp_path_factory.mktemp("coverage") / "scenario.yaml"
        scenario_file.write_text(
            f"network: {{kind: sumo, path: '{sumo_file(relative)}'}}\n"
            "base_stations: {count: 9}\nesm: {kind: random}\n"
        )
        scenario = load_scenario(str(scenario_file))
    if keep is not None:
        network = restricted(scenario.network, np.random.default_rng(3), keep=keep, keep_u_turn=0.2)
        scenario = dataclasses.replace(scenario, network=network)
    assert scenario.cell_rule.value == "coverage"
    gamma = scenario.gamma_mbps
    layout = BinLayout(scenario.network, scenario.bin_length_m)
    covered = model_covered_bins(
        layout, scenario.radio_model(), scenario.esm_speeds_mps, gamma, scenario.epsilon
    )
    graph = coverage_graph(layout, scenario.esm_speeds_mps, covered)
    usable = covered_segments(layout, covered) & (scenario.esm_speeds_mps > 0)
    driven = move_pair_graph(scenario.network, np.where(usable, scenario.esm_speeds_mps, 0.0))
    return scenario, model_snapshot(scenario, [gamma]), graph, driven


def driven_s(network, esm, segment_ids) -> float:
    return driven_duration_s(network, list(segment_ids), esm)


def hands_over_between_neighbours(cells, cell_sequence) -> bool:
    """Whether each cell of the sequence shares a core node with the next (the raw CellMap)."""
    by_id = {c.cell_id: c for c in cells.cells}
    return all(
        any(q.neighbour_cell_id == b for q in by_id[a].core_nodes)
        for a, b in zip(cell_sequence, cell_sequence[1:])
    )


def test_cc_router_returns_every_fully_covered_route_and_only_those(case):
    scenario, snapshot, graph, driven = case
    network, gamma, esm = scenario.network, scenario.gamma_mbps, snapshot.esm_speeds_mps
    cells, tables = snapshot.maps[0].cell_map, snapshot.maps[0].index
    assert snapshot.two_layer_as_driven
    rng = np.random.default_rng(11)
    starts = rng.choice(
        network.n_intersections, size=min(12, network.n_intersections), replace=False
    )
    counts = {"covered": 0, "not covered": 0, "paper compared": 0}
    for start in starts.tolist():
        best = fully_covered_times(graph, start)
        goals = rng.choice(network.n_intersections, size=min(40, network.n_intersections))
        for goal in sorted(set(goals.tolist()) | set(list(best)[:20])):
            if goal == start:
                continue
            fast = route(snapshot, start, goal, gamma)
            if goal not in best:
                counts["not covered"] += 1
                assert fast.status in (RouteStatus.NO_ROUTE, RouteStatus.UNREACHABLE), (start, goal)
                continue
            counts["covered"] += 1
            assert fast.status is RouteStatus.OK, (start, goal, fast.message)
            assert fast.trip_duration_s >= best[goal] * (1 - REL), (start, goal)
            first = [s for s in snapshot.road.options(start).tolist() if driven.speed_mps[s] > 0]
            fastest = fastest_driven_route(driven, first, goal).segment_ids
            fast_s = driven_s(network, esm, fast.segment_ids)
            assert same_time(fast_s, driven_s(network, esm, fastest)), (start, goal)
            assert network.forbidden_moves(list(fast.segment_ids)) == 0
            assert walk_is_cc_feasible(network, cells, fast.intersection_ids, fast.segment_ids)
            assert hands_over_between_neighbours(cells, fast.cell_sequence), (start, goal)
            cruise = tables.route(start, goal)  # the cruise-time optimum of the Step 2 tables
            assert same_time(cruise.trip_duration_s, best[goal]), (start, goal)
            assert fast_s <= driven_s(network, esm, cruise.segment_ids) * (1 + REL)
            if counts["covered"] > 60:  # the paper mode enumerates G_BS paths: a sample suffices
                continue
            paper = route(snapshot, start, goal, gamma, "two_layer_paper")
            if paper.status is RouteStatus.OK and not paper.enumeration_truncated:
                counts["paper compared"] += 1
                if len(set(cruise.cell_sequence)) == len(cruise.cell_sequence):
                    assert same_time(paper.trip_duration_s, cruise.trip_duration_s)
            if paper.status is RouteStatus.OK:
                assert paper.trip_duration_s >= best[goal] * (1 - REL)
    assert counts["covered"] >= 20, counts


def test_batch_answers_two_layer_as_driven_as_route(case):
    scenario, snapshot, graph, _ = case
    network, gamma = scenario.network, scenario.gamma_mbps
    rng = np.random.default_rng(17)
    pairs = []
    for start in rng.choice(network.n_intersections, size=8).tolist():  # covered goals first
        covered_goals = list(fully_covered_times(graph, start))[:4]
        pairs += [
            (start, g) for g in covered_goals + rng.integers(0, network.n_intersections, 2).tolist()
        ]
    pairs = [(s, g) for s, g in pairs if s != g]
    columns = route_many(snapshot, [(s, g, gamma, "two_layer") for s, g in pairs])
    routed = 0
    for q, (start, goal) in enumerate(pairs):
        single = route(snapshot, start, goal, gamma, "two_layer")
        assert columns.status[q] == single.status.value, (start, goal)
        if single.status is RouteStatus.OK:
            routed += 1
            first, last = columns.segment_ids_offsets[q], columns.segment_ids_offsets[q + 1]
            assert tuple(columns.segment_ids[first:last].tolist()) == single.segment_ids
    assert routed >= 5
