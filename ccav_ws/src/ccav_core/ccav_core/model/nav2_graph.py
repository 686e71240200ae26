"""Load Nav2 route graphs (nav2_route's GeoJSON graph files) as a RoadNetwork.

A file is a GeoJSON FeatureCollection. Nodes are ``Point`` features with an integer
``properties.id``; edges are ``MultiLineString`` (or ``LineString``) features with
``properties.id``, ``startid`` and ``endid`` — directed, so a two-way passage is two edges.
Coordinates are metres in the map frame, as nav2_route uses them (the file's ``crs`` member is
not interpreted). An edge's polyline is its geometry's coordinates (the parts of a
MultiLineString joined), or the straight line between its nodes when it has none; its length is
the polyline's. Lanes and speed limit come from the caller (the scenario's ``network.lanes`` and
``network.speed_limit_mps``), per edge overridden by ``properties.metadata.lanes`` /
``speed_limit_mps`` when given. RIs are the nodes some edge joins. An edge's reverse is an edge
from its end node to its start node (the first in file order; mutual pairs only); the two share a
centre line when neither has its own geometry. Nav2 graphs carry no turn restrictions: every
move at a node is allowed.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from ccav_core.errors import CcavError
from ccav_core.model.roadnet import RoadNetwork, RoadNetworkError


class Nav2GraphError(CcavError):
    """A Nav2 graph file that cannot be used; the message starts with ``path: <file>`` and names
    the feature or edge at fault."""


class _Invalid(ValueError):
    """A fault inside the document (prefixed with the file by load_nav2_graph)."""


def load_nav2_graph(
    path: str | Path, lanes: int = 1, speed_limit_mps: float = 13.89
) -> RoadNetwork:
    """Read a nav2_route GeoJSON graph file into a RoadNetwork (see the module docstring)."""
    path = Path(path)
    if not path.is_file():
        raise Nav2GraphError(f"path: no such Nav2 graph file: {path}")
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise Nav2GraphError(f"path: {path} is not a GeoJSON file: {error}") from None
    try:
        return _network(document, lanes, speed_limit_mps)
    except (_Invalid, RoadNetworkError) as error:
        raise Nav2GraphError(f"path: {path}: {error}") from None


def _network(document: Any, lanes: int, speed_limit_mps: float) -> RoadNetwork:
    features = document.get("features") if isinstance(document, dict) else None
    if not isinstance(features, list):
        raise _Invalid("not a GeoJSON FeatureCollection")
    nodes: dict[int, tuple[float, float]] = {}
    edges: list[tuple[int, int, int, list[list[float]], dict]] = []
    for i, feature in enumerate(features):
        geometry = feature.get("geometry") if isinstance(feature, dict) else None
        properties = feature.get("properties") if isinstance(feature, dict) else None
        kind = geometry.get("type") if isinstance(geometry, dict) else None
        if not isinstance(properties, dict) or kind not in (
            "Point",
            "LineString",
            "MultiLineString",
        ):
            raise _Invalid(
                f"features[{i}]: must be a Point node or a (Multi)LineString edge with properties"
            )
        if kind == "Point":
            node_id = _integer(properties.get("id"), f"features[{i}].properties.id")
            if node_id in nodes:
                raise _Invalid(f"features[{i}].properties.id: node id {node_id} appears twice")
            nodes[node_id] = tuple(
                _points([geometry.get("coordinates")], f"features[{i}].geometry")[0]
            )
        else:
            ends = [
                _integer(properties.get(k), f"features[{i}].properties.{k}")
                for k in ("id", "startid", "endid")
            ]
            coordinates = geometry.get("coordinates") or []
            parts = coordinates if kind == "MultiLineString" else [coordinates]
            if not isinstance(parts, list) or not all(isinstance(p, list) for p in parts):
                raise _Invalid(f"features[{i}].geometry: coordinates must be lists of [x, y]")
            points = _points([q for part in parts for q in part], f"features[{i}].geometry")
            edges.append((*ends, points, properties.get("metadata") or {}))
    if not edges:
        raise _Invalid("no edges")
    touched = {e[1] for e in edges} | {e[2] for e in edges}
    used = [n for n in nodes if n in touched]
    index = {n: k for k, n in enumerate(used)}
    xy = np.array([nodes[n] for n in used], dtype=np.float64).reshape(-1, 2)
    seg_from, seg_to, shapes, seg_lanes, seg_speed = [], [], [], [], []
    for edge_id, start, end, points, metadata in edges:
        for node in (start, end):
            if node not in nodes:
                raise _Invalid(f"edge {edge_id}: node {node} is not a node of the graph")
        shape = np.array(
            points if len(points) >= 2 else [nodes[start], nodes[end]], dtype=np.float64
        )
        seg_from.append(index[start])
        seg_to.append(index[end])
        shapes.append(shape)
        seg_lanes.append(_integer(metadata.get("lanes", lanes), f"edge {edge_id}: metadata.lanes"))
        seg_speed.append(metadata.get("speed_limit_mps", speed_limit_mps))
    length = np.array([np.hypot(*np.diff(s, axis=0).T).sum() for s in shapes])
    if (length <= 0).any():
        raise _Invalid(f"edge {edges[int(np.argmax(length <= 0))][0]}: has zero length")
    first_by_pair: dict[tuple[int, int], int] = {}
    for k, pair in enumerate(zip(seg_from, seg_to)):
        first_by_pair.setdefault(pair, k)
    reverse = np.array(
        [first_by_pair.get((t, f), -1) for f, t in zip(seg_from, seg_to)], dtype=np.int64
    )
    reverse[(reverse >= 0) & (reverse[np.maximum(reverse, 0)] != np.arange(len(edges)))] = -1
    reverse[np.array(seg_from) == np.array(seg_to)] = -1
    try:
        speeds = np.array(seg_speed, dtype=np.float64)
    except (TypeError, ValueError):
        raise _Invalid("metadata.speed_limit_mps: must be numbers") from None
    return RoadNetwork(
        intersection_xy_m=xy,
        segment_from=np.array(seg_from),
        segment_to=np.array(seg_to),
        segment_length_m=length,
        segment_lanes=np.array(seg_lanes),
        segment_speed_limit_mps=speeds,
        segment_reverse=reverse,
        shape_xy_m=np.vstack(shapes),
        shape_offsets=np.concatenate([[0], np.cumsum([len(s) for s in shapes])]),
        intersection_names=tuple(str(n) for n in used),
        segment_names=tuple(str(e[0]) for e in edges),
    )


def _integer(value: Any, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value):
        raise _Invalid(f"{where}: must be an integer, got {value!r}")
    return int(value)


def _points(values: list, where: str) -> list[list[float]]:
    points = []
    for value in values:
        if (
            not isinstance(value, list)
            or len(value) < 2
            or not all(
                isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c)
                for c in value[:2]
            )
        ):
            raise _Invalid(f"{where}: coordinates must be finite [x, y] pairs")
        points.append([float(value[0]), float(value[1])])
    return points
