"""The paper's routing experiment (section III-B), offline and in-process.

Every trial draws a random ESM and one random start/goal query (``trial_plan``); the four
algorithms route it on the cells of the radio model at that ESM (``point_model``), one trial
at every point (``trial_run``), the trials spread over worker processes or a Dask cluster
(``parallel``); the results are written as tables, CSVs and figures (``result_files``).

Points evaluated: the main run (the scenario's BSs, gamma_mbps) on all trials (Figs. cdf_time,
cdf_coverage); a gamma sweep on the scenario's BSs (Fig. coverage_snr) and a BS-count sweep
(lattice placement snapped to RIs, at gamma_mbps; Figs. coverage_bs, satisfactory_bs) on the
first ``sweep_trials`` trials (FULL: all 10,000). The BS-count lattices follow the scenario's
channel reuse (``Scenario.lattice_channels``). Each point's coverage table is computed once, on
the workers, before the trials (``prepare``).
"""

from __future__ import annotations

import pathlib
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.builder import CellBuilder
from ccav_core.experiments.findings import Finding, evaluate, write_findings
from ccav_core.experiments.metrics import AlgorithmSummary, TripOutcome, summarise
from ccav_core.experiments.parallel import available_cores, parallel_map
from ccav_core.experiments.point_model import PointModel, coverage_table
from ccav_core.experiments.result_files import run_parameters, write_outputs
from ccav_core.experiments.trial_plan import (
    ALGORITHMS,
    DEFAULT_SEED,
    FULL,
    QUICK,
    ExperimentConfig,
    deployment_counts,
    deployments,
)
from ccav_core.experiments.trial_run import TrialOutcome, TrialSetup, run_trials
from ccav_core.model.radio import RadioModel
from ccav_core.model.scenario import Scenario, load_scenario


@dataclass(frozen=True)
class ExperimentResult:
    """Summaries of the main run, of every sweep point, and the files written."""

    summaries: list[AlgorithmSummary]
    gamma_sweep: dict[float, list[AlgorithmSummary]]
    bs_sweep: dict[int, list[AlgorithmSummary]]
    findings: list[Finding]
    parameters: dict
    paths: list[pathlib.Path]


@dataclass(frozen=True, eq=False)
class _TableSetup:
    """What the coverage-table jobs need: a job (deployment, gamma) builds its radio model."""

    scenario: Scenario
    layout: BinLayout
    bs_xy_m: tuple[NDArray[np.float64], ...]
    bs_count: tuple[int, ...]  # BSs of each deployment's lattice (0: the scenario's own)


def _radio(setup: _TableSetup, deployment: int) -> RadioModel:
    """The radio model of a deployment (0: the scenario's own; a sweep lattice of ``count``
    BSs gets the scenario's reuse pattern, ``Scenario.lattice_channels``)."""
    loaded = setup.scenario
    if deployment == 0:
        return loaded.radio_model()
    channels = loaded.lattice_channels(setup.bs_count[deployment])
    return RadioModel(
        loaded.network, setup.bs_xy_m[deployment], loaded.radio, loaded.seed, channels
    )


def _table_job(setup: _TableSetup, key: tuple[int, float]) -> NDArray[np.bool_]:
    deployment, gamma_mbps = key
    loaded = setup.scenario
    return coverage_table(
        setup.layout,
        _radio(setup, deployment),
        loaded.speed_classes_mps,
        gamma_mbps,
        loaded.epsilon,
    )


def prepare(
    config: ExperimentConfig, seed: int, workers: int, scenario: str | None
) -> tuple[
    Scenario, TrialSetup, list[tuple[int, float]], list[NDArray[np.float64]], dict[int, int]
]:
    """The scenario, the workers' setup (coverage tables on ``workers`` processes, covered runs
    per class), the (deployment, gamma) key of each point, the BS deployments and the
    deployment of each BS count."""
    loaded = load_scenario(scenario)
    network, speeds = loaded.network, loaded.speed_classes_mps
    layout = BinLayout(network, loaded.bin_length_m)
    bs_xy, bs_index = deployments(loaded, config.bs_counts)
    builders = [
        CellBuilder(layout, xy, loaded.cell_rule, loaded.handover_tolerance_m) for xy in bs_xy
    ]
    keys = list(
        dict.fromkeys(
            [
                (0, config.gamma_mbps),
                *((0, g) for g in config.gamma_sweep_mbps),
                *((bs_index[k], config.gamma_mbps) for k in config.bs_counts),
            ]
        )
    )
    tables = parallel_map(
        _table_job,
        _TableSetup(loaded, layout, tuple(bs_xy), deployment_counts(bs_index, len(bs_xy))),
        keys,
        workers,
        None,
        "coverage tables",
    )
    points = tuple(
        PointModel(g, loaded.epsilon, speeds, builders[d], table)
        for (d, g), table in zip(keys, tables)
    )
    for point in points:
        _ = point.run_table  # and class_runs: once here, not in every worker
    setup = TrialSetup(
        network, loaded.bin_length_m, speeds, seed, min(config.sweep_trials, config.trials), points
    )
    return loaded, setup, keys, bs_xy, bs_index


def run_experiment(
    output_dir: pathlib.Path,
    quick: bool = False,
    seed: int = DEFAULT_SEED,
    workers: int | None = None,
    scenario: str | None = None,
    config: ExperimentConfig | None = None,
    scheduler: str | None = None,
) -> ExperimentResult:
    """Run the experiment (``config``, else FULL or QUICK) on ``scenario`` (a YAML path; None:
    the packaged Manhattan one) with ``workers`` processes (None: one per available core,
    ``available_cores``), or its trials on the Dask distributed scheduler at ``scheduler``
    (e.g. "tcp://10.0.0.5:8786"); the files are the same whatever the workers or scheduler.
    Write the figures, their CSVs, trials.csv, summary.csv and parameters.json into
    ``output_dir``."""
    config = config or (QUICK if quick else FULL)
    workers = available_cores() if workers is None else workers
    loaded, setup, keys, bs_xy, bs_index = prepare(config, seed, workers, scenario)
    outcomes = run_trials(setup, config.trials, workers, scheduler)

    def summary(key: tuple[int, float], trials: int) -> list[AlgorithmSummary]:
        return summarise(_point_outcomes(outcomes[:trials], keys.index(key)))

    main = _point_outcomes(outcomes, 0)
    gamma_sweep = {g: summary((0, g), setup.sweep_trials) for g in config.gamma_sweep_mbps}
    bs_sweep = {
        k: summary((bs_index[k], config.gamma_mbps), setup.sweep_trials) for k in config.bs_counts
    }
    parameters = run_parameters(loaded, config, seed, quick, bs_xy, bs_index)
    summaries = summarise(main)
    paths = write_outputs(
        output_dir,
        main,
        len(loaded.bs_xy_m),
        summaries,
        gamma_sweep,
        bs_sweep,
        parameters,
        config.gamma_mbps,
    )
    greedy_cc = ALGORITHMS.index("greedy_cc")
    findings = evaluate(
        main,
        summaries,
        gamma_sweep,
        bs_sweep,
        np.array([o.segments[0, greedy_cc] for o in outcomes], dtype=np.int64),
        np.array([o.cc_segment_bound for o in outcomes], dtype=np.int64),
    )
    paths += write_findings(findings, output_dir)
    return ExperimentResult(summaries, gamma_sweep, bs_sweep, findings, parameters, paths)


def _point_outcomes(outcomes: Sequence[TrialOutcome], point: int) -> list[TripOutcome]:
    """TripOutcomes of every trial (in order) and algorithm at one point."""
    return [
        TripOutcome(
            a,
            bool(o.found[point, i]),
            float(o.duration_s[point, i]),
            float(o.covered_fraction[point, i]),
        )
        for o in outcomes
        for i, a in enumerate(ALGORITHMS)
    ]
