"""What traffic control needs to know of a cell's roads: lanes, road area, one-way roads.

Paper, section IV-A: a cell's lanes L into (= out of) it and its BS coverage C (road surface
covered, C / W = total lane length); section IV-B: one-way roads as sequences of cells, each
with its lanes in the cell (the input of Lemma 2).
"""

from __future__ import annotations

import math
import weakref
from collections import Counter
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from ccav_core.cctc.cell_kpi import CellGeometry
from ccav_core.cctc.channel_allocation import Road, RoadSegment
from ccav_core.cells.types import CellMap
from ccav_core.model.roadnet import RoadNetwork

STRAIGHT_AHEAD_DEG = 30.0  # a road continues through an RI onto the segment closest to straight


def cell_lanes(roads: Sequence[Road]) -> Counter[str]:
    """L_i per cell: the lanes of every one-way road part in it (the red cell of the paper's
    Fig. traffic2 has L = 2, the green one L = 4), so that sum_j l_ij = L_i as Lemma 2 assumes."""
    lanes: Counter[str] = Counter()
    for road in roads:
        for part in road.segments:
            lanes[part.cell] += part.lanes
    return lanes


def cell_geometry(
    network: RoadNetwork,
    cell_map: CellMap,
    bs_id: int,
    lane_width_m: float,
    roads: Sequence[Road] | None = None,
) -> CellGeometry | None:
    """L and C of one cell (C = covered length x lanes x W over its segments); None when the
    cell is empty or no road crosses it."""
    cell = next((c for c in cell_map.cells if c.bs_id == bs_id), None)
    roads = roads_through_cells(network, cell_map) if roads is None else roads
    lanes = cell_lanes(roads)[str(bs_id)]
    if cell is None or lanes < 1:
        return None
    area_m2 = sum(
        (c.end_m - c.start_m) * int(network.segment_lanes[c.segment_id]) * lane_width_m
        for c in cell.segments
    )
    return CellGeometry(lanes=lanes, road_area_m2=area_m2) if area_m2 > 0 else None


def _end_headings_rad(network: RoadNetwork) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Per segment, the heading of its polyline's first and of its last piece (radians)."""
    xy, offsets = network.shape_xy_m, network.shape_offsets
    first, last = xy[offsets[:-1] + 1] - xy[offsets[:-1]], xy[offsets[1:] - 1] - xy[offsets[1:] - 2]
    return np.arctan2(first[:, 1], first[:, 0]), np.arctan2(last[:, 1], last[:, 0])


_ONE_WAY_ROADS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def one_way_roads(
    network: RoadNetwork, max_turn_deg: float = STRAIGHT_AHEAD_DEG
) -> tuple[tuple[int, ...], ...]:
    """Chains of segments that continue (nearly) straight through each RI; every segment in one.
    A function of the network alone: computed once per network and angle (cached)."""
    cached = _ONE_WAY_ROADS.setdefault(network, {})
    if max_turn_deg not in cached:
        cached[max_turn_deg] = _one_way_roads(network, max_turn_deg)
    return cached[max_turn_deg]


def _one_way_roads(network: RoadNetwork, max_turn_deg: float) -> tuple[tuple[int, ...], ...]:
    start_heading, end_heading = (h.tolist() for h in _end_headings_rad(network))
    reverse = network.segment_reverse.tolist()
    successor: dict[int, int] = {}
    outgoing: dict[int, list[int]] = {}
    for segment, tail in enumerate(network.segment_from.tolist()):
        outgoing.setdefault(tail, []).append(segment)
    for segment, head in enumerate(network.segment_to.tolist()):
        best, best_turn = None, math.radians(max_turn_deg)
        for following in outgoing.get(head, []):
            if following == reverse[segment]:
                continue
            turn = abs(
                (start_heading[following] - end_heading[segment] + math.pi) % (2 * math.pi)
                - math.pi
            )
            if turn <= best_turn:
                best, best_turn = following, turn
        if best is not None:
            successor[segment] = best
    has_predecessor = {following: segment for segment, following in successor.items()}
    if len(has_predecessor) < len(successor):  # two segments continue onto one: keep the first
        successor = {s: f for f, s in has_predecessor.items()}
    roads, seen = [], set()
    starts = [s for s in range(network.n_segments) if s not in has_predecessor] + list(
        range(network.n_segments)
    )
    for start in starts:  # chains first, then the remaining cycles
        if start in seen:
            continue
        road, segment = [], start
        while segment is not None and segment not in seen:
            seen.add(segment)
            road.append(segment)
            segment = successor.get(segment)
        roads.append(tuple(road))
    return tuple(roads)


def _segment_cells(network: RoadNetwork, cell_map: CellMap) -> np.ndarray:
    """Per segment, the BS whose cell covers most of it (-1 if none)."""
    covered = np.zeros((network.n_segments, len(cell_map.cells)))
    for cell in cell_map.cells:
        for cover in cell.segments:
            covered[cover.segment_id, cell.bs_id] += cover.end_m - cover.start_m
    return np.where(covered.max(axis=1) > 0, covered.argmax(axis=1), -1)


def roads_through_cells(network: RoadNetwork, cell_map: CellMap) -> list[Road]:
    """Lemma 2's roads: each one-way road as the cells it crosses in order, with its lanes there.

    A segment belongs to the cell covering most of it; uncovered stretches are skipped (no BS
    controls AVs there); a road within a single cell constrains nothing and is kept as is.
    """
    owner = _segment_cells(network, cell_map)
    roads = []
    for index, chain in enumerate(one_way_roads(network)):
        parts: list[RoadSegment] = []
        for segment in chain:
            bs = int(owner[segment])
            if bs < 0:
                continue
            lanes = int(network.segment_lanes[segment])
            if parts and parts[-1].cell == str(bs):
                parts[-1] = RoadSegment(str(bs), max(parts[-1].lanes, lanes))
            else:
                parts.append(RoadSegment(str(bs), lanes))
        if parts:
            roads.append(Road(f"road_{index}", tuple(parts)))
    return roads
