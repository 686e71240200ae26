"""Trip metrics of the paper's section III-B, per algorithm.

Trip duration statistics are over the trips whose route was found; P_c counts a trip without
a route as 0 % covered and unsuccessful; the successful-trip percentage is the share of all
trips (with or without a route) that were covered 100 % of their driving time.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ccav_core.routing.registry import ALGORITHMS

ALGORITHM_ORDER = tuple(ALGORITHMS)
ALGORITHM_LABELS = {name: algorithm.label for name, algorithm in ALGORITHMS.items()}


@dataclass(frozen=True)
class TripOutcome:
    algorithm: str
    route_found: bool
    trip_duration_s: float
    covered_fraction: float  # P_c in [0, 1]

    @property
    def success(self) -> bool:
        return self.route_found and self.covered_fraction >= 1.0 - 1e-12


@dataclass(frozen=True)
class AlgorithmSummary:
    algorithm: str
    trips: int
    routes_found: int
    median_duration_s: float
    p90_duration_s: float
    mean_covered_fraction: float
    success_pct: float


def summarise(outcomes: Iterable[TripOutcome]) -> list[AlgorithmSummary]:
    """One summary per algorithm, in the paper's order."""
    by_algorithm: dict[str, list[TripOutcome]] = {}
    for outcome in outcomes:
        by_algorithm.setdefault(outcome.algorithm, []).append(outcome)
    order = sorted(
        by_algorithm, key=lambda a: (ALGORITHM_ORDER.index(a) if a in ALGORITHM_ORDER else 99, a)
    )
    summaries = []
    for algorithm in order:
        trips = by_algorithm[algorithm]
        durations = np.array([t.trip_duration_s for t in trips if t.route_found])
        covered = np.array([t.covered_fraction if t.route_found else 0.0 for t in trips])
        summaries.append(
            AlgorithmSummary(
                algorithm,
                len(trips),
                len(durations),
                float(np.median(durations)) if len(durations) else math.nan,
                float(np.percentile(durations, 90)) if len(durations) else math.nan,
                float(covered.mean()),
                100.0 * sum(t.success for t in trips) / len(trips),
            )
        )
    return summaries


# summary.csv (the demo's evaluation and the experiment): every share in percent (0-100)
SUMMARY_CSV_COLUMNS = (
    "algorithm",
    "trips",
    "routes_found",
    "median_duration_s",
    "p90_duration_s",
    "mean_covered_pct",
    "success_pct",
)


def summary_csv_rows(summaries: Iterable[AlgorithmSummary]) -> list[tuple]:
    """The rows of summary.csv under SUMMARY_CSV_COLUMNS (mean P_c in percent, as success_pct)."""
    return [
        (
            s.algorithm,
            s.trips,
            s.routes_found,
            s.median_duration_s,
            s.p90_duration_s,
            100.0 * s.mean_covered_fraction,
            s.success_pct,
        )
        for s in summaries
    ]


def format_table(summaries: list[AlgorithmSummary]) -> str:
    """A plain-text table (also valid Markdown)."""
    lines = [
        "| algorithm | trips | routes | median duration (s) | p90 duration (s) | mean P_c | successful trips |",
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    for s in summaries:
        lines.append(
            f"| {ALGORITHM_LABELS.get(s.algorithm, s.algorithm)} | {s.trips} | {s.routes_found} | "
            f"{s.median_duration_s:.1f} | {s.p90_duration_s:.1f} | {100 * s.mean_covered_fraction:.1f} % | "
            f"{s.success_pct:.1f} % |"
        )
    return "\n".join(lines)
