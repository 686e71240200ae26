"""The experiment's files: trials.csv, summary.csv, each figure's CSV and PNG, and
parameters.json (everything the results depend on, so a rerun gives identical files)."""

from __future__ import annotations

import csv
import dataclasses
import hashlib
import json
import math
import pathlib
from collections.abc import Sequence
from importlib import resources

import numpy as np
from numpy.typing import NDArray

from ccav_core.experiments.metrics import (
    SUMMARY_CSV_COLUMNS,
    AlgorithmSummary,
    TripOutcome,
    summary_csv_rows,
)
from ccav_core.experiments.plots import plot_cdfs, plot_sweep
from ccav_core.experiments.trial_plan import ALGORITHMS, ExperimentConfig
from ccav_core.model.scenario import Scenario

TRIAL_COLUMNS = (
    "trial",
    "algorithm",
    "gamma_mbps",
    "n_bs",
    "route_found",
    "trip_duration_s",
    "covered_fraction",
    "success",
)
SWEEP_FIGURES = (  # name, x column, summary field, x label, y label, title
    (
        "coverage_snr",
        "gamma_mbps",
        "success_pct",
        "gamma (Mbit/s)",
        "successful trips (%)",
        "Successful trips vs gamma",
    ),
    (
        "coverage_bs",
        "n_bs",
        "mean_covered_fraction",
        "number of BSs",
        "mean P_c (%)",
        "Mean P_c vs BSs",
    ),
    (
        "satisfactory_bs",
        "n_bs",
        "success_pct",
        "number of BSs",
        "successful trips (%)",
        "Successful trips vs BSs",
    ),
)


def run_parameters(
    scenario: Scenario,
    config: ExperimentConfig,
    seed: int,
    quick: bool,
    bs_xy: list[NDArray[np.float64]],
    bs_index: dict[int, int],
) -> dict:
    """Everything the results depend on (a rerun with these gives identical files)."""
    return {
        "seed": seed,
        "quick": quick,
        **dataclasses.asdict(config),
        "scenario": {
            "name": scenario.name,
            "source": _relative_source(scenario),
            "text_sha256": hashlib.sha256(scenario.text.encode()).hexdigest(),
            "radio_seed": scenario.seed,
            "epsilon": scenario.epsilon,
            "bin_length_m": scenario.bin_length_m,
            "speed_classes_mps": list(scenario.speed_classes_mps),
            "bs_xy_m": scenario.bs_xy_m.tolist(),
            "channel_reuse": scenario.channel_reuse,
            "bs_channels": None if scenario.bs_channels is None else scenario.bs_channels.tolist(),
        },
        "bs_sweep_xy_m": {str(k): bs_xy[d].tolist() for k, d in bs_index.items()},
        "bs_sweep_channel_reuse": max(scenario.channel_reuse, 1),
        "algorithms": list(ALGORITHMS),
        "seeding": "trial t: s = SeedSequence((seed, t)).generate_state(1)[0]; ESM = EsmSpec('random', "
        "speed_classes_mps).speeds(network, seed=s); start, goal = C[default_rng((s, 2)).choice("
        "len(C), 2, replace=False)], C = the RIs of the largest strongly connected component; "
        "greedy baselines: route(..., seed=s)",
        "pairs_component_intersections": int(len(scenario.network.largest_component)),
    }


def _relative_source(scenario: Scenario) -> str:
    """The scenario file without the machine's directories: "ccav_core/scenarios/NAME" for a
    packaged one, else the file name (its text's sha256 identifies it)."""
    path = pathlib.Path(scenario.source)
    packaged = pathlib.Path(str(resources.files("ccav_core") / "scenarios")).resolve()
    return f"ccav_core/scenarios/{path.name}" if path.parent.resolve() == packaged else path.name


def write_outputs(
    output_dir: pathlib.Path,
    main: list[TripOutcome],
    n_bs: int,
    summaries: list[AlgorithmSummary],
    gamma_sweep: dict[float, list[AlgorithmSummary]],
    bs_sweep: dict[int, list[AlgorithmSummary]],
    parameters: dict,
    gamma_mbps: float,
) -> list[pathlib.Path]:
    """Write parameters.json, trials.csv, summary.csv and the figures with their CSVs into
    ``output_dir``; the paths written."""
    output_dir.mkdir(parents=True, exist_ok=True)
    paths = [output_dir / "parameters.json", output_dir / "trials.csv", output_dir / "summary.csv"]
    paths[0].write_text(json.dumps(parameters, indent=2) + "\n")
    _write_csv(
        paths[1],
        TRIAL_COLUMNS,
        [
            (
                i // len(ALGORITHMS),
                o.algorithm,
                gamma_mbps,
                n_bs,
                int(o.route_found),
                "" if math.isnan(o.trip_duration_s) else repr(o.trip_duration_s),
                repr(o.covered_fraction),
                int(o.success),
            )
            for i, o in enumerate(main)
        ],
    )
    _write_csv(paths[2], SUMMARY_CSV_COLUMNS, summary_csv_rows(summaries))
    paths += plot_cdfs(main, output_dir, gamma_mbps)  # Figs. cdf_time, cdf_coverage
    for name, x_name, field, xlabel, ylabel, title in SWEEP_FIGURES:
        sweep, fixed = (
            (gamma_sweep, f"{n_bs} BSs")
            if x_name == "gamma_mbps"
            else (bs_sweep, f"gamma = {gamma_mbps:g} Mbit/s")
        )
        rows = [
            (x, s.algorithm, s.trips, s.routes_found, getattr(s, field))
            for x, ss in sweep.items()
            for s in ss
        ]
        _write_csv(
            output_dir / f"{name}.csv", (x_name, "algorithm", "trips", "routes_found", field), rows
        )
        scale = 100.0 if field == "mean_covered_fraction" else 1.0
        points = {a: [(x, y * scale) for x, b, _, _, y in rows if b == a] for a in ALGORITHMS}
        paths += [
            output_dir / f"{name}.csv",
            plot_sweep(
                points,
                xlabel,
                ylabel,
                f"{title} ({fixed}, {rows[0][2]} ESMs)",
                output_dir / f"{name}.png",
            ),
        ]
    return paths


def _write_csv(path: pathlib.Path, header: Sequence[str], rows) -> None:
    with open(path, "w", newline="") as file:
        writer = csv.writer(file, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(rows)
