"""The fleet's route batch client: /ccav/get_routes (ccav_msgs/srv/GetRoutes).

Trips are asked for in one batch, routed by the router on one routing snapshot. A batch without
an answer within `route_timeout_s` is resent (the reply path may still be being discovered), at
most CALL_ATTEMPTS times, and given up on at once when the router has left the graph; the first
answer of any of its sends is taken (a send that was only slow, e.g. a capacity-aware batch
searched longer than the timeout, answers after its resend, which the client budget it spent
may defer). A
transient answer (no map yet, no answer: ccav_core.sim.route_retry) is asked again after the
policy's backoff, with every trip waiting then; a refused or malformed batch is final. Counted
on /diagnostics: route_request_retries, route_retries, route_retries_exhausted,
rejected_route_batch, error_request_failed (a request write that rmw refused: resent as a lost
one)."""

from __future__ import annotations

import math
from collections.abc import Callable

from rclpy.node import Node
from rclpy.task import Future

from ccav_core.routing.batch import InvalidBatch
from ccav_core.routing.facade import RouteResult, RouteStatus
from ccav_core.sim.route_retry import RouteRetryPolicy, is_transient
from ccav_core.trust.identities import FLEET_CLIENT
from ccav_msgs.srv import GetRoutes
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.qos import SERVICE_QOS
from ccav_ros.route_batch import columns_of_response, request_columns
from ccav_ros.security import Security
from ccav_ros.service_calls import CALL_ATTEMPTS
from ccav_sim.trip_plan import PlannedTrip

Answer = tuple[PlannedTrip, RouteResult | None]  # a trip and its final answer (None: none came)


class RouteRequests:
    """The batch in flight and the trips waiting to be asked again. ``client`` (the GetRoutes
    client) and ``wall_s`` (the wall clock [s]) are the seams a test replaces."""

    def __init__(
        self,
        node: Node,
        security: Security,
        diagnostics: DiagnosticCounters,
        retry_policy: RouteRetryPolicy,
        route_timeout_s: float,
        gamma_mbps: float,
        capacity_blind: bool,
        wall_s: Callable[[], float],
    ) -> None:
        self._security, self._diagnostics, self._logger = security, diagnostics, node.get_logger()
        self._retry_policy, self._route_timeout_s = retry_policy, route_timeout_s
        self._gamma_mbps, self._capacity_blind = gamma_mbps, capacity_blind
        self.client = node.create_client(GetRoutes, "get_routes", qos_profile=SERVICE_QOS)
        self._service_name = node.resolve_service_name("get_routes")
        self.wall_s = wall_s
        self._retries: dict[tuple[str, int], int] = {}  # trip -> transient answers retried
        self.retrying: list[PlannedTrip] = []  # asked again at the due time
        self._retry_due_wall_s = 0.0
        self._batch: tuple | None = None  # (trips, its sends' futures, last sent wall s, attempt)

    def router_ready(self) -> bool:
        return self.client.service_is_ready()

    @property
    def pending(self) -> bool:
        """A batch unanswered, or trips waiting to be asked again."""
        return self._batch is not None or bool(self.retrying)

    def due_retries(self) -> list[PlannedTrip]:
        """The trips to ask again, once their backoff has passed (taken: asked first, in one
        batch); else none."""
        if not self.retrying or self.wall_s() < self._retry_due_wall_s:
            return []
        due, self.retrying = self.retrying, []
        return due

    def retries_spent(self, trip: PlannedTrip) -> int:
        """The transient answers retried for a trip that is given up; forgotten."""
        return self._retries.pop(trip[:2], 0)

    def request(
        self, planned: list[PlannedTrip], attempt: int = 1, earlier: tuple[Future, ...] = ()
    ) -> None:
        """One /ccav/get_routes batch for these trips: all routed on one routing snapshot
        (``earlier``: the futures of its sends still unanswered, a resend's)."""
        _avs, trip_ids, algorithms, starts, goals = zip(*planned)
        requests = request_columns(
            starts,
            goals,
            [self._gamma_mbps] * len(planned),
            algorithms,
            seeds=trip_ids,
            capacity_blind=[self._capacity_blind] * len(planned),
        )
        request = self._security.sign_client_request(
            GetRoutes.Request(requests=requests, omit_paths=True),
            FLEET_CLIENT,
            self._service_name,
        )
        future = self._diagnostics.send("a route batch", lambda: self.client.call_async(request))
        if future is None:  # refused by rmw: resent at the next check, as an unanswered one
            self._batch = (planned, earlier, -math.inf, attempt)
            return
        self._batch = (planned, (*earlier, future), self.wall_s(), attempt)

    def collect(self) -> list[Answer]:
        """The final answers of the batch in flight, in its trips' order (none while it waits);
        resends a batch without an answer in time, gives up on it at once when the router has
        left the graph, and keeps the trips of transient answers to ask again (`_retry_later`)."""
        if self._batch is None:
            return []
        planned, futures, sent_s, attempt = self._batch
        router_up = self.router_ready()
        answered = next((f for f in futures if f.done()), None)  # whichever send answered
        if answered is None and router_up and self.wall_s() - sent_s <= self._route_timeout_s:
            return []
        if answered is None and router_up and attempt < CALL_ATTEMPTS:
            self._diagnostics.increment("route_request_retries")
            self.request(planned, attempt + 1, futures)
            return []
        for future in futures:
            if future is not answered:
                self.client.remove_pending_request(future)
        answer = None if answered is None else answered.result()
        self._batch = None
        responses, refused = self._responses(answer, len(planned))
        answers = []
        for trip, response in zip(planned, responses):
            if response is not None and response.status is RouteStatus.OK:
                self._retries.pop(trip[:2], None)
            elif not refused and self._retry_later(
                trip, None if response is None else response.status
            ):
                continue
            answers.append((trip, response))
        return answers

    def _responses(
        self, answer: GetRoutes.Response | None, count: int
    ) -> tuple[list[RouteResult | None], bool]:
        """Each trip's answer (None: none), and whether the batch was refused (final: the same
        batch would be refused again; a malformed answer is as final, unless its answers fit)."""
        refused = answer is not None and answer.status != GetRoutes.Response.STATUS_OK
        if refused:
            self._logger.error(f"route batch refused: {answer.message}")
        if answer is None or refused:
            return [None] * count, refused
        try:
            results = columns_of_response(answer.responses).results()
        except (InvalidBatch, ValueError) as error:
            self._diagnostics.increment("rejected_route_batch")
            self._logger.error(f"malformed route batch answer: {error}")
            return [None] * count, True
        if len(results) != count:
            self._diagnostics.increment("rejected_route_batch")
            self._logger.error(f"{len(results)} answers to {count} trips")
            return [None] * count, True
        return results, False

    def _retry_later(self, trip: PlannedTrip, status: RouteStatus | None) -> bool:
        """A transient answer within the trip's retry bound: the trip is asked again after the
        policy's backoff (with every trip waiting then); whether it will be."""
        key = trip[:2]
        done = self._retries.get(key, 0)
        delay_s = self._retry_policy.next_delay_s(status, done)
        if delay_s is None:
            if is_transient(status):
                self._diagnostics.increment("route_retries_exhausted")
            return False
        self._retries[key] = done + 1
        self.retrying.append(trip)
        self._retry_due_wall_s = max(self._retry_due_wall_s, self.wall_s() + delay_s)
        self._diagnostics.increment("route_retries")
        return True
