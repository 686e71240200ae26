"""A route request's answer: ``RouteStatus`` and ``RouteResult`` (the fields of GetRoute's
response; ``facade.route`` makes them, ``batch.RouteColumns`` holds many)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum


class RouteStatus(IntEnum):
    """Outcome of a route request; values equal ccav_msgs/srv/GetRoute STATUS_* constants (the
    router maps them by value). OFF_NETWORK and INTERNAL_ERROR are set by the router node: a
    position beyond the snap tolerance, an exception caught at the service boundary."""

    OK = 0
    NO_ROUTE = 1
    UNKNOWN_START = 2
    UNKNOWN_GOAL = 3
    OFF_NETWORK = 4
    INVALID_GAMMA = 5
    GAMMA_UNAVAILABLE = 6
    UNKNOWN_ALGORITHM = 7
    NO_CELL_MAP = 8
    INTERNAL_ERROR = 9
    UNREACHABLE = 10
    BEST_EFFORT = 19  # no fully covered route: the one with the least uncovered time (asked for)
    INVALID_PARETO_ROUTES = 20  # pareto_routes above best_effort.MAX_PARETO_ROUTES
    NO_CAPACITY = 21  # capacity-aware: every route within the delay bound enters a full BS
    DEFERRED = 22  # the client's routing budget or the batch's work bound came first; send again
    UNAUTHENTICATED = 18  # no valid route-client signature (TrackRoute: goal), anonymous refused


@dataclass(frozen=True)
class UncoveredStretch:
    """The part [start_m, end_m] of segment ``segment_id`` outside every cell of the map, driven
    in ``duration_s`` at the ESM speed."""

    segment_id: int
    start_m: float
    end_m: float
    duration_s: float


@dataclass(frozen=True)
class RouteResult:
    """Answer to one route request (NaN / empty fields when there is no route)."""

    status: RouteStatus
    message: str
    algorithm: str
    intersection_ids: tuple[int, ...] = ()
    segment_ids: tuple[int, ...] = ()
    trip_duration_s: float = math.nan
    length_m: float = math.nan
    covered_fraction: float = math.nan  # share of trip time inside the cells of the map used
    cell_sequence: tuple[int, ...] = ()  # cell ids of the cells crossed (two_layer*)
    bs_sequence: tuple[int, ...] = ()  # the BS of each of those cells
    gamma_used_mbps: float = math.nan
    planning_time_s: float = 0.0
    top_layer_paths: int = 0  # two_layer_paper: top-layer paths; shortest_time: routes timed
    enumeration_truncated: bool = False  # the bound cut Step 1 (shortest_time: its search) short
    cell_map_revision: int = 0
    esm_revision: int = 0
    uncovered_s: float = math.nan  # driving time outside every cell (0 for CC routes)
    uncovered_stretches: tuple[UncoveredStretch, ...] = ()  # in driving order
    departure_delay_s: float = 0.0  # capacity-aware: how long the AV waits at its origin
    pareto_front: tuple[RouteResult, ...] = ()  # pareto_routes > 0: fastest first
