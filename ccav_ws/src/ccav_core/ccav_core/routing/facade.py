"""The routing query façade (called by the router node and the CLI; no ROS imports).

A ``RoutingSnapshot`` is immutable: the road network, the ESM speeds and their revision, and
the cell maps of several gammas with everything precomputed for them (``LayeredCells`` and the
two-layer tables). Build it once per cell-map / ESM update (``build_snapshot``;
``update_snapshot`` recomputes only what changed) and answer any number of ``route`` calls on
it. A request for gamma uses the map of the smallest available gamma_map >= gamma
(conservative); above every map is GAMMA_UNAVAILABLE. Remark 1: with
``allow_gamma_relaxation`` a CC algorithm that finds no route retries on the next lower maps.
``route`` never raises for a bad request; it answers a status. A query without a route is
UNREACHABLE when no trip at all joins start to goal on the road network (drivable segments,
allowed moves: ``RoadGraph.reachable``), else NO_ROUTE (no route satisfying the algorithm).
"""

from __future__ import annotations

import bisect
import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from enum import IntEnum
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.cells.types import CellMap
from ccav_core.model.arrays import check_speeds
from ccav_core.model.road_path import RoadPath
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.algorithm import RouteQuery, RoutingAlgorithm
from ccav_core.routing.baselines import RoadGraph
from ccav_core.routing.cell_graph import CellGraphError, LayeredCells, build_layered_cells
from ccav_core.routing.registry import ALGORITHMS, DEFAULT_ALGORITHM
from ccav_core.routing.two_layer import TWO_LAYER, TwoLayerIndex, build_two_layer
from ccav_core.routing.two_layer_batch import route_many as route_two_layer_many

DEFAULT_MAX_TOP_LAYER_PATHS = 10_000
GAMMA_TOLERANCE_MBPS = 1e-9  # a map serves requests up to this much above its gamma


class RouteStatus(IntEnum):
    """Outcome of a route request; values equal ccav_msgs/srv/GetRoute STATUS_* constants (the
    router maps them by value). OFF_NETWORK and INTERNAL_ERROR are set by the router node: a
    position beyond the snap tolerance, an exception caught at the service boundary."""

    OK = 0
    NO_ROUTE = 1
    UNKNOWN_START = 2
    UNKNOWN_GOAL = 3
    OFF_NETWORK = 4
    INVALID_GAMMA = 5
    GAMMA_UNAVAILABLE = 6
    UNKNOWN_ALGORITHM = 7
    NO_CELL_MAP = 8
    INTERNAL_ERROR = 9
    UNREACHABLE = 10


@dataclass(frozen=True)
class RouteResult:
    """Answer to one route request (NaN / empty fields when there is no route)."""

    status: RouteStatus
    message: str
    algorithm: str
    intersection_ids: tuple[int, ...] = ()
    segment_ids: tuple[int, ...] = ()
    trip_duration_s: float = math.nan
    length_m: float = math.nan
    covered_fraction: float = math.nan  # share of trip time inside the cells of the map used
    cell_sequence: tuple[int, ...] = ()  # BS ids of the cells crossed (two_layer*)
    gamma_used_mbps: float = math.nan
    planning_time_s: float = 0.0
    top_layer_paths: int = 0  # two_layer_paper: complete top-layer paths evaluated
    enumeration_truncated: bool = False  # two_layer_paper: the bound cut Step 1 short
    cell_map_revision: int = 0
    esm_revision: int = 0


@dataclass(frozen=True, eq=False)
class MapRouting:
    """Everything precomputed for one cell map."""

    layered: LayeredCells
    index: TwoLayerIndex

    @property
    def cell_map(self) -> CellMap:
        return self.layered.cell_map

    @property
    def gamma_mbps(self) -> float:
        return self.layered.gamma_mbps


@dataclass(frozen=True, eq=False)
class RoutingSnapshot:
    """Immutable routing state: network, ESM (+ revision), one MapRouting per gamma (ascending)."""

    network: RoadNetwork
    esm_speeds_mps: NDArray[np.float64]
    esm_revision: int
    maps: tuple[MapRouting, ...]
    road: RoadGraph = field(repr=False)

    @cached_property
    def gammas_mbps(self) -> tuple[float, ...]:
        return tuple(m.gamma_mbps for m in self.maps)

    @property
    def tables_nbytes(self) -> int:
        """Memory of the precomputed two-layer tables of all maps."""
        return sum(m.index.nbytes for m in self.maps)


def build_snapshot(
    network: RoadNetwork,
    esm_speeds_mps: ArrayLike,
    cell_maps: Iterable[CellMap] = (),
    esm_revision: int = 0,
    previous: RoutingSnapshot | None = None,
) -> RoutingSnapshot:
    """A snapshot for these cell maps (distinct gammas) and ESM. With ``previous``, the map of
    the same gamma is updated incrementally: only cells whose GammaCell or segment speeds
    changed get new graphs and tables. Raises ValueError (CellGraphError) on bad input."""
    same_esm = previous is not None and esm_speeds_mps is previous.esm_speeds_mps
    esm = (
        previous.esm_speeds_mps
        if same_esm
        else check_speeds(esm_speeds_mps, network.n_segments, CellGraphError)
    )
    ordered = sorted(cell_maps, key=lambda cm: cm.gamma_mbps)
    gammas = [cm.gamma_mbps for cm in ordered]
    if not all(math.isfinite(g) and g > 0 for g in gammas) or len(set(gammas)) != len(gammas):
        raise ValueError("cell_maps: gammas must be finite, > 0 and distinct")
    old = (
        {}
        if previous is None or previous.network is not network
        else {m.gamma_mbps: m for m in previous.maps}
    )
    maps = []
    for cell_map in ordered:
        before = old.get(cell_map.gamma_mbps)
        # The same ESM as before is passed as the object the previous map holds (not re-checked).
        map_esm = before.layered.esm_speeds_mps if same_esm and before else esm
        layered = build_layered_cells(network, map_esm, cell_map, before and before.layered)
        maps.append(MapRouting(layered, build_two_layer(layered, before and before.index)))
    road = previous.road if same_esm and previous.network is network else RoadGraph(network, esm)
    return RoutingSnapshot(network, esm, int(esm_revision), tuple(maps), road)


def update_snapshot(
    snapshot: RoutingSnapshot,
    cell_maps: Iterable[CellMap] | None = None,
    esm_speeds_mps: ArrayLike | None = None,
    esm_revision: int | None = None,
) -> RoutingSnapshot:
    """A new snapshot with the given parts replaced, recomputing only what changed."""
    return build_snapshot(
        snapshot.network,
        snapshot.esm_speeds_mps if esm_speeds_mps is None else esm_speeds_mps,
        [m.cell_map for m in snapshot.maps] if cell_maps is None else cell_maps,
        snapshot.esm_revision if esm_revision is None else esm_revision,
        previous=snapshot,
    )


def route(
    snapshot: RoutingSnapshot,
    start: int,
    goal: int,
    gamma_mbps: float,
    algorithm: str = DEFAULT_ALGORITHM,
    allow_gamma_relaxation: bool = False,
    seed: int = 0,
    max_top_layer_paths: int = DEFAULT_MAX_TOP_LAYER_PATHS,
    started_s: float | None = None,
) -> RouteResult:
    """Route between RIs ``start`` and ``goal`` for rate requirement ``gamma_mbps``.

    ``algorithm``: a name of ``registry.ALGORITHMS`` ("" is the default, two_layer). ``seed`` drives
    the greedy baselines (an integer, taken modulo 2**64); ``max_top_layer_paths`` bounds
    two_layer_paper's Step 1 (<= 0: the default). start == goal is a zero-length route (OK, one RI,
    covered_fraction 1 when the RI is in a cell, else 0). ``planning_time_s`` counts from
    ``started_s`` (a ``time.perf_counter()`` value, e.g. when a service got the request; default:
    this call)."""
    began = time.perf_counter() if started_s is None else started_s
    name = algorithm or DEFAULT_ALGORITHM

    def answer(status: RouteStatus, message: str, **fields) -> RouteResult:
        return RouteResult(
            status,
            message,
            name,
            planning_time_s=time.perf_counter() - began,
            esm_revision=snapshot.esm_revision,
            **fields,
        )

    n = snapshot.network.n_intersections
    algorithm_entry = ALGORITHMS.get(name) if isinstance(name, str) else None
    if algorithm_entry is None:
        return answer(
            RouteStatus.UNKNOWN_ALGORITHM,
            f"unknown algorithm {algorithm!r}; one of {list(ALGORITHMS)}",
        )
    if not _is_intersection(start, n):
        return answer(
            RouteStatus.UNKNOWN_START, f"start {start!r} is not an intersection id in [0, {n})"
        )
    if not _is_intersection(goal, n):
        return answer(
            RouteStatus.UNKNOWN_GOAL, f"goal {goal!r} is not an intersection id in [0, {n})"
        )
    gamma = _as_gamma(gamma_mbps)
    if gamma is None:
        return answer(
            RouteStatus.INVALID_GAMMA, f"gamma_mbps {gamma_mbps!r} must be finite and > 0"
        )
    if not snapshot.maps:
        return answer(RouteStatus.NO_CELL_MAP, "no gamma-rate cell map available yet")
    gammas = snapshot.gammas_mbps
    first = bisect.bisect_left(gammas, gamma - GAMMA_TOLERANCE_MBPS)
    if first == len(gammas):
        return answer(
            RouteStatus.GAMMA_UNAVAILABLE,
            f"gamma {gamma:g} Mbit/s is above every available cell map {list(gammas)}",
        )
    cc = algorithm_entry.is_cc
    relax = allow_gamma_relaxation and cc
    tried = [first, *range(first - 1, -1, -1)] if relax else [first]
    max_paths = (
        int(max_top_layer_paths)
        if isinstance(max_top_layer_paths, (int, np.integer)) and max_top_layer_paths > 0
        else DEFAULT_MAX_TOP_LAYER_PATHS
    )
    for i in tried:
        prepared = snapshot.maps[i]
        path, paths_evaluated, truncated = _solve(
            snapshot, prepared, algorithm_entry, int(start), int(goal), int(seed), max_paths
        )
        if path is not None:
            break
    fields = dict(
        gamma_used_mbps=prepared.gamma_mbps,
        top_layer_paths=paths_evaluated,
        enumeration_truncated=truncated,
        cell_map_revision=prepared.cell_map.revision,
    )
    if path is None and not snapshot.road.reachable(int(start), int(goal)):
        return answer(
            RouteStatus.UNREACHABLE,
            f"goal {goal} is unreachable from start {start} on the road network "
            "(drivable segments, allowed turns), whatever gamma",
            **fields,
        )
    if path is None:
        lowest = f" (relaxed down to {prepared.gamma_mbps:g})" if relax else ""
        reason = algorithm_entry.no_route_reason
        cut = "; top-layer enumeration was truncated" if truncated else ""
        outside = _outside_every_cell(prepared.layered, int(start), int(goal)) if cc else ""
        return answer(
            RouteStatus.NO_ROUTE,
            f"{reason} at gamma {gammas[first]:g} Mbit/s{lowest}{cut}{outside}",
            **fields,
        )
    relaxed = f", relaxed from {gammas[first]:g}" if prepared is not snapshot.maps[first] else ""
    return _found(snapshot, prepared, name, cc, path, paths_evaluated, truncated, relaxed, began)


def _found(
    snapshot: RoutingSnapshot,
    prepared: MapRouting,
    name: str,
    cc: bool,
    path: RoadPath,
    paths_evaluated: int,
    truncated: bool,
    relaxed: str,
    began: float,
) -> RouteResult:
    """The OK answer of ``route`` for a route found on map ``prepared``."""
    return RouteResult(
        RouteStatus.OK,
        f"{name} route at gamma {prepared.gamma_mbps:g} Mbit/s{relaxed}",
        name,
        intersection_ids=path.intersection_ids,
        segment_ids=path.segment_ids,
        trip_duration_s=path.trip_duration_s,
        length_m=path.length_m,
        covered_fraction=_covered_fraction(prepared.layered, path, cc),
        cell_sequence=path.cell_sequence,
        gamma_used_mbps=prepared.gamma_mbps,
        planning_time_s=time.perf_counter() - began,
        top_layer_paths=paths_evaluated,
        enumeration_truncated=truncated,
        cell_map_revision=prepared.cell_map.revision,
        esm_revision=snapshot.esm_revision,
    )


def route_many(
    snapshot: RoutingSnapshot, queries: Sequence[tuple], started_s: float | None = None
) -> list[RouteResult]:
    """``route(snapshot, *query)`` for each query (``route``'s arguments after the snapshot, from
    start, goal and gamma_mbps on), in order (``planning_time_s`` counts from
    ``started_s`` for all). The two-layer queries (``two_layer`` or the default algorithm)
    between distinct RIs are routed in one compiled pass per cell map
    (``two_layer_batch.route_many``: the same answers); the others, and the queries that pass
    finds no route for, by ``route``."""
    began = time.perf_counter() if started_s is None else started_s
    answers: list[RouteResult | None] = [None] * len(queries)
    by_map: dict[int, list[int]] = {}
    n, gammas = snapshot.network.n_intersections, snapshot.gammas_mbps
    for q, (start, goal, gamma_mbps, algorithm, *_) in enumerate(queries):
        gamma = _as_gamma(gamma_mbps)
        if (
            algorithm in ("", TWO_LAYER.name)
            and _is_intersection(start, n)
            and _is_intersection(goal, n)
            and start != goal
            and gamma is not None
        ):
            first = bisect.bisect_left(gammas, gamma - GAMMA_TOLERANCE_MBPS)
            if first < len(gammas):
                by_map.setdefault(first, []).append(q)
    for first, chosen in by_map.items():
        prepared = snapshot.maps[first]
        paths = route_two_layer_many(
            prepared.index, [queries[q][0] for q in chosen], [queries[q][1] for q in chosen]
        )
        for q, path in zip(chosen, paths):
            if path is not None:
                answers[q] = _found(
                    snapshot, prepared, TWO_LAYER.name, True, path, 0, False, "", began
                )
    return [
        answer if answer is not None else route(snapshot, *query, started_s=began)
        for answer, query in zip(answers, queries)
    ]


def _solve(
    snapshot: RoutingSnapshot,
    prepared: MapRouting,
    algorithm: RoutingAlgorithm,
    start: int,
    goal: int,
    seed: int,
    max_paths: int,
) -> tuple[RoadPath | None, int, bool]:
    """(route or None, top-layer paths evaluated, enumeration truncated) on one cell map."""
    if start == goal:
        cells = prepared.layered.cells_at(start)[0][:1].tolist() if algorithm.is_cc else []
        return RoadPath((start,), (), 0.0, 0.0, tuple(cells)), 0, False
    return tuple(algorithm.solve(snapshot, prepared, RouteQuery(start, goal, seed, max_paths)))


def _outside_every_cell(layered: LayeredCells, start: int, goal: int) -> str:
    """Why a CC route cannot exist on this map: "; start is in no γ-rate cell" and/or the goal
    ("" when both ends lie in some cell). With relaxation it is judged on the lowest map tried."""
    ends = (("start", layered.cells_at(start)[0]), ("goal", layered.arrivals_at(goal)[0]))
    return "".join(f"; {end} is in no γ-rate cell" for end, cells in ends if not len(cells))


def _covered_fraction(layered: LayeredCells, path: RoadPath, cc_route: bool) -> float:
    """Share of the trip time inside the map's cells (1 for CC routes, by construction)."""
    if path.trip_duration_s <= 0:
        return 1.0 if len(layered.cells_at(path.intersection_ids[0])[0]) else 0.0
    if cc_route:
        return 1.0
    seg = np.asarray(path.segment_ids, dtype=np.int64)
    time_s = layered.network.segment_length_m[seg] / layered.esm_speeds_mps[seg]
    return float(np.dot(time_s, layered.segment_covered_fraction[seg]) / time_s.sum())


def _is_intersection(value: object, n: int) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool) and 0 <= value < n


def _as_gamma(value: object) -> float | None:
    if isinstance(value, bool):
        return None
    try:
        gamma = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return None
    return gamma if math.isfinite(gamma) and gamma > 0 else None
