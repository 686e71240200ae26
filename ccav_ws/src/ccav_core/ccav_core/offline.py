"""A scenario's ground-truth cells and routing state, without ROS: what the CLI's offline
commands (`ccav cells`, `ccav scenario export`, `ccav scenario check`, `ccav route`,
`ccav route --batch`) share.

Cells come from the radio model at the scenario's ESM (each segment's bins judged at its ESM
speed), one map per gamma; they are exactly what `ccav scenario export` writes. Built maps are
kept in a cache directory (``cell_cache_dir``), one file per map keyed by the scenario's
content, the gamma and the ccav_core sources, and beside them the routing snapshot built on
them (``model_snapshot``: one file per set of gammas, keyed by their maps' keys): written
atomically (concurrent runs at worst build the same entry twice), and an entry that cannot be
read is rebuilt with a log line.
"""

from __future__ import annotations

import bisect
import dataclasses
import functools
import gc
import hashlib
import io
import json
import logging
import math
import os
import pathlib
import pickle
import stat
import tempfile
from collections.abc import Callable, Iterable, Iterator, Mapping

import numpy as np

from ccav_core.cells.model_cells import cells_from_model
from ccav_core.cells.types import CellMap
from ccav_core.errors import CcavError
from ccav_core.model.bs_placement import closest_pair
from ccav_core.model.scenario import Scenario
from ccav_core.routing.facade import (
    GAMMA_TOLERANCE_MBPS,
    RouteResult,
    RoutingSnapshot,
    build_snapshot,
    route,
)
from ccav_core.routing.two_layer import warm_up_queries


class InvalidRouteQuery(CcavError):
    """A batch line that is not a route query."""


CELL_CACHE_FORMAT = 1  # bump when what a cache file holds changes shape
SNAPSHOT_CACHE_ENTRIES = 4  # routing snapshots kept, the last written (Manhattan: 26 MB each)
_log = logging.getLogger("ccav.cell_cache")


def cell_cache_dir() -> pathlib.Path:
    """$CCAV_CACHE_DIR, else $XDG_CACHE_HOME/ccav (default ~/.cache/ccav), + /cells."""
    root = os.environ.get("CCAV_CACHE_DIR") or pathlib.Path(
        os.environ.get("XDG_CACHE_HOME") or pathlib.Path.home() / ".cache", "ccav"
    )
    return pathlib.Path(root) / "cells"


@functools.cache
def _sources_digest() -> str:
    """The ccav_core sources' digest: a change of the code invalidates every cached map."""
    package = pathlib.Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for path in sorted(package.rglob("*.py")):
        digest.update(str(path.relative_to(package)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()


def cell_map_key(scenario: Scenario, gamma_mbps: float) -> str:
    """The cache key of one model cell map: everything the map is computed from."""
    digest = hashlib.sha256(f"{CELL_CACHE_FORMAT}|{float(gamma_mbps)!r}|".encode())
    digest.update(_sources_digest().encode())
    digest.update(scenario.text.encode() + b"\0" + scenario.network_sha256.encode())
    for array in (scenario.bs_xy_m, scenario.esm_speeds_mps, scenario.bs_channels):
        digest.update(b"\0" if array is None else np.ascontiguousarray(array).tobytes())
    return digest.hexdigest()


def _private_dir(directory: pathlib.Path) -> bool:
    """Created 0700 when missing; usable only when this user owns it and no one else may write
    it (the cache holds pickles)."""
    directory.mkdir(parents=True, exist_ok=True, mode=0o700)
    status = directory.stat()
    return status.st_uid == os.getuid() and not status.st_mode & (stat.S_IWGRP | stat.S_IWOTH)


def _cached(
    directory: pathlib.Path | None,
    name: str,
    build: Callable[[], object],
    holds: Callable[[object], bool],
    what: str,
    shared: Mapping[str, object] | None = None,
):
    """The object cached in ``directory`` under ``name`` when it ``holds`` (a predicate), else
    ``build()``, kept there (atomically). A file that cannot be read or holds something else
    is rebuilt with a log line; a folder others may write is not used (the cache holds
    pickles). ``shared`` objects (e.g. the scenario's network) are stored by name, not
    pickled: the loaded object holds the caller's, as one built from them does."""
    shared = shared or {}
    if directory is not None and not _private_dir(directory):
        _log.warning("cell cache: %s is writable by others; not used", directory)
        directory = None
    path = None if directory is None else directory / name
    if path is not None:
        try:
            with open(path, "rb") as file:
                cached = _load(file, shared)
            if holds(cached):
                return cached
            _log.warning("cell cache: %s holds no %s; rebuilt", path, what)
        except FileNotFoundError:
            pass
        except Exception as error:  # a torn or foreign file: rebuilt, never fatal
            _log.warning("cell cache: %s unreadable (%s); rebuilt", path, type(error).__name__)
    value = build()
    if path is not None:
        _write_atomically(path, _dumps(value, shared))
    return value


def _prune(directory: pathlib.Path, pattern: str, keep: int) -> None:
    """Remove all but the ``keep`` last written entries matching ``pattern`` (a run reading
    one that goes meanwhile still reads it whole, or rebuilds it)."""

    def written(entry: pathlib.Path) -> float:
        try:
            return entry.stat().st_mtime
        except OSError:
            return -math.inf

    entries = sorted(directory.glob(pattern), key=written, reverse=True)
    for entry in entries[keep:]:
        try:
            entry.unlink(missing_ok=True)
        except OSError as error:
            _log.warning("cell cache: cannot remove %s (%s)", entry, error.strerror or error)


def _dumps(value: object, shared: Mapping[str, object]) -> bytes:
    """``value`` pickled, each of the ``shared`` objects in it as a reference by name."""
    names = {id(obj): name for name, obj in shared.items()}

    class Pickler(pickle.Pickler):
        def persistent_id(self, obj: object) -> str | None:
            return names.get(id(obj))

    buffer = io.BytesIO()
    Pickler(buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(value)
    return buffer.getvalue()


def _load(file, shared: Mapping[str, object]) -> object:
    """pickle.load with the ``shared`` objects (``_dumps``), without the cyclic garbage
    collector, which would otherwise scan the many objects a snapshot holds again and again
    while they are created (none is garbage)."""

    class Unpickler(pickle.Unpickler):
        def persistent_load(self, name: str) -> object:
            if name not in shared:
                raise pickle.UnpicklingError(f"no shared object {name!r}")
            return shared[name]

    enabled = gc.isenabled()
    gc.disable()
    try:
        return Unpickler(file).load()
    finally:
        if enabled:
            gc.enable()


def _cached_cell_map(
    scenario: Scenario, gamma_mbps: float, directory: pathlib.Path | None
) -> CellMap:
    def build() -> CellMap:
        return cells_from_model(
            scenario.network,
            scenario.radio_model(),
            scenario.bs_xy_m,
            scenario.esm_speeds_mps,
            gamma_mbps,
            scenario.epsilon,
            scenario.bin_length_m,
            cell_rule=scenario.cell_rule,
            handover_tolerance_m=scenario.handover_tolerance_m,
        )

    return _cached(
        directory,
        f"{cell_map_key(scenario, gamma_mbps)}.pickle",
        build,
        lambda cached: isinstance(cached, CellMap) and cached.gamma_mbps == gamma_mbps,
        f"cell map of gamma {gamma_mbps:g}",
    )


def _write_atomically(path: pathlib.Path, data: bytes) -> None:
    """A reader sees the old file or the whole new one; a failed write is logged, not fatal."""
    temporary = None
    try:
        with tempfile.NamedTemporaryFile(dir=path.parent, suffix=".tmp", delete=False) as file:
            temporary = pathlib.Path(file.name)
            file.write(data)
        os.replace(temporary, path)
    except OSError as error:
        _log.warning("cell cache: cannot write %s (%s)", path, error.strerror or error)
        if temporary is not None:
            temporary.unlink(missing_ok=True)


def model_cell_maps(
    scenario: Scenario, gammas_mbps: Iterable[float], cache_dir: pathlib.Path | None = None
) -> list[CellMap]:
    """One model cell map per distinct gamma, ascending; with ``cache_dir``, taken from (and
    kept in) the cell cache there."""
    return [
        _cached_cell_map(scenario, gamma, cache_dir)
        for gamma in sorted(set(float(g) for g in gammas_mbps))
    ]


def snapshot_key(scenario: Scenario, gammas_mbps: Iterable[float]) -> str:
    """The cache key of the routing snapshot of the model cell maps of these gammas: their
    maps' keys (everything each map is computed from, the ESM and the network included)."""
    digest = hashlib.sha256(f"{CELL_CACHE_FORMAT}|snapshot|".encode())
    for gamma in sorted(set(float(g) for g in gammas_mbps)):
        digest.update(cell_map_key(scenario, gamma).encode())
    return digest.hexdigest()


def model_snapshot(
    scenario: Scenario, gammas_mbps: Iterable[float], cache_dir: pathlib.Path | None = None
) -> RoutingSnapshot:
    """The routing snapshot of the model cell maps of these gammas; with ``cache_dir``, the
    snapshot itself is taken from (and kept in) the cache there, beside the maps, so a warm
    run builds neither the cells nor the routing tables."""
    gammas = sorted(set(float(g) for g in gammas_mbps))

    def build() -> RoutingSnapshot:
        return build_snapshot(
            scenario.network,
            scenario.esm_speeds_mps,
            model_cell_maps(scenario, gammas, cache_dir),
        )

    def build_to_keep() -> RoutingSnapshot:
        snapshot = build()
        # The road's components kept in the entry: a warm NO_ROUTE answer imports no scipy.
        snapshot.road.components  # noqa: B018
        return snapshot

    if cache_dir is None:
        return build()
    snapshot = _cached(
        cache_dir,
        f"{snapshot_key(scenario, gammas)}.snapshot.pickle",
        build_to_keep,
        lambda cached: isinstance(cached, RoutingSnapshot) and list(cached.gammas_mbps) == gammas,
        f"routing snapshot of gammas {gammas}",
        shared={"network": scenario.network, "esm": scenario.esm_speeds_mps},
    )
    if _private_dir(cache_dir):  # never prune a folder others may write
        _prune(cache_dir, "*.snapshot.pickle", SNAPSHOT_CACHE_ENTRIES)
    return snapshot


def query_gammas(scenario: Scenario, gamma_mbps: float, relax: bool) -> list[float]:
    """The gammas whose maps one query for ``gamma_mbps`` can use, of the scenario's levels and
    ``gamma_mbps`` itself: the map serving it (``routing.facade.route``) and, with ``relax``,
    every lower one. A snapshot of these answers the query as one of all of them does."""
    gammas = sorted({*map(float, scenario.gamma_levels_mbps), float(gamma_mbps)})
    first = bisect.bisect_left(gammas, gamma_mbps - GAMMA_TOLERANCE_MBPS)
    return gammas[: first + 1] if relax else [gammas[first]]


def coverage_statistics(scenario: Scenario, cell_map: CellMap) -> dict:
    """Covered share of the road length (any cell), per-cell sizes and G_BS connectivity."""
    import networkx as nx

    from ccav_core.cells.bs_graph import bs_graph

    network = scenario.network
    covered = [set() for _ in range(network.n_segments)]
    for cell in cell_map.cells:
        for c in cell.segments:
            covered[c.segment_id].add((c.start_m, c.end_m))
    covered_m = sum(_union_length(intervals) for intervals in covered)
    top = bs_graph(cell_map)
    return {
        "road_length_m": float(network.segment_length_m.sum()),
        "covered_length_m": covered_m,
        "covered_fraction": covered_m / float(network.segment_length_m.sum()),
        "cells": len(cell_map.cells),
        "empty_cells": sum(c.is_empty for c in cell_map.cells),
        "g_bs_edges": top.number_of_edges(),
        "g_bs_components": nx.number_connected_components(top),
    }


def _union_length(intervals: set[tuple[float, float]]) -> float:
    total, end = 0.0, -math.inf
    for a, b in sorted(intervals):
        if b > end:
            total += b - max(a, end)
            end = b
    return total


def export_document(scenario: Scenario, cell_map: CellMap) -> dict:
    """The `ccav scenario export` JSON document (ids are integers)."""
    network = scenario.network
    return {
        "scenario": scenario.name,
        "gamma_mbps": cell_map.gamma_mbps,
        "epsilon": cell_map.epsilon,
        "bin_length_m": scenario.bin_length_m,
        "intersections": [
            {"id": i, "x_m": float(x), "y_m": float(y)}
            for i, (x, y) in enumerate(network.intersection_xy_m)
        ],
        "segments": [
            {
                "id": s,
                "from": int(network.segment_from[s]),
                "to": int(network.segment_to[s]),
                "length_m": float(network.segment_length_m[s]),
                "speed_mps": float(scenario.esm_speeds_mps[s]),
                "lanes": int(network.segment_lanes[s]),
                "speed_limit_mps": float(network.segment_speed_limit_mps[s]),
            }
            for s in range(network.n_segments)
        ],
        "connections": np.column_stack(
            network.allowed_moves()
        ).tolist(),  # every allowed move, grid included
        "base_stations": [
            {"id": b, "x_m": float(x), "y_m": float(y)} for b, (x, y) in enumerate(scenario.bs_xy_m)
        ],
        "cells": [
            {
                "cell_id": cell.cell_id,
                "bs_id": cell.bs_id,
                "intersections": cell.intersections.ids.tolist(),
                "segments": [
                    {"id": c.segment_id, "start_m": c.start_m, "end_m": c.end_m}
                    for c in cell.segments
                ],
                "core_nodes": [
                    {
                        "neighbour_cell_id": k.neighbour_cell_id,
                        "intersection": k.intersection_id,
                        "segment": k.segment_id,
                        "offset_m": k.offset_m,
                    }
                    for k in cell.core_nodes
                ],
            }
            for cell in cell_map.cells
        ],
    }


LARGEST_COMPONENT_WARNING_SHARE = 0.9  # warn when fewer RIs than this share are mutually reachable


def scenario_check(scenario: Scenario) -> dict:
    """What `ccav scenario check` reports: network size, allowed moves, turn states, strongly
    connected components (``RoadNetwork.strong_components``; trips are drawn inside the
    largest), BS sites with their closest pair and the minimum distance snapping keeps
    (``snapped_min_distance_m``; 0 when not snapped), and warnings (the placement's first)."""
    network = scenario.network
    a, b = network.allowed_moves()
    label, sizes = network.components  # all RSs, as the fleet and the experiment draw pairs
    n = network.n_intersections
    largest = int(sizes[0]) if len(sizes) else 0
    dead_ends = int(
        np.sum(
            np.diff(network.turn_states.state_ptr)[network.turn_states.segment_arrival_state] == 0
        )
    )
    sites, count = np.unique(np.round(scenario.bs_xy_m, 3), axis=0, return_counts=True)
    warnings = list(scenario.warnings)
    closest = closest_pair(scenario.bs_xy_m) if len(scenario.bs_xy_m) > 1 else None
    if largest < LARGEST_COMPONENT_WARNING_SHARE * n:
        warnings.append(
            f"only {largest} of {n} RIs ({100 * largest / max(n, 1):.1f} %) are in the largest strongly "
            f"connected component; trips are drawn inside it, routes between components are UNREACHABLE"
        )
    if (label < 0).any():
        warnings.append(
            f"{int((label < 0).sum())} RIs lie on no cycle of the road network (one-way access only)"
        )
    if dead_ends:
        warnings.append(f"{dead_ends} RSs allow no move at their end (dead ends without a U-turn)")
    if (count > 1).any():
        warnings.append(
            f"{int((count > 1).sum())} BS sites hold more than one BS ({int(count.max())} at most)"
        )
    if not (scenario.esm_speeds_mps > 0).all():
        warnings.append(
            f"{int((scenario.esm_speeds_mps <= 0).sum())} RSs have ESM speed 0 (not drivable)"
        )
    fastest_class_mps = scenario.speed_classes_mps[-1]
    # the live ESM is capped by the speed limit; above the fastest class a segment is not covered
    too_fast = np.maximum(scenario.esm_speeds_mps, network.segment_speed_limit_mps)
    if (too_fast > fastest_class_mps).any():
        warnings.append(
            f"{int((too_fast > fastest_class_mps).sum())} RSs have an ESM speed or speed limit "
            f"above the fastest speed class ({fastest_class_mps:g} m/s): driven faster than it, "
            "they lie in no cell"
        )
    return {
        "scenario": scenario.name,
        "intersections": n,
        "segments": network.n_segments,
        "two_way_segments": int((network.segment_reverse >= 0).sum()),
        "road_length_m": float(network.segment_length_m.sum()),
        "move_rules": "explicit"
        if network.has_move_restrictions
        else "all moves allowed (U-turns included)",
        "allowed_moves": int(len(a)),
        "allowed_u_turns": int(np.sum(network.segment_from[a] == network.segment_to[b])),
        "turn_states": network.turn_states.n_states,
        "components": int(len(sizes)),
        "component_sizes": sizes[:10].tolist(),
        "largest_component": largest,
        "largest_component_share": largest / max(n, 1),
        "base_stations": int(len(scenario.bs_xy_m)),
        "bs_sites": int(len(sites)),
        "bs_closest_pair": None if closest is None else list(closest[:2]),
        "bs_closest_distance_m": None if closest is None else closest[2],
        "bs_snapped": scenario.snap_to_intersection,
        "bs_min_distance_m": scenario.bs_min_distance_m,
        "warnings": warnings,
    }


def result_document(result: RouteResult) -> dict:
    """One `ccav route` answer as JSON-ready values (status by name; NaN as null)."""

    def number(value: float) -> float | None:
        return value if math.isfinite(value) else None

    return {
        "status": result.status.name,
        "message": result.message,
        "algorithm": result.algorithm,
        "trip_duration_s": number(result.trip_duration_s),
        "length_m": number(result.length_m),
        "intersections": list(result.intersection_ids),
        "segments": list(result.segment_ids),
        "covered_fraction": number(result.covered_fraction),
        "cells": list(result.cell_sequence),
        "bs": list(result.bs_sequence),
        "gamma_used_mbps": number(result.gamma_used_mbps),
        "planning_time_s": result.planning_time_s,
        "top_layer_paths": result.top_layer_paths,
        "enumeration_truncated": result.enumeration_truncated,
        "uncovered_s": number(result.uncovered_s),
        "uncovered_stretches": [dataclasses.asdict(s) for s in result.uncovered_stretches],
        "pareto_front": [result_document(r) for r in result.pareto_front],
    }


def parse_query(line: str, default_gamma_mbps: float | None = None) -> dict:
    """A batch line: {"start": RI, "goal": RI[, "gamma_mbps": G][, "algorithm": A][, "seed": S]
    [, "id": ANY]}; a line without gamma_mbps gets ``default_gamma_mbps`` (the scenario's), as a
    single query does."""
    try:
        query = json.loads(line)
    except json.JSONDecodeError as error:
        raise InvalidRouteQuery(f"not JSON: {error}") from None
    if isinstance(query, dict) and "gamma_mbps" not in query and default_gamma_mbps is not None:
        query["gamma_mbps"] = default_gamma_mbps
    if not isinstance(query, dict) or not {"start", "goal", "gamma_mbps"} <= set(query):
        raise InvalidRouteQuery("needs the keys start, goal (and gamma_mbps, or a default)")
    if not isinstance(query.get("seed", 0), int) or not isinstance(query.get("algorithm", ""), str):
        raise InvalidRouteQuery("seed must be an integer and algorithm a string")
    return query


def batch_queries(
    lines: Iterable[str], default_gamma_mbps: float | None = None
) -> list[tuple[dict, dict | InvalidRouteQuery]]:
    """Each non-empty line's label (``line``: its 1-based number, ``id``: the query's own id when
    it has one; every answer to it starts with these) and its query or the reason it is none."""
    parsed: list[tuple[dict, dict | InvalidRouteQuery]] = []
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            query = parse_query(line, default_gamma_mbps)
        except InvalidRouteQuery as error:
            parsed.append(({"line": number}, error))
            continue
        label = {"line": number, **({"id": query["id"]} if "id" in query else {})}
        parsed.append((label, query))
    return parsed


def answer_batch(
    scenario: Scenario, lines: Iterable[str], cache_dir: pathlib.Path | None = None
) -> Iterator[dict]:
    """Answers, in order, on the model cells of every gamma the batch asks for (a line without
    gamma_mbps: the scenario's); each answer starts with its line's label (``batch_queries``)."""
    parsed = batch_queries(lines, scenario.gamma_mbps)
    gammas = [
        q["gamma_mbps"] for _, q in parsed if isinstance(q, dict) and _positive(q["gamma_mbps"])
    ]
    snapshot = (
        model_snapshot(scenario, gammas, cache_dir)
        if gammas
        else build_snapshot(scenario.network, scenario.esm_speeds_mps)
    )
    for prepared in snapshot.maps[:1]:  # kernels loaded before the first line's planning time
        warm_up_queries(prepared.index)
    for label, query in parsed:
        if isinstance(query, InvalidRouteQuery):
            yield {**label, "status": "INVALID_QUERY", "message": str(query)}
            continue
        yield {
            **label,
            **result_document(
                route(
                    snapshot,
                    query["start"],
                    query["goal"],
                    query["gamma_mbps"],
                    query.get("algorithm", "two_layer"),
                    seed=query.get("seed", 0),
                )
            ),
        }


def _positive(value: object) -> bool:
    return (
        isinstance(value, (int, float))
        and not isinstance(value, bool)
        and math.isfinite(value)
        and value > 0
    )
