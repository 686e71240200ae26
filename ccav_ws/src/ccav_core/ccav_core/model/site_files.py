"""Operator BS site files: a CSV ``x_m,y_m[,name]`` or a GeoJSON file of Points, in the road
network's metre frame (as nav2_route keeps its graphs); the scenario's explicit placement
reads them (``base_stations.sites_file``). Every error is a ScenarioError naming the key.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ccav_core.model.roadnet import RoadNetwork
from ccav_core.model.scenario_errors import ScenarioError


def read_sites_file(
    value: object, key: str, base_dir: Path | None, network: RoadNetwork
) -> tuple[NDArray[np.float64], tuple[str, ...]]:
    """Operator sites from the file ``value`` (scenario key ``key``, relative to ``base_dir``):
    CSV with header ``x_m,y_m[,name]``, or GeoJSON (.geojson / .json) Points (a
    FeatureCollection, Features or geometries) whose coordinates are map metres in the
    network's frame, ``properties.name`` (or ``id``) naming them."""
    if not isinstance(value, str) or not value:
        raise ScenarioError(f"{key}: must be a file path")
    file = Path(value)
    if not file.is_absolute():
        if base_dir is None:
            raise ScenarioError(f"{key}: relative path {value!r} in a scenario read from text")
        file = base_dir / file
    if not file.is_file():
        raise ScenarioError(f"{key}: no such sites file: {file}")
    text = file.read_text(encoding="utf-8")
    sites = (
        _geojson_sites(text, key)
        if file.suffix.lower() in (".geojson", ".json")
        else _csv_sites(text, key)
    )
    if not sites:
        raise ScenarioError(f"{key}: {file} holds no sites")
    xy = np.array([(x, y) for x, y, _ in sites], dtype=np.float64)
    names = tuple(name for _, _, name in sites)
    x0, y0, x1, y1 = network.bounding_box_m()
    looks_geographic = (np.abs(xy[:, 0]) <= 180).all() and (np.abs(xy[:, 1]) <= 90).all()
    if looks_geographic and not ((xy >= (x0, y0)) & (xy <= (x1, y1))).all():
        raise ScenarioError(
            f"{key}: the sites look like longitude/latitude degrees; give map metres "
            "in the road network's frame"
        )
    return xy, names if any(names) else ()


def _csv_sites(text: str, key: str) -> list[tuple[float, float, str]]:
    rows = list(csv.DictReader(io.StringIO(text)))
    sites = []
    for line, row in enumerate(rows, start=2):
        try:
            x, y = float(row["x_m"]), float(row["y_m"])
        except (KeyError, TypeError, ValueError):
            raise ScenarioError(
                f"{key}: line {line}: needs numbers in columns x_m and y_m (header x_m,y_m[,name])"
            ) from None
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ScenarioError(f"{key}: line {line}: x_m and y_m must be finite")
        sites.append((x, y, (row.get("name") or "").strip()))
    return sites


def _geojson_sites(text: str, key: str) -> list[tuple[float, float, str]]:
    try:
        document = json.loads(text)
    except json.JSONDecodeError as error:
        raise ScenarioError(f"{key}: not valid JSON: {error}") from None
    features = document.get("features") if isinstance(document, dict) else None
    items = features if isinstance(features, list) else [document]
    sites = []
    for i, item in enumerate(items):
        geometry = item.get("geometry", item) if isinstance(item, dict) else None
        properties = (item.get("properties") or {}) if isinstance(item, dict) else {}
        coordinates = geometry.get("coordinates") if isinstance(geometry, dict) else None
        if (
            not isinstance(geometry, dict)
            or geometry.get("type") != "Point"
            or not isinstance(coordinates, list)
            or len(coordinates) < 2
            or not all(
                isinstance(c, (int, float)) and not isinstance(c, bool) and math.isfinite(c)
                for c in coordinates[:2]
            )
        ):
            raise ScenarioError(
                f"{key}: feature {i}: must be a Point with finite [x, y] coordinates"
            )
        name = properties.get(
            "name", properties.get("id", item.get("id", "") if isinstance(item, dict) else "")
        )
        sites.append((float(coordinates[0]), float(coordinates[1]), str(name)))
    return sites
