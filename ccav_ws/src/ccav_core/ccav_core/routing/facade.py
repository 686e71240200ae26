"""The routing query façade (called by the router node and the CLI; no ROS imports).

A ``RoutingSnapshot`` is immutable: the road network, the ESM speeds and their revision, and
the cell maps of several gammas with everything precomputed for them (``LayeredCells`` and the
two-layer tables). Build it once per cell-map / ESM update (``build_snapshot``;
``update_snapshot`` recomputes only what changed) and answer any number of ``route`` calls on
it (``route_many``: a batch, as columns, the two-layer queries in one compiled pass). A
request for gamma uses the map of the smallest available gamma_map >= gamma (conservative);
above every map is GAMMA_UNAVAILABLE. Remark 1: with
``allow_gamma_relaxation`` a CC algorithm that finds no route retries on the next lower maps.
``route`` never raises for a bad request; it answers a status. A query without a route is
UNREACHABLE when no trip at all joins start to goal on the road network (drivable segments,
allowed moves: ``RoadGraph.reachable``), else NO_ROUTE (no route satisfying the algorithm).
"""

from __future__ import annotations

import bisect
import dataclasses
import math
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.cells.types import CellMap
from ccav_core.model.arrays import check_speeds, frozen
from ccav_core.model.road_path import RoadPath
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.algorithm import RouteQuery, RoutingAlgorithm
from ccav_core.routing.baselines import RoadGraph
from ccav_core.routing.batch import STRETCH_DTYPE, RouteColumns, columns_of, merged, offsets_of
from ccav_core.routing.best_effort import (
    ParetoRoutesError,
    best_effort_path,
    check_pareto_routes,
    pareto_paths,
)
from ccav_core.routing.cell_graph import CellGraphError
from ccav_core.routing.layered import LayeredCells, build_layered_cells
from ccav_core.routing.registry import ALGORITHMS, DEFAULT_ALGORITHM
from ccav_core.routing.result import RouteResult, RouteStatus
from ccav_core.routing.two_layer import TWO_LAYER, TwoLayerIndex, build_two_layer
from ccav_core.routing.two_layer_batch import ManyRoutes
from ccav_core.routing.two_layer_batch import route_many as route_two_layer_many

DEFAULT_MAX_TOP_LAYER_PATHS = 10_000
GAMMA_TOLERANCE_MBPS = 1e-9  # a map serves requests up to this much above its gamma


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

    @cached_property
    def cell_bs(self) -> NDArray[np.int64]:
        """The BS of each cell, by cell id (an answer's ``bs_sequence``)."""
        cells = self.cell_map.cells
        return frozen(np.fromiter((c.bs_id for c in cells), np.int64, len(cells)))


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
    best_effort: bool = False,
    pareto_routes: int = 0,
) -> RouteResult:
    """Route between RIs ``start`` and ``goal`` for rate requirement ``gamma_mbps``.

    ``algorithm``: a name of ``registry.ALGORITHMS`` ("" is the default, two_layer). ``seed`` drives
    the greedy baselines (an integer, taken modulo 2**64); ``max_top_layer_paths`` bounds
    two_layer_paper's Step 1 (<= 0: the default). start == goal is a zero-length route (OK, one RI,
    covered_fraction 1 when the RI is in a cell, else 0). ``planning_time_s`` counts from
    ``started_s`` (a ``time.perf_counter()`` value, e.g. when a service got the request; default:
    this call).

    ``best_effort`` (CC algorithms): where no CC route exists but the goal is reachable, the
    answer is the route with the least time outside the cells of the map serving gamma, the
    fastest of those (``best_effort.best_effort_path``), with status BEST_EFFORT and its uncovered
    stretches; an OK or UNREACHABLE answer is unchanged. ``pareto_routes`` k > 0 (at most
    ``MAX_PARETO_ROUTES``, else INVALID_PARETO_ROUTES): the answer also carries up to k routes on
    the Pareto front of duration vs uncovered time on that map (``pareto_front``, fastest first;
    each OK when fully covered, else BEST_EFFORT), whatever the algorithm."""
    began = time.perf_counter() if started_s is None else started_s
    name = algorithm or DEFAULT_ALGORITHM
    request = _checked_request(
        snapshot, name, algorithm, start, goal, gamma_mbps, pareto_routes, began
    )
    if isinstance(request, RouteResult):
        return request
    algorithm_entry, first, k = request
    cc = algorithm_entry.is_cc
    relax = allow_gamma_relaxation and cc
    max_paths = _max_paths(max_top_layer_paths)
    prepared, (path, paths_evaluated, truncated) = _first_route(
        snapshot, first, relax, algorithm_entry, int(start), int(goal), int(seed), max_paths
    )
    served, gamma_served = snapshot.maps[first], snapshot.gammas_mbps[first]
    if path is None:
        result = _not_found(
            snapshot,
            prepared,
            algorithm_entry,
            name,
            int(start),
            int(goal),
            gamma_served,
            relax,
            paths_evaluated,
            truncated,
            began,
        )
        if best_effort and cc and result.status is RouteStatus.NO_ROUTE:
            result = _best_effort(snapshot, served, result, int(start), int(goal), began)
    else:
        relaxed = f", relaxed from {gamma_served:g}" if prepared is not served else ""
        result = found_result(
            snapshot, prepared, name, cc, path, paths_evaluated, truncated, relaxed, began
        )
    if not k or result.status is RouteStatus.UNREACHABLE:
        return result
    paths = pareto_paths(served.layered.uncovered, int(start), int(goal), k)
    front = tuple(_uncovered_answer(snapshot, served, name, p, began) for p in paths)
    return dataclasses.replace(result, pareto_front=front, planning_time_s=_since(began))


def _checked_request(
    snapshot: RoutingSnapshot,
    name: str,
    algorithm: str,
    start: int,
    goal: int,
    gamma_mbps: float,
    pareto_routes: int,
    began: float,
) -> tuple[RoutingAlgorithm, int, int] | RouteResult:
    """``route``'s request checked, in order: (the algorithm, the index of the map serving gamma,
    the Pareto routes asked), or the answer refusing it."""

    def refused(status: RouteStatus, message: str) -> RouteResult:
        return RouteResult(
            status,
            message,
            name,
            planning_time_s=_since(began),
            esm_revision=snapshot.esm_revision,
        )

    n = snapshot.network.n_intersections
    algorithm_entry = ALGORITHMS.get(name) if isinstance(name, str) else None
    if algorithm_entry is None:
        return refused(
            RouteStatus.UNKNOWN_ALGORITHM,
            f"unknown algorithm {algorithm!r}; one of {list(ALGORITHMS)}",
        )
    if not _is_intersection(start, n):
        return refused(
            RouteStatus.UNKNOWN_START, f"start {start!r} is not an intersection id in [0, {n})"
        )
    if not _is_intersection(goal, n):
        return refused(
            RouteStatus.UNKNOWN_GOAL, f"goal {goal!r} is not an intersection id in [0, {n})"
        )
    gamma = _as_gamma(gamma_mbps)
    if gamma is None:
        return refused(
            RouteStatus.INVALID_GAMMA, f"gamma_mbps {gamma_mbps!r} must be finite and > 0"
        )
    try:
        k = check_pareto_routes(pareto_routes)
    except ParetoRoutesError as error:
        return refused(RouteStatus.INVALID_PARETO_ROUTES, str(error))
    if not snapshot.maps:
        return refused(RouteStatus.NO_CELL_MAP, "no gamma-rate cell map available yet")
    gammas = snapshot.gammas_mbps
    first = bisect.bisect_left(gammas, gamma - GAMMA_TOLERANCE_MBPS)
    if first == len(gammas):
        return refused(
            RouteStatus.GAMMA_UNAVAILABLE,
            f"gamma {gamma:g} Mbit/s is above every available cell map {list(gammas)}",
        )
    return algorithm_entry, first, k


def _max_paths(max_top_layer_paths: int) -> int:
    """two_layer_paper's Step 1 bound: ``max_top_layer_paths`` when a positive integer, else the
    default."""
    return (
        int(max_top_layer_paths)
        if isinstance(max_top_layer_paths, (int, np.integer)) and max_top_layer_paths > 0
        else DEFAULT_MAX_TOP_LAYER_PATHS
    )


def _first_route(
    snapshot: RoutingSnapshot,
    first: int,
    relax: bool,
    algorithm: RoutingAlgorithm,
    start: int,
    goal: int,
    seed: int,
    max_paths: int,
) -> tuple[MapRouting, tuple[RoadPath | None, int, bool]]:
    """The first map where ``algorithm`` finds a route, with ``_solve``'s answer there, else the
    last map tried, with its answer: map ``first``, then (``relax``: Remark 1) the lower ones."""
    for i in [first, *range(first - 1, -1, -1)] if relax else [first]:
        prepared = snapshot.maps[i]
        solved = _solve(snapshot, prepared, algorithm, start, goal, seed, max_paths)
        if solved[0] is not None:
            break
    return prepared, solved


def _since(began: float) -> float:
    return time.perf_counter() - began


def _uncovered_answer(
    snapshot: RoutingSnapshot, prepared: MapRouting, name: str, path: RoadPath, began: float
) -> RouteResult:
    """A route chosen for its uncovered time on map ``prepared`` (a best-effort or Pareto
    route): OK when every point of it lies in some cell, else BEST_EFFORT."""
    uncovered = prepared.layered.uncovered
    stretches = uncovered.along(path.segment_ids)
    uncovered_s = float(sum(s.duration_s for s in stretches))
    status = RouteStatus.BEST_EFFORT if stretches else RouteStatus.OK
    return RouteResult(
        status,
        f"{uncovered_s:.1f} s of {path.trip_duration_s:.1f} s outside the gamma-rate cells "
        f"of gamma {prepared.gamma_mbps:g} Mbit/s ({len(stretches)} stretches)",
        name,
        intersection_ids=path.intersection_ids,
        segment_ids=path.segment_ids,
        trip_duration_s=path.trip_duration_s,
        length_m=path.length_m,
        covered_fraction=route_covered_fraction(prepared.layered, path, False),
        gamma_used_mbps=prepared.gamma_mbps,
        planning_time_s=_since(began),
        cell_map_revision=prepared.cell_map.revision,
        esm_revision=snapshot.esm_revision,
        uncovered_s=uncovered_s,
        uncovered_stretches=stretches,
    )


def _best_effort(
    snapshot: RoutingSnapshot,
    prepared: MapRouting,
    no_route: RouteResult,
    start: int,
    goal: int,
    began: float,
) -> RouteResult:
    """The best-effort answer on map ``prepared`` in place of ``no_route`` (NO_ROUTE: the goal
    is reachable, so a route exists)."""
    path = best_effort_path(prepared.layered.uncovered, start, goal)
    found = _uncovered_answer(snapshot, prepared, no_route.algorithm, path, began)
    return dataclasses.replace(
        found,
        status=RouteStatus.BEST_EFFORT,  # no CC route, even where the cells' union covers it
        message=f"best effort: {no_route.message}; {found.message}",
        top_layer_paths=no_route.top_layer_paths,
        enumeration_truncated=no_route.enumeration_truncated,
    )


def _not_found(
    snapshot: RoutingSnapshot,
    prepared: MapRouting,
    algorithm: RoutingAlgorithm,
    name: str,
    start: int,
    goal: int,
    gamma_mbps: float,
    relax: bool,
    paths_evaluated: int,
    truncated: bool,
    began: float,
) -> RouteResult:
    """``route``'s answer when no route was found for gamma_mbps (down to map ``prepared``, the
    last one tried): UNREACHABLE without any trip on the road network, else NO_ROUTE."""
    if not snapshot.road.reachable(start, goal):
        status = RouteStatus.UNREACHABLE
        message = (
            f"goal {goal} is unreachable from start {start} on the road network "
            "(drivable segments, allowed turns), whatever gamma"
        )
    else:
        status = RouteStatus.NO_ROUTE
        lowest = f" (relaxed down to {prepared.gamma_mbps:g})" if relax else ""
        cut = "; top-layer enumeration was truncated" if truncated else ""
        outside = _outside_every_cell(prepared.layered, start, goal) if algorithm.is_cc else ""
        message = (
            f"{algorithm.no_route_reason} at gamma {gamma_mbps:g} Mbit/s{lowest}{cut}{outside}"
        )
    return RouteResult(
        status,
        message,
        name,
        gamma_used_mbps=prepared.gamma_mbps,
        planning_time_s=time.perf_counter() - began,
        top_layer_paths=paths_evaluated,
        enumeration_truncated=truncated,
        cell_map_revision=prepared.cell_map.revision,
        esm_revision=snapshot.esm_revision,
    )


def _ok_message(name: str, gamma_mbps: float, relaxed: str = "") -> str:
    return f"{name} route at gamma {gamma_mbps:g} Mbit/s{relaxed}"


def found_result(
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
        _ok_message(name, prepared.gamma_mbps, relaxed),
        name,
        intersection_ids=path.intersection_ids,
        segment_ids=path.segment_ids,
        trip_duration_s=path.trip_duration_s,
        length_m=path.length_m,
        covered_fraction=route_covered_fraction(prepared.layered, path, cc),
        cell_sequence=path.cell_sequence,
        bs_sequence=tuple(prepared.cell_bs[list(path.cell_sequence)].tolist()),
        gamma_used_mbps=prepared.gamma_mbps,
        planning_time_s=time.perf_counter() - began,
        top_layer_paths=paths_evaluated,
        enumeration_truncated=truncated,
        cell_map_revision=prepared.cell_map.revision,
        esm_revision=snapshot.esm_revision,
        **_uncovered_along(prepared.layered, path, cc),
    )


def route_many(
    snapshot: RoutingSnapshot, queries: Sequence[tuple], started_s: float | None = None
) -> RouteColumns:
    """``route`` for each query, in order, as columns (``planning_time_s`` counts from
    ``started_s`` for all). A query is ``route``'s arguments after the snapshot, from start,
    goal and gamma_mbps on, without started_s (so best_effort and pareto_routes are its 8th
    and 9th entries). The two-layer queries (``two_layer`` or the default algorithm) between
    distinct RIs and without a Pareto front are routed in one compiled pass per cell map
    (``two_layer_batch.route_many``: the same answers); the others, and those that pass finds
    no route for with relaxation or best effort asked, by ``route`` (columns carry no Pareto
    front: ask ``route`` for those)."""
    began = time.perf_counter() if started_s is None else started_s
    by_map: dict[int, list[int]] = {}
    n, gammas = snapshot.network.n_intersections, snapshot.gammas_mbps
    for q, query in enumerate(queries):
        start, goal, gamma_mbps, algorithm = query[:4]
        gamma = _as_gamma(gamma_mbps)
        if (
            algorithm in ("", TWO_LAYER.name)
            and _is_intersection(start, n)
            and _is_intersection(goal, n)
            and start != goal
            and gamma is not None
            and not (len(query) > 8 and query[8])
        ):
            first = bisect.bisect_left(gammas, gamma - GAMMA_TOLERANCE_MBPS)
            if first < len(gammas):
                by_map.setdefault(first, []).append(q)
    parts, answered, unrouted = [], np.zeros(len(queries), bool), []
    for first, chosen in by_map.items():
        prepared = snapshot.maps[first]
        many = route_two_layer_many(
            prepared.index, [queries[q][0] for q in chosen], [queries[q][1] for q in chosen]
        )
        routed = many.routed & (many.trip_duration_s > 0)  # else route's covered_fraction rule
        positions = np.asarray(chosen, np.int64)[routed]
        parts.append((positions, _found_columns(snapshot, prepared, many, routed, began)))
        answered[positions] = True
        for q in np.asarray(chosen)[many.not_found].tolist():  # no gamma relaxation asked
            if not any(queries[q][4:5] + queries[q][7:8]):  # relaxation, best effort
                unrouted.append((q, prepared, gammas[first]))
    results = [
        _not_found(snapshot, prepared, TWO_LAYER, TWO_LAYER.name, *queries[q][:2], gamma_mbps,
                   False, 0, False, began)
        for q, prepared, gamma_mbps in unrouted
    ]  # fmt: skip
    answered[[q for q, _, _ in unrouted]] = True
    rest = np.flatnonzero(~answered).tolist()
    results += [
        route(
            snapshot,
            *queries[q][:7],
            started_s=began,
            **dict(zip(("best_effort", "pareto_routes"), queries[q][7:9])),
        )
        for q in rest
    ]
    parts.append(([q for q, _, _ in unrouted] + rest, columns_of(results)))
    return merged(parts, len(queries))


def _cc_coverage(
    layered: LayeredCells, segment_ids: NDArray[np.int64], offsets: NDArray[np.uint32]
) -> dict[str, NDArray[np.float64]]:
    """``covered_fraction`` and ``uncovered_s`` of CC routes (``segment_ids[offsets[i]:
    offsets[i + 1]]``, each non-empty): 1 and 0 by construction, unless the map hands over
    across uncovered gaps."""
    count = len(offsets) - 1
    if not layered.has_handover_gaps:
        return {"covered_fraction": np.ones(count), "uncovered_s": np.zeros(count)}
    bounds = offsets.astype(np.int64)
    routes = [tuple(segment_ids[a:b].tolist()) for a, b in zip(bounds[:-1], bounds[1:])]
    return {
        "covered_fraction": routes_covered_fraction(layered, segment_ids, bounds[:-1]),
        "uncovered_s": np.array([layered.uncovered.uncovered_s(r) for r in routes], np.float64),
    }


def _found_columns(
    snapshot: RoutingSnapshot,
    prepared: MapRouting,
    many: ManyRoutes,
    routed: NDArray[np.bool_],
    began: float,
) -> RouteColumns:
    """``route``'s OK answers (``found_result``) of the ``routed`` queries of a compiled pass."""
    count = int(routed.sum())

    def sequence(name: str, dtype) -> tuple[NDArray, NDArray[np.uint32]]:
        values, offsets = getattr(many, name), getattr(many, f"{name}_offsets")
        lengths = np.diff(offsets)  # zero where not routed
        return values.astype(dtype), offsets_of(lengths[routed])

    intersections, intersection_offsets = sequence("intersection_ids", np.int64)
    segments, segment_offsets = sequence("segment_ids", np.int64)
    cells, cell_offsets = sequence("cell_sequence", np.int32)
    message = _ok_message(TWO_LAYER.name, prepared.gamma_mbps)
    return RouteColumns(
        status=np.full(count, RouteStatus.OK.value, np.uint8),
        message=[message] * count,
        algorithm=[TWO_LAYER.name] * count,
        intersection_ids=intersections,
        intersection_ids_offsets=intersection_offsets,
        segment_ids=segments,
        segment_ids_offsets=segment_offsets,
        trip_duration_s=many.trip_duration_s[routed],
        length_m=many.length_m[routed],
        **_cc_coverage(prepared.layered, segments, segment_offsets),
        uncovered_stretches=np.zeros(0, STRETCH_DTYPE),
        uncovered_stretches_offsets=np.zeros(count + 1, np.uint32),
        cell_sequence=cells,
        cell_sequence_offsets=cell_offsets,
        bs_sequence=prepared.cell_bs[cells].astype(np.int32),
        bs_sequence_offsets=cell_offsets,
        gamma_used_mbps=np.full(count, prepared.gamma_mbps),
        planning_time_s=np.full(count, time.perf_counter() - began),
        top_layer_paths=np.zeros(count, np.uint32),
        enumeration_truncated=np.zeros(count, np.bool_),
        cell_map_revision=np.full(count, prepared.cell_map.revision, np.uint64),
        esm_revision=np.full(count, snapshot.esm_revision, np.uint64),
        departure_delay_s=np.zeros(count),
    )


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


def _uncovered_along(layered: LayeredCells, path: RoadPath, cc_route: bool) -> dict:
    """``uncovered_s`` and ``uncovered_stretches`` of a route: none on a CC route, by
    construction, unless the map hands over across uncovered gaps."""
    if cc_route and not layered.has_handover_gaps:
        return {"uncovered_s": 0.0, "uncovered_stretches": ()}
    road = layered.uncovered
    return {
        "uncovered_s": road.uncovered_s(path.segment_ids),
        "uncovered_stretches": road.along(path.segment_ids),
    }


def route_covered_fraction(layered: LayeredCells, path: RoadPath, cc_route: bool) -> float:
    """Share of the trip time inside the map's cells (1 for CC routes, by construction, unless
    the map hands over across uncovered gaps)."""
    if path.trip_duration_s <= 0:
        return 1.0 if len(layered.cells_at(path.intersection_ids[0])[0]) else 0.0
    if cc_route and not layered.has_handover_gaps:
        return 1.0
    return float(routes_covered_fraction(layered, np.asarray(path.segment_ids, np.int64), [0])[0])


def routes_covered_fraction(
    layered: LayeredCells, segment_ids: NDArray[np.int64], starts: Sequence[int]
) -> NDArray[np.float64]:
    """Share of the trip time inside the map's cells of routes ``segment_ids[starts[i]:...]``
    (each non-empty, at the ESM speeds)."""
    time_s = layered.network.segment_length_m[segment_ids] / layered.esm_speeds_mps[segment_ids]
    inside_s = time_s * layered.segment_covered_fraction[segment_ids]
    return np.add.reduceat(inside_s, starts) / np.add.reduceat(time_s, starts)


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
