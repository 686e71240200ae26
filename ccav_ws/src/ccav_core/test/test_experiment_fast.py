"""The experiment's fast path equals the straightforward one (cells from the whole covered mask
by ``CellBuilder.build``, routes by ``facade.route`` on a full ``build_snapshot`` with the
two-layer tables), on a small seeded grid, on the packaged city (a real street network with
move restrictions) and on Manhattan: cells from per-class covered runs, the layered expansion
from their arrays (``RunLayered``), Two-Layer's one-query search, Remark 3 durations, and the
parameters file."""

import dataclasses
import json
import math
import os
from importlib import resources

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.builder import CellBuilder
from ccav_core.cells.speed_classes import judged_class
from ccav_core.cells.types import END_TOLERANCE_M
from ccav_core.experiments import routing_experiment
from ccav_core.experiments.point_model import PointModel, coverage_table, trial_query
from ccav_core.experiments.routing_experiment import run_experiment
from ccav_core.experiments.trial_plan import ALGORITHMS, ExperimentConfig, random_trial
from ccav_core.experiments.trial_run import TrialSetup, _GreedyCcRoutes, run_trial
from ccav_core.model.scenario import load_scenario
from ccav_core.model.speed_profile import REMARK3_ACCELERATION_MPS2
from ccav_core.routing import baselines
from ccav_core.routing.baselines import (
    GREEDY_CC,
    LookedUpMask,
    RoadGraph,
    default_max_cc_segments,
    shortest_time_route,
)
from ccav_core.routing.cell_graph import build_cell_graphs, cell_transitions
from ccav_core.routing.cell_graph_kernels import graph_arrays
from ccav_core.routing.facade import RouteStatus, build_snapshot, route
from ccav_core.routing.layered import build_layered_cells, fastest_cc_route
from ccav_core.routing.move_cost import driven_duration_s
from ccav_core.routing.oracle import oracle_graph, oracle_route
from ccav_core.routing.run_cells import RunLayered
from ccav_core.routing.two_layer import build_two_layer
from ccav_core.sim.trip import drive

SEED = 5
SCENARIO = """
name: small_fast
seed: 3
network: {kind: grid, avenues: 9, streets: 13}
base_stations: {count: 9, channel_reuse: 3}
gamma_levels_mbps: [55.0]
"""
GAMMAS_MBPS = (30.0, 55.0, 80.0)
TRIALS = 8
CITY = str(resources.files("ccav_core") / "scenarios" / "city.yaml")


@pytest.fixture(scope="module")
def scenario_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("scenario") / "small_fast.yaml"
    path.write_text(SCENARIO)
    return str(path)


def point_models(path: str | None, gammas_mbps, rule: str = "paper") -> tuple:
    """The scenario at ``path`` (None: Manhattan) and a PointModel per gamma on its BSs, cells
    under ``rule`` (the reference definitions below are the paper's)."""
    scenario = load_scenario(path)
    layout = BinLayout(scenario.network, scenario.bin_length_m)
    builder = CellBuilder(layout, scenario.bs_xy_m, rule)
    radio, speeds = scenario.radio_model(), scenario.speed_classes_mps
    return scenario, tuple(
        PointModel(
            g,
            scenario.epsilon,
            speeds,
            builder,
            coverage_table(layout, radio, speeds, g, scenario.epsilon),
        )
        for g in gammas_mbps
    )


@pytest.fixture(scope="module")
def points(scenario_path):
    return point_models(scenario_path, GAMMAS_MBPS)


@pytest.fixture(scope="module")
def city_points():
    return point_models(CITY, (30.0, 55.0))


@pytest.fixture(scope="module")
def city_coverage_points():
    return point_models(CITY, (30.0, 55.0), "coverage")


@pytest.fixture(params=["points", "city_points", "city_coverage_points"])
def any_points(request):
    """The small grid's points, then the city's, under the paper's rule and the default."""
    return request.getfixturevalue(request.param)


def esm_mask(point: PointModel, esm_speeds_mps) -> np.ndarray:
    """(n_bins, K) covered mask at an ESM: each bin at the class its segment is judged at."""
    layout = point.builder.layout
    bin_class = judged_class(esm_speeds_mps, point.speeds_mps)[layout.bin_segment]
    return point.covered[bin_class, np.arange(layout.n_bins)]


def reference_membership(builder: CellBuilder, mask: np.ndarray):
    """Bins (K, n_bins) and RIs (K, n) of each cell from the bin graph itself (the module
    docstring's definition): one component search per BS."""
    layout, net = builder.layout, builder.layout.network
    pairs, bin_ri = layout.adjacency["bin_pairs"], layout.adjacency["bin_ri"]
    size = layout.n_bins + net.n_intersections + 1
    bins, ris = [], []
    for b in range(builder.n_bs):
        covered = mask[:, b]
        edges = [pairs[covered[pairs[:, 0]] & covered[pairs[:, 1]]], bin_ri[covered[bin_ri[:, 0]]]]
        anchors = builder.anchors[b][covered[builder.anchors[b]]]
        edges.append(np.column_stack([anchors, np.full(len(anchors), size - 1)]))
        edge = np.concatenate(edges)
        graph = coo_matrix((np.ones(len(edge)), (edge[:, 0], edge[:, 1])), shape=(size, size))
        _, labels = connected_components(graph, directed=False)
        inside = (labels == labels[-1]) & (np.arange(size) < size - 1)
        if not len(anchors):
            inside[:] = False
        bins.append(inside[: layout.n_bins])
        ris.append(inside[layout.n_bins : -1])
    return np.array(bins), np.array(ris)


def cell_bins(layout: BinLayout, cell) -> np.ndarray:
    inside = np.zeros(layout.n_bins, dtype=bool)
    for run in cell.segments:
        first = layout.bin_index(run.segment_id, run.start_m)
        last = layout.bin_index(run.segment_id, run.end_m - 1e-9)
        inside[first : last + 1] = True
    return inside


@pytest.mark.parametrize("density", [0.6, 0.9])
def test_the_builder_equals_the_bin_graph_definition(points, density):
    """Cells of random covered masks: member bins and RIs as the bin graph's components, full
    segments, and core RIs exactly the RIs two cells share."""
    scenario, models = points
    builder = models[0].builder
    layout, net = builder.layout, scenario.network
    rng = np.random.default_rng(int(density * 10))
    mask = rng.random((layout.n_bins, builder.n_bs)) < density
    cells = builder.build(mask, 55.0, 0.05)
    bins, ris = reference_membership(builder, mask)
    assert bins.any()
    for b, cell in enumerate(cells.cells):
        assert (cell_bins(layout, cell) == bins[b]).all()
        assert cell.intersections == frozenset(np.flatnonzero(ris[b]).tolist())
        offsets = layout.segment_bin_offsets
        full = {s for s in range(net.n_segments) if bins[b, offsets[s] : offsets[s + 1]].all()}
        assert cell.full_segments == full
        for other in range(builder.n_bs):
            core_ris = {q.intersection_id for q in cell.core_nodes if q.neighbour_cell_id == other}
            shared = set(np.flatnonzero(ris[b] & ris[other]).tolist()) if other != b else set()
            assert core_ris - {None} == shared


def reference_core_nodes(builder: CellBuilder, table) -> list[tuple]:
    """Core nodes by their definition (paper, section II-B), from a CellTable's runs and RIs:
    for each cell a and neighbour b != a, the RIs both hold (by id), then the midpoint of each
    overlap of a run of a with a run of b touching no RI (by first bin); under the ``coverage``
    rule also the boundary where a run of one ends and a run of the other begins."""
    layout = builder.layout
    offsets = layout.segment_bin_offsets
    first = layout.bin_index(table.segment, table.start_m + 1e-6)  # inside, off the boundary
    last = layout.bin_index(table.segment, table.end_m - 1e-6)
    reach = 1 if builder.rule.value == "coverage" else 0  # bins two runs may be apart
    ris = [set(table.ri_id[table.ri_cell == c].tolist()) for c in range(table.n_cells)]
    rows = []
    for a in range(table.n_cells):
        for b in range(table.n_cells):
            if a == b:
                continue
            rows += [(a, b, int(r), -1, math.nan) for r in sorted(ris[a] & ris[b])]
            overlaps = []
            for i in np.flatnonzero(table.cell == a):
                for j in np.flatnonzero((table.cell == b) & (table.segment == table.segment[i])):
                    lo, hi = max(first[i], first[j]), min(last[i], last[j])
                    s = table.segment[i]
                    if lo <= hi + reach and lo > offsets[s] and hi < offsets[s + 1] - 1:
                        middle = 0.5 * (layout.bin_start_m[lo] + layout.bin_end_m[hi])
                        overlaps.append((lo, (a, b, -1, int(s), float(middle))))
            rows += [row for _, row in sorted(overlaps)]
    return rows


def test_core_nodes_are_the_shared_ris_and_the_midpoints_of_shared_runs(any_points):
    """``CellBuilder._core_nodes`` (compiled) against the definition, on the cells of ESMs and
    of random masks (many shared runs), under both cell rules."""
    scenario, models = any_points
    rng = np.random.default_rng(6)
    n_points = 0
    for model in models:
        builder = model.builder
        for index in range(3):
            esm = random_trial(scenario.network, scenario.speed_classes_mps, SEED, index)
            runs = model.runs(esm.esm_speeds_mps)
            if index == 2:
                runs = builder.covered_runs(rng.random((builder.layout.n_bins, builder.n_bs)) < 0.8)
            table = builder.cell_table(runs)
            got = list(zip(*(column.tolist() for column in table.core)))
            expected = reference_core_nodes(builder, table)
            assert len(got) == len(expected)
            for row, want in zip(got, expected):
                assert row[:4] == want[:4]
                assert row[4] == want[4] or (math.isnan(row[4]) and math.isnan(want[4]))
            n_points += sum(row[2] < 0 for row in got)
    assert n_points > 0  # midpoints are compared, not only RIs


@pytest.mark.parametrize("covered", [False, True])
def test_the_builder_takes_an_empty_and_a_full_mask(points, covered):
    _, models = points
    builder = models[0].builder
    mask = np.full((builder.layout.n_bins, builder.n_bs), covered)
    cells = builder.build(mask, 55.0, 0.05)
    bins, ris = reference_membership(builder, mask)
    for b, cell in enumerate(cells.cells):
        assert cell.is_empty != covered
        assert (cell_bins(builder.layout, cell) == bins[b]).all()
        assert cell.intersections == frozenset(np.flatnonzero(ris[b]).tolist())


def test_cells_from_class_runs_equal_the_builder_on_the_whole_mask(points):
    scenario, models = points
    for model in models:
        for index in range(TRIALS):
            trial = random_trial(scenario.network, scenario.speed_classes_mps, SEED, index)
            expected = model.builder.build(
                esm_mask(model, trial.esm_speeds_mps), model.gamma_mbps, model.epsilon
            )
            assert model.cells(trial.esm_speeds_mps) == expected


def reference_cc_drivable(layered) -> np.ndarray:
    """Segments a chain of pieces drives whole (the ``segment_cc_drivable`` definition), by a
    search per segment over (cell, local node): its pieces, and the transitions at points on
    it, from pieces leaving its start to pieces reaching its end."""
    length = layered.network.segment_length_m
    moves, starts, ends = {}, {}, {}
    for c, graph in enumerate(layered.graphs):
        for p, s in enumerate(graph.piece_segment.tolist()):
            tail, head = (c, int(graph.piece_tail[p])), (c, int(graph.piece_head[p]))
            moves.setdefault(s, {}).setdefault(tail, []).append(head)
            if graph.piece_start_m[p] <= END_TOLERANCE_M:
                starts.setdefault(s, []).append(tail)
            if graph.piece_end_m[p] >= length[s] - END_TOLERANCE_M:
                ends.setdefault(s, set()).add(head)
        for u, b, v in layered.transitions[c].tolist():
            s = int(graph.node_segment[u])
            if s >= 0:
                moves.setdefault(s, {}).setdefault((c, u), []).append((b, v))
    drivable = np.zeros(layered.network.n_segments, dtype=bool)
    for s, sources in starts.items():
        seen, todo = set(sources), list(sources)
        while todo:
            for nxt in moves[s].get(todo.pop(), []):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        drivable[s] = bool(seen & ends.get(s, set()))
    return drivable


def test_the_expansion_from_arrays_equals_the_layered_cells_of_the_cell_map(any_points):
    """``RunLayered`` of a point's ``CellTable`` against ``build_layered_cells`` of its CellMap:
    the same transitions, CC-drivable segments, cells at the ends of a query and fastest route
    (the same RoadPath: the search graphs are equal edge for edge) on many pairs of RIs."""
    scenario, models = any_points
    network = scenario.network
    rng = np.random.default_rng(2)
    routed = compared = 0
    for model in models:
        for index in range(3):
            esm = random_trial(network, scenario.speed_classes_mps, SEED, index).esm_speeds_mps
            layered = build_layered_cells(network, esm, model.cells(esm))
            fast = RunLayered.of(network, esm, model.builder.cell_table(model.runs(esm)))
            offset = layered.node_offset
            expected = {
                (offset[c] + u, offset[b] + v)
                for c in range(len(layered.graphs))
                for u, b, v in cell_transitions(layered.graphs, c).tolist()
            }
            assert expected  # cells meet: transitions are compared, not two empty sets
            assert set(zip(*(t.tolist() for t in fast.transitions))) == expected
            drivable = reference_cc_drivable(layered)
            assert drivable.any()
            assert model.builder.rule.value == "coverage" or not drivable.all()
            assert (fast.segment_cc_drivable == drivable).all()
            assert (layered.segment_cc_drivable == drivable).all()
            for start, goal in rng.choice(network.n_intersections, (30, 2)).tolist():
                assert fast.starts_in_cells(start) == bool(len(layered.cells_at(start)[0]))
                assert fast.ends_in_cells(goal) == bool(len(layered.arrivals_at(goal)[0]))
                route_found = fast.fastest_route(start, goal)
                assert route_found == fastest_cc_route(layered, start, goal)
                compared += 1
                routed += route_found is not None
    assert routed > compared // 4  # many queries have a CC route, not a vacuous check


def test_both_paths_build_cell_graphs_with_one_compiled_signature(points):
    """The live path (``build_cell_graphs`` of a CellMap: strided columns of its tables) and
    the experiment's (``RunLayered`` of a CellTable), cells with and without core nodes (an
    empty column is contiguous), call ``cell_graph_arrays``'s kernel with one signature: each
    other layout would compile another in the router (15-45 s without answers)."""
    scenario, models = points
    network, model = scenario.network, models[0]
    esm = random_trial(network, scenario.speed_classes_mps, SEED, 0).esm_speeds_mps
    cells = model.cells(esm).cells
    assert any(c.core_nodes for c in cells)
    alone = [dataclasses.replace(c, core_nodes=()) for c in cells]
    build_cell_graphs(network, esm, cells)
    build_cell_graphs(network, esm, alone)
    RunLayered.of(network, esm, model.builder.cell_table(model.runs(esm)))
    assert len(graph_arrays.signatures) == 1, graph_arrays.signatures


def test_the_one_query_search_equals_the_two_layer_tables_and_the_oracle(points):
    """``fastest_cc_route`` (Two-Layer in the experiment) against ``TwoLayerIndex.route`` on
    every pair of a sample of RIs, and against the networkx oracle on some of them."""
    scenario, models = points
    network = scenario.network
    rng = np.random.default_rng(1)
    compared = routed = 0
    for model in models:
        for index in range(3):
            esm = random_trial(network, scenario.speed_classes_mps, SEED, index).esm_speeds_mps
            layered = build_layered_cells(network, esm, model.cells(esm))
            tables, oracle = build_two_layer(layered), oracle_graph(layered)
            ris = rng.choice(network.n_intersections, 8, replace=False).tolist()
            for start in ris:
                for goal in ris:
                    if start == goal:
                        continue
                    fast, two_layer = (
                        fastest_cc_route(layered, start, goal),
                        tables.route(start, goal),
                    )
                    compared += 1
                    assert (fast is None) == (two_layer is None)
                    if fast is None:
                        continue
                    routed += 1
                    assert math.isclose(
                        fast.trip_duration_s, two_layer.trip_duration_s, rel_tol=1e-12
                    )
                    if routed % 7 == 0:
                        best = oracle_route(oracle, layered, start, goal)
                        assert math.isclose(
                            fast.trip_duration_s, best.trip_duration_s, rel_tol=1e-12
                        )
    assert routed > compared // 4  # many queries have a CC route, not a vacuous check


def assert_trials_equal_the_facade(scenario, models, trials: int) -> None:
    """``run_trial`` against ``facade.route`` on ``build_snapshot`` of ``CellBuilder.build``'s
    cells: routes found, P_c and Remark 3 durations identical (Two-Layer: identical ESM
    durations; among equally fast routes the two searches may pick different ones)."""
    network = scenario.network
    setup = TrialSetup(
        network, scenario.bin_length_m, scenario.speed_classes_mps, SEED, trials, models
    )
    two_layer = ALGORITHMS.index("two_layer")
    found = 0
    for index in range(trials):
        trial = random_trial(network, scenario.speed_classes_mps, SEED, index)
        outcome = run_trial(setup, index)
        for p, model in enumerate(models):
            esm = trial.esm_speeds_mps
            cells = model.builder.build(esm_mask(model, esm), model.gamma_mbps, model.epsilon)
            snapshot = build_snapshot(network, esm, [cells])
            fast_snapshot = model.snapshot(trial)
            for a, algorithm in enumerate(ALGORITHMS):
                result = route(
                    snapshot, trial.start, trial.goal, model.gamma_mbps, algorithm, seed=trial.seed
                )
                ok = result.status == RouteStatus.OK
                assert outcome.found[p, a] == ok, (index, model.gamma_mbps, algorithm)
                if not ok:
                    continue
                found += a == two_layer
                trace = drive(network, result.segment_ids, esm, scenario.bin_length_m)
                assert outcome.covered_fraction[p, a] == model.covered_fraction(trace)
                if a == two_layer:
                    fast = model.route(fast_snapshot, trial, algorithm)
                    assert math.isclose(fast.trip_duration_s, result.trip_duration_s, rel_tol=1e-12)
                else:
                    duration = driven_duration_s(network, result.segment_ids, esm)
                    assert outcome.duration_s[p, a] == duration
                    assert outcome.segments[p, a] == len(result.segment_ids)
    assert found  # Two-Layer routes were compared, not only its misses


def test_trial_outcomes_equal_the_facade_on_the_builders_cells(any_points):
    assert_trials_equal_the_facade(*any_points, TRIALS)


@pytest.mark.slow
def test_trial_outcomes_equal_the_facade_on_manhattan():
    """The packaged scenario of the experiment (21 BSs, reuse 3), at two gammas."""
    assert_trials_equal_the_facade(*point_models(None, (30.0, 55.0)), 3)


def test_remark3_durations_brake_before_slower_segments(points):
    scenario, _ = points
    network = scenario.network
    trial = random_trial(network, scenario.speed_classes_mps, SEED, 0)
    esm = trial.esm_speeds_mps
    segments = list(
        shortest_time_route(RoadGraph(network, esm), trial.start, trial.goal).path.segment_ids
    )
    assert len(set(esm[segments].tolist())) > 1  # the speed changes along the route
    duration = driven_duration_s(network, segments, esm)
    planned = float((network.segment_length_m[segments] / esm[segments]).sum())
    assert duration > planned
    profiled = drive(network, segments, esm, 1.0, REMARK3_ACCELERATION_MPS2).duration_s
    assert math.isclose(duration, profiled, rel_tol=1e-12)
    uniform = np.full(network.n_segments, 20.0)
    assert math.isclose(
        driven_duration_s(network, segments, uniform),
        float(network.segment_length_m[segments].sum() / 20.0),
        rel_tol=1e-12,
    )


def test_parameters_name_no_absolute_path(scenario_path, tmp_path):
    config = ExperimentConfig(2, 1, 55.0, (55.0,), (9,))
    run_experiment(tmp_path, seed=SEED, workers=1, scenario=scenario_path, config=config)
    parameters = json.loads((tmp_path / "parameters.json").read_text())

    def strings(value):
        if isinstance(value, dict):
            return [s for v in value.values() for s in strings(v)]
        if isinstance(value, list):
            return [s for v in value for s in strings(v)]
        return [value] if isinstance(value, str) else []

    assert not [s for s in strings(parameters) if s.startswith("/") or ":\\" in s]
    assert parameters["scenario"]["source"] == "small_fast.yaml"
    assert len(parameters["scenario"]["text_sha256"]) == 64


class _Prepared(Exception):
    """Raised instead of preparing the run: its worker count is all the test needs."""


@pytest.mark.parametrize(("workers", "expected"), [(None, 3), (1, 1)])
def test_the_experiment_runs_one_worker_per_available_core(
    monkeypatch, tmp_path, workers, expected
):
    """By default one worker process per core of this process's CPU affinity (not the
    machine's core count), else the number asked for."""
    seen = []

    def prepare(config, seed, workers, scenario):
        seen.append(workers)
        raise _Prepared

    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 3, 5})
    monkeypatch.setattr(routing_experiment, "prepare", prepare)
    with pytest.raises(_Prepared):
        run_experiment(tmp_path, workers=workers)
    assert seen == [expected]


def test_greedy_cc_reads_the_distances_it_read_one_by_one(points):
    """``greedy_cc_route`` looks its distances to the goal up in one array of every RI's (once
    per call): each equals the one-RI ``distance_to_m`` it computed per step before, bit for
    bit, so its walks are unchanged."""
    scenario, _ = points
    network = scenario.network
    road = RoadGraph(network, np.full(network.n_segments, 10.0))
    everyone = np.arange(network.n_intersections)
    for goal in everyone.tolist():
        all_m = road.distance_to_m(goal, everyone)
        one_m = [road.distance_to_m(goal, np.array([i]))[0] for i in everyone.tolist()]
        assert all_m.tolist() == one_m


def test_greedy_cc_routes_are_reused_only_where_the_walk_repeats(points):
    """Greedy s.t. CC's route depends on its CC-drivable mask only through the RSs its walk
    looked up (``LookedUpMask``): with every other RS flipped the route is the same. A trial's
    points reuse routes by that rule (``_GreedyCcRoutes``): each gets the route a fresh walk
    on its own mask gives, and some are reused."""
    scenario, models = points
    network = scenario.network
    reused = compared = 0
    for index in range(TRIALS):
        trial = random_trial(network, scenario.speed_classes_mps, SEED, index)
        road = RoadGraph(network, trial.esm_speeds_mps)
        routes = _GreedyCcRoutes([])
        for model in models:
            snapshot = model.snapshot(trial, road)
            mask = snapshot.maps[0].layered.segment_cc_drivable
            recorded = LookedUpMask(mask)
            fresh = GREEDY_CC.route(road, recorded, trial_query(trial))
            flipped = ~mask
            flipped[list(recorded.looked_up)] = mask[list(recorded.looked_up)]
            assert GREEDY_CC.route(road, flipped, trial_query(trial)) == fresh
            before = len(routes.found)
            assert routes.route(snapshot, trial) == fresh
            reused += len(routes.found) == before
            compared += 1
    assert 0 < reused < compared


def test_the_compiled_greedy_cc_walk_equals_its_python_function(any_points):
    """Greedy s.t. CC's walk is one compiled call drawing from the query's numpy Generator;
    its Python function (what runs without numba, e.g. ``ccav route`` from a cached snapshot)
    makes the same moves, reads the same RSs and leaves the Generator in the same state, at
    every point of a few trials."""
    scenario, models = any_points
    network = scenario.network
    walks = 0
    for index in range(TRIALS):
        trial = random_trial(network, scenario.speed_classes_mps, SEED, index)
        road = RoadGraph(network, trial.esm_speeds_mps)
        for model in models:
            mask = model.snapshot(trial, road).maps[0].layered.segment_cc_drivable
            ptr, seg = road._allowed
            ri_m = road.distance_to_m(trial.goal, np.arange(network.n_intersections))
            bound = default_max_cc_segments(road, trial.start, trial.goal)
            results = []
            for steps in (baselines._greedy_cc_steps, baselines._greedy_cc_steps.py_func):
                rng, looked = np.random.default_rng(trial.seed), np.zeros(len(mask), bool)
                walk, here, state = steps(
                    ptr, seg, mask, looked, road.leads_to(trial.goal), ri_m,
                    network.segment_to, network.segment_reverse,
                    network.turn_states.segment_arrival_state, network.segment_length_m,
                    road.esm_speeds_mps, trial.start, trial.goal, rng, bound,
                )  # fmt: skip
                results.append(
                    (walk.tolist(), int(here), int(state), looked.tolist(), rng.random())
                )
            assert results[0] == results[1]
            walks += len(results[0][0]) > 0
    assert walks > 0
