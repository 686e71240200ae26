"""ccav_router: the router node, communication-constrained routes for AVs.

It owns the routing state and wires the router's parts, which take that state through an
accessor: the route service (GetRoute, the fleet's GetRoutes: ccav_router.route_service), the
route tracker (the TrackRoute action: ccav_router.route_tracker), the route clients
(authentication, work budgets: ccav_router.clients) and capacity-aware admission
(ccav_router.capacity). The node subscribes the cell map of every configured gamma and the ESM;
each update is validated (ccav_core.trust.validation; refusals counted by reason on
/diagnostics) and builds a new immutable routing snapshot (ccav_core.routing.facade,
recomputing only the cells that changed: a cell whose GammaCell.revision repeats is not even
converted, ccav_ros.conversions.CellMapStream), swapped in with one assignment, so a query
always sees one consistent state; then every tracked route is re-judged on it.
`snap_tolerance_m` and `max_top_layer_paths` may be changed at run time (security off): the
next request uses them.
"""

from __future__ import annotations

import time

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node

from ccav_core.cells.types import CellMap
from ccav_core.routing.facade import build_snapshot, update_snapshot
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_core.trust.validation import InvalidInput, check_topic
from ccav_msgs.msg import EffectiveSpeedMap, GammaCellMap
from ccav_ros.conversions import (
    CellMapStream,
    InvalidCellMap,
    InvalidSpeedMap,
    esm_from_msg,
    gamma_topic,
)
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.parameters import declare
from ccav_ros.qos import MAP_QOS
from ccav_ros.runtime import run_nodes
from ccav_ros.scenario_param import declare_scenario
from ccav_ros.security import Security
from ccav_router.capacity import RouterCapacity
from ccav_router.clients import RouteClients
from ccav_router.route_service import RouteService, Snap
from ccav_router.route_tracker import RouteTracker


class RouterNode(Node):
    """Holds the latest routing snapshot; the route service and the route tracker use it."""

    def __init__(self, **node_options) -> None:
        super().__init__("router", **node_options)
        self.scenario = declare_scenario(self)
        network = self.scenario.network
        self._set_snap_tolerance(
            declare(self, "snap_tolerance_m", on_change=self._set_snap_tolerance)
        )
        self._diagnostics = DiagnosticCounters(self)
        self._security = Security(
            self,
            self._diagnostics,
            MessageSizeBounds.of(network, len(self.scenario.bs_xy_m)),
            keyring=True,
        )  # AVs' keys: tracking
        self._cell_maps: dict[float, CellMap] = {}
        self._snapshot = build_snapshot(network, self.scenario.esm_speeds_mps)
        updates = MutuallyExclusiveCallbackGroup()  # rebuilds never block queries (own thread)
        self._subscribe_maps(updates)
        capacity = RouterCapacity(self, self._security, self._diagnostics, updates)
        clients = RouteClients(self, self._security, self._diagnostics)
        self.route_service = RouteService(
            self,
            network,
            lambda: (self._snapshot, self._snap),  # one consistent state per query
            self._diagnostics,
            clients,
            capacity,
        )
        self.route_tracker = RouteTracker(
            self,
            network,
            lambda: self._snapshot,
            self._diagnostics,
            self._security,
            capacity,
            updates,
        )

    def _subscribe_maps(self, updates: MutuallyExclusiveCallbackGroup) -> None:
        """The cell map of every configured gamma and the ESM, in the updates group."""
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

    def _set_snap_tolerance(self, tolerance_m: float) -> None:
        """Applies `snap_tolerance_m`: one assignment of (tolerance, the bounds grown by it)."""
        self._snap = Snap.of(self.scenario.network, tolerance_m)

    @property
    def snap_tolerance_m(self) -> float:
        return self._snap.tolerance_m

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
        self.route_tracker.rejudge()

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
            cell_map = stream.accept(message, self._snap.bounds)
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


def main() -> None:
    raise SystemExit(run_nodes([RouterNode], threads=2))
