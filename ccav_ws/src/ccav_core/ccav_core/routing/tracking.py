"""Tracked routes: the decisions behind /ccav/track_route (no ROS imports).

A tracked route is the full RS sequence the AV was sent (start first); its progress is the index
of the RS it is on and the offset along it. When the routing snapshot changes (a new cell map or
ESM), ``judge`` decides whether the AV keeps its route, gets a new one, or has no feasible
continuation:

- the *remaining route* is the RSs after the current one (the AV cannot leave the RS it is on);
  it is *feasible* when every point of it lies inside some γ-rate cell of the map the request
  is served on (paper, section III: a CC route lies inside the cells everywhere);
- a *candidate* is the fastest CC route on the new snapshot from the turn state the AV reaches at
  the end of its current RS (the moves allowed after that RS only): the facade's route from the
  end RI when its first move is allowed (it is then also the fastest from that turn state, whose
  routes are a subset of the RI's), else ``continuation_from_state``, an exact search of the
  cell-layered expansion from that turn state (the oracle's graph, started at the state);
- an infeasible remaining route is replaced by a usable candidate (``Reason.INFEASIBLE``), or
  ends the tracking when there is none; a feasible one is replaced only when a usable candidate
  saves more than ``min_saving_fraction`` of the remaining trip time (``Reason.FASTER``).

With best effort (the goal's ``best_effort``), a route is tracked with a status: OK while its
remaining route is feasible, else BEST_EFFORT, and the tracking never ends for want of a
continuation. An infeasible remaining route without a usable candidate is replaced by the
best-effort continuation from the AV's turn state (``best_effort.best_effort_path``) when that
has less uncovered time (``Reason.LESS_UNCOVERED``; ``Reason.INFEASIBLE`` when the route was OK
until now, the route kept if it is no worse); a BEST_EFFORT route becomes OK again by a usable
candidate, or by its own remaining route lying in the cells (``Reason.COVERED``).
"""

from __future__ import annotations

import bisect
import dataclasses
import functools
import math
from dataclasses import dataclass
from enum import IntEnum
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ccav_core.model.road_path import RoadPath
from ccav_core.routing.best_effort import best_effort_path
from ccav_core.routing.cell_graph import Leg
from ccav_core.routing.facade import (
    GAMMA_TOLERANCE_MBPS,
    MapRouting,
    RouteResult,
    RouteStatus,
    RoutingSnapshot,
    route,
    route_covered_fraction,
)
from ccav_core.routing.layered import LayeredCells
from ccav_core.routing.result import UncoveredStretch

if TYPE_CHECKING:
    from scipy.sparse import csr_array

COVERED_TOLERANCE = 1e-9  # a segment whose covered share is within this of 1 is inside the cells
ARRIVAL_TOLERANCE_M = 1e-6
TRACKABLE = (RouteStatus.OK, RouteStatus.BEST_EFFORT)  # the statuses a track starts on


class TrackStatus(IntEnum):
    """Result of a tracked route beyond RouteStatus (whose values it shares for a first route
    that cannot be planned); values equal ccav_msgs/action/TrackRoute result STATUS_*."""

    ARRIVED = 0  # = RouteStatus.OK
    NO_CONTINUATION = 12
    CANCELED = 13
    PROGRESS_TIMEOUT = 14
    TOO_MANY_GOALS = 15
    INVALID_GOAL = 16
    UNAUTHENTICATED = 18


def track_status_name(code: int) -> str:
    """'ARRIVED', 'NO_ROUTE', ... for a TrackRoute result status (the code itself when unknown)."""
    for enum in (TrackStatus, RouteStatus):
        try:
            return enum(code).name
        except ValueError:
            continue
    return str(code)


class Reason(IntEnum):
    """Why a route is sent; values equal ccav_msgs/action/TrackRoute feedback REASON_*."""

    INITIAL = 0
    INFEASIBLE = 1
    FASTER = 2
    COVERED = 3  # best effort: fully covered again (status OK)
    LESS_UNCOVERED = 4  # best effort: a continuation with less uncovered time


def track_reason_name(code: int) -> str:
    """'infeasible', 'faster', ... for a TrackRoute feedback reason (the code when unknown)."""
    try:
        return Reason(code).name.lower()
    except ValueError:
        return str(code)


@dataclass(frozen=True)
class Progress:
    """Where the AV is on its tracked route: RS index into the route, offset along that RS."""

    index: int
    offset_m: float


@dataclass(frozen=True)
class Judgement:
    """Outcome of ``judge``: ``reason`` None keeps the route; with a reason, ``segment_ids`` is
    the new full route (unchanged up to and including the current RS) and ``candidate`` the
    facade's answer for its continuation; ``no_continuation`` ends the tracking."""

    reason: Reason | None
    message: str
    segment_ids: tuple[int, ...] = ()
    candidate: RouteResult | None = None
    remaining_s: float = math.nan  # of the route kept or sent, from the AV's position
    saved_s: float = 0.0  # REASON_FASTER: remaining time saved
    no_continuation: bool = False
    status: RouteStatus = RouteStatus.OK  # of the route kept or sent: OK or BEST_EFFORT
    cell_map_revision: int = 0  # with a reason: of the map the route was judged on


def locate(segment_ids: tuple[int, ...], progress: Progress, segment_id: int) -> int | None:
    """Index of the AV's reported RS on its route: the first occurrence at or after its last
    known index (routes never go back), None when the RS is not ahead on the route."""
    for index in range(max(progress.index, 0), len(segment_ids)):
        if segment_ids[index] == segment_id:
            return index
    return None


def advanced(
    lengths_m: NDArray[np.float64],
    segment_ids: tuple[int, ...],
    progress: Progress,
    segment_id: int,
    offset_m: float,
) -> Progress | None:
    """The AV's new progress from its report (RS, offset along it), or None when the RS is not
    ahead on the route, the offset is not a finite distance within that RS, or the report lies
    behind the last known position on the same RS (stale or replayed)."""
    index = locate(segment_ids, progress, segment_id)
    if index is None or not math.isfinite(offset_m):
        return None
    if not 0.0 <= offset_m <= float(lengths_m[segment_ids[index]]) + ARRIVAL_TOLERANCE_M:
        return None
    if index == progress.index and offset_m < progress.offset_m:
        return None
    return Progress(index, float(offset_m))


def followed(
    lengths_m: NDArray[np.float64],
    routes: tuple[tuple[int, ...], ...],
    progress: Progress,
    segment_id: int,
    offset_m: float,
) -> tuple[int, Progress] | None:
    """Which of ``routes`` the AV's report shows it drives: the index of the first one the
    report ``advanced`` on (the route sent last first, then those it replaced while the AV may
    not have taken the replacement), with the new progress; None when it advances on none.
    Every route shares the driven part up to ``progress``: a re-route keeps it."""
    for index, segment_ids in enumerate(routes):
        moved = advanced(lengths_m, segment_ids, progress, segment_id, offset_m)
        if moved is not None:
            return index, moved
    return None


def arrived(snapshot: RoutingSnapshot, segment_ids: tuple[int, ...], progress: Progress) -> bool:
    """True when the AV is at the end of the route's last RS (an empty route: at once)."""
    if not segment_ids:
        return True
    last = len(segment_ids) - 1
    length_m = float(snapshot.network.segment_length_m[segment_ids[last]])
    return progress.index == last and progress.offset_m >= length_m - ARRIVAL_TOLERANCE_M


def served_map(snapshot: RoutingSnapshot, gamma_mbps: float) -> MapRouting | None:
    """The map a request for ``gamma_mbps`` is served on (the smallest gamma >= it), as in the
    facade; None when there is none."""
    gammas = snapshot.gammas_mbps
    first = bisect.bisect_left(gammas, gamma_mbps - GAMMA_TOLERANCE_MBPS)
    return snapshot.maps[first] if first < len(gammas) else None


def given_route(
    snapshot: RoutingSnapshot,
    start: int,
    goal: int,
    gamma_mbps: float,
    algorithm: str,
    segment_ids,
) -> RouteResult | None:
    """A client's own route (e.g. a batch answer) as the RouteResult to track; None unless it
    drives from RI ``start`` to RI ``goal`` on the network with allowed moves."""
    network = snapshot.network
    ids = tuple(int(s) for s in segment_ids)
    if not ids or not all(0 <= s < network.n_segments for s in ids):
        return None
    if (
        int(network.segment_from[ids[0]]) != start
        or int(network.segment_to[ids[-1]]) != goal
        or network.forbidden_moves(ids)
    ):
        return None
    prepared = served_map(snapshot, gamma_mbps)
    return RouteResult(
        RouteStatus.OK,
        "the client's route",
        algorithm,
        intersection_ids=(start, *network.segment_to[list(ids)].tolist()),
        segment_ids=ids,
        trip_duration_s=remaining_duration_s(snapshot, ids, Progress(0, 0.0)),
        length_m=float(network.segment_length_m[list(ids)].sum()),
        gamma_used_mbps=math.nan if prepared is None else prepared.gamma_mbps,
        cell_map_revision=0 if prepared is None else prepared.cell_map.revision,
        esm_revision=snapshot.esm_revision,
    )


def first_route(
    snapshot: RoutingSnapshot,
    start: int,
    goal: int,
    gamma_mbps: float,
    algorithm: str,
    best_effort: bool,
    segment_ids,
) -> RouteResult | None:
    """The route a track starts on: the facade's, or the AV's own ``segment_ids`` when it sent
    some and the facade found a route or none (``given_route``: judged at the next update);
    None when those do not drive from start to goal with allowed moves."""
    first = route(snapshot, start, goal, gamma_mbps, algorithm, best_effort=best_effort)
    if len(segment_ids) and first.status in (*TRACKABLE, RouteStatus.NO_ROUTE):
        return given_route(snapshot, start, goal, gamma_mbps, algorithm, segment_ids)
    return first


def remaining_feasible(
    prepared: MapRouting, segment_ids: tuple[int, ...], progress: Progress
) -> bool:
    """True when every RS after the current one lies wholly inside the map's cells (or, where
    the map hands over across uncovered gaps, can be driven from cell to cell)."""
    rest = np.asarray(segment_ids[progress.index + 1 :], dtype=np.int64)
    layered = prepared.layered
    inside = layered.segment_covered_fraction[rest] >= 1.0 - COVERED_TOLERANCE
    if layered.has_handover_gaps:
        inside |= layered.segment_cc_drivable[rest]
    return bool(np.all(inside))


def remaining_duration_s(
    snapshot: RoutingSnapshot, segment_ids: tuple[int, ...], progress: Progress
) -> float:
    """Trip time from the AV's position to the route's end at the snapshot's ESM speeds."""
    if not segment_ids:
        return 0.0
    seg = np.asarray(segment_ids[progress.index :], dtype=np.int64)
    length_m = snapshot.network.segment_length_m[seg].astype(np.float64)
    length_m[0] = max(length_m[0] - progress.offset_m, 0.0)
    return float(np.sum(length_m / snapshot.esm_speeds_mps[seg]))


def uncovered_along(
    snapshot: RoutingSnapshot, gamma_mbps: float, segment_ids: tuple[int, ...]
) -> tuple[UncoveredStretch, ...]:
    """The stretches of these segments outside the cells of the map serving ``gamma_mbps``
    (none without such a map)."""
    prepared = served_map(snapshot, gamma_mbps)
    return () if prepared is None else prepared.layered.uncovered.along(segment_ids)


def judge(
    snapshot: RoutingSnapshot,
    segment_ids: tuple[int, ...],
    progress: Progress,
    goal: int,
    gamma_mbps: float,
    algorithm: str,
    min_saving_fraction: float,
    best_effort: bool = False,
    tracked_status: RouteStatus = RouteStatus.OK,
) -> Judgement:
    """Keep, replace or end a tracked route on ``snapshot`` (see the module docstring);
    ``tracked_status``: the status the route was last sent with (best effort only)."""
    prepared = served_map(snapshot, gamma_mbps)
    if prepared is None or not segment_ids:
        return Judgement(
            None,
            "no cell map for this gamma, or nothing left to drive: route kept",
            status=tracked_status,
        )
    revision = prepared.cell_map.revision
    covered_again = best_effort and tracked_status is RouteStatus.BEST_EFFORT
    current = segment_ids[progress.index]
    kept_s = remaining_duration_s(snapshot, segment_ids, progress)
    feasible = remaining_feasible(prepared, segment_ids, progress)
    head = int(snapshot.network.segment_to[current])
    candidate = route(snapshot, head, goal, gamma_mbps, algorithm)
    if candidate.status is RouteStatus.OK and not _move_allowed(
        snapshot, current, candidate.segment_ids
    ):  # its first move is forbidden after the current RS: search from the turn state
        candidate = _from_turn_state(prepared, current, goal, candidate)
    if candidate.status is not RouteStatus.OK:
        if feasible:
            return _kept(segment_ids, kept_s, revision, covered_again)
        if best_effort:
            return _best_effort_judgement(
                snapshot, prepared, segment_ids, progress, goal, kept_s, tracked_status
            )
        return Judgement(
            None,
            f"the remaining route leaves the gamma-rate cells and no feasible continuation "
            f"exists from RI {head}: {candidate.message}",
            remaining_s=kept_s,
            no_continuation=True,
        )
    new_ids = (*segment_ids[: progress.index + 1], *candidate.segment_ids)
    new_s = remaining_duration_s(snapshot, new_ids, progress)
    if not feasible:
        return Judgement(
            Reason.COVERED if covered_again else Reason.INFEASIBLE,
            f"the remaining route leaves the gamma-rate cells of gamma "
            f"{prepared.gamma_mbps:g} Mbit/s: re-routed from RI {head}"
            + (" on a fully covered route" if covered_again else ""),
            new_ids,
            candidate,
            new_s,
            kept_s - new_s,
            cell_map_revision=revision,
        )
    saved_s = kept_s - new_s
    if new_ids != segment_ids and saved_s > min_saving_fraction * kept_s:
        return Judgement(
            Reason.FASTER,
            f"a feasible route {saved_s:.1f} s faster ({saved_s / kept_s:.0%} of the remaining "
            f"{kept_s:.1f} s; threshold {min_saving_fraction:.0%})",
            new_ids,
            candidate,
            new_s,
            saved_s,
            cell_map_revision=revision,
        )
    return _kept(segment_ids, kept_s, revision, covered_again)


def _kept(
    segment_ids: tuple[int, ...], kept_s: float, revision: int, covered_again: bool
) -> Judgement:
    """The judgement of a feasible route kept as it is: REASON_COVERED when it is a tracked
    best-effort route that now lies inside the cells, else no change."""
    if covered_again:
        return Judgement(
            Reason.COVERED,
            "the remaining route lies inside the gamma-rate cells now",
            segment_ids,
            remaining_s=kept_s,
            cell_map_revision=revision,
        )
    return Judgement(None, "remaining route still inside the cells", remaining_s=kept_s)


UNCOVERED_TOLERANCE_S = 1e-6  # a continuation must save more uncovered time than this


def _best_effort_judgement(
    snapshot: RoutingSnapshot,
    prepared: MapRouting,
    segment_ids: tuple[int, ...],
    progress: Progress,
    goal: int,
    kept_s: float,
    tracked_status: RouteStatus,
) -> Judgement:
    """A best-effort track whose remaining route leaves the cells and has no CC continuation:
    the best-effort continuation from the AV's turn state when it has less uncovered time,
    else the route kept (announced when it was OK until now)."""
    network, uncovered = snapshot.network, prepared.layered.uncovered
    current = segment_ids[progress.index]
    head = int(network.segment_to[current])
    state = int(network.turn_states.segment_arrival_state[current])
    path = best_effort_path(uncovered, head, goal, source_state=state)
    kept_uncovered_s = uncovered.uncovered_s(segment_ids[progress.index + 1 :])
    better = path is not None and (
        uncovered.uncovered_s(path.segment_ids) < kept_uncovered_s - UNCOVERED_TOLERANCE_S
    )
    if not better and tracked_status is RouteStatus.BEST_EFFORT:
        return Judgement(
            None,
            "best effort: no continuation with less uncovered time, route kept",
            remaining_s=kept_s,
            status=RouteStatus.BEST_EFFORT,
        )
    new_ids = (*segment_ids[: progress.index + 1], *path.segment_ids) if better else segment_ids
    new_s = remaining_duration_s(snapshot, new_ids, progress)
    left = uncovered.uncovered_s(new_ids[progress.index + 1 :])
    return Judgement(
        Reason.LESS_UNCOVERED if tracked_status is RouteStatus.BEST_EFFORT else Reason.INFEASIBLE,
        f"best effort: no fully covered continuation from RI {head} at gamma "
        f"{prepared.gamma_mbps:g} Mbit/s; {left:.1f} s of the remaining route outside the cells",
        new_ids,
        None,
        new_s,
        kept_s - new_s,
        status=RouteStatus.BEST_EFFORT,
        cell_map_revision=prepared.cell_map.revision,
    )


def continuation_from_state(prepared: MapRouting, current: int, goal: int) -> RoadPath | None:
    """The fastest CC route to RI ``goal`` for an AV at the end of RS ``current``, leaving in the
    turn state it arrives in (only the moves allowed after ``current``); None when there is none.

    Exact: Dijkstra (scipy) on the cell-layered expansion (``LayeredCells.expanded_edges``, the
    oracle's graph) from that state in every cell holding it to the goal's terminal."""
    layered = prepared.layered
    network = layered.network
    head = int(network.segment_to[current])
    cells, local = layered.query_index.at_state(
        int(network.turn_states.segment_arrival_state[current])
    )
    if not len(cells):
        return None
    offset = layered.node_offset
    target = int(offset[-1]) + network.n_intersections + int(goal)  # the goal's terminal
    from scipy.sparse.csgraph import dijkstra  # here: the nodes start without scipy

    distance_s, predecessor, _source = dijkstra(
        _expansion(layered),
        indices=offset[cells] + local,
        min_only=True,
        return_predecessors=True,
    )
    if not np.isfinite(distance_s[target]):
        return None
    walk = [int(predecessor[target])]
    while predecessor[walk[-1]] >= 0:
        walk.append(int(predecessor[walk[-1]]))
    walk.reverse()
    walk_cells = (np.searchsorted(offset, walk, side="right") - 1).tolist()
    legs: list[Leg] = []  # each stay in a cell: its pieces (consecutive stays meet at a transition)
    start = 0
    for i in range(1, len(walk) + 1):
        if i == len(walk) or walk_cells[i] != walk_cells[start]:
            cell = walk_cells[start]
            nodes = [node - int(offset[cell]) for node in walk[start:i]]
            legs.append((cell, layered.graphs[cell].pieces_along(nodes)))
            start = i
    return layered.describe(head, legs)


@functools.lru_cache(maxsize=2)
def _expansion(layered: LayeredCells) -> csr_array:
    """The expansion of a map as a CSR graph, parallel edges merged to the fastest (cached for
    the latest maps: re-routes on one map share it)."""
    from scipy.sparse import csr_array

    tail, head, time_s = layered.expanded_edges()
    n = int(layered.node_offset[-1]) + 2 * layered.network.n_intersections
    order = np.lexsort((time_s, head, tail))
    tail, head, time_s = tail[order], head[order], time_s[order]
    first = np.ones(len(tail), dtype=bool)
    first[1:] = (tail[1:] != tail[:-1]) | (head[1:] != head[:-1])
    indptr = np.searchsorted(tail[first], np.arange(n + 1))
    return csr_array((time_s[first], head[first], indptr), shape=(n, n))


def _from_turn_state(
    prepared: MapRouting, current: int, goal: int, from_head: RouteResult
) -> RouteResult:
    """``from_head`` (the facade's route from the end RI of ``current``, whose first move is
    forbidden after it) replaced by ``continuation_from_state``, or NO_ROUTE without one."""
    path = continuation_from_state(prepared, current, goal)
    if path is None:
        return dataclasses.replace(
            from_head,
            status=RouteStatus.NO_ROUTE,
            message=f"no CC route from the turn state after RS {current} (its first move "
            "from the end RI is forbidden)",
        )
    return dataclasses.replace(
        from_head,
        message=f"{from_head.message}, from the turn state after RS {current}",
        intersection_ids=path.intersection_ids,
        segment_ids=path.segment_ids,
        trip_duration_s=path.trip_duration_s,
        length_m=path.length_m,
        covered_fraction=route_covered_fraction(prepared.layered, path, True),
        uncovered_s=prepared.layered.uncovered.uncovered_s(path.segment_ids),
        uncovered_stretches=prepared.layered.uncovered.along(path.segment_ids),
        cell_sequence=path.cell_sequence,
        bs_sequence=tuple(prepared.cell_bs[list(path.cell_sequence)].tolist()),
    )


def _move_allowed(snapshot: RoutingSnapshot, current: int, continuation: tuple[int, ...]) -> bool:
    """True when the continuation may follow the current RS (an empty one: the goal is its end)."""
    return not continuation or snapshot.network.forbidden_moves([current, continuation[0]]) == 0
