"""The web view's functional core: scene JSON from CCAV messages (live or from a bag); no rclpy.

The page is drawn from *layers*, each a JSON text with a version that rises when it changes:

- ``scene``: roads (one polyline per road, a segment and its coinciding reverse drawn once),
  BSs and the map's bounds; sent once;
- ``cells``: per cell its covered runs (polylines), BS, gamma, covered length;
- ``routes``: each tracked route (``/ccav/track_route`` feedback) and its re-routes;
- ``state``: AVs (position, speed, inside a cell or not), per-BS load (the AVs it serves, and
  CellControl's v*, N, active AVs, channels), the rate map's /diagnostics counters, and what
  is missing (no scenario, no cells, no AVs...), so the page can say so.

``ViewState.apply(topic, message)`` takes a deserialised message (any object with the ROS
fields: the core never imports rclpy), or for the two large streams an ``AvSample`` /
``CellMapSample`` read straight from the CDR (``av_sample_from_cdr``, ``cell_map_from_cdr``);
``ViewState.layers()`` renders what changed. A server
sends each client the newest version of each layer it has not seen, so a slow client skips
versions (counted as dropped frames) and never holds anything back. ``Timeline`` samples a
recording into the layers at fixed steps of log time for ``ccav view BAG``'s slider.
"""

from __future__ import annotations

import bisect
import functools
import json
import math
import re
import struct
from collections import Counter, OrderedDict
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ccav_core.model.roadnet import RoadNetwork
from ccav_core.model.scenario import Scenario

LAYERS = ("scene", "cells", "routes", "state")
SCENARIO_TOPIC = "/ccav/scenario"
AV_STATES_TOPIC = "/ccav/av_states"
CELL_MAPS_PREFIX = "/ccav/cell_maps/"
CELL_CONTROL_RE = re.compile(r"^/ccav/bs_(\d+)/cell_control$")
FEEDBACK_TOPIC = "/ccav/track_route/_action/feedback"
STATUS_TOPIC = "/ccav/track_route/_action/status"
DIAGNOSTICS_TOPIC = "/diagnostics"
RATEMAP_NODE_SUFFIX = "/ratemap"
MAX_ROUTES = 64  # tracked goals drawn at most (the newest)
STALE_AV_S = 5.0  # an AV with no state for this long (its trip ended) is no longer drawn
MAX_REVISIONS_PER_ROUTE = 8  # earlier routes of one goal kept, faint
GOAL_DONE_STATUSES = frozenset({4, 5, 6})  # action_msgs GoalStatus SUCCEEDED, CANCELED, ABORTED
DECIMALS = 1  # coordinates are sent in metres to 0.1 m
SEND_GOAL_EVENT_TOPIC = "/ccav/track_route/_action/send_goal/_service_event"
RESULT_EVENT_TOPIC = "/ccav/track_route/_action/get_result/_service_event"
_EXACT_TOPICS = frozenset(
    {
        SCENARIO_TOPIC,
        AV_STATES_TOPIC,
        FEEDBACK_TOPIC,
        STATUS_TOPIC,
        DIAGNOSTICS_TOPIC,
        SEND_GOAL_EVENT_TOPIC,
    }
)


def is_view_topic(topic: str) -> bool:
    """Whether the view draws anything from this topic (a bag reader skips the others)."""
    return (
        topic in _EXACT_TOPICS
        or topic.startswith(CELL_MAPS_PREFIX)
        or CELL_CONTROL_RE.match(topic) is not None
    )


def _flat(points_xy_m: np.ndarray) -> list[float]:
    """(p, 2) metres -> [x0, y0, x1, y1, ...] rounded for the wire."""
    return np.round(np.asarray(points_xy_m, dtype=float), DECIMALS).ravel().tolist()


def runs_polylines(
    network: RoadNetwork, segment_ids: np.ndarray, start_m: np.ndarray, end_m: np.ndarray
) -> list[np.ndarray]:
    """The polyline of each covered run [start_m, end_m] of a segment: its two ends (vectorised)
    and, on a curved segment, the shape points between them."""
    ends = network.point_at(segment_ids[:, None], np.stack([start_m, end_m], axis=1))
    lines = []
    for i, segment in enumerate(segment_ids.tolist()):
        shape = network.segment_shape(segment)
        if len(shape) > 2:
            arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(shape, axis=0).T))])
            arc *= network.segment_length_m[segment] / arc[-1] if arc[-1] > 0 else 1.0
            inner = shape[(arc > start_m[i]) & (arc < end_m[i])]
            lines.append(np.vstack([ends[i, :1], inner, ends[i, 1:]]))
        else:
            lines.append(ends[i])
    return lines


def scene_document(scenario: Scenario) -> dict:
    """The static layer: roads, BSs, bounds (metres, map frame)."""
    network = scenario.network
    same = network.coincides_with_reverse
    drawn = [
        s for s in range(network.n_segments) if not same[s] or s < int(network.segment_reverse[s])
    ]
    x0, y0, x1, y1 = network.bounding_box_m()
    return {
        "name": scenario.name,
        "bounds_m": [x0, y0, x1, y1],
        "roads": [_flat(network.segment_shape(s)) for s in drawn],
        "bss": [
            {"bs_id": i, "x_m": round(float(x), DECIMALS), "y_m": round(float(y), DECIMALS)}
            for i, (x, y) in enumerate(np.asarray(scenario.bs_xy_m))
        ],
        "gamma_mbps": scenario.gamma_mbps,
    }


class MalformedAvState(ValueError):
    """A serialized AvState too short or inconsistent to read (counted, never fatal)."""


class MalformedCellMap(ValueError):
    """A serialized GammaCellMap too short or inconsistent to read (counted, never fatal)."""


class AvSample(NamedTuple):  # a tuple: built 720 times a second under a fleet
    """What the view draws of one AvState."""

    av_id: str
    x_m: float
    y_m: float
    segment_id: int
    offset_m: float
    speed_mps: float
    serving_bs_id: int


def av_sample(state: object) -> AvSample:
    """The AvSample of a deserialised AvState."""
    p = state.pose.position
    return AvSample(
        state.av_id,
        float(p.x),
        float(p.y),
        int(state.segment_id),
        float(state.offset_m),
        float(state.speed_mps),
        int(state.serving_bs_id),
    )


@functools.lru_cache(maxsize=64)
def _struct(fmt: str) -> struct.Struct:
    return struct.Struct(fmt)


class _Cdr:
    """A little-endian CDR (XCDR1, what rclpy writes) reader: alignment from the payload start;
    every inconsistency raises ``error``."""

    def __init__(self, data: bytes, error: type[ValueError]) -> None:
        self.error = error
        if len(data) < 4 or data[1] != 1:  # encapsulation CDR_LE (0x0001)
            raise error("not little-endian CDR")
        self.data, self.at = data, 4

    def take(self, fmt: str, size: int):
        layout = _struct(fmt)
        self.at += -(self.at - 4) % size
        if self.at + layout.size > len(self.data):
            raise self.error("truncated")
        values = layout.unpack_from(self.data, self.at)
        self.at += layout.size
        return values

    def array(self, dtype, size: int) -> np.ndarray:
        """A sequence of fixed-size elements aligned to ``size`` (a primitive or a struct of
        8-byte members), as a numpy array viewing the data."""
        (count,) = self.take("<I", 4)
        dtype = np.dtype(dtype)
        if count:
            self.at += -(self.at - 4) % size
        if self.at + count * dtype.itemsize > len(self.data):
            raise self.error("sequence longer than the message")
        values = np.frombuffer(self.data, dtype, count, self.at)
        self.at += count * dtype.itemsize
        return values

    def string(self) -> str:
        (length,) = self.take("<I", 4)
        if length == 0 or self.at + length > len(self.data):
            raise self.error("bad string length")
        text = self.data[self.at : self.at + length - 1]  # without its NUL
        self.at += length
        return text.decode("utf-8", "replace")


_AV_HEAD = struct.Struct("<4xiII")  # encapsulation, header.stamp (sec, nanosec), frame_id length
_UINT32 = struct.Struct("<I")
# trip_id, pose (position, orientation), segment_id, offset_m, speed_mps, serving_bs_id:
# contiguous once trip_id is 8-aligned
_AV_BODY = struct.Struct("<Q7dqddi")


def av_sample_from_cdr(data: bytes) -> AvSample:
    """The AvSample of a serialized ccav_msgs/AvState, read directly (the view takes every AV
    state of the fleet: deserialising each whole costs ~10 times more). Field order as in
    AvState.msg: header (stamp, frame_id), av_id, trip_id, pose, segment_id, offset_m,
    speed_mps, serving_bs_id; the rest is not read. Raises MalformedAvState."""
    size = len(data)
    if size < _AV_HEAD.size or data[1] != 1:  # encapsulation CDR_LE (0x0001)
        raise MalformedAvState("not little-endian CDR")
    frame_id_length = _AV_HEAD.unpack_from(data)[2]
    at = _AV_HEAD.size + frame_id_length
    at += -(at - 4) % 4  # CDR alignment counts from the payload start, after the encapsulation
    if frame_id_length == 0 or at + 4 > size:
        raise MalformedAvState("bad frame_id length")
    (av_id_length,) = _UINT32.unpack_from(data, at)
    at += 4
    if av_id_length == 0 or at + av_id_length > size:
        raise MalformedAvState("bad av_id length")
    av_id = data[at : at + av_id_length - 1].decode("utf-8", "replace")  # without its NUL
    at += av_id_length
    at += -(at - 4) % 8
    if at + _AV_BODY.size > size:
        raise MalformedAvState("truncated")
    _trip, x, y, _z, _qx, _qy, _qz, _qw, segment, offset_m, speed_mps, serving = (
        _AV_BODY.unpack_from(data, at)
    )
    return AvSample(av_id, x, y, segment, offset_m, speed_mps, serving)


@dataclass(frozen=True)
class CellSample:
    """What the view draws of one GammaCell: its covered runs as arrays."""

    cell_id: int
    bs_id: int
    gamma_mbps: float
    covered_length_m: float
    revision: int
    segment_ids: np.ndarray  # int64
    start_m: np.ndarray
    end_m: np.ndarray


@dataclass(frozen=True)
class CellMapSample:
    """What the view draws of one GammaCellMap."""

    revision: int
    reports_used: int
    cells: tuple[CellSample, ...]


def cell_map_sample(message: object) -> CellMapSample:
    """The CellMapSample of a deserialised GammaCellMap."""

    def arrays(cell) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        runs = cell.segments
        return (
            np.fromiter((r.segment_id for r in runs), np.int64, len(runs)),
            np.fromiter((r.start_m for r in runs), float, len(runs)),
            np.fromiter((r.end_m for r in runs), float, len(runs)),
        )

    return CellMapSample(
        int(message.revision),
        int(message.reports_used),
        tuple(
            CellSample(
                int(c.cell_id),
                int(c.bs_id),
                float(c.gamma_mbps),
                float(c.covered_length_m),
                int(c.revision),
                *arrays(c),
            )
            for c in message.cells
        ),
    )


def cell_map_from_cdr(data: bytes) -> CellMapSample:
    """The CellMapSample of a serialized ccav_msgs/GammaCellMap, read directly (a Manhattan map
    is about 340 kB of nested sequences: rclpy builds ~10^4 Python objects from it, this reads
    the runs as arrays). Field order as in GammaCellMap.msg, GammaCell.msg, SegmentCoverage.msg
    and CoreNode.msg (each core node skipped). Raises MalformedCellMap."""
    cdr = _Cdr(data, MalformedCellMap)
    cdr.take("<iI", 4)  # header.stamp
    cdr.string()  # header.frame_id
    (revision,) = cdr.take("<Q", 8)
    cdr.take("<ddd", 8)  # gamma_mbps, epsilon, bin_length_m
    _esm_revision, reports_used = cdr.take("<QQ", 8)
    (n_cells,) = cdr.take("<I", 4)
    cells = []
    for _ in range(n_cells):
        cell_id, bs_id = cdr.take("<ii", 4)
        cdr.take("<ddd", 8)  # bs_position
        gamma_mbps, _epsilon = cdr.take("<dd", 8)
        cdr.array("<i8", 8)  # intersection_ids
        runs = cdr.array([("segment_id", "<i8"), ("start_m", "<f8"), ("end_m", "<f8")], 8)
        (n_core,) = cdr.take("<I", 4)
        for _ in range(
            n_core
        ):  # neighbour_cell_id, intersection_id, segment_id, offset_m, position
            cdr.take("<i", 4)
            cdr.take("<qqd3d", 8)
        covered_length_m, cell_revision = cdr.take("<dQ", 8)
        cells.append(
            CellSample(
                cell_id,
                bs_id,
                gamma_mbps,
                covered_length_m,
                cell_revision,
                runs["segment_id"].copy(),
                runs["start_m"].copy(),
                runs["end_m"].copy(),
            )
        )
    cdr.take("<QiI", 8)  # signer_sequence, expires
    cdr.string()  # key_id
    cdr.array("<u1", 1)  # signature (read so that a truncated message is refused)
    return CellMapSample(revision, reports_used, tuple(cells))


@dataclass
class _Route:
    av_id: str
    trip_id: int
    revisions: list[dict] = field(default_factory=list)  # oldest first


class ViewState:
    """What the page shows, folded from messages; layers() renders the changed layers."""

    def __init__(self, scenario: Scenario | None = None, gamma_mbps: float | None = None) -> None:
        self.scenario: Scenario | None = None
        self._gamma_mbps = gamma_mbps
        self._cell_map: CellMapSample | None = None  # the viewed gamma's
        self._covered = (np.zeros(0, np.int64), np.zeros(0), np.zeros(0))  # all runs by segment
        self._covered_lists: tuple[list[float], list[float]] = ([], [])  # its starts, ends
        self._cell_documents: dict[tuple[int, int, int], dict] = {}  # (cell, BS, revision) -> JSON
        self._avs: dict[str, tuple[float, AvSample]] = {}  # av_id -> (time_s, its last state)
        self._controls: dict[int, object] = {}  # bs_id -> its last CellControl
        self._diagnostics: dict[str, str] = {}
        self._routes: OrderedDict[bytes, _Route] = OrderedDict()  # goal id -> route
        self._goal_owner: dict[bytes, tuple[str, int]] = {}  # from send_goal events
        self.ignored = 0  # messages of a known topic that could not be used (counted, not fatal)
        self.time_s = 0.0
        self._versions = dict.fromkeys(LAYERS, 0)
        self._rendered: dict[str, tuple[int, str]] = {}
        if scenario is not None:
            self.set_scenario(scenario)

    # ---------------------------------------------------------------- folding messages
    def set_scenario(self, scenario: Scenario) -> None:
        self.scenario = scenario
        if self._gamma_mbps is None:
            self._gamma_mbps = scenario.gamma_mbps
        self._touch("scene", "cells", "state")

    def _touch(self, *layers: str) -> None:
        for layer in layers:
            self._versions[layer] += 1

    @property
    def gamma_topic(self) -> str | None:
        if self._gamma_mbps is None:
            return None
        return (
            CELL_MAPS_PREFIX
            + "gamma_"
            + f"{self._gamma_mbps:g}".replace(".", "_").replace("-", "m")
        )

    def apply(self, topic: str, message: object, time_s: float | None = None) -> bool:
        """Fold one message in; True when the topic is one the view draws (None: a message
        that could not be read, counted as ignored)."""
        if time_s is not None:
            self.time_s = time_s
        if message is None:
            self.ignored += 1
            return False
        if topic == AV_STATES_TOPIC:
            sample = message if isinstance(message, AvSample) else av_sample(message)
            self._avs[sample.av_id] = (self.time_s, sample)
            self._touch("state")
        elif topic == self.gamma_topic:
            self._set_cell_map(message)
        elif (match := CELL_CONTROL_RE.match(topic)) is not None:
            self._controls[int(match.group(1))] = message
            self._touch("state")
        elif topic == DIAGNOSTICS_TOPIC:
            for status in message.status:
                if status.name.endswith(RATEMAP_NODE_SUFFIX):
                    self._diagnostics = {kv.key: kv.value for kv in status.values}
                    self._touch("state")
        elif topic == FEEDBACK_TOPIC:
            self._add_feedback(bytes(message.goal_id.uuid), message.feedback)
        elif topic == STATUS_TOPIC:
            done = {
                bytes(s.goal_info.goal_id.uuid)
                for s in message.status_list
                if s.status in GOAL_DONE_STATUSES
            }
            if done & set(self._routes):
                for goal in done:
                    self._routes.pop(goal, None)
                self._touch("routes")
        elif topic == SEND_GOAL_EVENT_TOPIC:
            for request in message.request:
                self._goal_owner[bytes(request.goal_id.uuid)] = (
                    request.goal.av_id,
                    int(request.goal.trip_id),
                )
        else:
            return False
        return True

    def _set_cell_map(self, message: object) -> None:
        sample = message if isinstance(message, CellMapSample) else cell_map_sample(message)
        segment_ids, start_m, end_m = (
            np.concatenate([np.zeros(0, dtype), *(getattr(c, name) for c in sample.cells)])
            for name, dtype in (("segment_ids", np.int64), ("start_m", float), ("end_m", float))
        )
        order = np.argsort(segment_ids, kind="stable")
        self._cell_map = sample
        self._covered = (segment_ids[order], start_m[order], end_m[order])
        self._covered_lists = (self._covered[1].tolist(), self._covered[2].tolist())
        self._touch("cells", "state")

    def _add_feedback(self, goal: bytes, feedback: object) -> None:
        owner = self._goal_owner.get(goal, ("", 0))
        route = self._routes.pop(goal, None) or _Route(*owner)
        self._routes[goal] = route  # newest last
        route.revisions.append(
            {
                "revision": int(feedback.route_revision),
                "reason": int(feedback.reason),
                "segment_ids": [int(s) for s in feedback.segment_ids],
            }
        )
        del route.revisions[:-MAX_REVISIONS_PER_ROUTE]
        while len(self._routes) > MAX_ROUTES:
            self._routes.popitem(last=False)
        self._touch("routes")

    def in_cells(self, segment_ids: list[int], offsets_m: list[float]) -> list[bool]:
        """Whether each road position lies in a covered run of any cell."""
        segments, start_m, end_m = self._covered
        low = np.searchsorted(segments, segment_ids, "left").tolist()
        high = np.searchsorted(segments, segment_ids, "right").tolist()
        starts, ends = self._covered_lists
        return [
            any(starts[i] <= offset <= ends[i] for i in range(a, b))
            for a, b, offset in zip(low, high, offsets_m)
        ]

    # ---------------------------------------------------------------- rendering
    def missing(self) -> list[str]:
        """What the page cannot show, in words (empty when everything arrived)."""
        notes = []
        if self.scenario is None:
            notes.append(f"no scenario ({SCENARIO_TOPIC}): no roads or BSs")
        if self._cell_map is None:
            notes.append(f"no cell map ({self.gamma_topic or CELL_MAPS_PREFIX + '...'})")
        elif not any(len(c.segment_ids) for c in self._cell_map.cells):
            notes.append("the cell map has no covered road yet")
        if not self._avs:
            notes.append(f"no AVs ({AV_STATES_TOPIC})")
        if not self._controls:
            notes.append("no cell control (/ccav/bs_<id>/cell_control): no load against N")
        if not self._diagnostics:
            notes.append("no rate-map diagnostics (/diagnostics)")
        return notes

    def _scene(self) -> dict:
        return {} if self.scenario is None else scene_document(self.scenario)

    def _cells(self) -> dict:
        if self._cell_map is None or self.scenario is None:
            return {"cells": [], "revision": None}
        cells = []
        rendered: dict[tuple[int, int, int], dict] = {}
        for cell in self._cell_map.cells:
            key = (cell.cell_id, cell.bs_id, cell.revision)
            document = self._cell_documents.get(key) if cell.revision > 0 else None
            rendered[key] = document or self._cell_document(cell)
            cells.append(rendered[key])
        self._cell_documents = rendered  # a cell whose revision repeats is not drawn again
        return {
            "cells": cells,
            "revision": self._cell_map.revision,
            "reports_used": self._cell_map.reports_used,
        }

    def _cell_document(self, cell: CellSample) -> dict:
        network = self.scenario.network
        valid = (cell.segment_ids >= 0) & (cell.segment_ids < network.n_segments)
        lines = (
            runs_polylines(network, cell.segment_ids[valid], cell.start_m[valid], cell.end_m[valid])
            if valid.any()
            else []
        )
        return {
            "cell_id": cell.cell_id,
            "bs_id": cell.bs_id,
            "gamma_mbps": cell.gamma_mbps,
            "covered_length_m": round(cell.covered_length_m, 1),
            "runs": [_flat(line) for line in lines],
        }

    def _routes_doc(self) -> dict:
        if self.scenario is None:
            return {"routes": []}
        network = self.scenario.network

        def line(segment_ids: Iterable[int]) -> list[float]:
            valid = [s for s in segment_ids if 0 <= s < network.n_segments]
            if not valid:
                return []
            return _flat(np.vstack([network.segment_shape(s) for s in valid]))

        routes = []
        for route in self._routes.values():
            routes.append(
                {
                    "av_id": route.av_id,
                    "trip_id": route.trip_id,
                    "reroutes": route.revisions[-1]["revision"],
                    "revisions": [
                        {
                            "revision": r["revision"],
                            "reason": r["reason"],
                            "xy_m": r.setdefault("xy_m", line(r["segment_ids"])),  # drawn once
                        }
                        for r in route.revisions
                    ],
                }
            )
        return {"routes": routes}

    def _expire_avs(self) -> None:
        """Forget the AVs without a state for STALE_AV_S (a finished trip's AV stops sending)."""
        stale = [a for a, (t_s, _) in self._avs.items() if self.time_s - t_s > STALE_AV_S]
        for av_id in stale:
            del self._avs[av_id]
        if stale:
            self._touch("state")

    def _state(self) -> dict:
        avs = []
        served: Counter[int] = Counter()
        drawn = [
            av
            for _av_id, (_t_s, av) in sorted(self._avs.items())
            if math.isfinite(av.x_m) and math.isfinite(av.y_m)
        ]
        served.update(av.serving_bs_id for _t_s, av in self._avs.values())
        inside = self.in_cells([av.segment_id for av in drawn], [av.offset_m for av in drawn])
        for av, in_cell in zip(drawn, inside):
            avs.append(
                {
                    "av_id": av.av_id,
                    "x_m": round(av.x_m, DECIMALS),
                    "y_m": round(av.y_m, DECIMALS),
                    "speed_mps": round(av.speed_mps, 2),
                    "in_cell": in_cell,
                }
            )
        load = [
            {
                "bs_id": bs_id,
                "v_star_mps": round(float(c.optimal_speed_mps), 3),
                "n_max": int(c.max_controllable_avs),
                "active_avs": int(c.active_avs),
                "served_avs": served[bs_id],  # AVs whose AvState names this BS as serving
                "channels": round(float(c.allocated_channels), 3),
            }
            for bs_id, c in sorted(self._controls.items())
        ]
        return {
            "time_s": round(self.time_s, 3),
            "avs": avs,
            "load": load,
            "diagnostics": self._diagnostics,
            "missing": self.missing(),
        }

    def layers(self) -> dict[str, tuple[int, str]]:
        """Every layer as (version, JSON text), re-rendered only when its version rose."""
        render = {
            "scene": self._scene,
            "cells": self._cells,
            "routes": self._routes_doc,
            "state": self._state,
        }
        self._expire_avs()
        for layer in LAYERS:
            version = self._versions[layer]
            if self._rendered.get(layer, (-1, ""))[0] != version:
                document = {"layer": layer, "version": version, **render[layer]()}
                self._rendered[layer] = (version, json.dumps(document, separators=(",", ":")))
        return dict(self._rendered)


class Timeline:
    """A recording sampled into layers every ``step_s`` of log time, for the slider."""

    def __init__(
        self,
        records: Iterable[tuple[str, object, int]],
        scenario: Scenario | None = None,
        step_s: float = 0.5,
    ) -> None:
        """``records``: (topic, message, log_time_ns) in file order; a /ccav/scenario message
        (its ``data``: the YAML) loads the scenario unless one is given."""
        from ccav_core.model.scenario import load_scenario_text

        self.state = ViewState(scenario)
        self.times_s: list[float] = []
        self.frames: list[dict[str, tuple[int, str]]] = []
        start_ns = None
        for topic, message, log_ns in records:
            start_ns = log_ns if start_ns is None else start_ns
            t_s = (log_ns - start_ns) / 1e9
            while self.times_s and t_s > self.times_s[-1] + step_s:  # frame T: all up to T
                self._sample(self.times_s[-1] + step_s)
            if not self.times_s:
                self._sample(0.0)
            if topic == SCENARIO_TOPIC and self.state.scenario is None:
                self.state.set_scenario(load_scenario_text(message.data, SCENARIO_TOPIC))
            else:
                self.state.apply(topic, message, t_s)
        self.state.time_s = self.times_s[-1] if self.times_s else 0.0
        if self.times_s:
            self.frames[-1] = self.state.layers()
        else:
            self._sample(0.0)

    def _sample(self, t_s: float) -> None:
        self.state.time_s = t_s
        self.times_s.append(t_s)
        self.frames.append(self.state.layers())

    @property
    def duration_s(self) -> float:
        return self.times_s[-1]

    def at(self, t_s: float) -> dict[str, tuple[int, str]]:
        """The layers as they were at ``t_s`` seconds after the recording's first message."""
        return self.frames[max(0, bisect.bisect_right(self.times_s, t_s) - 1)]


def changed_layers(
    layers: dict[str, tuple[int, str]], sent: dict[str, int]
) -> Iterator[tuple[str, int, str]]:
    """(layer, version, text) of the layers newer than what a client was sent, in LAYERS order."""
    for layer in LAYERS:
        if layer in layers and layers[layer][0] != sent.get(layer):
            yield layer, *layers[layer]
