"""The router's route service: /ccav/get_route (ccav_msgs/srv/GetRoute) and the fleet's batches
on /ccav/get_routes (ccav_msgs/srv/GetRoutes), answered by ccav_core.routing.facade.

Each request is answered on one state (the node's routing snapshot and snap area, read once),
a batch on one snapshot for all its requests. Bad requests get a status code and a message,
never an exception: each request is validated first (ccav_core.trust.validation: an algorithm
name of at most 64 bytes, never echoed; finite positions inside the map's bounding box plus the
snap tolerance; the enumeration bound capped at the router's `max_top_layer_paths`, which may
change at run time); refusals are counted by reason on /diagnostics. Who may ask and how much
routing each client may take: ccav_router.clients; callers are answered in turn, not first
come, first served (ccav_ros.fair_service: one client's calls in flight do not queue another's
behind them); capacity-aware answers: ccav_router.capacity. Service introspection publishes every call on
/ccav/get_route/_service_event and /ccav/get_routes/_service_event (recorded); the last single
route is published on /ccav/route (nav_msgs/Path).
"""

from __future__ import annotations

import contextlib
import math
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import NamedTuple

import numpy as np
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from rclpy.node import Node
from rclpy.service_introspection import ServiceIntrospectionState

from ccav_core.kernels import interpreted
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.batch import (
    InvalidBatch,
    RouteColumns,
    SegmentShapes,
    batch_size,
    columns_of,
    merged,
    offsets_of,
)
from ccav_core.routing.facade import RouteResult, RouteStatus, RoutingSnapshot, route, route_many
from ccav_core.routing.registry import DEFAULT_ALGORITHM
from ccav_core.trust.validation import InvalidInput, MapBounds, bounded_name
from ccav_msgs.srv import GetRoute, GetRoutes
from ccav_ros.conversions import MAP_FRAME, point, route_status_name
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.fair_service import FairService
from ccav_ros.parameters import declare
from ccav_ros.qos import BATCH_SERVICE_QOS, MAP_QOS, SERVICE_QOS, STREAM_QOS
from ccav_ros.route_batch import (
    REQUIRED_REQUEST_COLUMNS,
    as_field,
    request_sizes,
    response_columns,
    stretch_messages,
    view,
)
from ccav_router.capacity import RouterCapacity
from ccav_router.clients import RouteClients

NONE = GetRoute.Request.NONE


class Snap(NamedTuple):
    """Where a request's position may lie: within ``tolerance_m`` of an RI, inside ``bounds``
    (the network's bounding box grown by that tolerance)."""

    tolerance_m: float
    bounds: MapBounds

    @classmethod
    def of(cls, network: RoadNetwork, tolerance_m: float) -> Snap:
        return cls(tolerance_m, MapBounds.of(network, tolerance_m))


RoutingState = Callable[[], tuple[RoutingSnapshot, Snap]]  # the node's current state, one read
BatchRefusal = tuple[int, str | None, object]  # status, counted reason (None: not counted), error


def route_path(shapes: SegmentShapes, result: RouteResult, stamp) -> Path:
    """nav_msgs/Path along the route's segment polylines (map frame)."""
    path = Path()
    path.header.frame_id = MAP_FRAME
    path.header.stamp = stamp
    for xy in shapes.polylines(columns_of([result]))[0]:
        pose = PoseStamped()
        pose.header = path.header
        pose.pose.position = point(xy)
        pose.pose.orientation.w = 1.0
        path.poses.append(pose)
    return path


def endpoints(network: RoadNetwork, intersections, x_m, y_m, snap: Snap) -> list[int | None]:
    """RI ids; a NONE id takes the RI nearest its position (None: off the network)."""
    ids = np.array(intersections, dtype=np.int64)
    by_position = ids == NONE
    if by_position.any():
        xy = np.zeros((len(ids), 2))  # an empty column: GetRoute's default, 0
        for axis, values in enumerate((x_m, y_m)):
            if len(values):
                xy[:, axis] = values
        xy = xy[by_position]
        nearest = network.nearest_intersection(xy, snap.tolerance_m)
        ids[by_position] = np.where(snap.bounds.contains(xy[:, 0], xy[:, 1]), nearest, -1)
    off = by_position & (ids < 0)
    return [None if o else i for i, o in zip(ids.tolist(), off.tolist())]


def _finite(value: float) -> float:
    return value if math.isfinite(value) else 0.0


def _column(columns, name: str, default, count: int) -> list:
    """A RouteRequests column as a list (an empty optional column: ``default`` for all)."""
    values = getattr(columns, name)
    return values.tolist() if len(values) else [default] * count


class RouteService:
    """GetRoute and GetRoutes of one router; uses the node only for its entities, logger, clock."""

    def __init__(
        self,
        node: Node,
        network: RoadNetwork,
        state: RoutingState,
        diagnostics: DiagnosticCounters,
        clients: RouteClients,
        capacity: RouterCapacity,
        kernels_loaded: threading.Event,
    ) -> None:
        self._network, self._state, self._diagnostics = network, state, diagnostics
        self._kernels_loaded = kernels_loaded  # until set, single routes run the kernels as Python
        self._clients, self._capacity = clients, capacity
        self._logger, self._clock = node.get_logger(), node.get_clock()
        self.max_top_layer_paths = declare(
            node,
            "max_top_layer_paths",
            on_change=lambda value: setattr(self, "max_top_layer_paths", value),
        )
        self.max_batch_routes = declare(node, "max_batch_routes")
        self.max_batch_work_s = declare(node, "max_batch_work_s")
        self._shapes = SegmentShapes.of(network)  # route polylines
        self._route_publisher = node.create_publisher(Path, "route", MAP_QOS)
        # what a route client's signature covers (its service's full name)
        self._route_service_name = node.resolve_service_name("get_route")
        self._batch_service_name = node.resolve_service_name("get_routes")
        max_queued_calls = declare(node, "max_queued_calls")
        for kind, name, handler, client_of, qos in (
            (GetRoute, "get_route", self.on_get_route, self.route_client, SERVICE_QOS),
            (GetRoutes, "get_routes", self.on_get_routes, self.batch_client, BATCH_SERVICE_QOS),
        ):
            served = FairService(  # callers in turn, each call authenticated once
                node, kind, name, handler, client_of, qos, max_queued_calls, diagnostics
            )
            served.service.configure_introspection(  # recorded
                node.get_clock(), STREAM_QOS, ServiceIntrospectionState.CONTENTS
            )

    def route_client(self, request: GetRoute.Request) -> str | None:
        """Whose budget a GetRoute request is served from (None: refused; ccav_router.clients)."""
        return self._clients.client_of(request, self._route_service_name)

    def batch_client(self, request: GetRoutes.Request) -> str | None:
        """Whose budget a GetRoutes batch is served from (None: refused)."""
        return self._clients.client_of(request, self._batch_service_name)

    # ------------------------------------------------------------------ one route
    def on_get_route(
        self, request: GetRoute.Request, response: GetRoute.Response, client: str | None
    ) -> GetRoute.Response:
        """The answer to one GetRoute from ``client`` (route_client's, None: refused)."""
        snapshot, snap = self._state()  # one consistent state for the whole query
        start, goal = (
            endpoints(self._network, [r_id], [p.x], [p.y], snap)[0]
            for r_id, p in (
                (request.start_intersection, request.start_position),
                (request.goal_intersection, request.goal_position),
            )
        )
        result, served = self._served(request, client, snapshot, snap, start, goal)
        if self._capacity.active and served:
            (result,) = self._capacity.admit(
                snapshot, [result], [start], [goal], [request.capacity_blind]
            )
        self._diagnostics.increment(f"requests_{result.status.name.lower()}")
        self._fill(response, result, publish=True, with_path=True)
        return response

    def _served(
        self,
        request: GetRoute.Request,
        client: str | None,
        snapshot: RoutingSnapshot,
        snap: Snap,
        start: int | None,
        goal: int | None,
    ) -> tuple[RouteResult, bool]:
        """The request's answer, and whether it was routed (not refused, not deferred)."""
        if client is None:
            return RouteResult(
                RouteStatus.UNAUTHENTICATED, self._clients.refusal(), DEFAULT_ALGORITHM
            ), False
        if self._clients.available_s(client) <= 0:
            self._clients.deferred(1)
            return RouteResult(
                RouteStatus.DEFERRED,
                "not routed: this client's routing budget (client_work_rate, "
                f"client_work_burst_s) is spent; send it again in "
                f"{self._clients.wait_s(client):.1f} s",
                DEFAULT_ALGORITHM,
            ), False
        result = self._route(
            snapshot,
            snap,
            start,
            goal,
            request.gamma_mbps,
            request.algorithm,
            request.allow_gamma_relaxation,
            request.seed,
            request.max_top_layer_paths,
            request.best_effort,
            request.pareto_routes,
        )
        self._clients.spend(client, result.planning_time_s)
        return result, True

    def _route(
        self,
        snapshot: RoutingSnapshot,
        snap: Snap,
        start: int | None,
        goal: int | None,
        gamma_mbps: float,
        algorithm: str,
        allow_gamma_relaxation: bool,
        seed: int,
        max_top_layer_paths: int,
        best_effort: bool = False,
        pareto_routes: int = 0,
    ) -> RouteResult:
        """One request's answer on ``snapshot`` (start / goal None: a position off the network);
        bad input is a status and a message, never an exception."""
        started = time.perf_counter()
        try:
            name = bounded_name(algorithm, "algorithm")
            if start is not None and goal is not None:
                loaded = self._kernels_loaded.is_set()
                with contextlib.nullcontext() if loaded else interpreted():
                    return route(  # its planning_time_s counts from ``started``
                        snapshot,
                        start,
                        goal,
                        gamma_mbps,
                        name,
                        allow_gamma_relaxation,
                        seed,
                        self._top_layer_bound(max_top_layer_paths),
                        started,
                        best_effort,
                        pareto_routes,
                    )
            result = RouteResult(
                RouteStatus.OFF_NETWORK,
                f"{'start' if start is None else 'goal'} position is not finite or farther "
                f"than {snap.tolerance_m:g} m from every intersection",
                name or DEFAULT_ALGORITHM,
                esm_revision=snapshot.esm_revision,
            )
        except InvalidInput as error:  # the string is neither echoed nor logged
            self._diagnostics.increment(f"rejected_{error.reason}")
            self._logger.warn(f"refused a route request: {error}", throttle_duration_sec=5.0)
            result = RouteResult(RouteStatus.UNKNOWN_ALGORITHM, str(error), "")
        except Exception as error:  # never let a request take the node down
            self._logger.error(
                f"route request failed: {type(error).__name__}: {error}", throttle_duration_sec=5.0
            )
            result = RouteResult(
                RouteStatus.INTERNAL_ERROR,
                f"internal error: {type(error).__name__}",
                DEFAULT_ALGORITHM,
            )
        return replace(result, planning_time_s=time.perf_counter() - started)

    def _top_layer_bound(self, requested: int) -> int:
        """two_layer_paper's Step 1 bound: the request's, at most the node's (0: the node's)."""
        return min(requested or self.max_top_layer_paths, self.max_top_layer_paths)

    def _fill(self, response, result: RouteResult, publish: bool, with_path: bool) -> None:
        response.status = result.status.value
        response.message = result.message
        response.algorithm = result.algorithm
        response.gamma_used_mbps = _finite(result.gamma_used_mbps)
        response.top_layer_paths = result.top_layer_paths
        response.enumeration_truncated = result.enumeration_truncated
        response.cell_map_revision = result.cell_map_revision
        response.esm_revision = result.esm_revision
        response.planning_time_s = result.planning_time_s
        front = columns_of(result.pareto_front)  # always decodable, also when empty
        response.pareto_front = response_columns(
            front, self._shapes.polylines(front) if with_path else None
        )
        if result.status not in (RouteStatus.OK, RouteStatus.BEST_EFFORT):
            return
        response.intersection_ids = list(result.intersection_ids)
        response.segment_ids = list(result.segment_ids)
        response.trip_duration_s = result.trip_duration_s
        response.length_m = result.length_m
        response.covered_fraction = result.covered_fraction
        response.cell_sequence = list(result.cell_sequence)
        response.bs_sequence = list(result.bs_sequence)
        response.uncovered_s = result.uncovered_s
        response.departure_delay_s = result.departure_delay_s
        response.uncovered_stretches = stretch_messages(result.uncovered_stretches)
        if with_path:
            response.path = route_path(self._shapes, result, self._clock.now().to_msg())
        if publish:
            self._diagnostics.publish_on(self._route_publisher, response.path)

    # ------------------------------------------------------------------ batches
    def on_get_routes(
        self, request: GetRoutes.Request, response: GetRoutes.Response, client: str | None
    ) -> GetRoutes.Response:
        """The answers to one GetRoutes batch from ``client`` (batch_client's, None: refused)."""
        started = time.perf_counter()
        snapshot, snap = self._state()  # one snapshot for the whole batch
        count, refusal = self._batch_refusal(request.requests, client)
        if refusal is not None:
            self._refuse_batch(response, *refusal)
        else:
            self._answer_batch(response, request, client, count, snapshot, snap, started)
        response.esm_revision = snapshot.esm_revision
        response.planning_time_s = time.perf_counter() - started
        return response

    def _batch_refusal(self, columns, client: str | None) -> tuple[int, BatchRefusal | None]:
        """The batch's size, and why it is refused as a whole (None: it is answered)."""
        refusal: BatchRefusal | None = None
        try:
            count = batch_size(request_sizes(columns), REQUIRED_REQUEST_COLUMNS)
        except InvalidBatch as error:
            count, refusal = 0, (GetRoutes.Response.STATUS_INVALID_BATCH, "invalid_batch", error)
        if client is None:  # counted as rejected_client_<reason>
            refusal = (GetRoutes.Response.STATUS_UNAUTHENTICATED, None, self._clients.refusal())
        elif count > self.max_batch_routes:
            error = (
                f"{count} requests in one batch; at most max_batch_routes = {self.max_batch_routes}"
            )
            refusal = (GetRoutes.Response.STATUS_BATCH_TOO_LARGE, "batch_too_large", error)
        return count, refusal

    def _refuse_batch(
        self, response: GetRoutes.Response, status: int, reason: str | None, error
    ) -> None:
        response.status = status
        response.message = f"{error}: none answered"
        if reason:
            self._diagnostics.increment(f"rejected_{reason}")
            self._logger.warn(response.message, throttle_duration_sec=5.0)

    def _answer_batch(
        self,
        response: GetRoutes.Response,
        request: GetRoutes.Request,
        client: str,
        count: int,
        snapshot: RoutingSnapshot,
        snap: Snap,
        started: float,
    ) -> None:
        available_s = self._clients.available_s(client)
        work_bound_s = min(self.max_batch_work_s, available_s) if available_s > 0 else None
        table, fronts = self._route_batch(
            request.requests, count, snapshot, snap, started, work_bound_s
        )
        self._clients.spend(client, time.perf_counter() - started)
        for status, n in zip(*np.unique(table.status, return_counts=True)):
            name = route_status_name(int(status)).lower()
            self._diagnostics.increment(f"requests_{name}", int(n))
        paths = None if request.omit_paths else self._shapes.polylines(table)
        response.responses = response_columns(table, paths)
        front = columns_of([r for routes in fronts for r in routes])
        paths = None if request.omit_paths else self._shapes.polylines(front)
        response.pareto_fronts = response_columns(front, paths)
        response.pareto_fronts_offsets = as_field(offsets_of(list(map(len, fronts))), np.uint32)
        response.status = GetRoutes.Response.STATUS_OK
        deferred = int(np.count_nonzero(table.status == RouteStatus.DEFERRED))
        response.message = f"{count} requests answered" + (
            f", {deferred} of them deferred (max_batch_work_s or this client's routing "
            f"budget): send those again"
            if deferred
            else ""
        )
        self._diagnostics.increment("batches_ok")

    def _route_batch(
        self,
        columns,
        count: int,
        snapshot: RoutingSnapshot,
        snap: Snap,
        started_s: float,
        work_bound_s: float | None,
    ) -> tuple[RouteColumns, list[tuple[RouteResult, ...]]]:
        """The answers to ``count`` requests given as RouteRequests columns, in order (an empty
        optional column: GetRoute's default for every request), and each request's Pareto
        front; the two-layer ones' planning times count from ``started_s``, the batch's
        arrival. Requests left once ``work_bound_s`` of routing is spent are deferred (at least
        one is routed), every one when it is None (the client's budget is spent)."""
        starts, goals, rows = self._batch_rows(columns, count, snap)
        plain, many = self._route_plain(snapshot, rows, started_s, work_bound_s)
        rest = sorted(set(range(count)) - set(plain))
        answers = self._route_each(snapshot, snap, rows, rest, started_s, work_bound_s)
        fronts: list[tuple[RouteResult, ...]] = [()] * count
        for i, answer in zip(rest, answers):
            fronts[i] = answer.pareto_front
        table = merged([(plain, many), (rest, columns_of(answers))], count)
        if not self._capacity.active:
            return table, fronts
        admitted = self._capacity.admit(
            snapshot,
            table.results(),
            starts,
            goals,
            list(columns.capacity_blind) or [False] * count,
        )
        return columns_of(admitted), fronts

    def _batch_rows(
        self, columns, count: int, snap: Snap
    ) -> tuple[list[int | None], list[int | None], list[tuple]]:
        """The batch's starts, goals and rows (the arguments of ``_route`` after the snap)."""
        starts, goals = (
            endpoints(
                self._network,
                view(getattr(columns, f"{end}_intersection")),
                view(getattr(columns, f"{end}_position_x")),
                view(getattr(columns, f"{end}_position_y")),
                snap,
            )
            for end in ("start", "goal")
        )
        rows = list(
            zip(
                starts,
                goals,
                view(columns.gamma_mbps).tolist(),
                list(columns.algorithm) or [""] * count,
                list(columns.allow_gamma_relaxation) or [False] * count,
                _column(columns, "seed", 0, count),
                _column(columns, "max_top_layer_paths", 0, count),
                list(columns.best_effort) or [False] * count,
                _column(columns, "pareto_routes", 0, count),
            )
        )
        return starts, goals, rows

    def _route_plain(
        self,
        snapshot: RoutingSnapshot,
        rows: Sequence[tuple],
        started_s: float,
        work_bound_s: float | None,
    ) -> tuple[list[int], RouteColumns]:
        """The rows on the network, two_layer, without a front, in one compiled pass
        (facade.route_many): their indexes and answers (none when the client's budget is
        spent, or when the pass fails: those are answered one by one, each guarded)."""
        plain = [
            i
            for i, row in enumerate(rows)
            if None not in row[:2] and row[3] in ("", "two_layer") and not row[8]
        ]
        if work_bound_s is None:  # the client's budget is spent: nothing routed
            plain = []
        try:
            many = route_many(
                snapshot,
                [(*rows[i][:6], self._top_layer_bound(rows[i][6]), rows[i][7]) for i in plain],
                started_s,
            )
        except Exception as error:
            self._logger.error(
                f"batch routing failed: {type(error).__name__}: {error}", throttle_duration_sec=5.0
            )
            return [], columns_of([])
        return plain, many

    def _route_each(
        self,
        snapshot: RoutingSnapshot,
        snap: Snap,
        rows: Sequence[tuple],
        rest: Sequence[int],
        started_s: float,
        work_bound_s: float | None,
    ) -> list[RouteResult]:
        """The answers to the rows ``rest``, one by one within the work bound (the first one
        always, if any bound); the rows left then are deferred."""
        answers: list[RouteResult] = []
        for i in rest:
            elapsed_s = time.perf_counter() - started_s
            if work_bound_s is None or (answers and elapsed_s > work_bound_s):
                if work_bound_s is None or work_bound_s < self.max_batch_work_s:  # the budget's
                    self._clients.deferred(len(rest) - len(answers))
                answers += [self._deferred(rows[j][3]) for j in rest[len(answers) :]]
                break
            answers.append(self._route(snapshot, snap, *rows[i]))
        return answers

    def _deferred(self, algorithm: str) -> RouteResult:
        return RouteResult(
            RouteStatus.DEFERRED,
            f"not routed: this batch reached its work bound first (max_batch_work_s = "
            f"{self.max_batch_work_s:g} s, or this client's routing budget); send it again",
            algorithm,
        )
