"""An action server whose goal requests are answered senders in turn, not first come, first
served.

rclpy's ActionServer takes one goal request per executor turn in arrival order, so a flood of
goals (338 unsigned TrackRoute goals/s) puts a legitimate AV's goal behind every goal the flood
sent before it, and under load behind more than its client waits for
(scripts/bench_track_flood.py). Here, whenever goal requests are waiting, the server takes them
all (at most 1 + DRAIN_MAX a turn) and names each one's sender with ``sender_of``
(authenticated: None for a refused goal, which ``sender_of`` counts and logs). Authentic goals
are queued per sender (ccav_core.routing.fair_queue) and each turn hands rclpy the next one in
turn, which goes through the goal callback as before; a goal beyond its sender's queue bound is
dropped unanswered, counted (``dropped_queue_full_<action>``) and logged. Refused goals wait in
one short queue (REFUSED_QUEUED) and each turn answers at most REFUSED_PER_TURN of them with a
rejection (no executor task, no goal callback); a refused goal beyond that queue is dropped
unanswered and counted (``dropped_refused_<action>``), so a flood costs the server one take and
one check per goal, not a response, and its client's own timeout applies. Cancel and result
requests are rclpy's, unchanged.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Callable, Hashable

from rclpy.action import ActionServer
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.node import Node

from ccav_core.routing.fair_queue import FairQueue
from ccav_ros.diagnostics import DiagnosticCounters

DRAIN_MAX = 1_000  # goal requests taken per turn beyond the first
REFUSED_QUEUED = 64  # refused goals waiting for their rejection
REFUSED_PER_TURN = 8  # refused goals answered in a turn
LOG_THROTTLE_S = 5.0


class FairActionServer(ActionServer):
    """rclpy's ActionServer with goals queued per ``sender_of(goal)`` (see the module
    docstring), at most ``max_queued`` per sender; every other argument is ActionServer's."""

    def __init__(
        self,
        node: Node,
        action_type,
        action_name: str,
        *,
        sender_of: Callable[[object], Hashable | None],
        max_queued: int,
        diagnostics: DiagnosticCounters,
        **server_arguments: object,
    ) -> None:
        self._sender_of, self._diagnostics = sender_of, diagnostics
        self._fair_logger = node.get_logger()
        self._goals: FairQueue[tuple[object, object]] = FairQueue(max_queued)
        self._refused: deque[object] = deque()  # request headers
        self._goals_lock = threading.Lock()
        self._label = action_name.strip("/").replace("/", "_")
        super().__init__(node, action_type, action_name, **server_arguments)
        self._more = node.create_guard_condition(  # wakes the executor while goals wait
            lambda: None, callback_group=ReentrantCallbackGroup()
        )

    def queued_goals(self) -> int:
        """Goal requests taken and not yet answered."""
        return len(self._goals) + len(self._refused)

    # Waitable API: goal requests go through the fair queue; the rest is rclpy's.
    def is_ready(self, wait_set) -> bool:
        ready = super().is_ready(wait_set)
        return ready or self.queued_goals() > 0

    def take_data(self) -> dict:
        with self._goals_lock:
            if self._is_goal_request_ready:
                self._take_goal_requests()
                self._is_goal_request_ready = False  # rclpy's take below must not take one
            for _ in range(min(REFUSED_PER_TURN, len(self._refused))):
                self._reject(self._refused.popleft())
            popped = self._goals.pop()
            more = self.queued_goals() > 0
        goal = None if popped is None else popped[1]
        data = super().take_data()
        if goal is not None:
            data["goal"] = goal
        if more:
            self._more.trigger()
        return data

    def _take_goal_requests(self) -> None:
        """Queue the goal requests waiting (at most 1 + DRAIN_MAX) by their sender."""
        request_type = self._action_type.Impl.SendGoalService.Request
        for _ in range(1 + DRAIN_MAX):
            with self._lock:
                header, request = self._handle.take_goal_request(request_type)
            if header is None or request is None:
                return
            sender = self._sender_of(request.goal)
            if sender is None:
                if len(self._refused) < REFUSED_QUEUED:
                    self._refused.append(header)
                else:
                    self._diagnostics.increment(f"dropped_refused_{self._label}")
            elif not self._goals.push(sender, (header, request)):
                self._diagnostics.increment(f"dropped_queue_full_{self._label}")
                self._fair_logger.warn(
                    f"dropped a {self._label} goal: {self._goals.queued(sender)} goals of its "
                    "sender already queued (max_queued_goals)",
                    throttle_duration_sec=LOG_THROTTLE_S,
                )

    def _reject(self, header) -> None:
        response = self._action_type.Impl.SendGoalService.Response(accepted=False)
        try:
            with self._lock:
                self._handle.send_goal_response(header, response)
        except Exception as error:  # the sender may have gone away: its goal stays refused
            self._fair_logger.warn(
                f"could not send a goal rejection: {type(error).__name__}: {error}",
                throttle_duration_sec=LOG_THROTTLE_S,
            )
