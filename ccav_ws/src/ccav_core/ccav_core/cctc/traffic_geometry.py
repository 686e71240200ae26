"""What traffic control needs to know of a BS's roads: lanes, road area, one-way roads.

Paper, section IV-A: a cell's lanes L into (= out of) it and its BS coverage C (road surface
covered, C / W = total lane length); section IV-B: one-way roads as sequences of cells, each
with its lanes in the cell (the input of Lemma 2). On overlapping cells (several per BS, cells of
different BSs covering the same road) the "cell" of traffic control is what one BS serves under
the association rule of ccav_core.cctc.association: each covered road point belongs to exactly
one BS, so L, C and the road parts of every BS follow from the stretches it serves.
"""

from __future__ import annotations

import math
import weakref
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.cctc.association import Association, serving_association
from ccav_core.cctc.cell_kpi import CellGeometry
from ccav_core.cctc.channel_allocation import Cell, Road, RoadSegment
from ccav_core.cells.types import CellMap
from ccav_core.model.roadnet import RoadNetwork

STRAIGHT_AHEAD_DEG = 30.0  # a road continues through an RI onto the segment closest to straight
# An AV back on a BS's road within this much road outside it has not left (ccav_core.sim.
# measured_flows's visits): a coverage hole or a junction on the scenarios' 10 m bins with 50 m
# shadowing decorrelation, not a block (100-250 m).
REENTRY_GAP_M = 50.0


def cell_lanes(roads: Sequence[Road]) -> Counter[str]:
    """L_i per BS: the lanes of every one-way road part it serves (the red cell of the paper's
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
    association: Association | None = None,
) -> CellGeometry | None:
    """L and C of the road BS ``bs_id`` serves (C = served length x lanes x W); None when it
    serves no road. ``roads`` and ``association``, when given, must be of this cell map."""
    if association is None:
        association = serving_association(network, cell_map)
    if roads is None:
        roads = roads_through_cells(network, cell_map, association)
    lanes = cell_lanes(roads)[str(bs_id)]
    area_m2 = sum(
        (r.end_m - r.start_m) * int(network.segment_lanes[r.segment_id]) * lane_width_m
        for r in association.bs_runs(bs_id)
    )
    return CellGeometry(lanes=lanes, road_area_m2=area_m2) if lanes >= 1 and area_m2 > 0 else None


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


@dataclass(frozen=True)
class RoadPart:
    """The stretch of a one-way road one BS serves, between the parts of other BSs: the road's
    most lanes there, and the association's runs in it (indices into Association.runs)."""

    bs_id: int
    lanes: int
    run_indices: tuple[int, ...]


def road_parts(network: RoadNetwork, association: Association) -> list[tuple[int, list[RoadPart]]]:
    """Each one-way road (by its index in one_way_roads) crossing served road, as the BSs
    serving it in driving order; stretches no BS serves are skipped."""
    roads = []
    for index, chain in enumerate(one_way_roads(network)):
        parts: list[RoadPart] = []
        for segment in chain:
            lanes = int(network.segment_lanes[segment])
            for k in association.segment_run_indices(segment):
                bs = association.runs[k].bs_id
                last = parts[-1] if parts else None
                if last is not None and last.bs_id == bs:
                    parts[-1] = RoadPart(bs, max(last.lanes, lanes), (*last.run_indices, k))
                else:
                    parts.append(RoadPart(bs, lanes, (k,)))
        if parts:
            roads.append((index, parts))
    return roads


def entry_lanes(
    network: RoadNetwork, association: Association, gap_m: float = REENTRY_GAP_M
) -> Counter[int]:
    """L per BS counted as the measured visits are: the lanes of each one-way road where it
    reaches the BS's runs, counted again only where the road comes back after more than
    ``gap_m`` of road outside them (cell_lanes counts a road part again after any stretch of
    another BS, and never after a stretch no BS serves)."""
    lanes: Counter[int] = Counter()
    chains = one_way_roads(network)
    for index, parts in road_parts(network, association):
        chain = list(chains[index])
        lengths_m = network.segment_length_m[chain]
        chain_start_m = dict(zip(chain, (np.cumsum(lengths_m) - lengths_m).tolist()))
        left_m: dict[int, float] = {}  # per BS, where the road last left its runs
        for run in (association.runs[k] for part in parts for k in part.run_indices):
            at_m = chain_start_m[run.segment_id] + run.start_m
            if at_m - left_m.get(run.bs_id, -math.inf) > gap_m:
                lanes[run.bs_id] += int(network.segment_lanes[run.segment_id])
            left_m[run.bs_id] = chain_start_m[run.segment_id] + run.end_m
    return lanes


def roads_through_cells(
    network: RoadNetwork, cell_map: CellMap, association: Association | None = None
) -> list[Road]:
    """Lemma 2's roads: each one-way road as the BSs serving it in order, with its lanes there.

    Parts follow the association (sub-segment: a segment may be split between BSs); uncovered
    stretches are skipped (no BS controls AVs there); a road served by a single BS constrains
    nothing and is kept as is.
    """
    if association is None:
        association = serving_association(network, cell_map)
    return [
        Road(f"road_{index}", tuple(RoadSegment(str(p.bs_id), p.lanes) for p in parts))
        for index, parts in road_parts(network, association)
    ]


def lemma2_problem(
    roads: Sequence[Road], flow_per_channel_by_bs: Mapping[int, float]
) -> tuple[list[Cell], list[Road]]:
    """Lemma 2's cells and roads: every BS that serves road (L_i >= 1 in ``roads``) and has an
    operating point (phi_i > 0 in ``flow_per_channel_by_bs``, whatever channels it holds now:
    a BS a solve gave 0 channels is in the next one), and the roads all of whose parts are
    such BSs (a BS without an operating point yet leaves its roads out until it has one)."""
    lanes = cell_lanes(roads)
    cells = [
        Cell(str(bs), phi, lanes[str(bs)])
        for bs, phi in sorted(flow_per_channel_by_bs.items())
        if phi > 0 and lanes[str(bs)] > 0
    ]
    known = {cell.name for cell in cells}
    return cells, [road for road in roads if all(part.cell in known for part in road.segments)]
