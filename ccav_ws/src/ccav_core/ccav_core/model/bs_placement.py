"""Where the BSs go: a lattice over the network's bounding box (``lattice_positions``, with its
channel reuse pattern ``lattice_channels``), snapping to distinct intersections
(``snap_to_distinct_intersections``: positions whose nearest RIs coincide are served nearest
first, and a placement that degenerates is noted), the documented minimum distance between
snapped BSs (``snapped_min_distance_m``) and the checks of explicit sites (no two on one site,
a road within ``MAX_SITE_ROAD_DISTANCE_M``). The scenario file's ``base_stations`` section
chooses among them (``scenario``); explicit sites may come from a file (``site_files``).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ccav_core.model.channel_plan import lattice_reuse_pattern
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.model.scenario_errors import PlacementError

MAX_SITE_ROAD_DISTANCE_M = 500.0  # default base_stations.max_road_distance_m (explicit sites)
MIN_SNAPPED_SPACING_SHARE = 0.5  # of the sites' spacing: snapped BSs closer are warned


def lattice_positions(
    count: int, bounding_box_m: tuple[float, float, float, float]
) -> NDArray[np.float64]:
    """``count`` positions spread uniformly over a box: centres of a cols x rows lattice with
    rows = ceil(count / cols) and cols chosen so the lattice cells are closest to square; a
    partial last row is spread evenly (21 BSs on the paper's grid: 3 x 7)."""
    return _lattice(count, bounding_box_m)[2]


def lattice_channels(
    count: int, bounding_box_m: tuple[float, float, float, float], reuse: int
) -> NDArray[np.int64]:
    """Channel ids of the ``count`` ``lattice_positions`` BSs under reuse ``reuse``
    (``channel_plan.lattice_reuse_pattern``; reuse 1: all on channel 0)."""
    col, row, xy = _lattice(count, bounding_box_m)
    return lattice_reuse_pattern(col, row, xy, reuse)


def _lattice(
    count: int, bounding_box_m: tuple[float, float, float, float]
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
    """Column, row and position of each ``lattice_positions`` site, row-major."""
    x0, y0, x1, y1 = bounding_box_m
    width, height = max(x1 - x0, 1e-9), max(y1 - y0, 1e-9)
    cols = min(
        range(1, count + 1),
        key=lambda c: abs(math.log((width / c) / (height / math.ceil(count / c)))),
    )
    rows = math.ceil(count / cols)
    sites = []
    for r in range(rows):
        in_row = min(cols, count - r * cols)
        sites += [
            (c, r, x0 + width * (c + 0.5) / in_row, y0 + height * (r + 0.5) / rows)
            for c in range(in_row)
        ]
    table = np.array(sites, dtype=np.float64).reshape(-1, 4)
    return table[:, 0].astype(np.int64), table[:, 1].astype(np.int64), table[:, 2:]


def snap_to_distinct_intersections(
    network: RoadNetwork, xy_m: NDArray[np.float64]
) -> tuple[NDArray[np.int64], list[str]]:
    """Each position's nearest RI, no RI twice: positions whose nearest RIs coincide are
    served nearest first, the others take their nearest free RI. Returns the RI ids and a
    note for every BS moved off its nearest RI, snapped farther than half the distance
    between placement positions (an area without roads there), or snapped closer to another
    BS than ``snapped_min_distance_m`` of the positions."""
    xy = np.asarray(xy_m, dtype=np.float64)
    if len(xy) > network.n_intersections:
        raise PlacementError(
            f"{len(xy)} BSs but only {network.n_intersections} intersections to place them on"
        )
    nearest = network.nearest_intersection(xy)
    ri_xy = network.intersection_xy_m
    distance = np.hypot(*(xy - ri_xy[nearest]).T)
    ids, used, notes = nearest.copy(), set(), []
    for b in np.argsort(distance, kind="stable").tolist():
        if int(nearest[b]) in used:
            order = np.argsort(np.hypot(*(ri_xy - xy[b]).T), kind="stable")
            ids[b] = next(int(r) for r in order.tolist() if r not in used)
            notes.append(
                f"BS {b} shares its nearest intersection {int(nearest[b])} with another BS: "
                f"moved to intersection {int(ids[b])}"
            )
        used.add(int(ids[b]))
    if len(xy) > 1:
        spacing_m = closest_pair(xy)[2]
        moved = np.hypot(*(xy - ri_xy[ids]).T)
        notes += [
            f"BS {b} snapped {moved[b]:.0f} m from its position (sites are {spacing_m:.0f} m apart): "
            "no road near it"
            for b in np.flatnonzero(moved > 0.5 * spacing_m).tolist()
        ]
        minimum_m = snapped_min_distance_m(xy)
        snapped = ri_xy[ids]
        pair_m = np.hypot(*(snapped[:, None, :] - snapped[None, :, :]).transpose(2, 0, 1))
        notes += [
            f"BS {i} and BS {j} snapped {pair_m[i, j]:.0f} m apart, closer than the minimum "
            f"{minimum_m:.0f} m ({MIN_SNAPPED_SPACING_SHARE:g} of the {spacing_m:.0f} m between "
            "their closest placement positions)"
            for i, j in zip(*np.nonzero(np.triu(pair_m < minimum_m, k=1)))
        ]
    return ids, notes


def closest_pair(xy_m: NDArray[np.float64]) -> tuple[int, int, float]:
    """The two closest of at least two positions (k, 2): (i, j, distance in metres), i < j."""
    xy = np.asarray(xy_m, dtype=np.float64)
    pair_m = np.hypot(*(xy[:, None, :] - xy[None, :, :]).transpose(2, 0, 1))
    pair_m[np.tril_indices(len(xy))] = np.inf
    i, j = np.unravel_index(int(np.argmin(pair_m)), pair_m.shape)
    return int(i), int(j), float(pair_m[i, j])


def snapped_min_distance_m(xy_m: NDArray[np.float64]) -> float:
    """The documented minimum distance between two snapped BSs: ``MIN_SNAPPED_SPACING_SHARE``
    of the smallest distance between their placement positions (0 for one BS). Snapping that
    puts two BSs closer is warned about (``snap_to_distinct_intersections``)."""
    return MIN_SNAPPED_SPACING_SHARE * closest_pair(xy_m)[2] if len(xy_m) > 1 else 0.0


def require_distinct_sites(xy: NDArray[np.float64], key: str) -> None:
    """PlacementError when two BSs share one site (unsnapped placement)."""
    _, first, counts = np.unique(xy, axis=0, return_index=True, return_counts=True)
    if (counts > 1).any():
        b = int(first[np.flatnonzero(counts > 1)[0]])
        raise PlacementError(f"{key}: two BSs on one site ({xy[b, 0]:g}, {xy[b, 1]:g}) m")


def require_roads_near(
    network: RoadNetwork, xy_m: NDArray[np.float64], max_road_m: float, key: str
) -> None:
    """PlacementError for the first explicit site farther than ``max_road_m`` from every road."""
    _, _, distance_m = network.project(xy_m, max_distance_m=max_road_m)
    far = np.flatnonzero(~np.isfinite(distance_m))
    if len(far):
        b = int(far[0])
        raise PlacementError(
            f"{key}: BS {b} at ({xy_m[b, 0]:.1f}, {xy_m[b, 1]:.1f}) m has no road within "
            f"{max_road_m:g} m ({len(far)} of {len(xy_m)} sites are that far; sites are map "
            "metres in the road network's frame; base_stations.max_road_distance_m sets the bound)"
        )
