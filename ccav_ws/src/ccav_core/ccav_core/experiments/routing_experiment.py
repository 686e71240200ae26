"""The paper's routing experiment (section III-B), offline and in-process.

Every trial draws a random ESM (each RS's speed uniform from the scenario's speed classes, the
paper's {10, 20, 30} m/s) and one random start/goal query (two distinct RIs); the four
algorithms route it. The cells are the radio model's at that ESM: coverage per bin, BS and
speed class does not depend on the ESM, so it is tabulated once per (BS deployment, gamma)
(``coverage_table``) with its covered runs per speed class (``PointModel.class_runs``), and at
an ESM each segment keeps the runs of its ESM speed class (``PointModel.runs``). The cells of
those runs stay arrays (``CellBuilder.cell_table``) and their cell-layered expansion is built
from the arrays (``run_cells.RunLayered``: the expansion ``build_layered_cells`` gives for the
CellMap, tested equal), so no CellMap objects are made on the trials' path.
Trip durations are those of Remark 3's speed profile (``remark3_duration_s``: braking before a
slower segment, as the fleet drives). P_c is the ground truth of ``trip.covered_fraction`` (the
radio model at each segment's ESM speed), looked up per bin (``lookup_covered_fraction``: the
trace samples are the bins).

Points evaluated: the main run (the scenario's BSs, gamma_mbps) on all trials (Figs. cdf_time,
cdf_coverage); a gamma sweep on the scenario's BSs (Fig. coverage_snr) and a BS-count sweep
(lattice placement snapped to RIs, at gamma_mbps; Figs. coverage_bs, satisfactory_bs) on the
first ``sweep_trials`` trials (FULL: all 10,000). The BS-count lattices follow the scenario's
channel reuse (``Scenario.lattice_channels``). Shortest Time and Greedy w/o CC do not look at
the cells, so their routes are computed once per trial and only their P_c is evaluated per
point; every distinct route of a trial is driven once (its duration, the bins of its samples);
the trial's RoadGraph is shared by its points. Two-Layer answers the trial's one query
by one search on the cell-layered expansion (``RunLayered.fastest_route``, the route of
``layered.fastest_cc_route``: the scheme's optimum, tested equal), run only when both ends
of the query lie in some cell. ``scripts/bench_experiment.py`` measures the cost per
ESM-point against a baseline revision on the same ESMs.

Seeds: trial t uses ``trial_seed(seed, t)`` for its ESM (``EsmSpec.speeds``), its query
(``default_rng((trial seed, 2))``) and the greedy baselines, so results do not depend on how
trials are spread over the workers (forked processes, Linux, one BLAS thread each; or the
workers of a Dask distributed cluster, ``scheduler``): both give byte-identical files.
"""

from __future__ import annotations

import csv
import ctypes
import dataclasses
import gc
import hashlib
import json
import math
import multiprocessing
import pathlib
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from functools import cached_property
from importlib import resources

import numpy as np
from numpy.typing import NDArray
from tqdm import tqdm

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.builder import CellBuilder, CoveredRuns
from ccav_core.cells.model_cells import model_covered_bins
from ccav_core.cells.types import CellMap
from ccav_core.experiments.findings import Finding, evaluate, write_findings
from ccav_core.experiments.metrics import (
    SUMMARY_CSV_COLUMNS,
    AlgorithmSummary,
    TripOutcome,
    summarise,
    summary_csv_rows,
)
from ccav_core.experiments.plots import plot_cdfs, plot_sweep
from ccav_core.kernels import kernel
from ccav_core.model.bs_placement import lattice_positions
from ccav_core.model.radio import RadioModel
from ccav_core.model.road_path import RoadPath
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.model.scenario import EsmSpec, Scenario, load_scenario
from ccav_core.routing.algorithm import RouteQuery
from ccav_core.routing.baselines import RoadGraph, default_max_cc_segments
from ccav_core.routing.facade import DEFAULT_MAX_TOP_LAYER_PATHS, MapRouting, RoutingSnapshot
from ccav_core.routing.registry import ALGORITHMS as REGISTRY
from ccav_core.routing.registry import PAPER_COMPARISON
from ccav_core.routing.run_cells import RunLayered
from ccav_core.sim.trip import REMARK3_ACCELERATION_MPS2, SpeedProfile, TripTrace, drive

ALGORITHMS = PAPER_COMPARISON  # the four methods of section III-B
ROAD_ALGORITHMS = tuple(
    a for a in ALGORITHMS if not REGISTRY[a].uses_cells
)  # routes independent of the cells
DEFAULT_SEED = 2020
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
CHUNK_TRIALS = 8  # trials per task sent to a worker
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


@dataclass(frozen=True)
class ExperimentConfig:
    """Sizes of the experiment (the seed and scenario are separate)."""

    trials: int
    sweep_trials: int  # the first trials, also evaluated at every sweep point
    gamma_mbps: float
    gamma_sweep_mbps: tuple[float, ...]
    bs_counts: tuple[int, ...]


FULL = ExperimentConfig(
    trials=10_000,
    sweep_trials=10_000,
    gamma_mbps=55.0,
    gamma_sweep_mbps=(30.0, 40.0, 50.0, 55.0, 60.0, 70.0, 80.0),
    bs_counts=tuple(range(9, 34, 4)),
)
QUICK = ExperimentConfig(
    trials=200,
    sweep_trials=100,
    gamma_mbps=55.0,
    gamma_sweep_mbps=(30.0, 40.0, 55.0, 70.0, 80.0),
    bs_counts=(9, 21, 33),
)


@dataclass(frozen=True)
class ExperimentResult:
    """Summaries of the main run, of every sweep point, and the files written."""

    summaries: list[AlgorithmSummary]
    gamma_sweep: dict[float, list[AlgorithmSummary]]
    bs_sweep: dict[int, list[AlgorithmSummary]]
    findings: list[Finding]
    parameters: dict
    paths: list[pathlib.Path]


# ---------------------------------------------------------------------- trials
@dataclass(frozen=True)
class Trial:
    """One random ESM and query."""

    index: int
    seed: int
    esm_speeds_mps: NDArray[np.float64]
    start: int
    goal: int


def trial_seed(seed: int, trial: int) -> int:
    """The seed of trial ``trial``, from the master seed alone."""
    return int(np.random.SeedSequence((seed, trial)).generate_state(1)[0])


def random_trial(network: RoadNetwork, speeds_mps: Sequence[float], seed: int, trial: int) -> Trial:
    """Trial ``trial``: each RS's ESM speed uniform from ``speeds_mps``, two distinct random RIs
    of the network's largest strongly connected component (every RI on the grid), so that the
    road network always joins them."""
    own = trial_seed(seed, trial)
    esm = EsmSpec("random", tuple(speeds_mps)).speeds(network, seed=own)
    candidates = network.largest_component
    start, goal = candidates[
        np.random.default_rng((own, 2)).choice(len(candidates), 2, replace=False)
    ]
    return Trial(trial, own, esm, int(start), int(goal))


def remark3_duration_s(
    network: RoadNetwork, segment_ids: Sequence[int], esm_speeds_mps: NDArray[np.float64]
) -> float:
    """A route's trip duration when driven with Remark 3's speed profile (``trip.SpeedProfile``,
    as the fleet drives it): the ESM speed caps each segment, and the AV brakes before a
    slower segment and accelerates after it at REMARK3_ACCELERATION_MPS2."""
    segments = np.asarray(segment_ids, dtype=np.int64)
    return SpeedProfile.of(
        network.segment_length_m[segments],
        esm_speeds_mps[segments],
        REMARK3_ACCELERATION_MPS2,
    ).duration_s


def speed_class(speeds_mps: NDArray[np.float64], classes_mps: Sequence[float]) -> NDArray[np.int64]:
    """Index of the nearest speed class of each speed."""
    classes = np.asarray(classes_mps, dtype=np.float64)
    return np.searchsorted(0.5 * (classes[1:] + classes[:-1]), speeds_mps)


# ---------------------------------------------------------------------- coverage tables
def coverage_table(
    layout: BinLayout,
    radio: RadioModel,
    speeds_mps: Sequence[float],
    gamma_mbps: float,
    epsilon: float,
) -> NDArray[np.bool_]:
    """(S, n_bins, K): P(rate > gamma) >= 1 - epsilon at bin centres, per speed class."""
    m = layout.network.n_segments
    return np.stack(
        [model_covered_bins(layout, radio, np.full(m, v), gamma_mbps, epsilon) for v in speeds_mps]
    )


def lookup_covered_fraction(
    trace: TripTrace,
    layout: BinLayout,
    best_covered: NDArray[np.bool_],
    speeds_mps: Sequence[float],
) -> float:
    """P_c of a trace sampled every bin length: ``trip.covered_fraction`` by table look-up;
    ``best_covered`` (S, n_bins) says whether some BS meets the requirement in a bin at a class."""
    return bins_covered_fraction(best_covered, trace_bins(trace, layout, speeds_mps), trace.dt_s)


def trace_bins(
    trace: TripTrace, layout: BinLayout, speeds_mps: Sequence[float]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The (speed class, bin) of each sample of a trace (the same at every point)."""
    return speed_class(trace.speed_mps, speeds_mps), layout.bin_index(
        trace.segment_id, trace.offset_m
    )


def bins_covered_fraction(
    best_covered: NDArray[np.bool_],
    bins: tuple[NDArray[np.int64], NDArray[np.int64]],
    dt_s: NDArray[np.float64],
) -> float:
    """P_c of samples at ``bins`` (``trace_bins``) lasting ``dt_s``, as trip.covered_fraction."""
    if len(dt_s) == 0:
        return 1.0
    return 1.0 - float(np.dot(~best_covered[bins], dt_s) / dt_s.sum())


@dataclass(frozen=True, eq=False)
class PointModel:
    """One (BS deployment, gamma) with everything that does not depend on the ESM."""

    gamma_mbps: float
    epsilon: float
    speeds_mps: tuple[float, ...]
    builder: CellBuilder
    covered: NDArray[np.bool_]  # (S, n_bins, K) coverage_table

    @property
    def n_bs(self) -> int:
        return self.builder.n_bs

    @cached_property
    def best_covered(self) -> NDArray[np.bool_]:
        """(S, n_bins): some BS meets the requirement (P_c ground truth per bin)."""
        return self.covered.any(axis=2)

    @cached_property
    def class_runs(self) -> tuple[CoveredRuns, NDArray[np.int64]]:
        """The covered runs of every speed class's mask (``CellBuilder.covered_runs``) that can
        lie in a cell (``CellBuilder.linked_runs``: a run touching no RI and holding no anchor
        bin is in none, whatever the ESM), merged and sorted by (BS, first bin, class), and the
        class of each run."""
        found = []
        for table in self.covered:
            runs = self.builder.covered_runs(table)
            linked = self.builder.linked_runs(runs)
            found.append(CoveredRuns(runs.bs[linked], runs.first[linked], runs.last[linked]))
        classes = np.repeat(np.arange(len(found)), [len(r.bs) for r in found])
        bs, first, last = (
            np.concatenate([getattr(r, f.name) for r in found])
            for f in dataclasses.fields(CoveredRuns)
        )
        order = np.lexsort((classes, first, bs))
        return CoveredRuns(bs[order], first[order], last[order]), classes[order]

    def runs(self, esm_speeds_mps: NDArray[np.float64]) -> CoveredRuns:
        """The covered runs at an ESM that can lie in a cell: each segment's bins judged at its
        ESM speed, i.e. the covered runs of each segment's row of its ESM speed class (runs
        never cross a segment), selected from ``class_runs`` (no per-bin work)."""
        segment, classes, table = self._run_table
        return CoveredRuns(
            *_runs_of_classes(segment, classes, table, speed_class(esm_speeds_mps, self.speeds_mps))
        )

    @cached_property
    def _run_table(self) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
        """``class_runs`` as the segment and class of each run and one (3, R) array of its BS,
        first and last bin (one selection per ESM)."""
        runs, classes = self.class_runs
        segment = self.builder.layout.bin_segment[runs.first]
        return segment, classes, np.stack([runs.bs, runs.first, runs.last])

    def cells(self, esm_speeds_mps: NDArray[np.float64]) -> CellMap:
        """The gamma-rate cells at an ESM (of ``runs``)."""
        return self.builder.build_from_runs(
            self.runs(esm_speeds_mps), self.gamma_mbps, self.epsilon
        )

    def snapshot(self, trial: Trial, road: RoadGraph | None = None) -> RoutingSnapshot:
        """A RoutingSnapshot of this point's cells at the trial's ESM for the trial's one query:
        its map is the cell-layered expansion built from the cells' arrays (``RunLayered``, the
        expansion ``build_layered_cells`` gives for ``cells``, without the CellMap objects),
        with ``road`` (the trial's RoadGraph, the same at every point) shared."""
        network, esm = self.builder.layout.network, trial.esm_speeds_mps
        layered = RunLayered.of(network, esm, self.builder.cell_table(self.runs(esm)))
        maps = (_OneQueryMapRouting(layered),)
        return RoutingSnapshot(network, esm, 0, maps, road or RoadGraph(network, esm))

    def route(self, snapshot: RoutingSnapshot, trial: Trial, algorithm: str) -> RoadPath | None:
        """The algorithm's route for the trial's query (its ``solve`` on this point's map, as
        ``facade.route`` calls it; the trial's start and goal are distinct RIs)."""
        query = RouteQuery(trial.start, trial.goal, trial.seed, DEFAULT_MAX_TOP_LAYER_PATHS)
        return REGISTRY[algorithm].solve(snapshot, snapshot.maps[0], query).path

    def covered_fraction(self, trace: TripTrace) -> float:
        return lookup_covered_fraction(
            trace, self.builder.layout, self.best_covered, self.speeds_mps
        )


@kernel
def _runs_of_classes(
    run_segment: NDArray[np.int64],
    run_class: NDArray[np.int64],
    table: NDArray[np.int64],
    segment_class: NDArray[np.int64],
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
    """The columns of ``table`` (3, R) whose run is of its segment's class, in order (compiled:
    one selection per ESM and point)."""
    keep = np.empty(len(run_segment), dtype=np.int64)
    n_kept = 0
    for r in range(len(run_segment)):
        if run_class[r] == segment_class[run_segment[r]]:
            keep[n_kept] = r
            n_kept += 1
    kept = keep[:n_kept]
    return table[0][kept], table[1][kept], table[2][kept]


class _OneQueryMapRouting(MapRouting):
    """A MapRouting for the one query of a trial: Greedy s.t. CC reads only
    ``layered.segment_cc_drivable`` and Two-Layer only ``index.route``, so both are served by a
    ``RunLayered``."""

    def __init__(self, layered: RunLayered) -> None:
        object.__setattr__(self, "layered", layered)
        object.__setattr__(self, "index", _OneQueryIndex(layered))


@dataclass(frozen=True, eq=False)
class _OneQueryIndex:
    """Stands in for the TwoLayerIndex in ``TwoLayer.solve``: the two-layer scheme's route is
    the fastest walk in the cell-layered expansion (its Step 2 tables and overlay only make
    many queries fast), so one query is one Dijkstra on it (``RunLayered.fastest_route``, the
    route of ``fastest_cc_route``; equal durations to ``TwoLayerIndex.route`` are tested)."""

    layered: RunLayered

    def route(self, start: int, goal: int) -> RoadPath | None:
        return self.layered.fastest_route(start, goal)


def _ends_in_cells(snapshot: RoutingSnapshot, trial: Trial) -> bool:
    """Whether the trial's start RI lies in some cell and its goal can be arrived at in one;
    otherwise no CC route (``is_cc``) exists, as ``TwoLayerIndex.route`` first tests, and no
    search is needed."""
    layered = snapshot.maps[0].layered
    return layered.starts_in_cells(trial.start) and layered.ends_in_cells(trial.goal)


# ---------------------------------------------------------------------- workers
@dataclass(frozen=True, eq=False)
class _Setup:
    """What a worker needs (inherited by forked workers, scattered to Dask ones); points[0] is
    the main run."""

    network: RoadNetwork
    bin_length_m: float
    speeds_mps: tuple[float, ...]
    seed: int
    sweep_trials: int
    points: tuple[PointModel, ...]


@dataclass(frozen=True)
class _TrialOutcome:
    """Per computed point and algorithm: route found, duration (s), P_c, RSs of the route; and
    the trial's Greedy s.t. CC segment bound (``default_max_cc_segments``)."""

    found: NDArray[np.bool_]
    duration_s: NDArray[np.float64]
    covered_fraction: NDArray[np.float64]
    segments: NDArray[np.int64]
    cc_segment_bound: int


_WORKER: dict[str, _Setup] = {}  # this process's setup, set once per worker by _init_worker
OPENBLAS_SET_THREADS = (
    "scipy_openblas_set_num_threads64_",
    "scipy_openblas_set_num_threads",
    "openblas_set_num_threads",
)


def _one_blas_thread() -> None:
    """One OpenBLAS thread in this process (Linux): two workers' spin-waiting BLAS threads on two
    cores slow both down."""
    with open("/proc/self/maps") as maps:
        libraries = sorted(
            {line.split()[-1] for line in maps if "openblas" in line.rsplit("/", 1)[-1]}
        )
    for path in libraries:
        library = ctypes.CDLL(path)
        setter = next(
            (getattr(library, name) for name in OPENBLAS_SET_THREADS if hasattr(library, name)),
            None,
        )
        if setter is not None:
            setter(1)


def _init_worker(shared: object, pool: bool) -> None:
    if pool:
        _one_blas_thread()
    _WORKER["shared"] = shared


def _call(job: tuple) -> object:
    """``function(shared, item)`` on this process's shared state (see ``_map``)."""
    function, item = job
    return function(_WORKER["shared"], item)


def _call_on_dask(shared: object, function, item) -> object:
    """``function(shared, item)`` in a Dask worker (one BLAS thread per worker process)."""
    if "blas" not in _WORKER:
        _one_blas_thread()
        _WORKER["blas"] = True
    return function(shared, item)


def _map(
    function, shared: object, items: Sequence, workers: int, scheduler: str | None, desc: str
) -> list:
    """``[function(shared, item) for item in items]``, in order: in this process (workers <= 1),
    on ``workers`` forked processes that inherit ``shared``, or on the Dask distributed
    scheduler at ``scheduler`` (``shared`` scattered once to every worker)."""
    results: list = []
    with tqdm(total=len(items), desc=desc, file=sys.stderr) as bar:
        if scheduler is not None:
            from dask.distributed import Client

            with Client(scheduler, set_as_default=False) as client:
                remote = client.scatter(shared, broadcast=True, hash=False)
                futures = [
                    client.submit(_call_on_dask, remote, function, item, pure=False)
                    for item in items
                ]
                for future in futures:
                    results.append(future.result())
                    bar.update()
        elif workers <= 1:
            _init_worker(shared, pool=False)
            try:
                for item in items:
                    results.append(function(shared, item))
                    bar.update()
            finally:
                _WORKER.clear()
        else:
            # The children must never collect the parent's objects: garbage of a library with
            # threads (e.g. rclpy handles in a process that ran nodes) finalised in a forked
            # child crashes it. So collect here, then freeze every object before the fork
            # (CPython's fork idiom; the children also share those pages instead of copying).
            gc.collect()
            gc.freeze()
            try:
                with ProcessPoolExecutor(
                    workers, multiprocessing.get_context("fork"), _init_worker, (shared, True)
                ) as pool:
                    for result in pool.map(_call, [(function, item) for item in items]):
                        results.append(result)
                        bar.update()
            finally:
                gc.unfreeze()
    return results


def _run_chunk(setup: _Setup, trials: Sequence[int]) -> list[_TrialOutcome]:
    return [_run_trial(setup, t) for t in trials]


def _run_trial(setup: _Setup, index: int) -> _TrialOutcome:
    """Trial ``index`` at the main point and, for the first sweep_trials, at every sweep point."""
    network = setup.network
    trial = random_trial(network, setup.speeds_mps, setup.seed, index)
    computed = setup.points if index < setup.sweep_trials else setup.points[:1]
    shape = (len(computed), len(ALGORITHMS))
    road_graph = RoadGraph(network, trial.esm_speeds_mps)
    outcome = _TrialOutcome(
        np.zeros(shape, bool),
        np.full(shape, np.nan),
        np.zeros(shape),
        np.zeros(shape, np.int64),
        default_max_cc_segments(road_graph, trial.start, trial.goal),
    )
    road: dict[str, RoadPath | None] = {}  # the cell-independent routes, once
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
                    remark3_duration_s(network, segments, trial.esm_speeds_mps),
                    trace_bins(trace, point.builder.layout, point.speeds_mps),
                    trace.dt_s,
                )
            duration_s, bins, dt_s = driven[segments]
            outcome.found[p, a] = True
            outcome.duration_s[p, a] = duration_s
            outcome.covered_fraction[p, a] = bins_covered_fraction(point.best_covered, bins, dt_s)
            outcome.segments[p, a] = len(segments)
    return outcome


def _run_all(
    setup: _Setup, trials: int, workers: int, scheduler: str | None
) -> list[_TrialOutcome]:
    """All trials in order, in chunks of CHUNK_TRIALS (see ``_map``)."""
    chunks = [range(i, min(i + CHUNK_TRIALS, trials)) for i in range(0, trials, CHUNK_TRIALS)]
    batches = _map(_run_chunk, setup, chunks, workers, scheduler, f"ESMs (x{CHUNK_TRIALS})")
    return [outcome for batch in batches for outcome in batch]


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


# ---------------------------------------------------------------------- the experiment
def deployments(
    scenario: Scenario, bs_counts: Sequence[int]
) -> tuple[list[NDArray[np.float64]], dict[int, int]]:
    """BS deployments: the scenario's first, then ``count`` BSs on a lattice snapped to RIs for
    each count (the scenario's own when equal); and the deployment index of each count."""
    network = scenario.network
    found, index = [scenario.bs_xy_m], {}
    for count in bs_counts:
        xy = network.intersection_xy_m[
            network.nearest_intersection(lattice_positions(count, network.bounding_box_m()))
        ]
        same = [i for i, other in enumerate(found) if np.array_equal(other, xy)]
        if not same:
            found.append(xy)
        index[count] = same[0] if same else len(found) - 1
    return found, index


def _deployment_counts(bs_index: dict[int, int], n_deployments: int) -> tuple[int, ...]:
    """BS count of each deployment's lattice (0 for the scenario's own, deployment 0)."""
    counts = [0] * n_deployments
    for count, deployment in bs_index.items():
        if deployment:
            counts[deployment] = count
    return tuple(counts)


def prepare(
    config: ExperimentConfig, seed: int, workers: int, scenario: str | None
) -> tuple[Scenario, _Setup, list[tuple[int, float]], list[NDArray[np.float64]], dict[int, int]]:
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
    tables = _map(
        _table_job,
        _TableSetup(loaded, layout, tuple(bs_xy), _deployment_counts(bs_index, len(bs_xy))),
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
        _ = point._run_table  # and class_runs: once here, not in every worker
    setup = _Setup(
        network, loaded.bin_length_m, speeds, seed, min(config.sweep_trials, config.trials), points
    )
    return loaded, setup, keys, bs_xy, bs_index


def run_experiment(
    output_dir: pathlib.Path,
    quick: bool = False,
    seed: int = DEFAULT_SEED,
    workers: int = 2,
    scenario: str | None = None,
    config: ExperimentConfig | None = None,
    scheduler: str | None = None,
) -> ExperimentResult:
    """Run the experiment (``config``, else FULL or QUICK) on ``scenario`` (a YAML path; None:
    the packaged Manhattan one) with ``workers`` processes, or its trials on the Dask distributed
    scheduler at ``scheduler`` (e.g. "tcp://10.0.0.5:8786"; same results); write the figures, their CSVs,
    trials.csv, summary.csv and parameters.json into ``output_dir``."""
    config = config or (QUICK if quick else FULL)
    loaded, setup, keys, bs_xy, bs_index = prepare(config, seed, workers, scenario)
    outcomes = _run_all(setup, config.trials, workers, scheduler)

    def summary(key: tuple[int, float], trials: int) -> list[AlgorithmSummary]:
        return summarise(_point_outcomes(outcomes[:trials], keys.index(key)))

    main = _point_outcomes(outcomes, 0)
    gamma_sweep = {g: summary((0, g), setup.sweep_trials) for g in config.gamma_sweep_mbps}
    bs_sweep = {
        k: summary((bs_index[k], config.gamma_mbps), setup.sweep_trials) for k in config.bs_counts
    }
    parameters = _parameters(loaded, config, seed, quick, bs_xy, bs_index)
    summaries = summarise(main)
    paths = _write_outputs(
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


def _point_outcomes(outcomes: Sequence[_TrialOutcome], point: int) -> list[TripOutcome]:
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


def _parameters(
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


# ---------------------------------------------------------------------- outputs
def _write_outputs(
    output_dir: pathlib.Path,
    main: list[TripOutcome],
    n_bs: int,
    summaries: list[AlgorithmSummary],
    gamma_sweep: dict[float, list[AlgorithmSummary]],
    bs_sweep: dict[int, list[AlgorithmSummary]],
    parameters: dict,
    gamma_mbps: float,
) -> list[pathlib.Path]:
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
