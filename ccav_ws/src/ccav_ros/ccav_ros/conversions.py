"""Conversions between ccav_core values and ccav_msgs messages (the nodes' only translation)."""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point

from ccav_core.cctc.cell_kpi import CctcParameters
from ccav_core.cells.types import CellMap, CoreNode, GammaCell, SegmentCoverage
from ccav_core.errors import CcavError
from ccav_core.routing.facade import RouteStatus
from ccav_core.trust.validation import InvalidInput, MapBounds, check_cell_map
from ccav_msgs.msg import CctcParameters as CctcParametersMsg
from ccav_msgs.msg import CoreNode as CoreNodeMsg
from ccav_msgs.msg import EffectiveSpeedMap, GammaCellMap
from ccav_msgs.msg import GammaCell as GammaCellMsg
from ccav_msgs.msg import SegmentCoverage as SegmentCoverageMsg

if TYPE_CHECKING:
    from ccav_core.model.scenario import Scenario
    from ccav_ros.auth import Security
    from ccav_ros.diagnostics import DiagnosticCounters

MAP_FRAME = "map"
NONE_ID = CoreNodeMsg.NONE


def point(xy_m) -> Point:
    return Point(x=float(xy_m[0]), y=float(xy_m[1]), z=0.0)


def gamma_topic(gamma_mbps: float) -> str:
    """Topic of the cell map for one gamma, e.g. 55 -> 'cell_maps/gamma_55', 27.5 -> 'gamma_27_5'."""
    return "cell_maps/gamma_" + f"{gamma_mbps:g}".replace(".", "_").replace("-", "m")


def cell_map_to_msg(
    cell_map: CellMap, stamp: Time, bin_length_m: float, reports_used: int
) -> GammaCellMap:
    message = GammaCellMap(
        revision=cell_map.revision,
        gamma_mbps=cell_map.gamma_mbps,
        epsilon=cell_map.epsilon,
        bin_length_m=bin_length_m,
        esm_revision=cell_map.esm_revision,
        reports_used=reports_used,
    )
    message.header.stamp = stamp
    message.header.frame_id = MAP_FRAME
    for cell in cell_map.cells:
        message.cells.append(
            GammaCellMsg(
                bs_id=cell.bs_id,
                bs_position=point(cell.bs_xy_m),
                gamma_mbps=cell.gamma_mbps,
                epsilon=cell.epsilon,
                intersection_ids=sorted(cell.intersections),
                segments=[
                    SegmentCoverageMsg(segment_id=s.segment_id, start_m=s.start_m, end_m=s.end_m)
                    for s in cell.segments
                ],
                core_nodes=[
                    CoreNodeMsg(
                        neighbour_bs_id=c.neighbour_bs_id,
                        intersection_id=NONE_ID if c.intersection_id is None else c.intersection_id,
                        segment_id=NONE_ID if c.segment_id is None else c.segment_id,
                        offset_m=math.nan if c.offset_m is None else c.offset_m,
                        position=point(c.xy_m),
                    )
                    for c in cell.core_nodes
                ],
                covered_length_m=cell.covered_length_m,
            )
        )
    return message


class InvalidCellMap(CcavError):
    """A GammaCellMap message that names segments the road network does not have."""

    reason = "invalid_cell_map"  # its diagnostics counter: rejected_invalid_cell_map


def cell_map_from_msg(message: GammaCellMap, full_length_m: np.ndarray) -> CellMap:
    """The core CellMap of a message; `full_length_m[segment]` decides which segments are whole.
    Raises InvalidCellMap for an unknown segment id (validate the rest with
    ccav_core.trust.validation.check_cell_map)."""
    cells = []
    for cell in message.cells:
        segments = tuple(
            SegmentCoverage(int(s.segment_id), float(s.start_m), float(s.end_m))
            for s in cell.segments
        )
        if any(not 0 <= s.segment_id < len(full_length_m) for s in segments):
            raise InvalidCellMap(
                f"cell {cell.bs_id}: segment ids outside 0..{len(full_length_m) - 1}"
            )
        cells.append(
            GammaCell(
                bs_id=int(cell.bs_id),
                bs_xy_m=(cell.bs_position.x, cell.bs_position.y),
                gamma_mbps=float(cell.gamma_mbps),
                epsilon=float(cell.epsilon),
                intersections=frozenset(int(i) for i in cell.intersection_ids),
                segments=segments,
                full_segments=frozenset(
                    s.segment_id
                    for s in segments
                    if s.start_m <= 0.0 and s.end_m >= full_length_m[s.segment_id]
                ),
                core_nodes=tuple(
                    CoreNode(
                        neighbour_bs_id=int(c.neighbour_bs_id),
                        intersection_id=None
                        if c.intersection_id == NONE_ID
                        else int(c.intersection_id),
                        segment_id=None if c.segment_id == NONE_ID else int(c.segment_id),
                        offset_m=None if math.isnan(c.offset_m) else float(c.offset_m),
                        xy_m=(c.position.x, c.position.y),
                    )
                    for c in cell.core_nodes
                ),
            )
        )
    return CellMap(
        gamma_mbps=float(message.gamma_mbps),
        epsilon=float(message.epsilon),
        cells=tuple(cells),
        revision=int(message.revision),
        esm_revision=int(message.esm_revision),
    )


def verified_cell_map(
    message: GammaCellMap,
    scenario: Scenario,
    bounds: MapBounds,
    security: Security,
    diagnostics: DiagnosticCounters,
) -> CellMap | None:
    """The message's cell map when its signature verifies and it is valid for `scenario`; else
    None, the rejection counted and logged (by `security`, or as rejected_<reason>)."""
    if not security.verify(message):
        return None
    try:
        return check_cell_map(
            cell_map_from_msg(message, scenario.network.segment_length_m),
            scenario.network,
            scenario.bs_xy_m,
            bounds,
        )
    except (InvalidCellMap, InvalidInput) as error:
        diagnostics.reject(error, f"cell map revision {message.revision}")
        return None


def esm_to_msg(speeds_mps: np.ndarray, revision: int, stamp: Time) -> EffectiveSpeedMap:
    message = EffectiveSpeedMap(
        revision=revision,
        segment_ids=list(range(len(speeds_mps))),
        speeds_mps=[float(v) for v in speeds_mps],
    )
    message.header.stamp = stamp
    message.header.frame_id = MAP_FRAME
    return message


class InvalidSpeedMap(CcavError):
    """An ESM message that does not fit the road network."""

    reason = "invalid_esm"


def esm_from_msg(
    message: EffectiveSpeedMap, n_segments: int, base_speeds_mps: np.ndarray
) -> np.ndarray:
    """Speeds per segment: `base_speeds_mps` overridden by the message's entries (validated)."""
    ids = np.asarray(message.segment_ids, dtype=np.int64)
    speeds = np.asarray(message.speeds_mps, dtype=np.float64)
    if ids.shape != speeds.shape:
        raise InvalidSpeedMap(f"{len(ids)} segment ids but {len(speeds)} speeds")
    if ids.size and (ids.min() < 0 or ids.max() >= n_segments):
        raise InvalidSpeedMap(f"segment ids outside 0..{n_segments - 1}")
    if not np.all(np.isfinite(speeds) & (speeds > 0)):
        raise InvalidSpeedMap("speeds must be finite and positive")
    result = np.array(base_speeds_mps, dtype=np.float64, copy=True)
    result[ids] = speeds
    return result


def cctc_parameters_to_msg(parameters: CctcParameters) -> CctcParametersMsg:
    return CctcParametersMsg(**dataclasses.asdict(parameters))


def cctc_parameters_from_msg(message: CctcParametersMsg) -> CctcParameters:
    """Validated (raises InvalidCctcParameters) model parameters of a CellControl message."""
    return CctcParameters(
        **{f.name: getattr(message, f.name) for f in dataclasses.fields(CctcParameters)}
    )


def route_status_name(code: int) -> str:
    """'OK', 'NO_ROUTE', ... for a GetRoute.Response status code (the code itself when unknown)."""
    try:
        return RouteStatus(code).name
    except ValueError:
        return str(code)
