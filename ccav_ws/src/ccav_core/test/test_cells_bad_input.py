"""Cells from hostile coverage: shadowing noise that leaves thousands of pockets, and a BS that
covers every bin. The build stays bounded (at most one cell per covered run), every covered bin
stays in a cell, and the CC router stays exact against the coverage oracle."""

import networkx as nx
import numpy as np
import pytest
from test_routing_turns import same_time, sumo_file

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.builder import CellBuilder
from ccav_core.cells.model_cells import model_covered_bins
from ccav_core.model.scenario import load_scenario
from ccav_core.routing.coverage_oracle import coverage_graph, fully_covered_times
from ccav_core.routing.facade import RouteStatus, build_snapshot, route

NOISE = 0.1  # share of each BS's bins flipped by shadowing (pockets and holes)


@pytest.fixture(scope="module")
def drt(tmp_path_factory):
    scenario_file = tmp_path_factory.mktemp("noise") / "drt.yaml"
    scenario_file.write_text(
        f"network: {{kind: sumo, path: '{sumo_file('tools/game/DRT/osm.net.xml')}'}}\n"
        "base_stations: {count: 9}\nesm: {kind: random}\n"
    )
    scenario = load_scenario(str(scenario_file))
    layout = BinLayout(scenario.network, scenario.bin_length_m)
    covered = model_covered_bins(
        layout,
        scenario.radio_model(),
        scenario.esm_speeds_mps,
        scenario.gamma_mbps,
        scenario.epsilon,
    )
    return scenario, layout, covered


def check_exact(scenario, layout, covered, cells, n_starts: int) -> int:
    """The CC router against the coverage oracle from ``n_starts`` starts; covered pairs seen."""
    network, esm = scenario.network, scenario.esm_speeds_mps
    snapshot = build_snapshot(network, esm, [cells])
    graph = coverage_graph(layout, esm, covered)
    rng = np.random.default_rng(5)
    seen = 0
    for start in rng.choice(network.n_intersections, n_starts, replace=False).tolist():
        best = fully_covered_times(graph, start)
        goals = set(rng.choice(network.n_intersections, 25).tolist()) | set(list(best)[:15])
        for goal in sorted(goals - {start}):
            found = route(snapshot, start, goal, cells.gamma_mbps)
            if goal in best:
                seen += 1
                assert found.status is RouteStatus.OK, (start, goal, found.message)
                assert same_time(found.trip_duration_s, best[goal]), (start, goal)
            else:
                assert found.status in (RouteStatus.NO_ROUTE, RouteStatus.UNREACHABLE)
    return seen


def test_thousands_of_pockets_stay_bounded_and_exact(drt):
    scenario, layout, clean = drt
    flip = np.random.default_rng(7).random(clean.shape) < NOISE
    noisy = clean ^ flip
    builder = CellBuilder(layout, scenario.bs_xy_m)
    runs = builder.covered_runs(noisy)
    assert len(runs.bs) > 3 * len(builder.covered_runs(clean).bs) and len(runs.bs) > 3000
    cells = builder.build(noisy, scenario.gamma_mbps, scenario.epsilon)
    assert 0 < len(cells.cells) <= len(runs.bs)  # at most one cell per covered run
    held = np.zeros(layout.n_bins, dtype=bool)
    for cell in cells.cells:
        for run in cell.segments:
            start = layout.segment_bin_offsets[run.segment_id]
            inside = (layout.bin_start_m[start:] >= run.start_m - 1e-6) & (
                layout.bin_end_m[start:] <= run.end_m + 1e-6
            )
            held[
                start
                + np.flatnonzero(inside[: layout.segment_bin_offsets[run.segment_id + 1] - start])
            ] = True
    np.testing.assert_array_equal(held, noisy.any(axis=1))  # every covered bin, nothing else
    assert check_exact(scenario, layout, noisy, cells, n_starts=6) >= 20


def test_a_bs_covering_every_bin_holds_the_whole_road(drt):
    scenario, layout, clean = drt
    everywhere = clean.copy()
    everywhere[:, 0] = True
    cells = CellBuilder(layout, scenario.bs_xy_m).build(
        everywhere, scenario.gamma_mbps, scenario.epsilon
    )
    network = scenario.network
    graph = network.to_networkx()
    pieces = [c for c in nx.weakly_connected_components(graph) if len(c) > 1]
    own = [c for c in cells.cells if c.bs_id == 0]  # one cell per piece of the road network
    assert len(own) == len(pieces)
    assert sum(c.covered_length_m for c in own) == pytest.approx(network.segment_length_m.sum())
    full = sorted(s for c in own for s in c.full_segments)
    assert full == list(range(network.n_segments))  # each segment whole, in one cell
    # Every other cell lies inside BS 0's: only those holding their own BS stay (redundant).
    others = [c for c in cells.cells if c.bs_id != 0]
    assert len({c.bs_id for c in others}) == len(others) <= len(scenario.bs_xy_m) - 1
    assert check_exact(scenario, layout, everywhere, cells, n_starts=4) >= 20
