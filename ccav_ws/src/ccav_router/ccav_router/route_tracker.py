"""The router's route tracker: /ccav/track_route (ccav_msgs/action/TrackRoute).

A goal gets its first route (the facade's, or the AV's own: ccav_core.routing.tracking.
first_route) and becomes a track; the AV's progress on /ccav/track_progress advances it, every
new routing snapshot re-judges it (``rejudge``, called by the node: kept, re-routed or ended by
ccav_core.routing.tracking.judge; a faster route through a full BS is refused), and a track
whose AV sends no progress for `progress_timeout_s` of the fleet's simulated time ends (the
router's clock, ccav_router.capacity: a fleet whose clock stands still, as it does while its
route batch is answered, never times its AVs out). A re-route can reach the AV after it
left the RS the re-route starts on (the AV then drives on): progress on a route the last re-route
replaced takes the track back to it (`reroutes_missed`) and re-judges it from there, so a new
re-route starts where the AV is. Every route sent is action feedback,
the end of a track the goal's result. With security on, a goal must carry the HMAC of a
keyring AV's key, within that AV's goal bucket (`track_goal_rate`, `track_goal_burst`), and
binds its track to that key: progress signed otherwise, unsigned or replayed is ignored and
counted (`rejected_progress_<reason>`, ccav_core.trust.authenticators.TrackAuthenticator). Tracks are
booked in ccav_router.capacity from their AV's progress.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

from rclpy.action import CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.callback_groups import CallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node

from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.client_budget import ClientBudgets, WorkBudget
from ccav_core.routing.facade import RouteResult, RouteStatus, RoutingSnapshot
from ccav_core.routing.registry import ALGORITHMS, DEFAULT_ALGORITHM
from ccav_core.routing.tracking import (
    TRACKABLE,
    Judgement,
    Progress,
    Reason,
    TrackStatus,
    advanced,
    arrived,
    first_route,
    followed,
    judge,
    track_status_name,
    uncovered_along,
)
from ccav_core.trust import authenticators
from ccav_core.trust.validation import InvalidInput, bounded_name
from ccav_msgs.action import TrackRoute
from ccav_msgs.msg import AvState
from ccav_ros.action_introspection import ActionIntrospection
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.fair_action import FairActionServer
from ccav_ros.message_signing import canonical_bytes, stamp_ns
from ccav_ros.parameters import declare
from ccav_ros.qos import ACTION_SERVER_QOS, STREAM_QOS
from ccav_ros.route_batch import stretch_messages
from ccav_ros.security import Security
from ccav_router.capacity import RouterCapacity

TrackKey = tuple[str, int]  # (av_id, trip_id)

MAX_REPLACED_ROUTES = 4  # routes a track keeps that its AV may still drive (re-routes in flight)


@dataclass(eq=False)
class _Track:
    """One tracked route: the goal, the full route sent last (start first), the AV's progress."""

    key: TrackKey
    goal: TrackRoute.Goal
    handle: ServerGoalHandle
    algorithm: str
    first: RouteResult
    progress_s: float  # the router's clock at the goal or the last progress [s, simulated]
    announced: bool = False  # the first route has gone out as feedback
    segment_ids: tuple[int, ...] = ()
    progress: Progress = Progress(0, 0.0)
    revision: int = 0
    remaining_s: float = 0.0
    cell_map_revision: int = 0
    status: RouteStatus = RouteStatus.OK  # OK or BEST_EFFORT (the goal's best_effort)
    replaced: tuple[tuple[int, ...], ...] = ()  # routes sent before, newest first, the AV's
    # progress has not ruled out (a re-route that reached it too late is not driven)

    def __post_init__(self) -> None:
        self.status = self.first.status
        self.segment_ids = self.first.segment_ids
        self.remaining_s = self.first.trip_duration_s
        self.cell_map_revision = self.first.cell_map_revision


class RouteTracker:
    """The tracked routes of one router; uses the node only for its entities, logger, clock.
    Tracks change in the updates group (progress, snapshots, expiry) and in goals (one lock)."""

    def __init__(
        self,
        node: Node,
        network: RoadNetwork,
        snapshot: Callable[[], RoutingSnapshot],
        diagnostics: DiagnosticCounters,
        security: Security,
        capacity: RouterCapacity,
        updates: CallbackGroup,
    ) -> None:
        self._network, self._snapshot, self._diagnostics = network, snapshot, diagnostics
        self._capacity = capacity
        self._logger, self._clock = node.get_logger(), node.get_clock()
        self.reroute_min_saving_fraction = declare(node, "reroute_min_saving_fraction")
        self.progress_timeout_s = declare(node, "progress_timeout_s")
        self.max_tracked_routes = declare(node, "max_tracked_routes")
        self._auth = (  # goals and progress signed by the AV's key (security on)
            authenticators.TrackAuthenticator(security.keyring) if security.enabled else None
        )
        if self._auth is not None:  # rotated or revoked AV keys, live
            security.on_keys_changed(lambda: self._auth.set_keyring(security.keyring))
        self._tracks: dict[TrackKey, _Track] = {}
        self._results: dict[bytes, TrackRoute.Result] = {}  # goal UUID -> its result
        self._lock = threading.Lock()
        security.subscribe(  # progress carries its AV's HMAC (_authentic), not the fleet's
            AvState,
            "track_progress",
            self._on_av_state,
            STREAM_QOS,
            owner_signed=False,
            callback_group=updates,
        )
        node.create_timer(1.0, self._expire, callback_group=updates)
        self._goal_budgets = ClientBudgets(  # tokens are goals here, not routing seconds
            WorkBudget(declare(node, "track_goal_rate"), declare(node, "track_goal_burst"))
        )
        self._server = FairActionServer(
            node,
            TrackRoute,
            "track_route",
            sender_of=self._goal_sender,
            max_queued=declare(node, "max_queued_goals"),
            diagnostics=diagnostics,
            goal_callback=self._admit_goal,
            execute_callback=self._end_track,
            handle_accepted_callback=self._track,
            cancel_callback=lambda _goal: CancelResponse.ACCEPT,
            callback_group=ReentrantCallbackGroup(),
            **ACTION_SERVER_QOS,
        )
        self._events = ActionIntrospection(node, TrackRoute, "track_route")  # recorded

    # ------------------------------------------------------------------ goals
    def _goal_sender(self, goal: TrackRoute.Goal) -> str | None:
        """Who sent ``goal``, as the fair action server queues it: with security on, the keyring
        AV whose valid signature it carries, or None (refused at once: counted as
        rejected_track_goal_<reason>, so it never becomes a goal handle, a status entry or a
        result; a flood of them costs its decoding and an HMAC); with security off, its AV."""
        if self._auth is None:
            return goal.av_id
        reason = self._auth.check_goal(
            goal.key_id,
            canonical_bytes(goal),
            bytes(goal.signature),
            goal.sequence,
            self._clock.now().nanoseconds,
        )
        if reason is None:
            return goal.key_id
        self._refuse_goal(reason)
        return None

    def _admit_goal(self, goal: TrackRoute.Goal) -> GoalResponse:
        """An authentic goal (``_goal_sender``) within its AV's bucket (``track_goal_rate``,
        ``track_goal_burst``; security on) is accepted; beyond it rejected
        (rejected_track_goal_rate_limited)."""
        if self._auth is None:
            return GoalResponse.ACCEPT
        now_s = time.monotonic()
        if self._goal_budgets.available_s(goal.key_id, now_s) < 1.0:
            self._refuse_goal("rate_limited")
            return GoalResponse.REJECT
        self._goal_budgets.spend(goal.key_id, 1.0, now_s)
        return GoalResponse.ACCEPT

    def _refuse_goal(self, reason: str) -> None:
        self._diagnostics.increment(f"rejected_track_goal_{reason}")
        self._logger.warn(f"rejected a track goal: {reason}", throttle_duration_sec=5.0)

    def _track(self, goal_handle) -> None:
        """An accepted goal: plans the first route and registers the track. The goal executes
        only when its track ends (``_finish``: arrival, no continuation, cancel, progress
        timeout; everything in between happens in the update callbacks), so no coroutine waits
        meanwhile: rclpy's executor resumes a waiting execute callback on every spin."""
        self._events.goal_accepted(goal_handle.goal_id, goal_handle.request)
        track, result = self._start_track(goal_handle)
        if track is None:
            self._end(goal_handle, result)
            return
        goal_handle.publish_feedback(self._feedback(track, Reason.INITIAL, "first route", 0.0))
        track.announced = True
        if arrived(self._snapshot(), track.segment_ids, track.progress):  # start == goal
            self._finish(track, TrackStatus.ARRIVED, "the start is the goal")

    def _end(self, goal_handle, result: TrackRoute.Result) -> None:
        """Executes the goal with its result (``_end_track``)."""
        self._results[bytes(goal_handle.goal_id.uuid)] = result
        goal_handle.execute()

    def _end_track(self, goal_handle) -> TrackRoute.Result:
        """The action's execute callback: the goal's terminal state and result."""
        result = self._results.pop(bytes(goal_handle.goal_id.uuid))
        self._diagnostics.increment(f"track_{track_status_name(result.status).lower()}")
        if result.status == TrackStatus.ARRIVED:
            goal_handle.succeed()
        elif result.status == TrackStatus.CANCELED:
            goal_handle.canceled()
        else:
            goal_handle.abort()
        self._events.result_sent(goal_handle.status, result)
        return result

    def _start_track(self, goal_handle) -> tuple[_Track | None, TrackRoute.Result]:
        """A registered track with its first route, or None and the result saying why not."""
        result = TrackRoute.Result()
        names = self._goal_names(goal_handle.request, result)  # signed: _admit_goal
        if names is None:
            return None, result
        with self._lock:
            track = self._register(goal_handle, *names, result)
        if track is None:
            self._diagnostics.increment("rejected_track_goal")
            self._logger.warn(f"refused a track goal: {result.message}", throttle_duration_sec=5.0)
        return track, result

    def _goal_names(
        self, goal: TrackRoute.Goal, result: TrackRoute.Result
    ) -> tuple[str, str] | None:
        """The goal's av_id and algorithm, or None with ``result`` saying why not (a bad name;
        with security on, an av_id that is not the signer's)."""
        try:
            av_id = bounded_name(goal.av_id, "av_id")
            algorithm = bounded_name(goal.algorithm, "algorithm") or DEFAULT_ALGORITHM
        except InvalidInput as error:  # the string is neither echoed nor logged
            self._diagnostics.increment(f"rejected_{error.reason}")
            self._logger.warn(f"refused a track goal: {error}", throttle_duration_sec=5.0)
            result.status, result.message = TrackStatus.INVALID_GOAL, str(error)
            return None
        if self._auth and av_id != goal.key_id:  # an AV tracks its own trips only
            self._diagnostics.increment("rejected_track_goal_other_av")
            self._logger.warn(
                "refused a track goal for another AV than its signer", throttle_duration_sec=5.0
            )
            result.status = TrackStatus.UNAUTHENTICATED
            result.message = "security on: a goal's av_id must be the keyring AV that signs it"
            return None
        return av_id, algorithm

    def _register(
        self, goal_handle, av_id: str, algorithm: str, result: TrackRoute.Result
    ) -> _Track | None:
        """The goal's track on its first route, booked (under the lock); None with ``result``
        saying why not."""
        goal = goal_handle.request
        key = (av_id, int(goal.trip_id))
        refusal = self._refusal(key, algorithm)
        if refusal is not None:
            result.status, result.message = refusal
            return None
        snapshot = self._snapshot()
        first = first_route(
            snapshot,
            goal.start_intersection,
            goal.goal_intersection,
            goal.gamma_mbps,
            algorithm,
            goal.best_effort,
            goal.segment_ids,
        )
        if first is None:
            result.status = TrackStatus.INVALID_GOAL
            result.message = "segment_ids do not drive from start to goal with allowed moves"
            return None
        result.status, result.message = first.status.value, first.message
        if first.status not in TRACKABLE:
            return None
        track = _Track(key, goal, goal_handle, algorithm, first, self._capacity.now_s())
        self._tracks[key] = track
        self._capacity.track(key, snapshot, goal.gamma_mbps, track.segment_ids, 0, 0.0)
        return track

    def _refusal(self, key: TrackKey, algorithm: str) -> tuple[int, str] | None:
        """Why a goal is not tracked before any routing (status, message), or None."""
        entry = ALGORITHMS.get(algorithm)
        if entry is not None and not entry.is_cc:
            return TrackStatus.INVALID_GOAL, (
                "algorithm is not communication-constrained: nothing to track"
            )
        if key in self._tracks:
            return TrackStatus.INVALID_GOAL, "this av_id and trip_id are already tracked"
        if len(self._tracks) >= self.max_tracked_routes:
            return TrackStatus.TOO_MANY_GOALS, (
                f"already tracking max_tracked_routes = {self.max_tracked_routes}"
            )
        return None

    def _feedback(
        self, track: _Track, reason: Reason, message: str, saved_s: float
    ) -> TrackRoute.Feedback:
        """The route sent to the AV: the rest of its route from the RS it is on."""
        snapshot, network = self._snapshot(), self._network
        rest = track.segment_ids[track.progress.index :]
        feedback = TrackRoute.Feedback(reason=int(reason), message=message, saved_s=saved_s)
        feedback.route_revision = track.revision
        feedback.segment_ids = list(rest)
        feedback.intersection_ids = (
            [int(network.segment_from[rest[0]]), *network.segment_to[list(rest)].tolist()]
            if rest
            else [int(track.goal.goal_intersection)]
        )
        feedback.remaining_duration_s = track.remaining_s
        feedback.cell_map_revision = track.cell_map_revision
        feedback.esm_revision = snapshot.esm_revision
        feedback.status = track.status.value
        stretches = uncovered_along(snapshot, track.goal.gamma_mbps, tuple(rest))
        feedback.uncovered_s = float(sum(s.duration_s for s in stretches))
        feedback.uncovered_stretches = stretch_messages(stretches)
        return feedback

    # ------------------------------------------------------------------ progress
    def _on_av_state(self, message: AvState) -> None:
        track = self._tracks.get((message.av_id, message.trip_id))
        if track is None or not self._authentic(track, message):
            return
        lengths_m = self._network.segment_length_m
        routes = (track.segment_ids, *track.replaced)
        found = followed(lengths_m, routes, track.progress, message.segment_id, message.offset_m)
        if found is None:
            self._diagnostics.increment("rejected_off_route_progress")
            return
        driven, progress = found
        track.replaced = tuple(  # the older routes this report is also on
            r
            for r in routes[driven + 1 :]
            if advanced(lengths_m, r, track.progress, message.segment_id, message.offset_m)
        )
        if driven:  # the AV did not take the re-route(s) sent after the route it drives
            track.segment_ids = routes[driven]
            self._diagnostics.increment("reroutes_missed")
        track.progress = progress
        track.progress_s = self._capacity.now_s()
        snapshot = self._snapshot()  # swapped in this callback group only: stays the same
        self._capacity.track(
            track.key,
            snapshot,
            track.goal.gamma_mbps,
            track.segment_ids,
            progress.index,
            progress.offset_m,
            stamp_ns(message.header.stamp) / 1e9,
            rebook=bool(driven),
        )
        if arrived(snapshot, track.segment_ids, track.progress):
            self._finish(track, TrackStatus.ARRIVED, "arrived at the goal")
        elif driven:
            self._judge(track, snapshot)  # a new re-route from where the AV is, if needed

    def _authentic(self, track: _Track, message: AvState) -> bool:
        """Whether the progress may move its track: with security on, signed by the goal's
        key and not replayed (else counted, logged, and the track is left as it was)."""
        reason = self._auth and self._auth.check_progress(
            track.goal.key_id,
            message.key_id,
            canonical_bytes(message),
            bytes(message.signature),
            message.signer_sequence,
            stamp_ns(message.header.stamp),
            self._clock.now().nanoseconds,
        )
        if reason:
            self._diagnostics.increment(f"rejected_progress_{reason}")
            self._logger.warn(
                f"ignoring progress for a tracked route of {track.key[0]!r}: {reason}",
                throttle_duration_sec=5.0,
            )
            return False
        return True

    # ------------------------------------------------------------------ snapshots, expiry
    def rejudge(self) -> None:
        """Re-judges every tracked route on the current snapshot (paper's CC condition)."""
        snapshot = self._snapshot()
        for track in list(self._tracks.values()):
            if track.announced:  # else its first feedback is not out yet
                self._judge(track, snapshot)

    def _judge(self, track: _Track, snapshot: RoutingSnapshot) -> None:
        """Keeps, re-routes or ends one announced track on ``snapshot``."""
        if track.handle.is_cancel_requested:
            self._finish(track, TrackStatus.CANCELED, "canceled")
            return
        verdict = judge(
            snapshot,
            track.segment_ids,
            track.progress,
            int(track.goal.goal_intersection),
            track.goal.gamma_mbps,
            track.algorithm,
            self.reroute_min_saving_fraction,
            track.goal.best_effort,
            track.status,
        )
        track.status = verdict.status
        if verdict.no_continuation:
            self._finish(track, TrackStatus.NO_CONTINUATION, verdict.message)
        elif verdict.reason is Reason.FASTER and not self._capacity.allows(
            track.key,
            snapshot,
            track.goal.gamma_mbps,
            verdict.segment_ids,
            track.progress.index,
            track.progress.offset_m,
        ):  # a faster route through a full BS is no improvement (its own booking aside)
            self._diagnostics.increment("reroutes_refused_capacity")
        elif verdict.reason is not None:
            self._reroute(track, verdict, snapshot)

    def _reroute(self, track: _Track, verdict: Judgement, snapshot: RoutingSnapshot) -> None:
        """Sends the judged route (re-booked from the AV's position)."""
        track.replaced = (track.segment_ids, *track.replaced)[:MAX_REPLACED_ROUTES]
        track.segment_ids = verdict.segment_ids
        self._capacity.track(
            track.key,
            snapshot,
            track.goal.gamma_mbps,
            track.segment_ids,
            track.progress.index,
            track.progress.offset_m,
            rebook=True,
        )
        track.revision += 1
        track.remaining_s = verdict.remaining_s
        track.cell_map_revision = verdict.cell_map_revision
        self._diagnostics.increment(f"reroutes_{verdict.reason.name.lower()}")
        track.handle.publish_feedback(
            self._feedback(track, verdict.reason, verdict.message, verdict.saved_s)
        )

    def _expire(self) -> None:
        """Ends the canceled tracks and those whose AV sent no progress for too long (simulated
        time)."""
        now_s = self._capacity.now_s()
        for track in list(self._tracks.values()):
            if track.handle.is_cancel_requested:
                self._finish(track, TrackStatus.CANCELED, "canceled")
            elif now_s - track.progress_s > self.progress_timeout_s:
                self._finish(
                    track,
                    TrackStatus.PROGRESS_TIMEOUT,
                    f"no AvState of {track.key[0]} trip {track.key[1]} for "
                    f"{self.progress_timeout_s:g} s",
                )

    def _finish(self, track: _Track, status: int, message: str) -> None:
        with self._lock:
            if self._tracks.pop(track.key, None) is None:
                return
        if status == TrackStatus.ARRIVED:  # else it may still drive: booked to its planned
            self._capacity.release(track.key)  # arrival (+ booking_ttl_s)
        result = TrackRoute.Result(
            status=status,
            message=message,
            segment_ids=list(track.segment_ids),
            reroutes=track.revision,
        )
        self._end(track.handle, result)
