"""The findings of the paper's section III-B as checks on an experiment's results.

Each ``Finding`` carries the paper's claim, the metric CCAV measures for it, the measured value
and whether the claim holds. ``ccav experiment`` writes them (findings.csv, findings.json) at
full size; the test suite evaluates the same functions on a reduced run.
"""

from __future__ import annotations

import csv
import json
import pathlib
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.experiments.metrics import AlgorithmSummary, TripOutcome

CLOSE_DURATION_RATIO = 1.25  # "close": Two-Layer's median duration ratio to Shortest Time's
STEP_MIN_SHARE = 0.01  # a CDF step: at least this share of Greedy s.t. CC's trips at its bound
STEP_MIN_RATIO = 1.5  # ... whose median duration is at least this many times the others'


@dataclass(frozen=True)
class Finding:
    name: str
    claim: str  # the paper's words, condensed
    metric: str  # what CCAV measures for it
    measured: str
    holds: bool


def _by_algorithm(summaries: Sequence[AlgorithmSummary]) -> dict[str, AlgorithmSummary]:
    return {s.algorithm: s for s in summaries}


def _series(sweep: dict, field: str) -> dict[str, list[float]]:
    """Per algorithm, ``field`` at every sweep point in order."""
    points = [_by_algorithm(s) for s in sweep.values()]
    return {a: [getattr(p[a], field) for p in points] for a in points[0]}


def _fmt(values: Sequence[float], scale: float = 1.0) -> str:
    return "/".join(f"{scale * v:.1f}" for v in values)


def _points(values: Sequence[float]) -> str:
    """Sweep x values: 30/40/50 (no trailing zeros)."""
    return "/".join(f"{v:g}" for v in values)


def evaluate(
    main: Sequence[TripOutcome],
    summaries: Sequence[AlgorithmSummary],
    gamma_sweep: dict[float, list[AlgorithmSummary]],
    bs_sweep: dict[int, list[AlgorithmSummary]],
    greedy_cc_segments: NDArray[np.int64],
    greedy_cc_bound: NDArray[np.int64],
) -> list[Finding]:
    """The seven findings; ``main`` is trial-major (every algorithm of trial 0, then 1, ...),
    ``greedy_cc_segments`` / ``greedy_cc_bound`` per trial: RSs of its route and its CC bound."""
    per = _by_algorithm(summaries)
    trials: dict[str, list[TripOutcome]] = {}
    for outcome in main:
        trials.setdefault(outcome.algorithm, []).append(outcome)
    return [
        _two_layer_full_coverage(trials["two_layer"]),
        _shortest_time_covers_worse(per["shortest_time"], per["greedy"]),
        *_gamma_sweep_findings(gamma_sweep),
        *_bs_sweep_findings(bs_sweep),
        _duration_close(trials["two_layer"], trials["shortest_time"]),
        _greedy_cc_steps(trials["greedy_cc"], greedy_cc_segments, greedy_cc_bound),
    ]


def _two_layer_full_coverage(two_layer: Sequence[TripOutcome]) -> Finding:
    """Two-Layer's routes are covered all the way (main run)."""
    found = [o.covered_fraction for o in two_layer if o.route_found]
    return Finding(
        "two_layer_full_coverage",
        "Two-Layer routes are covered 100 % of the time (P_c = 100 %)",
        "min P_c over Two-Layer's routes (routes found)",
        f"{100 * min(found):.1f} % over {len(found)} routes" if found else "no route",
        bool(found) and min(found) >= 1.0 - 1e-12,
    )


def _shortest_time_covers_worse(st: AlgorithmSummary, greedy: AlgorithmSummary) -> Finding:
    """Shortest Time covers less than Greedy w/o CC (main run)."""
    return Finding(
        "shortest_time_covers_worse_than_greedy",
        "Shortest Time has a worse P_c than Greedy w/o CC (fast roads, Doppler)",
        "mean P_c, Shortest Time vs Greedy w/o CC (main run)",
        f"{100 * st.mean_covered_fraction:.1f} % vs {100 * greedy.mean_covered_fraction:.1f} %",
        st.mean_covered_fraction < greedy.mean_covered_fraction,
    )


def _gamma_sweep_findings(gamma_sweep: dict[float, list[AlgorithmSummary]]) -> list[Finding]:
    """The gamma sweep: successful trips fall as gamma rises; Two-Layer has the most at every
    gamma."""
    gammas = list(gamma_sweep)
    success = _series(gamma_sweep, "success_pct")
    falls = {a: all(b <= c for b, c in zip(v[1:], v)) and v[-1] < v[0] for a, v in success.items()}
    best = [
        g
        for g, s in gamma_sweep.items()
        if all(_by_algorithm(s)["two_layer"].success_pct >= x.success_pct for x in s)
    ]
    return [
        Finding(
            "success_falls_with_gamma",
            "successful trips fall as gamma rises, for every algorithm",
            f"successful trips (%) at gamma {_points(gammas)} Mbit/s: never rising, last < first",
            "; ".join(f"{a} {_fmt(v)}" for a, v in success.items()),
            all(falls.values()),
        ),
        Finding(
            "two_layer_most_successful_every_gamma",
            "Two-Layer has the most successful trips at every gamma",
            "gammas where Two-Layer's successful trips >= every other algorithm's",
            f"{len(best)} of {len(gammas)}"
            + "".join(f"; not at {g:g} Mbit/s" for g in gammas if g not in best),
            len(best) == len(gammas),
        ),
    ]


def _bs_sweep_findings(bs_sweep: dict[int, list[AlgorithmSummary]]) -> list[Finding]:
    """The BS-count sweep: P_c and successful trips rise with the number of BSs."""
    counts = list(bs_sweep)
    findings = []
    for field, label, scale in (
        ("mean_covered_fraction", "mean P_c (%)", 100.0),
        ("success_pct", "successful trips (%)", 1.0),
    ):
        values = _series(bs_sweep, field)
        rises = {
            a: all(c >= b for b, c in zip(v, v[1:])) and v[-1] > v[0] for a, v in values.items()
        }
        findings.append(
            Finding(
                f"more_bss_raise_{'pc' if scale > 1 else 'success'}",
                f"{label} rise with the number of BSs (with CCR fewer BSs are needed)",
                f"{label} at {_points(counts)} BSs, every algorithm: never falling, last > first",
                "; ".join(f"{a} {_fmt(v, scale)}" for a, v in values.items()),
                all(rises.values()),
            )
        )
    return findings


def _duration_close(
    two_layer: Sequence[TripOutcome], shortest_time: Sequence[TripOutcome]
) -> Finding:
    """Two-Layer's trips last about as long as Shortest Time's (main run, query by query)."""
    ratio = [
        t.trip_duration_s / s.trip_duration_s
        for t, s in zip(two_layer, shortest_time)
        if t.route_found and s.route_found and s.trip_duration_s > 0
    ]
    median_ratio = float(np.median(ratio)) if ratio else float("nan")
    return Finding(
        "two_layer_duration_close_to_shortest_time",
        "Two-Layer's trip duration is close to Shortest Time's",
        f"median of T_two_layer / T_shortest_time on the queries both answer "
        f"(close: <= {CLOSE_DURATION_RATIO})",
        f"{median_ratio:.3f} over {len(ratio)} queries",
        bool(ratio) and median_ratio <= CLOSE_DURATION_RATIO,
    )


def _greedy_cc_steps(
    greedy_cc: Sequence[TripOutcome],
    greedy_cc_segments: NDArray[np.int64],
    greedy_cc_bound: NDArray[np.int64],
) -> Finding:
    """Greedy s.t. CC's duration CDF steps where its backtracking reaches the segment bound."""
    at_bound = greedy_cc_segments >= greedy_cc_bound
    durations = np.array([o.trip_duration_s for o in greedy_cc])
    found_cc = np.array([o.route_found for o in greedy_cc])
    hit, rest = durations[at_bound & found_cc], durations[~at_bound & found_cc]
    step = float(np.median(hit) / np.median(rest)) if len(hit) and len(rest) else float("nan")
    share = float(at_bound.mean()) if len(at_bound) else 0.0
    return Finding(
        "greedy_cc_cdf_steps_at_segment_bound",
        "Greedy s.t. CC's duration CDF steps where its backtracking reaches the segment bound",
        f"share of its trips driving >= the CC segment bound (>= {STEP_MIN_SHARE:.0%}) and "
        f"their median duration over the others' (>= {STEP_MIN_RATIO})",
        f"{100 * share:.1f} % of trips, median ratio {step:.2f}",
        share >= STEP_MIN_SHARE and step >= STEP_MIN_RATIO,
    )


def write_findings(findings: Sequence[Finding], output_dir: pathlib.Path) -> list[pathlib.Path]:
    """findings.csv and findings.json in ``output_dir``."""
    paths = [output_dir / "findings.csv", output_dir / "findings.json"]
    with open(paths[0], "w", newline="") as file:
        writer = csv.writer(file, lineterminator="\n")
        writer.writerow(["name", "claim", "metric", "measured", "holds"])
        writer.writerows([f.name, f.claim, f.metric, f.measured, int(f.holds)] for f in findings)
    paths[1].write_text(json.dumps([asdict(f) for f in findings], indent=2) + "\n")
    return paths


def format_findings(findings: Sequence[Finding]) -> str:
    """A Markdown table: claim, metric, measured, holds."""
    lines = ["| paper's claim | CCAV's metric | measured | holds |", "| --- | --- | --- | --- |"]
    lines += [
        f"| {f.claim} | {f.metric} | {f.measured} | {'yes' if f.holds else 'no'} |"
        for f in findings
    ]
    return "\n".join(lines)
