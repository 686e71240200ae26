"""Lemma 1 and Lemma 2 measured in traffic: cell and road flows from the AVs' trajectories.

Input: the AV states a fleet published (one per AV and tick: time, AV, segment, offset, speed; the
SUMO fleet's or the kinematic one's), the cell map, each controller's operating point (v*, N, lanes L,
road area C, F_m*: CellControl) and the channels per cell (Lemma 2's allocation).

Per cell i (the road its BS serves: a state belongs to the BS serving its point under the
association rule, ccav_core.cctc.association, as for L, C and Lemma 2's roads; a state on no
served road, e.g. in a coverage hole, belongs to none):
- a visit of an AV to cell i: its states in the cell, one visit as long as it comes back after
  driving at most REENTRY_GAP_M (traffic_geometry) outside (a coverage hole, a junction, a short stretch the
  association gives another BS); a visit starts at the AV's first state (a trip start in the
  cell) or when it enters from outside. Every state has a sample duration (until the AV's next
  state; an AV's last state, as long as its one before) and drives speed x duration;
- measured flow: visits per minute over the window from the first to the last state (AVs
  entering the cell's road, by crossing into it or by starting a trip on it; the trip starts
  alone also reported);
- measured occupancy N_bar (AV-seconds in the cell per second of the window) and speed v_bar
  (time-weighted mean of the states' speeds), and the distance each visit drove in the cell,
  d_visit = N_bar v_bar window / visits;
- eq. (flow) at the measured point, F(N_bar, v_bar) = 60 L W N_bar v_bar / C: what Lemma 1's flow
  model predicts for the traffic that was there. Since the measured flow is 60 N_bar v_bar /
  d_visit, measured / eq. (flow) = (C / (W L)) / d_visit exactly: eq. (flow) holds where the AVs
  drive, per visit, the cell's lane length per lane in (C / (W L)), as on straight lanes through
  the cell; trips that start, end or turn off inside drive less, detours more;
- the same with L counted as the visits are (traffic_geometry.entry_lanes: a road's lanes
  counted again only where it comes back after more than REENTRY_GAP_M outside; L counts a road
  part again after any stretch of another BS);
- Lemma 1's F_m* = F(N, v*): the cell's capacity, the most the controller can carry.
Per one-way road j crossing two or more cells: the measured flow of each of its cell parts
(visits to the part per minute, by the same rule) beside Lemma 2's predicted F_ij under the
controllers' allocation and under the equal split
(ccav_core.cctc.channel_allocation.allocation_flows); the spread of a road is
max_i F_ij / min_i F_ij (1 where flows match, Lemma 2's condition).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.cctc.association import serving_association
from ccav_core.cctc.channel_allocation import Cell, Road, allocation_flows, equal_split
from ccav_core.cctc.traffic_geometry import (
    REENTRY_GAP_M,
    RoadPart,
    cell_lanes,
    entry_lanes,
    road_parts,
    roads_through_cells,
)
from ccav_core.cells.types import CellMap
from ccav_core.errors import CcavError
from ccav_core.model.roadnet import RoadNetwork

SECONDS_PER_MINUTE = 60.0


class FlowMeasurementError(CcavError):
    """AV states measure_flows cannot use; the message names the field."""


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
    measured_av_per_min: float  # visits per minute (trip starts included)
    trip_starts_av_per_min: float  # of them, visits that began with a trip start in the cell
    mean_avs: float  # N_bar
    mean_speed_mps: float  # v_bar (nan when no AV was there)
    driven_per_visit_m: float  # d_visit (nan without visits)
    lanes: int  # L
    lane_length_per_lane_m: float  # C / (W L): what eq. (flow) takes d_visit to be
    model_at_measured_av_per_min: float  # eq. (flow) at N_bar, v_bar
    entry_lanes: int  # L counted as the visits are (traffic_geometry.entry_lanes)
    model_entry_lanes_av_per_min: float  # eq. (flow) at N_bar, v_bar with L = entry_lanes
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


@dataclass(frozen=True)
class _States:
    """The AV states sorted by AV, then time, with what every visit count needs."""

    av_ids: NDArray
    dt_s: NDArray[np.float64]  # the time each state stands for
    speed_mps: NDArray[np.float64]
    driven_before_m: NDArray[np.float64]  # the AV's distance driven before the state
    first_of_av: NDArray[np.bool_]

    def visit_starts(self, inside: NDArray[np.bool_]) -> NDArray[np.bool_]:
        """The states in ``inside`` that start a visit (module docstring): an AV's first state
        in it, or one after more than REENTRY_GAP_M driven outside since its last one there."""
        k = np.flatnonzero(inside)
        starts = np.zeros(len(inside), dtype=bool)
        if len(k) == 0:
            return starts
        left_m = self.driven_before_m[k] + self.speed_mps[k] * self.dt_s[k]  # where it left
        same_av = self.av_ids[k[1:]] == self.av_ids[k[:-1]]
        came_back = k[1:] > k[:-1] + 1  # states outside in between
        outside_m = self.driven_before_m[k[1:]] - left_m[:-1]
        starts[k] = np.concatenate([[True], ~same_av | (came_back & (outside_m > REENTRY_GAP_M))])
        return starts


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
    """The per-cell and per-road comparison (module docstring); states in any order.
    FlowMeasurementError for arrays of different lengths, a non-finite time, a negative or
    non-finite speed, or a lane width that is not > 0."""
    t_s, av_ids = np.asarray(t_s, dtype=np.float64), np.asarray(av_ids)
    segment_ids, offsets_m = np.asarray(segment_ids), np.asarray(offsets_m, dtype=np.float64)
    speed_mps = np.asarray(speed_mps, dtype=np.float64)
    _check_states(t_s, av_ids, segment_ids, offsets_m, speed_mps, lane_width_m)
    order = np.lexsort((t_s, av_ids))
    t_s, av_ids, segment_ids = t_s[order], av_ids[order], segment_ids[order]
    offsets_m, speed_mps = offsets_m[order], speed_mps[order]
    window_s = float(t_s.max() - t_s.min()) if len(t_s) else 0.0
    minutes = max(window_s, 1e-9) / SECONDS_PER_MINUTE
    states = _states(t_s, av_ids, speed_mps)
    association = serving_association(network, cell_map)
    roads = roads_through_cells(network, cell_map, association)
    run_of = association.run_indices(segment_ids, offsets_m)
    cell_of = association.run_bs_ids[run_of]  # -1 (no BS) at run index -1
    lanes_in = entry_lanes(network, association)
    cells = []
    for bs_id, point in sorted(controllers.items()):
        inside = cell_of == bs_id
        visits = states.visit_starts(inside)
        time_inside_s = float(states.dt_s[inside].sum())
        driven_m = float(np.dot(speed_mps[inside], states.dt_s[inside]))
        mean_avs = time_inside_s / max(window_s, 1e-9)
        mean_speed = driven_m / time_inside_s if time_inside_s > 0 else float("nan")
        lane_length_m = (
            point.road_area_m2 / (lane_width_m * point.lanes) if point.lanes > 0 else float("nan")
        )
        model, model_entry = (
            _flow_model(lanes, lane_width_m, mean_avs, mean_speed, point.road_area_m2)
            for lanes in (point.lanes, lanes_in[bs_id])
        )
        n_visits = int(visits.sum())
        cells.append(
            CellFlow(
                bs_id,
                n_visits / minutes,
                float((visits & states.first_of_av).sum() / minutes),
                float(mean_avs),
                mean_speed,
                driven_m / n_visits if n_visits else float("nan"),
                point.lanes,
                lane_length_m,
                model,
                lanes_in[bs_id],
                model_entry,
                point.cell_sum_flow_av_per_min,
                point.optimal_speed_mps,
                point.max_controllable_avs,
            )
        )
    parts = [p for _index, p in road_parts(network, association)]
    road_flows = _road_flows(roads, parts, run_of, states, controllers, channels, minutes)
    return FlowMeasurement(window_s, tuple(cells), road_flows)


def _flow_model(
    lanes: int, lane_width_m: float, mean_avs: float, mean_speed_mps: float, road_area_m2: float
) -> float:
    """eq. (flow) F = 60 L W N v / C at the measured N_bar, v_bar (0 without AVs or road)."""
    if lanes <= 0 or road_area_m2 <= 0 or not mean_avs > 0:
        return 0.0
    return SECONDS_PER_MINUTE * lanes * lane_width_m * mean_avs * mean_speed_mps / road_area_m2


def _check_states(
    t_s: NDArray[np.float64],
    av_ids: NDArray,
    segment_ids: NDArray,
    offsets_m: NDArray[np.float64],
    speed_mps: NDArray[np.float64],
    lane_width_m: float,
) -> None:
    n = len(t_s)
    for name, array in (
        ("av_ids", av_ids),
        ("segment_ids", segment_ids),
        ("offsets_m", offsets_m),
        ("speed_mps", speed_mps),
    ):
        if array.shape != (n,):
            raise FlowMeasurementError(f"{name}: shape {array.shape}, t_s has ({n},)")
    if not np.isfinite(t_s).all():
        raise FlowMeasurementError("t_s: must be finite")
    if not (np.isfinite(speed_mps) & (speed_mps >= 0)).all():
        raise FlowMeasurementError("speed_mps: must be finite and >= 0")
    if not np.issubdtype(segment_ids.dtype, np.integer) and n:
        raise FlowMeasurementError(f"segment_ids: integers, got {segment_ids.dtype}")
    if not (np.isfinite(lane_width_m) and lane_width_m > 0):
        raise FlowMeasurementError(f"lane_width_m: must be finite and > 0, got {lane_width_m!r}")


def _states(t_s: NDArray[np.float64], av_ids: NDArray, speed_mps: NDArray[np.float64]) -> _States:
    """States sorted by AV, then time: their durations and the distance driven before each."""
    dt_s = _sample_durations(t_s, av_ids)
    first = (
        np.concatenate([[True], av_ids[1:] != av_ids[:-1]]) if len(av_ids) else np.zeros(0, bool)
    )
    driven_m = speed_mps * dt_s
    total_m = np.cumsum(driven_m) - driven_m  # driven by all states before, then per AV:
    driven_before_m = total_m - np.maximum.accumulate(np.where(first, total_m, 0.0))
    return _States(av_ids, dt_s, speed_mps, driven_before_m, first)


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
    states: _States,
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
    flows = []
    for road, parts in chosen:
        measured = []
        for part in parts:
            inside = np.isin(run_of, np.array(part.run_indices, dtype=np.int64))
            measured.append(float(states.visit_starts(inside).sum() / minutes))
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
