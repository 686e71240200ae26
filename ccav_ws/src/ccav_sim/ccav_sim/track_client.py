"""The fleet's TrackRoute client: the router tracks each CC trip's route over /ccav/track_route
(ccav_msgs/action/TrackRoute).

A CC trip's goal names the batch answer it drives and the keyring AV it reports as (signed with
that AV's key when security is on); a tracked AV's progress goes out on /ccav/track_progress on
entering each RS and at arrival only. A re-route (action feedback) is driven from the AV's
current RS, or, when the AV has left that RS, counted too late and not driven: the AV keeps its
route and reports progress on it, from which the router re-judges the track (a new re-route
then starts where the AV is). Counted
on /diagnostics: tracked_trips, reroutes_taken, reroutes_too_late, track_result_<status>, and
error_request_failed for a goal, result request or cancel that rmw refused (the trip drives
untracked, the track's result goes uncounted, the router ends the track once progress stops).
A goal with no response within ``answer_timeout_s`` (lost under a flood of other goals, or the
router restarting) is signed and sent again after the route retries' backoff
(``ccav_core.sim.route_retry``), counted as track_goals_resent; the first send accepted is
tracked, a later acceptance cancelled (a send that was only slow may be accepted after its
resend, which the router then refuses as already tracked); after the last retry the trip drives
untracked (track_goals_unanswered)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from builtin_interfaces.msg import Time
from rclpy.action import ActionClient
from rclpy.node import Node

from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.registry import ALGORITHMS as ROUTING_ALGORITHMS
from ccav_core.routing.tracking import track_status_name
from ccav_core.sim.fleet import TripRecord
from ccav_core.sim.route_retry import RouteRetryPolicy
from ccav_msgs.action import TrackRoute
from ccav_msgs.msg import AvState
from ccav_ros.conversions import MAP_FRAME
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.qos import ACTION_CLIENT_QOS, STREAM_QOS
from ccav_ros.security import Security

Reroute = Callable[[str, list[int], int], bool]  # (AV, route from its RS, reason): driven?
Stamp = Callable[[], Time]  # the simulated clock now


@dataclass
class UnansweredGoal:
    """A goal not yet accepted: its message, how often it was sent again, its sends not yet
    answered, when it was last sent and when it is due again once that timed out (wall s)."""

    message: TrackRoute.Goal
    retries: int = 0
    outstanding: int = 0
    sent_wall_s: float = 0.0
    resend_wall_s: float | None = None


class TrackClient:
    """The tracked AVs: their goals, handles and last announced RS. ``client`` (the action
    client) and ``wall_s`` (the wall clock [s]) are the seams a test replaces."""

    def __init__(
        self,
        node: Node,
        security: Security,
        diagnostics: DiagnosticCounters,
        network: RoadNetwork,
        gamma_mbps: float,
        enabled: bool,
        credential: Callable[[str], str],
        reroute: Reroute,
        stamp: Stamp,
        retry_policy: RouteRetryPolicy,
        answer_timeout_s: float,
        wall_s: Callable[[], float],
    ) -> None:
        self._security, self._diagnostics, self._logger = security, diagnostics, node.get_logger()
        self._network, self._gamma_mbps, self._enabled = network, gamma_mbps, enabled
        self._credential, self._reroute, self._stamp = credential, reroute, stamp
        self._retry_policy, self._answer_timeout_s, self.wall_s = (
            retry_policy,
            answer_timeout_s,
            wall_s,
        )
        self._unanswered: dict[str, UnansweredGoal] = {}  # av_id -> its goal awaiting a response
        self._progress = node.create_publisher(AvState, "track_progress", STREAM_QOS)
        self._progress_segment: dict[str, int] = {}  # tracked AV -> RS last announced
        self.client = ActionClient(node, TrackRoute, "track_route", **ACTION_CLIENT_QOS)
        self._tracked: dict[str, object] = {}  # av_id -> its goal handle once accepted
        self._ever_tracked: set[str] = set()  # trips whose goal was sent (TripResult.tracked)

    def ever_tracked(self, av_id: str) -> bool:
        """Whether the trip's goal was sent (TripResult.tracked)."""
        return av_id in self._ever_tracked

    def track(
        self, av_id: str, trip_id: int, algorithm: str, start: int, goal: int, segment_ids
    ) -> None:
        """Has the router track a CC trip's route (the batch answer it drives); its progress:
        our AvStates."""
        if not (
            self._enabled and ROUTING_ALGORITHMS[algorithm].is_cc and self.client.server_is_ready()
        ):
            return
        goal_message = TrackRoute.Goal(
            start_intersection=start,
            goal_intersection=goal,
            gamma_mbps=self._gamma_mbps,
            algorithm=algorithm,
            av_id=self._credential(av_id),  # with security on, the router binds it to the key
            trip_id=trip_id,
            segment_ids=segment_ids,
        )
        self._tracked[av_id] = None
        self._ever_tracked.add(av_id)
        self._unanswered[av_id] = UnansweredGoal(goal_message)
        if self._send(av_id, self._unanswered[av_id]):
            self._diagnostics.increment("tracked_trips")

    def _send(self, av_id: str, goal: UnansweredGoal) -> bool:
        """Sign and send a goal (each send its own sequence number); False if rmw refused it
        (with no earlier send outstanding the trip then drives untracked)."""
        self._security.sign_av_message(goal.message, goal.message.av_id)
        sent = self._diagnostics.send(
            f"{av_id}'s TrackRoute goal",
            lambda: self.client.send_goal_async(
                goal.message,
                feedback_callback=lambda m, av=av_id: self._on_reroute(av, m.feedback),
            ),
        )
        goal.sent_wall_s, goal.resend_wall_s = self.wall_s(), None
        if sent is None:
            if not goal.outstanding:
                self._tracked.pop(av_id, None)
                self._unanswered.pop(av_id, None)
            return False
        goal.outstanding += 1
        sent.add_done_callback(lambda future, av=av_id: self._on_answered(av, future, goal))
        return True

    def resend_unanswered(self) -> None:
        """Send again the goals unanswered for ``answer_timeout_s``, each after the retry
        policy's delay; give up on those whose retries are spent (they drive untracked)."""
        now_s = self.wall_s()
        for av_id, goal in list(self._unanswered.items()):
            if goal.resend_wall_s is None:
                if now_s - goal.sent_wall_s <= self._answer_timeout_s:
                    continue
                delay_s = self._retry_policy.next_delay_s(None, goal.retries)
                if delay_s is None:
                    del self._unanswered[av_id]
                    self._tracked.pop(av_id, None)
                    self._diagnostics.increment("track_goals_unanswered")
                    self._logger.warn(
                        f"{av_id}: no response to its TrackRoute goal after {goal.retries} "
                        "retries; the trip drives untracked"
                    )
                    continue
                goal.resend_wall_s = now_s + delay_s
            if now_s >= goal.resend_wall_s:
                goal.retries += 1
                self._diagnostics.increment("track_goals_resent")
                self._send(av_id, goal)

    def _on_answered(self, av_id: str, future, goal: UnansweredGoal) -> None:
        """A send's response: the first acceptance is tracked, any later one cancelled (the
        router refuses a send whose goal it already tracks); the trip drives untracked once
        every send was refused."""
        handle = future.result()
        goal.outstanding -= 1
        accepted = handle is not None and handle.accepted
        waiting = self._unanswered.get(av_id) is goal and av_id in self._tracked
        if not accepted:
            if waiting and not goal.outstanding:
                del self._unanswered[av_id]
                self._tracked.pop(av_id, None)
            return
        if not waiting:  # a duplicate, given up on, or the trip ended meanwhile
            self._cancel(av_id, handle)
            return
        del self._unanswered[av_id]
        self._tracked[av_id] = handle
        result = self._diagnostics.send(
            f"{av_id}'s TrackRoute result request", handle.get_result_async
        )
        if result is not None:  # else the track goes on, its result uncounted
            result.add_done_callback(
                lambda result: self._diagnostics.increment(
                    f"track_result_{track_status_name(result.result().result.status).lower()}"
                )
            )

    def _cancel(self, av_id: str, handle) -> None:
        """Cancel a track (refused by rmw: the router ends it once the AV's progress stops)."""
        self._diagnostics.send(f"{av_id}'s TrackRoute cancel", handle.cancel_goal_async)

    def _on_reroute(self, av_id: str, feedback: TrackRoute.Feedback) -> None:
        """Drives a re-route: the rest of the trip from the AV's current RS (feedback's first)."""
        if feedback.reason == TrackRoute.Feedback.REASON_INITIAL:
            return
        if self._reroute(av_id, list(feedback.segment_ids), feedback.reason):
            self._diagnostics.increment("reroutes_taken")
            self._logger.info(f"{av_id}: re-routed ({feedback.message})")
            return
        self._diagnostics.increment("reroutes_too_late")  # the AV has left that RS: drives on

    def driving(self, state: AvState) -> None:
        """A tracked AV's state (as published on /ccav/av_states): its progress on entering an
        RS."""
        if state.av_id in self._tracked and self._progress_segment.get(state.av_id) != (
            state.segment_id
        ):
            self._progress_segment[state.av_id] = state.segment_id
            self._publish_progress(state)

    def arrived(self, record: TripRecord) -> None:
        """A tracked trip's last progress: at the end of its last RS, so the router sees it arrive."""
        self._progress_segment.pop(record.av_id, None)
        self._unanswered.pop(record.av_id, None)
        if self._tracked.pop(record.av_id, False) is False or not record.segment_ids:
            return
        last = record.segment_ids[-1]
        state = AvState(
            av_id=record.av_id,
            trip_id=record.trip_id,
            segment_id=last,
            offset_m=float(self._network.segment_length_m[last]),
            serving_bs_id=-1,
        )
        state.header.stamp = self._stamp()
        state.header.frame_id = MAP_FRAME
        state.pose.position.x, state.pose.position.y = self._network.point_at(
            last, state.offset_m
        ).tolist()
        self._publish_progress(state)

    def _publish_progress(self, state: AvState) -> None:
        """A tracked AV's progress under the identity and key its TrackRoute goal named."""
        state.av_id = self._credential(state.av_id)
        self._diagnostics.publish_on(
            self._progress, self._security.sign_av_message(state, state.av_id)
        )
