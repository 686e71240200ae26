"""The routing guarantee under the ``coverage`` cell rule, against its definition: for every
start and goal, if a route exists whose every bin some BS covers at the ESM speed (pointwise
union coverage, P_c = 100 %), the CC router returns the fastest such route, and NO_ROUTE (or
UNREACHABLE) only when none exists. The oracle (``routing.coverage_oracle``) reads the radio
model's covered bins, not the cells. Checked on the Manhattan grid, the packaged city, SUMO's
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
from ccav_core.routing.coverage_oracle import coverage_graph, fully_covered_times
from ccav_core.routing.facade import RouteStatus, route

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
    return scenario, model_snapshot(scenario, [gamma]), graph


def test_cc_router_returns_every_fully_covered_route_and_only_those(case):
    scenario, snapshot, graph = case
    network, gamma = scenario.network, scenario.gamma_mbps
    cells = snapshot.maps[0].cell_map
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
            assert same_time(fast.trip_duration_s, best[goal]), (start, goal)
            assert network.forbidden_moves(list(fast.segment_ids)) == 0
            assert walk_is_cc_feasible(network, cells, fast.intersection_ids, fast.segment_ids)
            if counts["covered"] > 60:  # the paper mode enumerates G_BS paths: a sample suffices
                continue
            paper = route(snapshot, start, goal, gamma, "two_layer_paper")
            if paper.status is RouteStatus.OK and not paper.enumeration_truncated:
                counts["paper compared"] += 1
                if len(set(fast.cell_sequence)) == len(fast.cell_sequence):
                    assert same_time(paper.trip_duration_s, fast.trip_duration_s)
            if paper.status is RouteStatus.OK:
                assert paper.trip_duration_s >= fast.trip_duration_s * (1 - REL)
    assert counts["covered"] >= 20, counts
