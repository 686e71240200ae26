"""Lemma 1 and Lemma 2 measured in traffic: cell and road flows from the AVs' trajectories.

Input: the AV states a fleet published (one per AV and tick: time, AV, segment, offset, speed; the
SUMO fleet's or the kinematic one's), the cell map, each controller's operating point (v*, N, lanes L,
road area C, F_m*: CellControl) and the channels per cell (Lemma 2's allocation).

Per cell i (the road its BS serves: a state belongs to the BS serving its point under the
association rule, ccav_core.cctc.association, as for L, C and Lemma 2's roads):
- measured flow: AVs entering the cell's roads per minute (an AV state in cell i whose previous
  state of the same AV was outside it, or its first state), over the window from the first to
  the last state;
- measured occupancy N_bar (AV-seconds in the cell per second of the window; a sample stands
  for the time until the AV's next one) and speed v_bar (time-weighted mean of their speeds);
- eq. (flow) at the measured point, F(N_bar, v_bar) = 60 L W N_bar v_bar / C: what Lemma 1's flow
  model predicts for the traffic that was there (checks the model under car following and lights);
- Lemma 1's F_m* = F(N, v*): the cell's capacity, the most the controller can carry.
Per one-way road j crossing two or more cells: the measured flow of each of its cell parts
(AV entries into the part per minute) beside Lemma 2's predicted F_ij under the controllers'
allocation and under the equal split (ccav_core.cctc.channel_allocation.allocation_flows); the
spread of a road is max_i F_ij / min_i F_ij (1 where flows match, Lemma 2's condition).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.cctc.association import serving_association
from ccav_core.cctc.channel_allocation import Cell, Road, allocation_flows, equal_split
from ccav_core.cctc.traffic_geometry import RoadPart, cell_lanes, road_parts, roads_through_cells
from ccav_core.cells.types import CellMap
from ccav_core.model.roadnet import RoadNetwork

SECONDS_PER_MINUTE = 60.0


@dataclass(frozen=True)
class ControllerPoint:
    """One controller's published operating point (CellControl)."""

    optimal_speed_mps: float  # v*
    max_controllable_avs: int  # N
    lanes: int  # L
    road_area_m2: float  # C
    allocated_channels: float  # B
    cell_sum_flow_av_per_min: float  # F_m* with the cell's B channels


@dataclass(frozen=True)
class CellFlow:
    bs_id: int
    measured_av_per_min: float
    mean_avs: float  # N_bar
    mean_speed_mps: float  # v_bar (nan when no AV was there)
    model_at_measured_av_per_min: float  # eq. (flow) at N_bar, v_bar
    lemma1_capacity_av_per_min: float  # F_m*
    optimal_speed_mps: float  # v*
    max_controllable_avs: int  # N


@dataclass(frozen=True)
class RoadFlow:
    name: str
    cells: tuple[str, ...]
    measured_av_per_min: tuple[float, ...]  # per cell part, in order
    lemma2_av_per_min: tuple[float, ...]  # F_ij under the controllers' allocation
    equal_split_av_per_min: tuple[float, ...]  # F_ij under the equal split


@dataclass(frozen=True)
class FlowMeasurement:
    window_s: float
    cells: tuple[CellFlow, ...]
    roads: tuple[RoadFlow, ...]


def spread(flows: tuple[float, ...]) -> float:
    """max / min of a road's flows along its cells (inf when some part carries none)."""
    low = min(flows)
    return float(max(flows) / low) if low > 0 else float("inf")


def measure_flows(
    network: RoadNetwork,
    cell_map: CellMap,
    t_s: NDArray[np.float64],
    av_ids: NDArray,
    segment_ids: NDArray[np.int64],
    offsets_m: NDArray[np.float64],
    speed_mps: NDArray[np.float64],
    controllers: Mapping[int, ControllerPoint],
    channels: Mapping[int, float],
    lane_width_m: float,
) -> FlowMeasurement:
    """The per-cell and per-road comparison (module docstring); states in any order."""
    order = np.lexsort((t_s, av_ids))
    t_s, av_ids = np.asarray(t_s)[order], np.asarray(av_ids)[order]
    segment_ids, offsets_m = np.asarray(segment_ids)[order], np.asarray(offsets_m)[order]
    speed_mps = np.asarray(speed_mps)[order]
    window_s = float(t_s.max() - t_s.min()) if len(t_s) else 0.0
    minutes = max(window_s, 1e-9) / SECONDS_PER_MINUTE
    dt_s = _sample_durations(t_s, av_ids)
    association = serving_association(network, cell_map)
    roads = roads_through_cells(network, cell_map, association)
    run_of = association.run_indices(segment_ids, offsets_m)
    cell_of = association.run_bs_ids[run_of]  # -1 (no BS) at run index -1
    new_av = (
        np.concatenate([[True], av_ids[1:] != av_ids[:-1]]) if len(av_ids) else np.zeros(0, bool)
    )
    previous_cell = np.concatenate([[-1], cell_of[:-1]]) if len(cell_of) else cell_of
    enters_cell = (cell_of >= 0) & (new_av | (previous_cell != cell_of))
    cells = []
    for bs_id, point in sorted(controllers.items()):
        inside = cell_of == bs_id
        time_inside_s = float(dt_s[inside].sum())
        mean_avs = time_inside_s / max(window_s, 1e-9)
        mean_speed = (
            float(np.dot(speed_mps[inside], dt_s[inside]) / time_inside_s)
            if time_inside_s > 0
            else float("nan")
        )
        model = (
            SECONDS_PER_MINUTE
            * point.lanes
            * lane_width_m
            * mean_avs
            * mean_speed
            / point.road_area_m2
            if time_inside_s > 0 and point.road_area_m2 > 0
            else 0.0
        )
        cells.append(
            CellFlow(
                bs_id,
                float((enters_cell & inside).sum() / minutes),
                float(mean_avs),
                mean_speed,
                float(model),
                point.cell_sum_flow_av_per_min,
                point.optimal_speed_mps,
                point.max_controllable_avs,
            )
        )
    parts = [p for _index, p in road_parts(network, association)]
    road_flows = _road_flows(roads, parts, run_of, new_av, controllers, channels, minutes)
    return FlowMeasurement(window_s, tuple(cells), road_flows)


def _sample_durations(t_s: NDArray[np.float64], av_ids: NDArray) -> NDArray[np.float64]:
    """The time each sample stands for (states sorted by AV, then time): until the AV's next
    sample; an AV's last sample, as long as its sample before (0 for a single sample)."""
    if len(t_s) == 0:
        return np.zeros(0)
    same_next = np.concatenate([av_ids[1:] == av_ids[:-1], [False]])
    gap = np.concatenate([np.diff(t_s), [0.0]])
    dt = np.where(same_next, gap, 0.0)
    last = np.flatnonzero(~same_next)
    has_previous = (last > 0) & np.concatenate([[False], same_next[:-1]])[last]
    dt[last[has_previous]] = dt[last[has_previous] - 1]
    return dt


def _road_flows(
    roads: list[Road],
    parts_by_road: list[list[RoadPart]],
    run_of: NDArray[np.int64],
    new_av: NDArray[np.bool_],
    controllers: Mapping[int, ControllerPoint],
    channels: Mapping[int, float],
    minutes: float,
) -> tuple[RoadFlow, ...]:
    """Measured and predicted (Lemma 2 allocation, equal split) flows of the roads crossing two
    or more cells that every controller of theirs operates."""
    lanes = cell_lanes(roads)
    operating = {
        str(bs): Cell(str(bs), p.cell_sum_flow_av_per_min / p.allocated_channels, lanes[str(bs)])
        for bs, p in controllers.items()
        if channels.get(bs, 0) > 0
        and p.allocated_channels > 0
        and p.cell_sum_flow_av_per_min > 0
        and lanes[str(bs)] > 0
    }
    chosen = [
        (road, parts)
        for road, parts in zip(roads, parts_by_road)
        if len(road.segments) >= 2 and all(s.cell in operating for s in road.segments)
    ]
    if not chosen:
        return ()
    cells = list(operating.values())
    kept = [road for road, _parts in chosen]
    allocated = allocation_flows(cells, kept, {c.name: channels[int(c.name)] for c in cells})
    total = sum(channels[int(c.name)] for c in cells)
    equal = allocation_flows(cells, kept, equal_split(cells, total))
    previous = np.concatenate([[-1], run_of[:-1]]) if len(run_of) else run_of
    flows = []
    for road, parts in chosen:
        measured = []
        for part in parts:
            members = np.array(part.run_indices, dtype=np.int64)
            inside, before = np.isin(run_of, members), np.isin(previous, members)
            measured.append(float((inside & (new_av | ~before)).sum() / minutes))
        flows.append(
            RoadFlow(
                road.name,
                tuple(s.cell for s in road.segments),
                tuple(measured),
                allocated.segment_flows_av_per_min[road.name],
                equal.segment_flows_av_per_min[road.name],
            )
        )
    return tuple(flows)
