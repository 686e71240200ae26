"""ccav_router: serves /ccav/get_route (ccav_msgs/srv/GetRoute) with the two-layer scheme.

Subscribes the cell map of every configured gamma and the ESM; each update builds a new
immutable routing snapshot (ccav_core.routing.facade, recomputing only the cells that changed) and
swaps it in with one assignment, so a query always sees one consistent state. Service
introspection publishes every call on /ccav/get_route/_service_event (recorded). The last
route is published on /ccav/route (nav_msgs/Path). Bad requests get a status code and a
message, never an exception: each request is validated first (ccav_core.trust.validation: an
algorithm name of at most 64 bytes, never echoed; finite positions inside the map's bounding
box plus the snap tolerance; the enumeration bound capped at the router's), and so is every cell
map and ESM before it replaces the routing state; refusals are counted by reason on /diagnostics.
`snap_tolerance_m` and `max_top_layer_paths` may be changed at run time (security off): the next
request uses them.
"""

from __future__ import annotations

import math
import time

import numpy as np
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from rclpy.service_introspection import ServiceIntrospectionState

from ccav_core.cells.types import CellMap
from ccav_core.routing.facade import (
    DEFAULT_MAX_TOP_LAYER_PATHS,
    RouteResult,
    RouteStatus,
    build_snapshot,
    route,
    update_snapshot,
)
from ccav_core.routing.registry import DEFAULT_ALGORITHM
from ccav_core.trust.validation import InvalidInput, MapBounds, bounded_name, check_cell_map
from ccav_msgs.msg import EffectiveSpeedMap, GammaCellMap
from ccav_msgs.srv import GetRoute
from ccav_ros.auth import Security
from ccav_ros.conversions import (
    MAP_FRAME,
    InvalidCellMap,
    InvalidSpeedMap,
    cell_map_from_msg,
    esm_from_msg,
    gamma_topic,
    point,
    route_status_name,
)
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.parameters import declare
from ccav_ros.qos import MAP_QOS, SERVICE_QOS, STREAM_QOS
from ccav_ros.runtime import run_nodes
from ccav_ros.scenario_param import declare_scenario

NONE = GetRoute.Request.NONE


def route_path(network, result: RouteResult, stamp) -> Path:
    """nav_msgs/Path along the route's segment polylines (map frame)."""
    path = Path()
    path.header.frame_id = MAP_FRAME
    path.header.stamp = stamp
    points = (
        [network.intersection_xy_m[result.intersection_ids[0]]] if result.intersection_ids else []
    )
    for segment in result.segment_ids:
        points.extend(network.segment_shape(segment)[1:])
    for xy in points:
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
            declare(
                self,
                "snap_tolerance_m",
                50.0,
                "request positions farther than this from every RI are refused, and "
                "so are cell maps reaching outside the road network's bounding box grown by it [m]; applied at run "
                "time",
                min=0.0,
                max=1e6,
                read_only=False,
                on_change=self._set_snap_tolerance,
            )
        )
        self.max_top_layer_paths = declare(
            self,
            "max_top_layer_paths",
            DEFAULT_MAX_TOP_LAYER_PATHS,
            "enumeration bound of two_layer_paper, the "
            "cap on a request's own bound [paths]; applied at run time",
            min=1,
            max=10_000_000,
            read_only=False,
            on_change=lambda value: setattr(self, "max_top_layer_paths", value),
        )
        self._diagnostics = DiagnosticCounters(self)
        self._security = Security(self, self._diagnostics)
        self._cell_maps: dict[float, CellMap] = {}
        self._snapshot = build_snapshot(self.scenario.network, self.scenario.esm_speeds_mps)
        updates = MutuallyExclusiveCallbackGroup()  # rebuilds never block queries (own thread)
        for gamma_mbps in self.scenario.gamma_levels_mbps:
            self.create_subscription(
                GammaCellMap,
                gamma_topic(gamma_mbps),
                self._on_cells,
                MAP_QOS,
                callback_group=updates,
            )
        self.create_subscription(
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

    def _on_cells(self, message: GammaCellMap) -> None:
        if not self._security.verify(message):
            return
        try:
            cell_map = check_cell_map(
                cell_map_from_msg(message, self.scenario.network.segment_length_m),
                self.scenario.network,
                self.scenario.bs_xy_m,
                self._snap[1],
            )
        except (InvalidCellMap, InvalidInput) as error:
            self._diagnostics.increment("rejected_cell_map")
            self.get_logger().error(
                f"ignoring cell map revision {message.revision}: {error}", throttle_duration_sec=5.0
            )
            return
        self._cell_maps[cell_map.gamma_mbps] = cell_map
        self._swap(cell_maps=list(self._cell_maps.values()))

    def _on_esm(self, message: EffectiveSpeedMap) -> None:
        if not self._security.verify(message):
            return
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
    def _endpoint(self, intersection: int, position, snap: tuple[float, MapBounds]) -> int | None:
        if intersection != NONE:
            return intersection
        tolerance_m, bounds = snap
        if not bounds.contains(position.x, position.y):
            return None
        xy = np.array([[position.x, position.y]])
        nearest = int(self.scenario.network.nearest_intersection(xy, tolerance_m)[0])
        return None if nearest < 0 else nearest

    def _on_get_route(
        self, request: GetRoute.Request, response: GetRoute.Response
    ) -> GetRoute.Response:
        started = time.perf_counter()
        snapshot, snap = self._snapshot, self._snap  # one consistent state for the whole query
        try:
            algorithm = bounded_name(request.algorithm, "algorithm")
            start = self._endpoint(request.start_intersection, request.start_position, snap)
            goal = self._endpoint(request.goal_intersection, request.goal_position, snap)
            if start is None or goal is None:
                response.status = RouteStatus.OFF_NETWORK
                response.message = (
                    f"{'start' if start is None else 'goal'} position is not finite or farther "
                    f"than {snap[0]:g} m from every intersection"
                )
                response.algorithm = algorithm or DEFAULT_ALGORITHM
            else:
                bound = min(
                    request.max_top_layer_paths or self.max_top_layer_paths,
                    self.max_top_layer_paths,
                )
                result = route(
                    snapshot,
                    start,
                    goal,
                    request.gamma_mbps,
                    algorithm,
                    request.allow_gamma_relaxation,
                    request.seed,
                    bound,
                )
                self._fill(response, result)
        except InvalidInput as error:  # the string is neither echoed nor logged
            self._diagnostics.increment(f"rejected_{error.reason}")
            self.get_logger().warn(f"refused a route request: {error}", throttle_duration_sec=5.0)
            response.status = RouteStatus.UNKNOWN_ALGORITHM
            response.message = str(error)
        except Exception as error:  # never let a request take the node down
            self.get_logger().error(
                f"route request failed: {type(error).__name__}: {error}", throttle_duration_sec=5.0
            )
            response.status = RouteStatus.INTERNAL_ERROR
            response.message = f"internal error: {type(error).__name__}"
        response.planning_time_s = time.perf_counter() - started
        self._diagnostics.increment(f"requests_{route_status_name(response.status).lower()}")
        return response

    def _fill(self, response: GetRoute.Response, result: RouteResult) -> None:
        response.status = result.status.value
        response.message = result.message
        response.algorithm = result.algorithm
        response.gamma_used_mbps = _finite(result.gamma_used_mbps)
        response.top_layer_paths = result.top_layer_paths
        response.enumeration_truncated = result.enumeration_truncated
        response.cell_map_revision = result.cell_map_revision
        response.esm_revision = result.esm_revision
        if result.status is not RouteStatus.OK:
            return
        response.intersection_ids = list(result.intersection_ids)
        response.segment_ids = list(result.segment_ids)
        response.trip_duration_s = result.trip_duration_s
        response.length_m = result.length_m
        response.covered_fraction = result.covered_fraction
        response.cell_sequence = list(result.cell_sequence)
        response.path = route_path(self.scenario.network, result, self.get_clock().now().to_msg())
        self._route_publisher.publish(response.path)


def _finite(value: float) -> float:
    return value if math.isfinite(value) else 0.0


def main() -> None:
    raise SystemExit(run_nodes([RouterNode], threads=2))
