"""Conversions between ccav_core values and ccav_msgs messages (the nodes' only translation)."""

from __future__ import annotations

import dataclasses
import math
import operator
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point

from ccav_core.cctc.cell_kpi import CctcParameters
from ccav_core.cells.cdr_index import MalformedCellMapCdr, cell_index_from_cdr
from ccav_core.cells.types import CellMap, CoreNode, GammaCell, IdSet, SegmentRuns
from ccav_core.chunked import changed_items
from ccav_core.errors import CcavError
from ccav_core.routing.facade import RouteStatus
from ccav_core.trust.validation import (
    InvalidInput,
    MapBounds,
    check_cell_control,
    check_cell_map,
    check_topic,
)
from ccav_msgs.msg import CctcParameters as CctcParametersMsg
from ccav_msgs.msg import CellControl, EffectiveSpeedMap, GammaCellMap
from ccav_msgs.msg import CoreNode as CoreNodeMsg
from ccav_msgs.msg import GammaCell as GammaCellMsg
from ccav_msgs.msg import SegmentCoverage as SegmentCoverageMsg

if TYPE_CHECKING:
    from ccav_core.model.roadnet import RoadNetwork
    from ccav_core.model.scenario import Scenario
    from ccav_ros.diagnostics import DiagnosticCounters

MAP_FRAME = "map"
NONE_ID = CoreNodeMsg.NONE


def point(xy_m) -> Point:
    return Point(x=float(xy_m[0]), y=float(xy_m[1]), z=0.0)


def gamma_topic(gamma_mbps: float) -> str:
    """Topic of the cell map for one gamma, e.g. 55 -> 'cell_maps/gamma_55', 27.5 -> 'gamma_27_5'."""
    return "cell_maps/gamma_" + f"{gamma_mbps:g}".replace(".", "_").replace("-", "m")


def cell_revisions(
    previous: CellMap | None, previous_revisions: Sequence[int], cell_map: CellMap
) -> tuple[int, ...]:
    """GammaCell.revision of every cell of ``cell_map``: ``previous_revisions[i]`` where the cell
    equals the previous map's cell i (compared by identity first, ``changed_items``), else the
    new map's revision (every cell when there is no previous map of as many cells)."""
    if previous is None or len(previous.cells) != len(cell_map.cells):
        return (cell_map.revision,) * len(cell_map.cells)
    revisions = list(previous_revisions)
    for i in changed_items(tuple(previous.cells), tuple(cell_map.cells)):
        revisions[i] = cell_map.revision
    return tuple(revisions)


def cell_to_msg(cell: GammaCell, revision: int) -> GammaCellMsg:
    return GammaCellMsg(
        cell_id=cell.cell_id,
        bs_id=cell.bs_id,
        bs_position=point(cell.bs_xy_m),
        gamma_mbps=cell.gamma_mbps,
        epsilon=cell.epsilon,
        intersection_ids=cell.intersections.ids.tolist(),
        segments=[
            SegmentCoverageMsg(segment_id=s, start_m=a, end_m=b)
            for s, a, b in zip(
                cell.segments.segment_id.tolist(),
                cell.segments.start_m.tolist(),
                cell.segments.end_m.tolist(),
            )
        ],
        core_nodes=[
            CoreNodeMsg(
                neighbour_cell_id=c.neighbour_cell_id,
                intersection_id=NONE_ID if c.intersection_id is None else c.intersection_id,
                segment_id=NONE_ID if c.segment_id is None else c.segment_id,
                offset_m=math.nan if c.offset_m is None else c.offset_m,
                position=point(c.xy_m),
            )
            for c in cell.core_nodes
        ],
        covered_length_m=cell.covered_length_m,
        revision=revision,
    )


def cell_map_to_msg(
    cell_map: CellMap,
    stamp: Time,
    bin_length_m: float,
    reports_used: int,
    revisions: Sequence[int] | None = None,
    previous: GammaCellMap | None = None,
) -> GammaCellMap:
    """The message of ``cell_map``; ``revisions`` are its cells' GammaCell.revision
    (``cell_revisions``; default: every cell changed at ``cell_map.revision``). A cell whose
    revision is that of the same cell in ``previous`` (the caller's last message of this stream,
    never modified since) reuses that GammaCell message."""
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
    if revisions is None:
        revisions = (cell_map.revision,) * len(cell_map.cells)
    earlier = previous.cells if previous is not None else []
    if len(earlier) != len(cell_map.cells):
        earlier = [None] * len(cell_map.cells)
    message.cells = [
        e if e is not None and e.revision == r else cell_to_msg(c, r)
        for c, r, e in zip(cell_map.cells, revisions, earlier, strict=True)
    ]
    return message


class InvalidCellMap(CcavError):
    """A GammaCellMap message that names segments the road network does not have."""

    reason = "invalid_cell_map"  # its diagnostics counter: rejected_invalid_cell_map


def cell_from_msg(cell: GammaCellMsg, full_length_m: np.ndarray) -> GammaCell:
    """The core GammaCell of a message cell; raises InvalidCellMap for an unknown segment id."""
    runs = cell.segments
    segments = SegmentRuns.from_columns(
        [s.segment_id for s in runs], [s.start_m for s in runs], [s.end_m for s in runs]
    )
    seg = segments.segment_id
    if ((seg < 0) | (seg >= len(full_length_m))).any():
        raise InvalidCellMap(
            f"cell {cell.cell_id}: segment ids outside 0..{len(full_length_m) - 1}"
        )
    return GammaCell(
        cell_id=int(cell.cell_id),
        bs_id=int(cell.bs_id),
        bs_xy_m=(cell.bs_position.x, cell.bs_position.y),
        gamma_mbps=float(cell.gamma_mbps),
        epsilon=float(cell.epsilon),
        intersections=IdSet.of(np.asarray(cell.intersection_ids, dtype=np.int64)),
        segments=segments,
        full_segments=IdSet.of(
            seg[(segments.start_m <= 0.0) & (segments.end_m >= full_length_m[seg])]
        ),
        core_nodes=tuple(
            CoreNode(
                neighbour_cell_id=int(c.neighbour_cell_id),
                intersection_id=None if c.intersection_id == NONE_ID else int(c.intersection_id),
                segment_id=None if c.segment_id == NONE_ID else int(c.segment_id),
                offset_m=None if math.isnan(c.offset_m) else float(c.offset_m),
                xy_m=(c.position.x, c.position.y),
            )
            for c in cell.core_nodes
        ),
    )


def cell_map_from_msg(
    message: GammaCellMap,
    full_length_m: np.ndarray,
    base: Sequence[GammaCell] = (),
    changed: Iterable[int] = (),
) -> CellMap:
    """The core CellMap of a message; `full_length_m[segment]` decides which segments are whole.
    With ``base`` (as many cells as the message's), only the cells at positions ``changed`` are
    converted and the others are ``base``'s objects. Raises InvalidCellMap for an unknown segment
    id (validate the rest with ccav_core.trust.validation.check_cell_map)."""
    if base:
        cells = list(base)
        for i in changed:
            cells[i] = cell_from_msg(message.cells[i], full_length_m)
    else:
        cells = [cell_from_msg(c, full_length_m) for c in message.cells]
    return CellMap(
        gamma_mbps=float(message.gamma_mbps),
        epsilon=float(message.epsilon),
        cells=tuple(cells),
        revision=int(message.revision),
        esm_revision=int(message.esm_revision),
    )


def message_column(messages: Sequence, field: str, dtype: type) -> np.ndarray:
    """One numeric field of every message (all of one generated type) as an array, read from
    the slot that the field's property returns (rosidl's ``_<field>``) without that Python
    call (4-16 times faster over 37,403 cells, the more so under load). Raises TypeError for a
    type without that slot."""
    if messages and "_" + field not in type(messages[0]).__slots__:
        raise TypeError(f"{type(messages[0]).__name__} has no field {field!r}")
    return np.fromiter(map(operator.attrgetter("_" + field), messages), dtype, len(messages))


class CellMapStream:
    """The last cell map accepted from one GammaCellMap topic and its cells' revisions; ``accept``
    converts and validates only the cells a new map changed.

    A cell of the new map whose position (= cell_id), bs_id and GammaCell.revision (> 0) repeat the
    previous map's is that map's cell object, when the new map continues the stream: a higher map
    revision, the same gamma, epsilon, cell count and validation bounds. The revision is trusted to
    name the cell's content: with security on, only the rate map signs maps (the signature covers
    every cell and its revision, ccav_ros.security), and a restarted rate map marks every cell of
    its first map with its new revision; a lower map revision starts the stream anew. (Left open: a
    receiver that misses a restarted rate map's first maps — the topic keeps the last one only —
    while the restarted revisions overtake its last map's could keep a cell the old stream gave the
    same revision.) With security off, any participant may publish a map, and a forged cell that
    repeats an existing cell's revision keeps that cell's earlier content until the cell changes
    again (as a forged map could replace it anyway)."""

    def __init__(self, network: RoadNetwork, bs_xy_m: np.ndarray) -> None:
        self._network, self._bs_xy_m = network, bs_xy_m
        self.cell_map: CellMap | None = None
        self._revisions = np.zeros(0, dtype=np.uint64)
        self._bs_ids = np.zeros(0, dtype=np.int64)  # of cell_map's cells
        self._bounds: MapBounds | None = None
        self.converted = 0  # cells the last accepted map converted (diagnostics, benchmarks)

    def accept(self, message: GammaCellMap, bounds: MapBounds, raw: bytes | None = None) -> CellMap:
        """The message's validated cell map, which becomes the stream's last; raises
        InvalidCellMap or InvalidInput (the stream unchanged). The cells' ids and revisions
        are compared as arrays, read from ``raw`` (the bytes the message was decoded from) in
        one compiled walk when given, else from every decoded cell; only the changed cells are
        converted and checked."""
        cell_ids, bs_ids, revisions = self._index(message, raw)
        n_cells = len(revisions)
        if np.any(revisions > message.revision):
            raise InvalidCellMap(f"cell revisions after the map's revision {message.revision}")
        previous = self.cell_map
        continues = (
            previous is not None
            and message.revision > previous.revision
            and message.gamma_mbps == previous.gamma_mbps
            and message.epsilon == previous.epsilon
            and n_cells == len(self._revisions)
            and bounds == self._bounds
        )
        if continues:
            kept = (
                (revisions == self._revisions)
                & (revisions > 0)
                & (cell_ids == np.arange(n_cells))
                & (bs_ids == self._bs_ids)
            )
            changed = np.flatnonzero(~kept).tolist()
            cell_map = cell_map_from_msg(
                message, self._network.segment_length_m, previous.cells, changed
            )
        else:
            changed = None
            cell_map = cell_map_from_msg(message, self._network.segment_length_m)
        check_cell_map(cell_map, self._network, self._bs_xy_m, bounds, changed)
        self.cell_map, self._revisions, self._bounds = cell_map, revisions, bounds
        self._bs_ids = bs_ids  # the checked cells' own; a kept cell's equals its previous one
        self.converted = n_cells if changed is None else len(changed)
        return cell_map

    @staticmethod
    def _index(message: GammaCellMap, raw: bytes | None) -> tuple[np.ndarray, ...]:
        """The cells' ids, BS ids and revisions (raises InvalidCellMap for bytes that are not
        the message's)."""
        if raw is None:
            return tuple(
                message_column(message.cells, field, dtype)
                for field, dtype in (
                    ("cell_id", np.int64),
                    ("bs_id", np.int64),
                    ("revision", np.uint64),
                )
            )
        try:
            index = cell_index_from_cdr(raw, len(message.cells))
        except MalformedCellMapCdr as error:
            raise InvalidCellMap(f"cell map bytes: {error}") from error
        if len(index.revisions) != len(message.cells) or index.map_revision != message.revision:
            raise InvalidCellMap("cell map bytes are not those of the decoded message")
        return index.cell_ids, index.bs_ids, index.revisions


def verified_cell_map(
    message: GammaCellMap,
    topic_gamma_mbps: float,
    scenario: Scenario,
    bounds: MapBounds,
    diagnostics: DiagnosticCounters,
    stream: CellMapStream | None = None,
) -> CellMap | None:
    """The cell map of a message whose signature was verified (ccav_ros.security.Security.subscribe)
    when it is the map of its topic's gamma and valid for `scenario`; else None, the rejection
    counted and logged as rejected_<reason>. With the `stream` of the message's topic, only the
    cells the map changed are converted and checked."""
    try:
        check_topic("GammaCellMap", "gamma_mbps", message.gamma_mbps, topic_gamma_mbps)
    except InvalidInput as error:
        diagnostics.reject(error, f"cell map revision {message.revision}")
        return None
    try:
        if stream is not None:
            return stream.accept(message, bounds)
        return check_cell_map(
            cell_map_from_msg(message, scenario.network.segment_length_m),
            scenario.network,
            scenario.bs_xy_m,
            bounds,
        )
    except (InvalidCellMap, InvalidInput) as error:
        diagnostics.reject(error, f"cell map revision {message.revision}")
        return None


def verified_cell_control(
    message: CellControl,
    topic_bs_id: int,
    n_bs: int,
    diagnostics: DiagnosticCounters,
) -> bool:
    """Whether a cell control whose signature was verified (Security.subscribe) is BS
    ``topic_bs_id``'s own (its topic's) and its operating point is valid; else the rejection is
    counted and logged as rejected_<reason>."""
    try:
        check_topic("CellControl", "bs_id", message.bs_id, topic_bs_id)
    except InvalidInput as error:
        diagnostics.reject(error, "a cell control")
        return False
    try:
        check_cell_control(
            message.bs_id,
            message.optimal_speed_mps,
            message.lanes,
            message.road_area_m2,
            n_bs,
            message.max_controllable_avs,
        )
    except InvalidInput as error:
        diagnostics.reject(error, f"cell control of BS {topic_bs_id}")
        return False
    return True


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
