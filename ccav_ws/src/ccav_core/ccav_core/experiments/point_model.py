"""One point of the experiment (a BS deployment and gamma, ``PointModel``): its coverage tables,
its cells at an ESM and the algorithms' routes on them.

The cells are the radio model's at the trial's ESM: coverage per bin, BS and speed class does
not depend on the ESM, so it is tabulated once per (BS deployment, gamma) (``coverage_table``)
with its covered runs per speed class (``PointModel.class_runs``), and at an ESM each segment
keeps the runs of the class it is judged at (``PointModel.runs``: the slowest class at or above
its ESM speed, ``speed_classes.judged_class``; none above the fastest). The cells of those runs
stay arrays (``CellBuilder.cell_table``) and their cell-layered expansion is built from the arrays
(``run_cells.RunLayered``: the expansion ``build_layered_cells`` gives for the CellMap, tested
equal), so no CellMap objects are made on the trials' path. Two-Layer answers the trial's one
query by one search on the cell-layered expansion (``RunLayered.fastest_route``, the route of
``layered.fastest_cc_route``: the scheme's optimum, tested equal). P_c is the ground truth of
``trip.covered_fraction`` (the radio model at each segment's ESM speed), looked up per bin
(``lookup_covered_fraction``: the trace samples are the bins).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.builder import CellBuilder, CoveredRuns
from ccav_core.cells.model_cells import model_covered_bins
from ccav_core.cells.speed_classes import judged_class
from ccav_core.cells.types import CellMap
from ccav_core.experiments.trial_plan import Trial
from ccav_core.kernels import kernel
from ccav_core.model.radio import RadioModel
from ccav_core.model.road_path import RoadPath
from ccav_core.routing.algorithm import RouteQuery
from ccav_core.routing.baselines import RoadGraph
from ccav_core.routing.facade import DEFAULT_MAX_TOP_LAYER_PATHS, MapRouting, RoutingSnapshot
from ccav_core.routing.registry import ALGORITHMS as REGISTRY
from ccav_core.routing.run_cells import RunLayered
from ccav_core.sim.trip import TripTrace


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
    """P_c of a trace sampled every bin length: ``trip.covered_fraction`` by table look-up
    (exact where the trace drives class speeds, as the experiment's do; a sample between classes
    is judged at the class above); ``best_covered`` (S + 1, n_bins) says whether some BS meets
    the requirement in a bin at a class (row S: above every class, never)."""
    return bins_covered_fraction(best_covered, trace_bins(trace, layout, speeds_mps), trace.dt_s)


def trace_bins(
    trace: TripTrace, layout: BinLayout, speeds_mps: Sequence[float]
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The (judged speed class, bin) of each sample of a trace (the same at every point)."""
    return judged_class(trace.speed_mps, speeds_mps), layout.bin_index(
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
        """(S + 1, n_bins): some BS meets the requirement (P_c ground truth per bin); row S,
        a speed above every class, is never covered."""
        above_every_class = np.zeros((1, self.covered.shape[1]), dtype=bool)
        return np.concatenate([self.covered.any(axis=2), above_every_class])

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
        """The covered runs at an ESM that can lie in a cell: each segment's bins judged at the
        slowest class at or above its ESM speed, i.e. the covered runs of each segment's row of
        that class (none above the fastest; runs never cross a segment), selected from
        ``class_runs`` (no per-bin work)."""
        segment, classes, table = self.run_table
        return CoveredRuns(
            *_runs_of_classes(
                segment, classes, table, judged_class(esm_speeds_mps, self.speeds_mps)
            )
        )

    @cached_property
    def run_table(self) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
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
        return REGISTRY[algorithm].solve(snapshot, snapshot.maps[0], trial_query(trial)).path

    def covered_fraction(self, trace: TripTrace) -> float:
        return lookup_covered_fraction(
            trace, self.builder.layout, self.best_covered, self.speeds_mps
        )


def trial_query(trial: Trial) -> RouteQuery:
    """The trial's one query, seeded with the trial's seed."""
    return RouteQuery(trial.start, trial.goal, trial.seed, DEFAULT_MAX_TOP_LAYER_PATHS)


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
