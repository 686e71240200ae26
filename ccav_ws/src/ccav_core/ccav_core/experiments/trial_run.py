"""One trial of the experiment at every point it is evaluated at (``run_trial``), and all trials
in chunks on the workers (``run_trials``).

Shortest Time and Greedy w/o CC do not look at the cells, so their routes are computed once per
trial and only their P_c is evaluated per point; every distinct route of a trial is driven once
(its duration, the bins of its samples); the trial's RoadGraph is shared by its points.
The CC algorithms (``is_cc``) run only when both ends of the query lie in some cell. Trip
durations are those of Remark 3's speed profile (``move_cost.driven_duration_s``:
braking before a slower segment, as the fleet drives). ``scripts/bench_experiment.py`` measures the cost per
ESM-point against a baseline revision on the same ESMs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.experiments.parallel import parallel_map
from ccav_core.experiments.point_model import (
    PointModel,
    bins_covered_fraction,
    trace_bins,
    trial_query,
)
from ccav_core.experiments.trial_plan import ALGORITHMS, Trial, random_trial
from ccav_core.model.road_path import RoadPath
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.baselines import (
    GREEDY_CC,
    LookedUpMask,
    RoadGraph,
    default_max_cc_segments,
)
from ccav_core.routing.facade import RoutingSnapshot
from ccav_core.routing.move_cost import driven_duration_s
from ccav_core.routing.registry import ALGORITHMS as REGISTRY
from ccav_core.sim.trip import drive

ROAD_ALGORITHMS = tuple(
    a for a in ALGORITHMS if not REGISTRY[a].uses_cells
)  # routes independent of the cells
CHUNK_TRIALS = 8  # trials per task sent to a worker


@dataclass(frozen=True, eq=False)
class TrialSetup:
    """What a worker needs (inherited by forked workers, scattered to Dask ones); points[0] is
    the main run."""

    network: RoadNetwork
    bin_length_m: float
    speeds_mps: tuple[float, ...]
    seed: int
    sweep_trials: int
    points: tuple[PointModel, ...]


@dataclass(frozen=True)
class TrialOutcome:
    """Per computed point and algorithm: route found, duration (s), P_c, RSs of the route; and
    the trial's Greedy s.t. CC segment bound (``default_max_cc_segments``)."""

    found: NDArray[np.bool_]
    duration_s: NDArray[np.float64]
    covered_fraction: NDArray[np.float64]
    segments: NDArray[np.int64]
    cc_segment_bound: int


def _ends_in_cells(snapshot: RoutingSnapshot, trial: Trial) -> bool:
    """Whether the trial's start RI lies in some cell and its goal can be arrived at in one;
    otherwise no CC route (``is_cc``) exists, as ``TwoLayerIndex.route`` first tests, and no
    search is needed."""
    layered = snapshot.maps[0].layered
    return layered.starts_in_cells(trial.start) and layered.ends_in_cells(trial.goal)


@dataclass
class _GreedyCcRoutes:
    """Greedy s.t. CC's routes of one trial, each with the RSs its walk looked up in its
    CC-drivable mask and their values there: at a point whose mask has those values, the walk
    (the same road, query and seed) makes the same moves, so the route is reused."""

    found: list[tuple[NDArray[np.int64], NDArray[np.bool_], RoadPath | None]]

    def route(self, snapshot: RoutingSnapshot, trial: Trial) -> RoadPath | None:
        mask = snapshot.maps[0].layered.segment_cc_drivable
        for looked_up, values, path in self.found:
            if np.array_equal(mask[looked_up], values):
                return path
        recorded = LookedUpMask(mask)
        path = GREEDY_CC.route(snapshot.road, recorded, trial_query(trial))
        looked_up = recorded.looked_up
        self.found.append((looked_up, mask[looked_up], path))
        return path


def _run_chunk(setup: TrialSetup, trials: Sequence[int]) -> list[TrialOutcome]:
    return [run_trial(setup, t) for t in trials]


def run_trial(setup: TrialSetup, index: int) -> TrialOutcome:
    """Trial ``index`` at the main point and, for the first sweep_trials, at every sweep point."""
    network = setup.network
    trial = random_trial(network, setup.speeds_mps, setup.seed, index)
    computed = setup.points if index < setup.sweep_trials else setup.points[:1]
    shape = (len(computed), len(ALGORITHMS))
    road_graph = RoadGraph(network, trial.esm_speeds_mps)
    outcome = TrialOutcome(
        np.zeros(shape, bool),
        np.full(shape, np.nan),
        np.zeros(shape),
        np.zeros(shape, np.int64),
        default_max_cc_segments(road_graph, trial.start, trial.goal),
    )
    road: dict[str, RoadPath | None] = {}  # the cell-independent routes, once
    greedy_cc = _GreedyCcRoutes([])
    # Per distinct route (many repeat over the points): its Remark 3 duration, the (class,
    # bin) and duration of its trace's samples (the points share one BinLayout: ``prepare``).
    driven: dict[tuple[int, ...], tuple[float, tuple, NDArray[np.float64]]] = {}
    for p, point in enumerate(computed):
        snapshot = point.snapshot(trial, road_graph)
        for a, algorithm in enumerate(ALGORITHMS):
            if algorithm in road:
                path = road[algorithm]
            elif REGISTRY[algorithm].is_cc and not _ends_in_cells(snapshot, trial):
                continue  # no route: not found, P_c 0
            elif algorithm == GREEDY_CC.name:
                path = greedy_cc.route(snapshot, trial)
            else:
                path = point.route(snapshot, trial, algorithm)
                if algorithm in ROAD_ALGORITHMS:
                    road[algorithm] = path
            if path is None:
                continue
            segments = path.segment_ids
            if segments not in driven:
                trace = drive(network, segments, trial.esm_speeds_mps, setup.bin_length_m)
                driven[segments] = (
                    driven_duration_s(network, segments, trial.esm_speeds_mps),
                    trace_bins(trace, point.builder.layout, point.speeds_mps),
                    trace.dt_s,
                )
            duration_s, bins, dt_s = driven[segments]
            outcome.found[p, a] = True
            outcome.duration_s[p, a] = duration_s
            outcome.covered_fraction[p, a] = bins_covered_fraction(point.best_covered, bins, dt_s)
            outcome.segments[p, a] = len(segments)
    return outcome


def run_trials(
    setup: TrialSetup, trials: int, workers: int, scheduler: str | None
) -> list[TrialOutcome]:
    """All trials in order, in chunks of CHUNK_TRIALS (see ``parallel_map``)."""
    chunks = [range(i, min(i + CHUNK_TRIALS, trials)) for i in range(0, trials, CHUNK_TRIALS)]
    batches = parallel_map(_run_chunk, setup, chunks, workers, scheduler, f"ESMs (x{CHUNK_TRIALS})")
    return [outcome for batch in batches for outcome in batch]
