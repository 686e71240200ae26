"""The offline routing experiment (paper, section III-B): file formats, reproducibility and the
paper's findings (experiments/findings.py) on a small seeded run: an 11 x 21 grid with the
Manhattan scenario's BS density and channel reuse 3, 60 ESMs, every one of them at every sweep
point (gamma 30/55/70 Mbit/s, 4/9/16 BSs). The full-size values are in docs/experiment.md."""

import csv

import numpy as np
import pytest

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.builder import CellBuilder
from ccav_core.experiments.point_model import PointModel, coverage_table, lookup_covered_fraction
from ccav_core.experiments.result_files import TRIAL_COLUMNS
from ccav_core.experiments.routing_experiment import run_experiment
from ccav_core.experiments.trial_plan import ALGORITHMS, ExperimentConfig, random_trial
from ccav_core.model.scenario import load_scenario
from ccav_core.sim.trip import covered_fraction, drive

SEED = 11
SCENARIO = """
name: small_manhattan
seed: 1
network: {kind: grid, avenues: 11, streets: 21}
base_stations: {count: 9, channel_reuse: 3}
gamma_levels_mbps: [55.0]
"""
CONFIG = ExperimentConfig(
    trials=60,
    sweep_trials=60,
    gamma_mbps=55.0,
    gamma_sweep_mbps=(30.0, 55.0, 70.0),
    bs_counts=(4, 9, 16),
)


pytestmark = pytest.mark.slow  # the module's reduced experiment takes ~40 s at a load of 7


@pytest.fixture(scope="module")
def scenario_path(tmp_path_factory):
    path = tmp_path_factory.mktemp("scenario") / "small.yaml"
    path.write_text(SCENARIO)
    return str(path)


@pytest.fixture(scope="module")
def run(scenario_path, tmp_path_factory):
    output = tmp_path_factory.mktemp("experiment")
    return run_experiment(
        output, seed=SEED, workers=2, scenario=scenario_path, config=CONFIG
    ), output


def read_trials(output):
    with open(output / "trials.csv", newline="") as file:
        return list(csv.DictReader(file))


def by_trial(rows):
    trials: dict[int, dict[str, dict]] = {}
    for row in rows:
        trials.setdefault(int(row["trial"]), {})[row["algorithm"]] = row
    return trials


@pytest.fixture(scope="module")
def models(scenario_path):
    """The main deployment's PointModel per gamma of the sweep, as the experiment builds it."""
    scenario = load_scenario(scenario_path)
    layout = BinLayout(scenario.network, scenario.bin_length_m)
    builder = CellBuilder(layout, scenario.bs_xy_m)
    return scenario, {
        g: PointModel(
            g,
            scenario.epsilon,
            scenario.speed_classes_mps,
            builder,
            coverage_table(
                layout, scenario.radio_model(), scenario.speed_classes_mps, g, scenario.epsilon
            ),
        )
        for g in CONFIG.gamma_sweep_mbps
    }


def test_trials_csv_has_one_row_per_trial_and_algorithm(run):
    result, output = run
    with open(output / "trials.csv", newline="") as file:
        assert tuple(next(csv.reader(file))) == TRIAL_COLUMNS
    rows = read_trials(output)
    assert [(int(r["trial"]), r["algorithm"]) for r in rows] == [
        (t, a) for t in range(CONFIG.trials) for a in ALGORITHMS
    ]
    for row in rows:
        assert row["route_found"] in ("0", "1") and row["success"] in ("0", "1")
        assert 0.0 <= float(row["covered_fraction"]) <= 1.0
        assert float(row["gamma_mbps"]) == 55.0 and int(row["n_bs"]) == 9
        if row["route_found"] == "0":
            assert (
                row["trip_duration_s"] == ""
                and float(row["covered_fraction"]) == 0.0
                and row["success"] == "0"
            )
    for name in (
        "parameters.json",
        "summary.csv",
        "cdf_time.png",
        "cdf_coverage.png",
        "coverage_snr.png",
        "coverage_snr.csv",
        "coverage_bs.png",
        "coverage_bs.csv",
        "satisfactory_bs.png",
        "satisfactory_bs.csv",
        "findings.csv",
        "findings.json",
    ):
        assert output / name in result.paths and (output / name).stat().st_size > 0


def test_a_rerun_with_the_same_seed_is_identical_whatever_the_workers(run, scenario_path, tmp_path):
    _, output = run
    run_experiment(tmp_path, seed=SEED, workers=1, scenario=scenario_path, config=CONFIG)
    for name in (
        "trials.csv",
        "parameters.json",
        "coverage_snr.csv",
        "coverage_bs.csv",
        "satisfactory_bs.csv",
        "findings.csv",
    ):
        assert (tmp_path / name).read_bytes() == (output / name).read_bytes(), name


def test_two_layer_routes_are_fully_covered(run):
    """(Remark 3 durations: a Two-Layer trip may brake less than Shortest Time's, so the ESM-time
    order of the two is checked on the routes, below, not on trials.csv.)"""
    trials = by_trial(read_trials(run[1]))
    found = [t for t in trials.values() if t["two_layer"]["route_found"] == "1"]
    assert found  # the claim is not vacuous
    for t in found:
        assert float(t["two_layer"]["covered_fraction"]) == 1.0 and t["two_layer"]["success"] == "1"


@pytest.mark.parametrize("gamma_mbps", CONFIG.gamma_sweep_mbps)
def test_two_layer_is_fastest_among_routes_inside_the_cells(models, gamma_mbps):
    """Whenever another algorithm's route stays inside the gamma-rate cells (every RS of it
    CC-drivable), Two-Layer routes that query, at least as fast (Remark 2). So where another
    algorithm succeeds and Two-Layer finds no route, that route left the cells."""
    scenario, by_gamma = models
    model = by_gamma[gamma_mbps]
    inside = 0
    for index in range(CONFIG.trials):
        trial = random_trial(scenario.network, scenario.speed_classes_mps, SEED, index)
        snapshot = model.snapshot(trial)
        drivable = snapshot.maps[0].layered.segment_cc_drivable
        results = {a: model.route(snapshot, trial, a) for a in ALGORITHMS}
        best = results["two_layer"]
        if best is not None:
            assert drivable[list(best.segment_ids)].all()
        for algorithm in ALGORITHMS[1:]:
            result = results[algorithm]
            if result is not None and drivable[list(result.segment_ids)].all():
                inside += 1
                assert best is not None and best.trip_duration_s <= result.trip_duration_s + 1e-9
    assert inside  # the claim is not vacuous


def test_the_pc_lookup_equals_trip_covered_fraction(models):
    scenario, by_gamma = models
    model = by_gamma[CONFIG.gamma_mbps]
    radio = scenario.radio_model()
    checked = 0
    for index in range(8):
        trial = random_trial(scenario.network, scenario.speed_classes_mps, SEED, index)
        snapshot = model.snapshot(trial)
        for algorithm in ALGORITHMS:
            result = model.route(snapshot, trial, algorithm)
            if result is None:
                continue
            trace = drive(
                scenario.network, result.segment_ids, trial.esm_speeds_mps, scenario.bin_length_m
            )
            expected = covered_fraction(radio, trace, model.gamma_mbps, model.epsilon)
            looked_up = lookup_covered_fraction(
                trace, model.builder.layout, model.best_covered, model.speeds_mps
            )
            assert looked_up == expected
            checked += 0.0 < expected < 1.0
    assert checked  # partly covered routes were compared, not only trivial ones


def success(summaries):
    return {s.algorithm: s.success_pct for s in summaries}


def test_two_layer_has_the_most_successful_trips_at_the_papers_gamma(run):
    """Fig. coverage_snr at gamma = 55 Mbit/s; the main run is that sweep point and BS count."""
    result, _ = run
    main = success(result.summaries)
    assert main == success(result.gamma_sweep[CONFIG.gamma_mbps]) == success(result.bs_sweep[9])
    assert all(main["two_layer"] >= main[a] for a in ALGORITHMS) and main["two_layer"] > 0


FINDINGS = (
    "two_layer_full_coverage",
    "shortest_time_covers_worse_than_greedy",
    "success_falls_with_gamma",
    "two_layer_most_successful_every_gamma",
    "more_bss_raise_pc",
    "more_bss_raise_success",
    "two_layer_duration_close_to_shortest_time",
    "greedy_cc_cdf_steps_at_segment_bound",
)


def test_the_findings_files_list_every_finding(run):
    result, output = run
    with open(output / "findings.csv", newline="") as file:
        rows = list(csv.DictReader(file))
    assert [r["name"] for r in rows] == [f.name for f in result.findings] == list(FINDINGS)
    assert [r["holds"] for r in rows] == [str(int(f.holds)) for f in result.findings]


@pytest.mark.parametrize("name", FINDINGS)
def test_paper_finding(run, name):
    """Each finding of section III-B on the reduced run. Under the paper's cell rule three
    failed here (Two-Layer less successful than the baselines at 30 Mbit/s, and more BSs
    lowering its P_c): covered islands cut off from their BS and cells touching without a
    shared bin, both gone with the ``coverage`` rule."""
    finding = {f.name: f for f in run[0].findings}[name]
    assert finding.holds, f"{finding.claim}: {finding.measured}"


def test_the_duration_finding_is_the_median_ratio_on_queries_both_answer(run):
    """The metric of two_layer_duration_close_to_shortest_time, recomputed from trials.csv."""
    ratios = [
        float(t["two_layer"]["trip_duration_s"]) / float(t["shortest_time"]["trip_duration_s"])
        for t in by_trial(read_trials(run[1])).values()
        if t["two_layer"]["route_found"] == "1"
    ]
    finding = {f.name: f for f in run[0].findings}["two_layer_duration_close_to_shortest_time"]
    assert finding.measured == f"{np.median(ratios):.3f} over {len(ratios)} queries"


def test_trip_durations_follow_the_paper(run):
    """Fig. cdf_time: Shortest Time has the shortest trips; Greedy s.t. CC the longest tail."""
    summaries = {s.algorithm: s for s in run[0].summaries}
    assert all(
        summaries[a].routes_found == CONFIG.trials for a in ("shortest_time", "greedy", "greedy_cc")
    )
    assert summaries["shortest_time"].median_duration_s <= summaries["greedy"].median_duration_s
    assert summaries["greedy_cc"].p90_duration_s >= summaries["greedy"].p90_duration_s


def test_no_route_is_faster_as_driven_than_shortest_time(run):
    """trials.csv's durations are driven with Remark 3's profile; Shortest Time plans with its
    move costs, so on every trial no algorithm's route is faster as driven."""
    trials = by_trial(read_trials(run[1]))
    assert len(trials) == CONFIG.trials
    for t in trials.values():
        fastest_s = float(t["shortest_time"]["trip_duration_s"])
        for algorithm, row in t.items():
            if row["route_found"] == "1":
                assert float(row["trip_duration_s"]) >= fastest_s - 1e-9, algorithm


DASK_CONFIG = ExperimentConfig(
    trials=12, sweep_trials=6, gamma_mbps=55.0, gamma_sweep_mbps=(30.0, 55.0), bs_counts=(4, 9)
)


def test_a_run_on_a_local_dask_cluster_is_byte_identical_to_the_local_run(scenario_path, tmp_path):
    """``ccav experiment --scheduler``: 2 worker processes on loopback, no dashboard."""
    from dask.distributed import LocalCluster

    local, remote = tmp_path / "local", tmp_path / "dask"
    run_experiment(local, seed=SEED, workers=2, scenario=scenario_path, config=DASK_CONFIG)
    with LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        run_experiment(
            remote,
            seed=SEED,
            scenario=scenario_path,
            config=DASK_CONFIG,
            scheduler=cluster.scheduler_address,
        )
    names = [p.name for p in local.iterdir() if p.suffix in (".csv", ".json")]
    assert "trials.csv" in names and len(names) >= 5
    for name in names:
        assert (remote / name).read_bytes() == (local / name).read_bytes(), name
