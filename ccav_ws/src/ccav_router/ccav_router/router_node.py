"""ccav_router: serves /ccav/get_route (ccav_msgs/srv/GetRoute)."""
from __future__ import annotations

from ccav_msgs.srv import GetRoute
from rclpy.node import Node
from rclpy.service_introspection import ServiceIntrospectionState

from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.qos import STREAM_QOS
from ccav_ros.runtime import main_for


class RouterNode(Node):
    """Answers route requests on the latest cell-map snapshot."""

    def __init__(self, **node_options) -> None:
        super().__init__("router", **node_options)
        self.declare_parameter("snap_tolerance_m", 50.0)
        self._diagnostics = DiagnosticCounters(self)
        self._service = self.create_service(GetRoute, "get_route", self._on_get_route)
        # Service introspection: every call appears on get_route/_service_event (recorded).
        self._service.configure_introspection(self.get_clock(), STREAM_QOS,
                                              ServiceIntrospectionState.CONTENTS)

    def _on_get_route(self, request: GetRoute.Request,
                      response: GetRoute.Response) -> GetRoute.Response:
        response.algorithm = request.algorithm or "two_layer"
        response.status = GetRoute.Response.STATUS_NO_CELL_MAP
        response.message = "no gamma-rate cell map received yet"
        self._diagnostics.increment("requests_no_cell_map")
        return response


main = main_for(RouterNode)
