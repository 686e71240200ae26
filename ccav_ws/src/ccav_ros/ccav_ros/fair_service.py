"""A service that answers its callers in turn, not first come, first served.

rclpy's service takes one request per executor turn in arrival order, so a caller keeping
hundreds of calls in flight puts every other caller's call behind all of its own (a 500-in-flight
flood of GetRoute raised a legitimate client's median response from 12 ms to 1.5 s:
scripts/bench_route_flood.py). A fair service is kept out of the executor's wait set
(raw_take.TakenGroup); a waitable of the node, in its own mutually exclusive callback group,
answers up to SERVE_PER_TURN calls a turn, one client at a time in turn: before each answer it
takes the requests waiting (at most 1 + DRAIN_MAX), names each one's client with ``client_of``
(authenticated: an unsigned or forged request is the refused callers', None) and queues it per
client (ccav_core.routing.fair_queue), so a caller's call waits for one call of each other
caller, not for a flood's; while calls remain it wakes itself again through a guard condition,
so that the node's other callbacks run between its turns.
A call beyond its client's queue bound is dropped unanswered, counted
(``dropped_queue_full_<service>``) and logged: its caller's own timeout then applies, and its
flood costs the router no answer. rcl still publishes service introspection for every request
taken and response sent.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from rclpy.qos import QoSProfile

from ccav_core.routing.fair_queue import FairQueue
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.raw_take import TakenGroup, TakenReady
from ccav_ros.runtime import stopping

DRAIN_MAX = 1_000  # requests taken per turn beyond the first
SERVE_PER_TURN = 32  # calls answered per executor turn before others run
LOG_THROTTLE_S = 5.0

Handler = Callable[[object, object, Hashable], object]  # (request, response, client) -> response


class FairService:
    """``srv_type`` served on ``name`` by ``handler(request, response, client)``, callers in
    turn by ``client_of(request)`` (see the module docstring); at most ``max_queued`` calls
    queued per client. ``handler`` answers every call itself (a status, never an exception);
    one that raises anyway is logged and counted (``errors_<service>``), its call unanswered."""

    def __init__(
        self,
        node: Node,
        srv_type,
        name: str,
        handler: Handler,
        client_of: Callable[[object], Hashable],
        qos: QoSProfile,
        max_queued: int,
        diagnostics: DiagnosticCounters,
    ) -> None:
        self._srv_type, self._handler, self._client_of = srv_type, handler, client_of
        self._diagnostics, self._logger = diagnostics, node.get_logger()
        self.service = node.create_service(
            srv_type, name, self._never_called, qos_profile=qos, callback_group=TakenGroup()
        )
        self._label = self.service.srv_name.strip("/").replace("/", "_")
        self._queue: FairQueue[tuple[object, object]] = FairQueue(max_queued)
        group = MutuallyExclusiveCallbackGroup()
        self._more = node.create_guard_condition(self._serve, callback_group=group)
        node.add_waitable(TakenReady(self.service, self._serve, group))

    @staticmethod
    def _never_called(request, response):  # the executor never takes this service's requests
        raise AssertionError("a fair service's requests are taken by its waitable")

    def _take(self, limit: int) -> None:
        """Queue the requests waiting, up to ``limit``."""
        for _ in range(limit):
            with self.service.handle:
                request, header = self.service.handle.service_take_request(self._srv_type.Request)
            if header is None:
                return
            client = self._client_of(request)
            if not self._queue.push(client, (request, header)):
                self._diagnostics.increment(f"dropped_queue_full_{self._label}")
                self._logger.warn(
                    f"dropped a {self.service.srv_name} call: {self._queue.queued(client)} "
                    f"calls of its client already queued (max_queued_calls)",
                    throttle_duration_sec=LOG_THROTTLE_S,
                )

    def _serve(self) -> None:
        """Answer up to SERVE_PER_TURN queued calls in turn, taking the requests that arrived
        before each (so a newly arrived caller's call waits one round, not a turn); wake again
        while calls remain."""
        for _ in range(SERVE_PER_TURN):
            self._take(1 + DRAIN_MAX)
            queued = self._queue.pop()
            if queued is None:
                return
            client, (request, header) = queued
            try:
                response = self._handler(request, self._srv_type.Response(), client)
            except Exception as error:  # never let one call take the node down
                self._diagnostics.increment(f"errors_{self._label}")
                self._logger.error(
                    f"{self.service.srv_name} call failed unanswered: "
                    f"{type(error).__name__}: {error}",
                    throttle_duration_sec=LOG_THROTTLE_S,
                )
                continue
            self.service.send_response(response, header)
            if stopping():
                return
        if len(self._queue):
            self._more.trigger()
