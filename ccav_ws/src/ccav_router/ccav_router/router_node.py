"""ccav_router: serves /ccav/get_route (ccav_msgs/srv/GetRoute) with the two-layer scheme.

Subscribes the cell map of every configured gamma and the ESM; each update builds a new
immutable routing snapshot (ccav_core.routing.facade, recomputing only the cells that changed:
a cell whose GammaCell.revision repeats is not even converted, ccav_ros.conversions.CellMapStream)
and swaps it in with one assignment, so a query always sees one consistent state. Service
introspection publishes every call on /ccav/get_route/_service_event (recorded). The last
route is published on /ccav/route (nav_msgs/Path). Bad requests get a status code and a
message, never an exception: each request is validated first (ccav_core.trust.validation: an
algorithm name of at most 64 bytes, never echoed; finite positions inside the map's bounding
box plus the snap tolerance; the enumeration bound capped at the router's), and so is every cell
map and ESM before it replaces the routing state; refusals are counted by reason on /diagnostics.
`snap_tolerance_m` and `max_top_layer_paths` may be changed at run time (security off): the next
request uses them.

Fleet API: /ccav/get_routes (ccav_msgs/srv/GetRoutes) answers a bounded batch of route requests on
one snapshot; /ccav/track_route (ccav_msgs/action/TrackRoute) tracks routes from the AVs' progress
on /ccav/track_progress and re-judges them on every new snapshot (ccav_core.routing.tracking).
With security on, a goal must carry the HMAC of a keyring AV's key and binds its track to that
key: progress signed otherwise, unsigned or replayed is ignored and counted
(`rejected_progress_<reason>`, ccav_core.trust.authenticators.TrackAuthenticator).
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass, replace

import numpy as np
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.service_introspection import ServiceIntrospectionState

from ccav_core.cells.types import CellMap
from ccav_core.routing.batch import (
    InvalidBatch,
    RouteColumns,
    SegmentShapes,
    batch_size,
    columns_of,
    merged,
    offsets_of,
)
from ccav_core.routing.client_budget import ClientBudgets, WorkBudget
from ccav_core.routing.facade import (
    RouteResult,
    RouteStatus,
    build_snapshot,
    route,
    route_many,
    update_snapshot,
)
from ccav_core.routing.registry import ALGORITHMS, DEFAULT_ALGORITHM
from ccav_core.routing.tracking import (
    Progress,
    Reason,
    TrackStatus,
    advanced,
    arrived,
    given_route,
    judge,
    track_status_name,
    uncovered_along,
)
from ccav_core.trust import authenticators
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_core.trust.validation import InvalidInput, MapBounds, bounded_name, check_topic
from ccav_msgs.action import TrackRoute
from ccav_msgs.msg import AvState, EffectiveSpeedMap, GammaCellMap
from ccav_msgs.srv import GetRoute, GetRoutes
from ccav_ros.action_introspection import ActionIntrospection
from ccav_ros.conversions import (
    MAP_FRAME,
    CellMapStream,
    InvalidCellMap,
    InvalidSpeedMap,
    esm_from_msg,
    gamma_topic,
    point,
    route_status_name,
)
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.message_signing import canonical_bytes, stamp_ns
from ccav_ros.parameters import declare
from ccav_ros.qos import MAP_QOS, SERVICE_QOS, STREAM_QOS
from ccav_ros.route_batch import (
    REQUIRED_REQUEST_COLUMNS,
    as_field,
    request_sizes,
    response_columns,
    stretch_messages,
    view,
)
from ccav_ros.runtime import run_nodes
from ccav_ros.scenario_param import declare_scenario
from ccav_ros.security import Security
from ccav_router.capacity import RouterCapacity
from ccav_router.clients import RouteClients

NONE = GetRoute.Request.NONE
_TRACKABLE = (RouteStatus.OK, RouteStatus.BEST_EFFORT)  # first routes a track starts on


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


class RouterNode(Node):
    """Holds the latest routing snapshot; ccav_core.routing.facade does the routing."""

    def __init__(self, **node_options) -> None:
        super().__init__("router", **node_options)
        self.scenario = declare_scenario(self)
        self._set_snap_tolerance(
            declare(self, "snap_tolerance_m", on_change=self._set_snap_tolerance)
        )
        self.max_top_layer_paths = declare(
            self,
            "max_top_layer_paths",
            on_change=lambda value: setattr(self, "max_top_layer_paths", value),
        )
        self._diagnostics = DiagnosticCounters(self)
        self._security = Security(
            self,
            self._diagnostics,
            MessageSizeBounds.of(self.scenario.network, len(self.scenario.bs_xy_m)),
            keyring=True,
        )  # AVs' keys: tracking
        self._cell_maps: dict[float, CellMap] = {}
        self._snapshot = build_snapshot(self.scenario.network, self.scenario.esm_speeds_mps)
        self._shapes = SegmentShapes.of(self.scenario.network)  # route polylines
        updates = MutuallyExclusiveCallbackGroup()  # rebuilds never block queries (own thread)
        self._cell_streams = {  # the last map of each gamma (Security's stream: kind and gamma)
            g: CellMapStream(self.scenario.network, self.scenario.bs_xy_m)
            for g in self.scenario.gamma_levels_mbps
        }
        for gamma_mbps in self.scenario.gamma_levels_mbps:
            self._security.subscribe(
                GammaCellMap,
                gamma_topic(gamma_mbps),
                lambda message, topic_gamma=gamma_mbps: self._on_cells(message, topic_gamma),
                MAP_QOS,
                callback_group=updates,
            )
        self._security.subscribe(
            EffectiveSpeedMap, "esm", self._on_esm, MAP_QOS, callback_group=updates
        )
        self._route_publisher = self.create_publisher(Path, "route", MAP_QOS)
        self._service = self.create_service(
            GetRoute,
            "get_route",
            self._on_get_route,
            qos_profile=SERVICE_QOS,
            callback_group=MutuallyExclusiveCallbackGroup(),
        )
        self._service.configure_introspection(
            self.get_clock(), STREAM_QOS, ServiceIntrospectionState.CONTENTS
        )
        self._capacity = RouterCapacity(self, self._security, self._diagnostics, updates)
        self._route_clients = RouteClients(self, self._security, self._diagnostics)
        # what a route client's signature covers (its service's full name)
        self._route_service_name = self.resolve_service_name("get_route")
        self._batch_service_name = self.resolve_service_name("get_routes")
        self._init_fleet_api(updates)

    def _set_snap_tolerance(self, tolerance_m: float) -> None:
        """Applies `snap_tolerance_m`: one assignment of (tolerance, the bounds grown by it)."""
        self._snap = (tolerance_m, MapBounds.of(self.scenario.network, tolerance_m))

    @property
    def snap_tolerance_m(self) -> float:
        return self._snap[0]

    # ------------------------------------------------------------------ state updates
    def _swap(self, **changes) -> None:
        started = time.perf_counter()
        try:
            self._snapshot = update_snapshot(self._snapshot, **changes)  # one atomic assignment
        except ValueError as error:
            self._diagnostics.increment("rejected_update")
            self.get_logger().error(f"kept the previous routing state: {error}")
            return
        self._diagnostics.values["snapshot_build_s"] = f"{time.perf_counter() - started:.4f}"
        self._diagnostics.values["esm_revision"] = str(self._snapshot.esm_revision)
        self._rejudge_tracks()

    def _on_cells(self, message: GammaCellMap, topic_gamma_mbps: float) -> None:
        """A new map of the gamma of its topic: only the cells it changed are converted and
        validated (all of them for a gamma the scenario does not list)."""
        try:
            check_topic("GammaCellMap", "gamma_mbps", message.gamma_mbps, topic_gamma_mbps)
        except InvalidInput as error:
            self._diagnostics.reject(error, f"cell map revision {message.revision}")
            return
        stream = self._cell_streams.get(message.gamma_mbps) or CellMapStream(
            self.scenario.network, self.scenario.bs_xy_m
        )
        try:
            cell_map = stream.accept(message, self._snap[1])
        except (InvalidCellMap, InvalidInput) as error:
            self._diagnostics.increment("rejected_cell_map")
            self.get_logger().error(
                f"ignoring cell map revision {message.revision}: {error}", throttle_duration_sec=5.0
            )
            return
        self._diagnostics.values["cells_converted"] = str(stream.converted)
        self._cell_maps[cell_map.gamma_mbps] = cell_map
        self._swap(cell_maps=list(self._cell_maps.values()))

    def _on_esm(self, message: EffectiveSpeedMap) -> None:
        try:
            speeds = esm_from_msg(
                message, self.scenario.network.n_segments, self._snapshot.esm_speeds_mps
            )
        except InvalidSpeedMap as error:
            self._diagnostics.increment("rejected_esm")
            self.get_logger().error(
                f"ignoring ESM revision {message.revision}: {error}", throttle_duration_sec=5.0
            )
            return
        self._swap(esm_speeds_mps=speeds, esm_revision=message.revision)

    # ------------------------------------------------------------------ the service
    def _endpoints(
        self, intersections: np.ndarray, x_m, y_m, snap: tuple[float, MapBounds]
    ) -> list[int | None]:
        """RI ids; a NONE id takes the RI nearest its position (None: off the network)."""
        ids = np.array(intersections, dtype=np.int64)
        by_position = ids == NONE
        if by_position.any():
            tolerance_m, bounds = snap
            xy = np.zeros((len(ids), 2))  # an empty column: GetRoute's default, 0
            for axis, values in enumerate((x_m, y_m)):
                if len(values):
                    xy[:, axis] = values
            xy = xy[by_position]
            nearest = self.scenario.network.nearest_intersection(xy, tolerance_m)
            ids[by_position] = np.where(bounds.contains(xy[:, 0], xy[:, 1]), nearest, -1)
        off = by_position & (ids < 0)
        return [None if o else i for i, o in zip(ids.tolist(), off.tolist())]

    def _on_get_route(
        self, request: GetRoute.Request, response: GetRoute.Response
    ) -> GetRoute.Response:
        snapshot, snap = self._snapshot, self._snap  # one consistent state for the whole query
        start, goal = (
            self._endpoints([r_id], [p.x], [p.y], snap)[0]
            for r_id, p in (
                (request.start_intersection, request.start_position),
                (request.goal_intersection, request.goal_position),
            )
        )
        client = self._route_clients.client_of(request, self._route_service_name)
        served = False
        if client is None:
            result = RouteResult(
                RouteStatus.UNAUTHENTICATED, self._route_clients.refusal(), DEFAULT_ALGORITHM
            )
        elif self._route_clients.available_s(client) <= 0:
            self._route_clients.deferred(1)
            result = RouteResult(
                RouteStatus.DEFERRED,
                "not routed: this client's routing budget (client_work_rate, "
                f"client_work_burst_s) is spent; send it again in "
                f"{self._route_clients.wait_s(client):.1f} s",
                DEFAULT_ALGORITHM,
            )
        else:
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
            self._route_clients.spend(client, result.planning_time_s)
            served = True
        if self._capacity.active and served:
            (result,) = self._capacity.admit(
                snapshot, [result], [start], [goal], [request.capacity_blind]
            )
        self._diagnostics.increment(f"requests_{result.status.name.lower()}")
        self._fill(response, result, publish=True, with_path=True)
        return response

    def _route(
        self,
        snapshot,
        snap,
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
            if start is None or goal is None:
                result = RouteResult(
                    RouteStatus.OFF_NETWORK,
                    f"{'start' if start is None else 'goal'} position is not finite or farther "
                    f"than {snap[0]:g} m from every intersection",
                    name or DEFAULT_ALGORITHM,
                    esm_revision=snapshot.esm_revision,
                )
            else:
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
        except InvalidInput as error:  # the string is neither echoed nor logged
            self._diagnostics.increment(f"rejected_{error.reason}")
            self.get_logger().warn(f"refused a route request: {error}", throttle_duration_sec=5.0)
            result = RouteResult(RouteStatus.UNKNOWN_ALGORITHM, str(error), "")
        except Exception as error:  # never let a request take the node down
            self.get_logger().error(
                f"route request failed: {type(error).__name__}: {error}", throttle_duration_sec=5.0
            )
            result = RouteResult(
                RouteStatus.INTERNAL_ERROR,
                f"internal error: {type(error).__name__}",
                DEFAULT_ALGORITHM,
            )
        return replace(result, planning_time_s=time.perf_counter() - started)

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
            stamp = self.get_clock().now().to_msg()
            response.path = route_path(self._shapes, result, stamp)
        if publish:
            self._diagnostics.publish_on(self._route_publisher, response.path)

    # ------------------------------------------------------------------ fleet API
    # /ccav/get_routes (batches on one snapshot) and /ccav/track_route (tracked routes that are
    # re-judged on every new snapshot; the decisions are ccav_core.routing.tracking's).
    def _init_fleet_api(self, updates: MutuallyExclusiveCallbackGroup) -> None:
        self.max_batch_routes = declare(self, "max_batch_routes")
        self.max_batch_work_s = declare(self, "max_batch_work_s")
        self.reroute_min_saving_fraction = declare(self, "reroute_min_saving_fraction")
        self.progress_timeout_s = declare(self, "progress_timeout_s")
        self.max_tracked_routes = declare(self, "max_tracked_routes")
        self._batch_service = self.create_service(
            GetRoutes,
            "get_routes",
            self._on_get_routes,
            qos_profile=SERVICE_QOS,
            callback_group=MutuallyExclusiveCallbackGroup(),
        )
        self._batch_service.configure_introspection(  # recorded, like /ccav/get_route
            self.get_clock(), STREAM_QOS, ServiceIntrospectionState.CONTENTS
        )
        self._track_auth = (  # goals and progress signed by the AV's key (security on)
            authenticators.TrackAuthenticator(self._security.keyring)
            if self._security.enabled
            else None
        )
        if self._track_auth is not None:  # rotated or revoked AV keys, live
            self._security.on_keys_changed(
                lambda: self._track_auth.set_keyring(self._security.keyring)
            )
        self._tracks: dict[tuple[str, int], _Track] = {}
        self._results: dict[bytes, TrackRoute.Result] = {}  # goal UUID -> its result
        self._tracks_lock = threading.Lock()  # tracks change in the updates group and in goals
        self._security.subscribe(
            AvState, "track_progress", self._on_av_state, STREAM_QOS, callback_group=updates
        )
        self.create_timer(1.0, self._expire_tracks, callback_group=updates)
        self._goal_budgets = ClientBudgets(  # tokens are goals here, not routing seconds
            WorkBudget(declare(self, "track_goal_rate"), declare(self, "track_goal_burst"))
        )
        self._track_server = ActionServer(
            self,
            TrackRoute,
            "track_route",
            goal_callback=self._admit_goal,
            execute_callback=self._end_track,
            handle_accepted_callback=self._track,
            cancel_callback=lambda _goal: CancelResponse.ACCEPT,
            callback_group=ReentrantCallbackGroup(),
        )
        self._track_events = ActionIntrospection(self, TrackRoute, "track_route")  # recorded

    def _on_get_routes(
        self, request: GetRoutes.Request, response: GetRoutes.Response
    ) -> GetRoutes.Response:
        started = time.perf_counter()
        snapshot, snap = self._snapshot, self._snap  # one snapshot for the whole batch
        columns = request.requests
        client = self._route_clients.client_of(request, self._batch_service_name)
        try:
            count = batch_size(request_sizes(columns), REQUIRED_REQUEST_COLUMNS)
        except InvalidBatch as error:
            count, refusal = 0, (GetRoutes.Response.STATUS_INVALID_BATCH, "invalid_batch", error)
        else:
            refusal = None
        if client is None:  # counted as rejected_client_<reason>
            refusal = (
                GetRoutes.Response.STATUS_UNAUTHENTICATED,
                None,
                self._route_clients.refusal(),
            )
        elif count > self.max_batch_routes:
            error = (
                f"{count} requests in one batch; at most max_batch_routes = {self.max_batch_routes}"
            )
            refusal = (GetRoutes.Response.STATUS_BATCH_TOO_LARGE, "batch_too_large", error)
        if refusal is not None:
            response.status, reason, error = refusal
            response.message = f"{error}: none answered"
            if reason:
                self._diagnostics.increment(f"rejected_{reason}")
                self.get_logger().warn(response.message, throttle_duration_sec=5.0)
        else:
            available_s = self._route_clients.available_s(client)
            work_bound_s = min(self.max_batch_work_s, available_s) if available_s > 0 else None
            table, fronts = self._route_batch(columns, count, snapshot, snap, started, work_bound_s)
            self._route_clients.spend(client, time.perf_counter() - started)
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
        response.esm_revision = snapshot.esm_revision
        response.planning_time_s = time.perf_counter() - started
        return response

    def _route_batch(
        self, columns, count: int, snapshot, snap, started_s: float, work_bound_s: float | None
    ) -> tuple[RouteColumns, list[tuple[RouteResult, ...]]]:
        """The answers to ``count`` requests given as RouteRequests columns, in order (an empty
        optional column: GetRoute's default for every request), and each request's Pareto
        front; the two-layer ones' planning times count from ``started_s``, the batch's
        arrival. Requests left once ``work_bound_s`` of routing is spent are deferred (at least
        one is routed), every one when it is None (the client's budget is spent)."""

        def column(name: str, default) -> list:
            values = getattr(columns, name)
            return values.tolist() if len(values) else [default] * count

        starts, goals = (
            self._endpoints(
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
                column("seed", 0),
                column("max_top_layer_paths", 0),
                list(columns.best_effort) or [False] * count,
                column("pareto_routes", 0),
            )
        )
        plain = [  # on the network, two_layer, no front: one compiled pass (facade.route_many)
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
        except Exception as error:  # answered one by one below, each guarded
            self.get_logger().error(
                f"batch routing failed: {type(error).__name__}: {error}", throttle_duration_sec=5.0
            )
            plain, many = [], columns_of([])
        rest = sorted(set(range(count)) - set(plain))
        answers = []
        for i in rest:  # one by one, within the work bound (the first one always, if any bound)
            elapsed_s = time.perf_counter() - started_s
            if work_bound_s is None or (answers and elapsed_s > work_bound_s):
                if work_bound_s is None or work_bound_s < self.max_batch_work_s:  # the budget's
                    self._route_clients.deferred(len(rest) - len(answers))
                answers += [self._deferred(rows[j][3]) for j in rest[len(answers) :]]
                break
            answers.append(self._route(snapshot, snap, *rows[i]))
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

    def _deferred(self, algorithm: str) -> RouteResult:
        return RouteResult(
            RouteStatus.DEFERRED,
            f"not routed: this batch reached its work bound first (max_batch_work_s = "
            f"{self.max_batch_work_s:g} s, or this client's routing budget); send it again",
            algorithm,
        )

    def _top_layer_bound(self, requested: int) -> int:
        """two_layer_paper's Step 1 bound: the request's, at most the node's (0: the node's)."""
        return min(requested or self.max_top_layer_paths, self.max_top_layer_paths)

    def _admit_goal(self, goal: TrackRoute.Goal) -> GoalResponse:
        """Before a goal is accepted, with security on: a goal without a keyring AV's valid
        signature, or beyond its AV's bucket (``track_goal_rate``, ``track_goal_burst``), is
        rejected at once (counted as rejected_track_goal_<reason>), so it never becomes a goal
        handle, a status entry or a result: a flood of them costs its decoding and an HMAC."""
        if self._track_auth is None:
            return GoalResponse.ACCEPT
        reason = self._track_auth.check_goal(
            goal.key_id,
            canonical_bytes(goal),
            bytes(goal.signature),
            goal.sequence,
            self.get_clock().now().nanoseconds,
        )
        now_s = time.monotonic()
        if reason is None and self._goal_budgets.available_s(goal.key_id, now_s) < 1.0:
            reason = "rate_limited"
        if reason:
            self._diagnostics.increment(f"rejected_track_goal_{reason}")
            self.get_logger().warn(f"rejected a track goal: {reason}", throttle_duration_sec=5.0)
            return GoalResponse.REJECT
        self._goal_budgets.spend(goal.key_id, 1.0, now_s)
        return GoalResponse.ACCEPT

    def _track(self, goal_handle) -> None:
        """An accepted goal: plans the first route and registers the track. The goal executes
        only when its track ends (``_finish``: arrival, no continuation, cancel, progress
        timeout; everything in between happens in the update callbacks), so no coroutine waits
        meanwhile: rclpy's executor resumes a waiting execute callback on every spin."""
        self._track_events.goal_accepted(goal_handle.goal_id, goal_handle.request)
        track, result = self._start_track(goal_handle)
        if track is None:
            self._end(goal_handle, result)
            return
        goal_handle.publish_feedback(self._feedback(track, Reason.INITIAL, "first route", 0.0))
        track.announced = True
        if arrived(self._snapshot, track.segment_ids, track.progress):  # start == goal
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
        self._track_events.result_sent(goal_handle.status, result)
        return result

    def _start_track(self, goal_handle) -> tuple[_Track | None, TrackRoute.Result]:
        """A registered track with its first route, or None and the result saying why not."""
        goal, result = goal_handle.request, TrackRoute.Result()  # signed: _admit_goal
        try:
            av_id = bounded_name(goal.av_id, "av_id")
            algorithm = bounded_name(goal.algorithm, "algorithm") or DEFAULT_ALGORITHM
        except InvalidInput as error:  # the string is neither echoed nor logged
            self._diagnostics.increment(f"rejected_{error.reason}")
            self.get_logger().warn(f"refused a track goal: {error}", throttle_duration_sec=5.0)
            result.status, result.message = TrackStatus.INVALID_GOAL, str(error)
            return None, result
        if self._track_auth and av_id != goal.key_id:  # an AV tracks its own trips only
            self._diagnostics.increment("rejected_track_goal_other_av")
            self.get_logger().warn(
                "refused a track goal for another AV than its signer", throttle_duration_sec=5.0
            )
            result.status = TrackStatus.UNAUTHENTICATED
            result.message = "security on: a goal's av_id must be the keyring AV that signs it"
            return None, result
        entry = ALGORITHMS.get(algorithm)
        key = (av_id, int(goal.trip_id))
        with self._tracks_lock:
            refusal = (
                "algorithm is not communication-constrained: nothing to track"
                if entry is not None and not entry.is_cc
                else "this av_id and trip_id are already tracked"
                if key in self._tracks
                else ""
            )
            if refusal:
                result.status, result.message = TrackStatus.INVALID_GOAL, refusal
            elif len(self._tracks) >= self.max_tracked_routes:
                result.status = TrackStatus.TOO_MANY_GOALS
                result.message = f"already tracking max_tracked_routes = {self.max_tracked_routes}"
            else:
                snapshot = self._snapshot
                first = route(
                    snapshot,
                    goal.start_intersection,
                    goal.goal_intersection,
                    goal.gamma_mbps,
                    algorithm,
                    best_effort=goal.best_effort,
                )
                if len(goal.segment_ids) and first.status in _TRACKABLE + (RouteStatus.NO_ROUTE,):
                    first = given_route(  # the AV's own route; judged at the next update
                        snapshot,
                        goal.start_intersection,
                        goal.goal_intersection,
                        goal.gamma_mbps,
                        algorithm,
                        goal.segment_ids,
                    )
                if first is None:
                    result.status = TrackStatus.INVALID_GOAL
                    result.message = (
                        "segment_ids do not drive from start to goal with allowed moves"
                    )
                else:
                    result.status, result.message = first.status.value, first.message
                    if first.status in _TRACKABLE:
                        track = _Track(key, goal, goal_handle, algorithm, first, self._wall_s())
                        self._tracks[key] = track
                        self._capacity.track(
                            key, snapshot, goal.gamma_mbps, track.segment_ids, 0, 0.0
                        )
                        return track, result
        self._diagnostics.increment("rejected_track_goal")
        self.get_logger().warn(f"refused a track goal: {result.message}", throttle_duration_sec=5.0)
        return None, result

    def _feedback(self, track: _Track, reason: Reason, message: str, saved_s: float):
        network = self.scenario.network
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
        feedback.esm_revision = self._snapshot.esm_revision
        feedback.status = track.status.value
        stretches = uncovered_along(self._snapshot, track.goal.gamma_mbps, tuple(rest))
        feedback.uncovered_s = float(sum(s.duration_s for s in stretches))
        feedback.uncovered_stretches = stretch_messages(stretches)
        return feedback

    def _on_av_state(self, message: AvState) -> None:
        track = self._tracks.get((message.av_id, message.trip_id))
        if track is None:
            return
        reason = self._track_auth and self._track_auth.check_progress(
            track.goal.key_id,
            message.key_id,
            canonical_bytes(message),
            bytes(message.signature),
            message.sequence,
            stamp_ns(message.header.stamp),
            self.get_clock().now().nanoseconds,
        )
        if reason:  # forged, replayed or unsigned: the track is left as it was
            self._diagnostics.increment(f"rejected_progress_{reason}")
            self.get_logger().warn(
                f"ignoring progress for a tracked route of {track.key[0]!r}: {reason}",
                throttle_duration_sec=5.0,
            )
            return
        progress = advanced(
            self.scenario.network.segment_length_m,
            track.segment_ids,
            track.progress,
            message.segment_id,
            message.offset_m,
        )
        if progress is None:
            self._diagnostics.increment("rejected_off_route_progress")
            return
        track.progress = progress
        track.progress_wall_s = self._wall_s()
        self._capacity.track(
            track.key,
            self._snapshot,
            track.goal.gamma_mbps,
            track.segment_ids,
            progress.index,
            progress.offset_m,
            stamp_ns(message.header.stamp) / 1e9,
        )
        if arrived(self._snapshot, track.segment_ids, track.progress):
            self._finish(track, TrackStatus.ARRIVED, "arrived at the goal")

    def _rejudge_tracks(self) -> None:
        """Re-judges every tracked route on the new snapshot (paper's CC condition)."""
        snapshot = self._snapshot
        for track in list(self._tracks.values()):
            if not track.announced:
                continue  # its first feedback is not out yet
            if track.handle.is_cancel_requested:
                self._finish(track, TrackStatus.CANCELED, "canceled")
                continue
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

    def _expire_tracks(self) -> None:
        now_s = self._wall_s()
        for track in list(self._tracks.values()):
            if track.handle.is_cancel_requested:
                self._finish(track, TrackStatus.CANCELED, "canceled")
            elif now_s - track.progress_wall_s > self.progress_timeout_s:
                self._finish(
                    track,
                    TrackStatus.PROGRESS_TIMEOUT,
                    f"no AvState of {track.key[0]} trip {track.key[1]} for "
                    f"{self.progress_timeout_s:g} s",
                )

    def _finish(self, track: _Track, status: int, message: str) -> None:
        with self._tracks_lock:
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

    def _wall_s(self) -> float:
        return time.monotonic()


@dataclass(eq=False)
class _Track:
    """One tracked route: the goal, the full route sent last (start first), the AV's progress."""

    key: tuple[str, int]
    goal: TrackRoute.Goal
    handle: ServerGoalHandle
    algorithm: str
    first: RouteResult
    progress_wall_s: float
    announced: bool = False  # the first route has gone out as feedback
    segment_ids: tuple[int, ...] = ()
    progress: Progress = Progress(0, 0.0)
    revision: int = 0
    remaining_s: float = 0.0
    cell_map_revision: int = 0
    status: RouteStatus = RouteStatus.OK  # OK or BEST_EFFORT (the goal's best_effort)

    def __post_init__(self) -> None:
        self.status = self.first.status
        self.segment_ids = self.first.segment_ids
        self.remaining_s = self.first.trip_duration_s
        self.cell_map_revision = self.first.cell_map_revision


def _finite(value: float) -> float:
    return value if math.isfinite(value) else 0.0


def main() -> None:
    raise SystemExit(run_nodes([RouterNode], threads=2))
