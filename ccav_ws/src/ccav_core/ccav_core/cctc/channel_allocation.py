"""Lemma 2 (paper section IV-B): frequency channels across cells so that road flows match.

Model: an area of cells i and one-way roads j; road j crosses a sequence of cells, with l_ij of
its lanes in cell i. Cell i has L_i lanes in all and, at its Lemma 1 operating point, a cell sum
traffic flow phi_i per channel (eq. (flow) with B = 1); by linearity its flow with B_i channels
is F_i = phi_i B_i. B_0 channels are shared, no channel by two cells: sum_i B_i <= B_0.
A cell's channels control its AVs uniformly, so every lane of cell i carries F_i / L_i and
    F_ij = (l_ij / L_i) phi_i B_i                       (road j's flow capacity in cell i)
    f_j  = min_i F_ij                                   (road throughput: its bottleneck cell)
    road-network throughput = sum_j f_j                 (AVs per minute).
Lemma 2: road throughputs are Pareto-optimal when every road's F_ij are equal in all the cells it
crosses (necessary and sufficient with per-road channel assignments B_ij, as in the paper; under
uniform control it stays sufficient when all B_0 channels go to cells that carry roads).
`allocate_channels` picks one such point by an objective, as a linear programme (continuous
channels, B_i real) or a mixed-integer one (B_i whole multiples of a granularity), both solved by
HiGHS through `scipy.optimize.milp`. With whole channels the flows can only match to within one
granule, as the paper notes for integer constraints. Under uniform control, matched flows exist
only when the lane geometry is consistent along the roads; `match_flows=False` drops the
condition and optimises the bottleneck flows alone.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # scipy.optimize is imported where it is used: ~0.45 s that every node's
    # parameter table (ccav_ros.parameter_table) would pay for DEFAULT_TOTAL_CHANNELS
    from scipy.optimize import Bounds, LinearConstraint, OptimizeResult

from ccav_core.errors import CcavError

# Relative tolerance for "equal" flows and for the fairness level kept in the second stage.
DEFAULT_TOTAL_CHANNELS = 10.0  # B_0 of the paper's traffic-control setup (the nodes' default)
_REL_TOL = 1e-7


class ChannelAllocationError(CcavError):
    """The allocation problem is malformed, or has no allocation with positive throughput."""


class Objective(StrEnum):
    """Which Pareto point to choose."""

    MAX_TOTAL_THROUGHPUT = "max_total_throughput"  # max sum_j w_j f_j
    MAX_MIN_FAIRNESS = "max_min_fairness"  # max t with f_j >= t w_j, then max sum_j f_j


EQUAL_SPLIT = "equal_split"  # the baseline: B_0 / n channels per cell, no Lemma 2
ALLOCATOR_OBJECTIVES = (*(o.value for o in Objective), EQUAL_SPLIT)


@dataclass(frozen=True)
class Cell:
    """A cell: its total lanes L_i and its cell sum traffic flow per channel phi_i."""

    name: str
    flow_per_channel_av_per_min: float
    lanes: int


@dataclass(frozen=True)
class RoadSegment:
    """The part of a road inside one cell: the cell and the road's lanes l_ij there."""

    cell: str
    lanes: int


@dataclass(frozen=True)
class Road:
    """A one-way road: the cells it crosses, in order."""

    name: str
    segments: tuple[RoadSegment, ...]


@dataclass(frozen=True)
class AllocationFlows:
    """The flows a channel allocation gives (all in AVs per minute)."""

    cell_flows_av_per_min: dict[str, float]  # F_i = phi_i B_i
    segment_flows_av_per_min: dict[str, tuple[float, ...]]  # F_ij along each road, in order
    road_flows_av_per_min: dict[str, float]  # f_j = min_i F_ij
    throughput_av_per_min: float  # sum_j f_j
    flows_matched: bool  # every road's F_ij equal (Lemma 2's condition)


@dataclass(frozen=True)
class ChannelAllocation:
    """A solved allocation: channels per cell, the resulting flows, and how it was chosen."""

    channels: dict[str, float]  # B_i
    flows: AllocationFlows
    objective: str
    granularity_channels: float  # 0: continuous
    solver_status: str


def _is_lane_count(lanes: object) -> bool:
    return isinstance(lanes, (int, np.integer)) and not isinstance(lanes, bool) and lanes >= 1


def _validated_cells(cells: Sequence[Cell], roads: Sequence[Road]) -> dict[str, int]:
    """Check the area; return each cell's index."""
    if not cells:
        raise ChannelAllocationError("no cells")
    if not roads:
        raise ChannelAllocationError("no roads")
    index = {cell.name: i for i, cell in enumerate(cells)}
    if len(index) != len(cells):
        raise ChannelAllocationError("cell names are not unique")
    if len({road.name for road in roads}) != len(roads):
        raise ChannelAllocationError("road names are not unique")
    for cell in cells:
        if not (
            math.isfinite(cell.flow_per_channel_av_per_min) and cell.flow_per_channel_av_per_min > 0
        ):
            raise ChannelAllocationError(
                f"cell {cell.name!r}: flow_per_channel_av_per_min must be finite and > 0, "
                f"got {cell.flow_per_channel_av_per_min!r}"
            )
        if not _is_lane_count(cell.lanes):
            raise ChannelAllocationError(
                f"cell {cell.name!r}: lanes must be an integer >= 1, got {cell.lanes!r}"
            )
    used_lanes = dict.fromkeys(index, 0)
    for road in roads:
        if not road.segments:
            raise ChannelAllocationError(f"road {road.name!r} crosses no cell")
        for segment in road.segments:
            if segment.cell not in index:
                raise ChannelAllocationError(
                    f"road {road.name!r} crosses unknown cell {segment.cell!r}"
                )
            if not _is_lane_count(segment.lanes):
                raise ChannelAllocationError(
                    f"road {road.name!r} in cell {segment.cell!r}: lanes must be an integer >= 1, "
                    f"got {segment.lanes!r}"
                )
            used_lanes[segment.cell] += segment.lanes
    for cell in cells:
        if used_lanes[cell.name] > cell.lanes:
            raise ChannelAllocationError(
                f"cell {cell.name!r}: its roads have {used_lanes[cell.name]} lanes, "
                f"more than its {cell.lanes}"
            )
    return index


def _segment_flow_per_channel(cell: Cell, segment: RoadSegment) -> float:
    """F_ij / B_i = (l_ij / L_i) phi_i: uniform control spreads the cell's flow over its lanes."""
    return cell.flow_per_channel_av_per_min * segment.lanes / cell.lanes


def allocation_flows(
    cells: Sequence[Cell], roads: Sequence[Road], channels: Mapping[str, float]
) -> AllocationFlows:
    """The cell, segment and road flows and the road-network throughput of an allocation B_i."""
    index = _validated_cells(cells, roads)
    if set(channels) != set(index):
        raise ChannelAllocationError(
            f"channels must be given for exactly the cells {sorted(index)}"
        )
    if not all(math.isfinite(b) and b >= 0 for b in channels.values()):
        raise ChannelAllocationError("channels must be finite and >= 0")
    segment_flows = {
        road.name: tuple(
            _segment_flow_per_channel(cells[index[s.cell]], s) * channels[s.cell]
            for s in road.segments
        )
        for road in roads
    }
    road_flows = {name: min(flows) for name, flows in segment_flows.items()}
    return AllocationFlows(
        cell_flows_av_per_min={
            c.name: c.flow_per_channel_av_per_min * channels[c.name] for c in cells
        },
        segment_flows_av_per_min=segment_flows,
        road_flows_av_per_min=road_flows,
        throughput_av_per_min=sum(road_flows.values()),
        flows_matched=all(
            max(flows) - min(flows) <= _REL_TOL * max(1.0, max(flows))
            for flows in segment_flows.values()
        ),
    )


def equal_split(cells: Sequence[Cell], total_channels: float) -> dict[str, float]:
    """B_0 / (number of cells) channels for every cell, the baseline of the paper's figures."""
    _check_total(total_channels)
    return {cell.name: total_channels / len(cells) for cell in cells}


def _check_total(total_channels: float) -> None:
    if not (math.isfinite(total_channels) and total_channels > 0):
        raise ChannelAllocationError(
            f"total_channels must be finite and > 0, got {total_channels!r}"
        )


def _solve(
    objective: np.ndarray,
    constraints: list[LinearConstraint],
    bounds: Bounds,
    integrality: np.ndarray,
) -> OptimizeResult:
    from scipy.optimize import milp

    result = milp(
        -objective,  # milp minimises
        constraints=constraints,
        bounds=bounds,
        integrality=integrality,
        options={"mip_rel_gap": 1e-9},
    )
    if result.status != 0:
        raise ChannelAllocationError(f"channel allocation not solved: {result.message}")
    return result


def allocate_or_share(
    cells: Sequence[Cell],
    roads: Sequence[Road],
    total_channels: float,
    *,
    objective: Objective = Objective.MAX_TOTAL_THROUGHPUT,
    granularity_channels: float | None = None,
) -> tuple[ChannelAllocation, str]:
    """Lemma 2's allocation under ``objective``, and the objective it met; where no allocation
    equalises every road's flows, the roads' bottleneck flows under max-min fairness instead
    (labelled so): the bottlenecks' total alone can give every channel to one cell and none to
    the others that roads cross (a bs3d demo: 8 of 9 BSs with AVs at N = 0), the worst road's
    flow cannot be raised without a channel in every cell it crosses."""
    try:
        return allocate_channels(
            cells,
            roads,
            total_channels,
            objective=objective,
            granularity_channels=granularity_channels,
        ), objective.value
    except ChannelAllocationError:  # no allocation equalises every road: bottlenecks only
        shared = allocate_channels(
            cells,
            roads,
            total_channels,
            objective=Objective.MAX_MIN_FAIRNESS,
            granularity_channels=granularity_channels,
            match_flows=False,
        )
        return shared, f"{Objective.MAX_MIN_FAIRNESS.value} (flows not matchable on every road)"


def allocate(
    cells: Sequence[Cell],
    roads: Sequence[Road],
    total_channels: float,
    *,
    objective: str = Objective.MAX_TOTAL_THROUGHPUT.value,
    granularity_channels: float | None = None,
) -> tuple[ChannelAllocation, str]:
    """The allocator's answer for ``objective`` (one of ALLOCATOR_OBJECTIVES), and the objective
    it met: Lemma 2 (``allocate_or_share``), or the equal split, the paper's baseline, to drive
    the same traffic under both (continuous: B_0 / n, whatever the granularity)."""
    if objective not in ALLOCATOR_OBJECTIVES:
        raise ChannelAllocationError(f"objective must be one of {ALLOCATOR_OBJECTIVES}")
    if objective != EQUAL_SPLIT:
        return allocate_or_share(
            cells,
            roads,
            total_channels,
            objective=Objective(objective),
            granularity_channels=granularity_channels,
        )
    _validated_cells(cells, roads)
    channels = equal_split(cells, total_channels)
    return ChannelAllocation(
        channels, allocation_flows(cells, roads, channels), EQUAL_SPLIT, 0.0, "not solved"
    ), EQUAL_SPLIT


def allocate_channels(
    cells: Sequence[Cell],
    roads: Sequence[Road],
    total_channels: float,
    *,
    objective: Objective = Objective.MAX_TOTAL_THROUGHPUT,
    demand_weights: Mapping[str, float] | None = None,
    granularity_channels: float | None = None,
    match_flows: bool = True,
) -> ChannelAllocation:
    """Channels per cell maximising `objective` over the road throughputs f_j (Lemma 2).

    Variables: B_i = g y_i (g = `granularity_channels`, y_i integer; g = 1 and y_i real when None),
    f_j, and t for max-min fairness. Constraints: sum_i B_i <= B_0 and, for every segment,
    0 <= F_ij - f_j <= tol_ij with tol_ij = 0 for continuous channels (Lemma 2's equal flows),
    one granule's flow g F_ij / B_i with a granularity, and inf when `match_flows` is False.
    `demand_weights` (road -> w_j > 0, default 1) weight the total or set the fair shares.
    """
    index = _validated_cells(cells, roads)
    _check_total(total_channels)
    if granularity_channels is not None and not (
        math.isfinite(granularity_channels) and granularity_channels > 0
    ):
        raise ChannelAllocationError(
            f"granularity_channels must be finite and > 0, got {granularity_channels!r}"
        )
    weights = _road_weights(roads, demand_weights)
    unit = granularity_channels or 1.0
    programme = _programme(
        cells, roads, index, total_channels, granularity_channels, match_flows, objective
    )
    if programme.fair:
        result = _solve_max_min_fair(programme, cells, roads, weights, granularity_channels)
    else:
        total = np.zeros(programme.n_vars)
        total[programme.road_var] = weights
        result = _solve(total, programme.constraints, programme.bounds, programme.integrality)

    n_cells = len(cells)
    y = np.round(result.x[:n_cells]) if granularity_channels else result.x[:n_cells]
    channels = {cell.name: float(unit * max(y[i], 0.0)) for i, cell in enumerate(cells)}
    flows = allocation_flows(cells, roads, channels)
    if flows.throughput_av_per_min <= 0:
        raise ChannelAllocationError(
            "no allocation gives a positive road-network throughput: "
            + (
                "under uniform control this lane geometry admits no allocation that makes every "
                "road's flows equal in all its cells (pass match_flows=False to optimise the "
                "bottlenecks alone)"
                if match_flows and not granularity_channels
                else "too few channels (or granules) to give every cell of a road at least one"
            )
        )
    return ChannelAllocation(
        channels=channels,
        flows=flows,
        objective=objective.value + ("_weighted" if demand_weights is not None else ""),
        granularity_channels=float(granularity_channels or 0.0),
        solver_status=result.message,
    )


def _road_weights(roads: Sequence[Road], demand_weights: Mapping[str, float] | None) -> np.ndarray:
    """The demand weights w_j in road order (1 when not given), checked."""
    if demand_weights is None:
        return np.ones(len(roads))
    if set(demand_weights) != {road.name for road in roads}:
        raise ChannelAllocationError("demand_weights must give a weight for exactly the roads")
    weights = np.array([demand_weights[road.name] for road in roads], dtype=float)
    if not np.all(np.isfinite(weights) & (weights > 0)):
        raise ChannelAllocationError("demand weights must be finite and > 0")
    return weights


@dataclass(frozen=True)
class _Programme:
    """Lemma 2's programme over the variables [y_i | f_j | t] (t: max-min fairness only)."""

    constraints: list[LinearConstraint]
    bounds: Bounds
    integrality: np.ndarray
    road_var: np.ndarray  # the variable of each f_j
    fair: bool

    @property
    def n_vars(self) -> int:
        return len(self.integrality)


def _programme(
    cells: Sequence[Cell],
    roads: Sequence[Road],
    index: dict[str, int],
    total_channels: float,
    granularity_channels: float | None,
    match_flows: bool,
    objective: Objective,
) -> _Programme:
    """The budget sum_i B_i <= B_0 and Lemma 2's equal flows f_j <= F_ij <= f_j + tol_ij, with
    the variables' bounds and integrality (t's shares are _solve_max_min_fair's)."""
    from scipy.optimize import Bounds, LinearConstraint

    unit = granularity_channels or 1.0
    # sum_i B_i <= B_0 (no channel in two cells), in units; whole granules when integer
    budget_units = (
        math.floor(total_channels / unit * (1 + _REL_TOL))
        if granularity_channels
        else total_channels
    )
    if budget_units < 1 and granularity_channels:
        raise ChannelAllocationError(
            f"granularity_channels {granularity_channels!r} exceeds total_channels {total_channels!r}"
        )
    n_cells, n_roads = len(cells), len(roads)
    fair = objective is Objective.MAX_MIN_FAIRNESS
    n_vars = n_cells + n_roads + int(fair)  # [y_i | f_j | t]
    road_var = n_cells + np.arange(n_roads)

    budget = np.zeros((1, n_vars))
    budget[0, :n_cells] = 1.0
    rows, upper = [], []
    for j, road in enumerate(roads):
        for segment in road.segments:
            per_unit = _segment_flow_per_channel(cells[index[segment.cell]], segment) * unit
            row = np.zeros(n_vars)
            row[index[segment.cell]] = per_unit  # F_ij
            row[road_var[j]] = -1.0  # - f_j
            rows.append(row)
            upper.append((per_unit if granularity_channels else 0.0) if match_flows else np.inf)
    constraints = [
        LinearConstraint(budget, -np.inf, budget_units),
        LinearConstraint(np.array(rows), 0.0, np.array(upper)),  # f_j <= F_ij (<= f_j + tol_ij)
    ]
    upper_bounds = np.full(n_vars, np.inf)
    upper_bounds[:n_cells] = budget_units
    integrality = np.zeros(n_vars)
    if granularity_channels:
        integrality[:n_cells] = 1
    return _Programme(
        constraints, Bounds(np.zeros(n_vars), upper_bounds), integrality, road_var, fair
    )


def _solve_max_min_fair(
    programme: _Programme,
    cells: Sequence[Cell],
    roads: Sequence[Road],
    weights: np.ndarray,
    granularity_channels: float | None,
) -> OptimizeResult:
    """Max-min fairness in two stages: the highest level t with f_j >= w_j t for every road, then,
    keeping that level, the most total throughput sum_j f_j (a Pareto point)."""
    from scipy.optimize import LinearConstraint

    n_vars, road_var = programme.n_vars, programme.road_var
    shares = np.zeros((len(roads), n_vars))
    shares[np.arange(len(roads)), road_var] = 1.0
    shares[:, -1] = -weights  # f_j - w_j t >= 0
    constraints = [*programme.constraints, LinearConstraint(shares, 0.0, np.inf)]
    bounds, integrality = programme.bounds, programme.integrality
    level = np.zeros(n_vars)
    level[-1] = 1.0
    first = _solve(level, constraints, bounds, integrality).x
    best_level = first[-1]
    if granularity_channels:
        # the level of the whole granules themselves: HiGHS's integrality tolerance lets
        # y_i be off a whole number by 1e-6, which can lift t just above every integer point
        whole = {c.name: granularity_channels * round(first[i]) for i, c in enumerate(cells)}
        road_flows = allocation_flows(cells, roads, whole).road_flows_av_per_min
        best_level = min(road_flows[road.name] / w for road, w in zip(roads, weights))
    # second stage: keep the fair level, then use what is left for the total (Pareto point)
    keep = LinearConstraint(level[np.newaxis, :], best_level * (1 - _REL_TOL), np.inf)
    total = np.zeros(n_vars)
    total[road_var] = 1.0
    return _solve(total, [*constraints, keep], bounds, integrality)
