"""Lemma 2's allocation against the equal split, driven under the same demand: predicted flows
(eq. (flow) from each run's channels) beside the measured entries, per cell and per road.

Input: two recordings of the same scenario, seeds and trips, one with the allocator's default
objective (Lemma 2) and one with `objective: equal_split` (docs/traffic_measured.md, "Lemma 2
against the equal split"). Each is read by `ccav eval`'s own evaluation
(ccav_bringup.evaluate), so the measured flows are its visits per minute and the predictions
its: per cell, F_m* = eq. (flow) at N = N(B) and v* from the last cell control; per one-way
road crossing two or more cells, F_ij = (l_ij / L_i) phi_i B_i under the run's allocation and
under the equal split. Prints per cell, per road the spread along it (max / min of its parts;
Lemma 2 predicts 1) and, across cells and roads, the coefficient of variation, predicted and
measured. Run after `export CCAV_ROOT=$PWD && . scripts/env.sh`:

    python scripts/lemma2_vs_equal_split.py LEMMA2.mcap EQUAL_SPLIT.mcap
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

import numpy as np

from ccav_bringup.evaluate import evaluate
from ccav_core.capacity.measured import format_capacity
from ccav_core.sim.measured_flows import FlowMeasurement, spread

RUNS = ("Lemma 2", "equal split")


def variation(values: list[float]) -> float:
    """Coefficient of variation (population standard deviation / mean); nan without a mean."""
    array = np.asarray(values, dtype=float)
    return float(array.std() / array.mean()) if len(array) and array.mean() > 0 else float("nan")


def ratio(values: list[float]) -> float:
    """max / min (inf when the smallest is 0)."""
    return spread(tuple(values)) if values else float("nan")


def measured(bag: Path) -> tuple[FlowMeasurement, object]:
    with tempfile.TemporaryDirectory() as output:
        evaluation = evaluate(bag, Path(output))
    if evaluation.flows is None or not evaluation.flows.cells:
        raise SystemExit(f"{bag}: no trip samples, cell map or cell controls")
    return evaluation.flows, evaluation


def cell_table(flows: dict[str, FlowMeasurement]) -> None:
    print(
        "| BS | N, Lemma 2 | N, equal split | F_m* predicted, Lemma 2 | measured, Lemma 2 "
        "| F_m* predicted, equal split | measured, equal split |"
    )
    print("| ---: " * 7 + "|")
    by_bs = {run: {c.bs_id: c for c in f.cells} for run, f in flows.items()}
    for bs in sorted(set(by_bs[RUNS[0]]) | set(by_bs[RUNS[1]])):
        row = [str(bs)]
        cells = [by_bs[run].get(bs) for run in RUNS]
        row += [str(c.max_controllable_avs) if c else "–" for c in cells]
        for c in cells:
            row += (
                [f"{c.lemma1_capacity_av_per_min:.1f}", f"{c.measured_av_per_min:.2f}"]
                if c
                else ["–", "–"]
            )
        print("| " + " | ".join(row) + " |")


def summary_rows(flows: dict[str, FlowMeasurement]) -> None:
    print()
    print(
        "| across the cells with AVs, and the roads crossing two or more cells "
        "| Lemma 2 run | equal-split run |"
    )
    print("| --- | ---: | ---: |")
    rows: dict[str, list[str]] = {}
    for run in RUNS:
        f = flows[run]
        cells = [c for c in f.cells if c.mean_avs > 0]
        predicted = [c.lemma1_capacity_av_per_min for c in cells]
        entries = [c.measured_av_per_min for c in cells]
        roads = f.roads
        along_predicted = [spread(r.lemma2_av_per_min) for r in roads]
        along_other = [spread(r.equal_split_av_per_min) for r in roads]
        along_measured = [spread(r.measured_av_per_min) for r in roads]
        road_predicted = [min(r.lemma2_av_per_min) for r in roads]
        road_measured = [float(np.mean(r.measured_av_per_min)) for r in roads]
        values = {
            "cells with AVs": str(len(cells)),
            "cells: CV of F_m*, predicted": f"{variation(predicted):.2f}",
            "cells: CV of entries per minute, measured": f"{variation(entries):.2f}",
            "cells: max / min of F_m*, predicted": f"{ratio(predicted):.2f}",
            "cells: max / min of entries, measured": f"{ratio(entries):.2f}",
            "cells: correlation of F_m* and entries": (
                f"{np.corrcoef(predicted, entries)[0, 1]:.2f}" if len(cells) > 1 else "–"
            ),
            "roads compared (every part's BS with channels)": str(len(roads)),
            "roads: median spread along a road, predicted (this run's channels)": (
                f"{np.median(along_predicted):.2f}" if roads else "–"
            ),
            "roads: median spread along a road, predicted under the equal split": (
                f"{np.median(along_other):.2f}" if roads else "–"
            ),
            "roads: median spread along a road, measured": (
                f"{np.median(along_measured):.2f}" if roads else "–"
            ),
            "roads: share with measured spread finite (every part entered)": (
                f"{np.mean(np.isfinite(along_measured)):.0%}" if roads else "–"
            ),
            "roads: CV of road flow f_j, predicted": f"{variation(road_predicted):.2f}",
            "roads: CV of road flow (mean of its parts), measured": (
                f"{variation(road_measured):.2f}"
            ),
        }
        for name, value in values.items():
            rows.setdefault(name, []).append(value)
    for name, values in rows.items():
        print(f"| {name} | " + " | ".join(values) + " |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("lemma2_bag", type=Path, help="the run with Lemma 2's allocation")
    parser.add_argument("equal_split_bag", type=Path, help="the run with objective equal_split")
    arguments = parser.parse_args()
    flows, evaluations = {}, {}
    for run, bag in zip(RUNS, (arguments.lemma2_bag, arguments.equal_split_bag)):
        flows[run], evaluations[run] = measured(bag)
        trips = evaluations[run].outcomes
        durations = [t.trip_duration_s for t in trips if t.route_found]
        print(
            f"{run}: {bag}, {flows[run].window_s:.0f} s of trips, {len(trips)} trips, "
            f"{len(durations)} routed, median duration {np.median(durations):.0f} s"
        )
        if evaluations[run].capacity is not None:
            print(f"  {format_capacity(evaluations[run].capacity)}")
    print(f"load average {' '.join(f'{x:.1f}' for x in os.getloadavg())}")
    print()
    cell_table(flows)
    summary_rows(flows)


if __name__ == "__main__":
    main()
