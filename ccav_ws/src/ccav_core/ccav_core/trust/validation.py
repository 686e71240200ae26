"""Validation of untrusted inputs, shared by every node (pure: no rclpy).

Every message a node receives is checked here before it computes: finite values, positions
inside the map's bounding box plus a tolerance, equal column lengths, bounded strings and batch
sizes, ids inside the scenario. A failed check raises ``InvalidInput`` carrying a short
``reason`` (a diagnostics counter key, e.g. ``oversized_batch``) and a message that never
echoes the offending string. Row-wise report checks (finite rate, known BS, inside these bounds,
on the network) stay in ``RateMapEstimator.add_reports``, ESM checks in
``ccav_ros.conversions.esm_from_msg``; this module holds the other whole-message checks.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.errors import CcavError

if TYPE_CHECKING:  # cells.estimator imports this module
    from ccav_core.cells.types import CellMap
    from ccav_core.model.roadnet import RoadNetwork

MAX_NAME_BYTES = 64  # algorithm names, av ids: longer strings are refused, never echoed
DEFAULT_MAX_BATCH_REPORTS = 100_000
REPORT_COLUMNS = (
    "av_ids",
    "bs_ids",
    "x_m",
    "y_m",
    "segment_ids",
    "offsets_m",
    "speeds_mps",
    "rates_mbps",
    "stamps_ns",
)


class InvalidInput(CcavError):
    """A message refused whole; ``reason`` is its diagnostics counter key."""

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(message)
        self.reason = reason


@dataclass(frozen=True)
class MapBounds:
    """The road network's bounding box grown by ``tolerance_m`` on every side (metres)."""

    x_min_m: float
    y_min_m: float
    x_max_m: float
    y_max_m: float

    @classmethod
    def of(cls, network: RoadNetwork, tolerance_m: float) -> MapBounds:
        x0, y0, x1, y1 = network.bounding_box_m()
        return cls(x0 - tolerance_m, y0 - tolerance_m, x1 + tolerance_m, y1 + tolerance_m)

    def contains(self, x_m: ArrayLike, y_m: ArrayLike) -> NDArray[np.bool_]:
        """True where (x, y) is finite and inside; NaN and infinities are outside."""
        x, y = np.asarray(x_m, dtype=np.float64), np.asarray(y_m, dtype=np.float64)
        with np.errstate(invalid="ignore"):
            return (
                (x >= self.x_min_m)
                & (x <= self.x_max_m)
                & (y >= self.y_min_m)
                & (y <= self.y_max_m)
            )


def bounded_name(value: str, field: str, max_bytes: int = MAX_NAME_BYTES) -> str:
    """``value`` when it is at most ``max_bytes`` of UTF-8, else InvalidInput (not echoed)."""
    size = len(value.encode("utf-8", "surrogatepass"))
    if size > max_bytes:
        raise InvalidInput(
            "oversized_string", f"{field}: {size} bytes, at most {max_bytes} allowed"
        )
    return value


def check_names(values: Iterable[str], field: str, max_bytes: int = MAX_NAME_BYTES) -> None:
    """Every string of ``values`` at most ``max_bytes`` of UTF-8 (a UTF-8 character is <= 4 bytes,
    so only strings longer than max_bytes / 4 characters need encoding)."""
    quick = max_bytes // 4
    for value in values:
        if len(value) > quick:
            bounded_name(value, field, max_bytes)


def check_report_batch(
    columns: dict[str, Sequence], max_reports: int = DEFAULT_MAX_BATCH_REPORTS
) -> int:
    """Whole-batch checks of a columnar report batch (RateReportArray's fields): size at most
    ``max_reports``, every column of the same length, av ids bounded. Returns the length."""
    lengths = {name: len(columns[name]) for name in REPORT_COLUMNS}
    n = max(lengths.values())
    if n > max_reports:
        raise InvalidInput(
            "oversized_batch", f"batch of {n} reports exceeds max_batch_reports={max_reports}"
        )
    if len(set(lengths.values())) != 1:
        short = sorted(name for name, length in lengths.items() if length != n)
        raise InvalidInput(
            "malformed_batch", f"column lengths differ ({', '.join(short)} shorter than {n})"
        )
    check_names(columns["av_ids"], "av_ids")
    return n


def check_topic(kind: str, field: str, carried: float, expected: float) -> None:
    """A signed message replayed on another stream's topic: its own (signed) ``field`` says
    ``carried`` where the topic it arrived on is that of ``expected``."""
    if carried != expected:
        raise InvalidInput(
            "wrong_topic", f"{kind} with {field} {carried:g} on the topic of {field} {expected:g}"
        )


def check_cell_map(
    cell_map: CellMap,
    network: RoadNetwork,
    bs_xy_m: ArrayLike,
    bounds: MapBounds,
    cells: Iterable[int] | None = None,
) -> CellMap:
    """A cell map that fits the scenario: cells listed by cell id, each of a known BS at that
    BS's position, gamma and epsilon valid, every RI and segment id known, every covered stretch inside its
    segment, every core node finite and on the map. ``cells``: the positions whose cells to
    check (default every one); the others must have passed this check at their positions."""
    bs_xy = np.asarray(bs_xy_m, dtype=np.float64).reshape(-1, 2)
    n_bs = len(bs_xy)
    if not (math.isfinite(cell_map.gamma_mbps) and cell_map.gamma_mbps > 0):
        raise InvalidInput("invalid_cell_map", "gamma_mbps must be finite and > 0")
    if not 0.0 < cell_map.epsilon < 1.0:
        raise InvalidInput("invalid_cell_map", "epsilon must be in (0, 1)")
    n_cells = len(cell_map.cells)
    positions = range(n_cells) if cells is None else list(cells)
    if any(cell_map.cells[i].cell_id != i for i in positions):
        raise InvalidInput("invalid_cell_map", "cells must be listed by cell id (0, 1, ...)")
    length_m = network.segment_length_m
    for cell in (cell_map.cells[i] for i in positions):
        where = f"cell {cell.cell_id}: "
        if not 0 <= cell.bs_id < n_bs:
            raise InvalidInput("invalid_cell_map", where + f"BS id outside 0..{n_bs - 1}")
        ids = cell.intersections.ids
        if len(ids) and (ids[0] < 0 or ids[-1] >= network.n_intersections):  # sorted ids
            raise InvalidInput("invalid_cell_map", where + "unknown intersection id")
        runs = cell.segments
        if ((runs.segment_id < 0) | (runs.segment_id >= network.n_segments)).any():
            raise InvalidInput("invalid_cell_map", where + "unknown segment id")
        inside = (runs.start_m >= 0.0) & (runs.start_m <= runs.end_m)
        inside &= runs.end_m <= length_m[runs.segment_id] + 1e-6
        if not inside.all():
            outside = int(runs.segment_id[np.argmin(inside)])
            raise InvalidInput("invalid_cell_map", where + f"stretch outside segment {outside}")
        if not np.allclose(cell.bs_xy_m, bs_xy[cell.bs_id], rtol=0.0, atol=1e-6):
            raise InvalidInput("invalid_cell_map", where + "not at the BS's position")
        xy = [c.xy_m for c in cell.core_nodes]
        if not bounds.contains([p[0] for p in xy], [p[1] for p in xy]).all():
            raise InvalidInput("invalid_cell_map", where + "core node off the map")
        for core in cell.core_nodes:
            if not 0 <= core.neighbour_cell_id < n_cells or core.neighbour_cell_id == cell.cell_id:
                raise InvalidInput("invalid_cell_map", where + "core node of an unknown cell")
            if core.intersection_id is None and core.segment_id is None:
                raise InvalidInput(
                    "invalid_cell_map", where + "core node at no intersection and no segment"
                )
            if (
                core.intersection_id is not None
                and not 0 <= core.intersection_id < network.n_intersections
            ):
                raise InvalidInput(
                    "invalid_cell_map", where + "core node at an unknown intersection"
                )
            if core.segment_id is not None and not (
                0 <= core.segment_id < network.n_segments
                and core.offset_m is not None
                and 0.0 <= core.offset_m <= length_m[core.segment_id] + 1e-6
            ):
                raise InvalidInput("invalid_cell_map", where + "core node off its segment")
    return cell_map


def check_cell_control(
    bs_id: int,
    optimal_speed_mps: float,
    lanes: int,
    road_area_m2: float,
    n_bs: int,
    max_controllable_avs: int = 0,
) -> None:
    """A controller's operating point: a known BS, finite non-negative speed, lanes, area, N."""
    if not 0 <= bs_id < n_bs:
        raise InvalidInput("invalid_cell_control", f"unknown BS {bs_id}")
    if not (math.isfinite(optimal_speed_mps) and optimal_speed_mps >= 0):
        raise InvalidInput("invalid_cell_control", "optimal_speed_mps must be finite and >= 0")
    if lanes < 0 or not (math.isfinite(road_area_m2) and road_area_m2 >= 0):
        raise InvalidInput("invalid_cell_control", "lanes and road_area_m2 must be finite and >= 0")
    if max_controllable_avs < 0:
        raise InvalidInput("invalid_cell_control", "max_controllable_avs must be >= 0")


def check_allocation(
    bs_ids: Sequence[int], channels: Sequence[float], n_bs: int, total_channels: float
) -> dict[int, float]:
    """Channels per BS of an allocation: equal lengths, known distinct BSs, channels in
    [0, total_channels] (no cell gets more than the area's B_0)."""
    if len(bs_ids) != len(channels):
        raise InvalidInput(
            "invalid_allocation", f"{len(bs_ids)} BS ids but {len(channels)} channel counts"
        )
    if len(set(bs_ids)) != len(bs_ids) or any(not 0 <= b < n_bs for b in bs_ids):
        raise InvalidInput("invalid_allocation", "BS ids must be distinct BSs of the scenario")
    values = np.asarray(channels, dtype=np.float64)
    if not np.all((values >= 0) & (values <= total_channels * (1 + 1e-9))):
        raise InvalidInput("invalid_allocation", f"channels must be in [0, {total_channels:g}]")
    return {int(b): float(c) for b, c in zip(bs_ids, values)}
