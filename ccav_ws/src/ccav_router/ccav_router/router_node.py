"""ccav_router: the router node, communication-constrained routes for AVs.

It owns the routing state and wires the router's parts, which take that state through an
accessor: the route service (GetRoute, the fleet's GetRoutes: ccav_router.route_service), the
route tracker (the TrackRoute action: ccav_router.route_tracker), the route clients
(authentication, work budgets: ccav_router.clients) and capacity-aware admission
(ccav_router.capacity). The node subscribes the cell map of every configured gamma and the ESM;
each update is validated (ccav_core.trust.validation; refusals counted by reason on
/diagnostics) and builds a new immutable routing snapshot (ccav_core.routing.facade,
recomputing only the cells that changed: a cell whose GammaCell.revision repeats is not even
converted, ccav_ros.conversions.CellMapStream, which reads the cells' revisions from the
received bytes) on the builder's thread
(ccav_router.snapshot_builder: the map of the scenario's gamma first, the inputs that arrived
during a build in one), swapped in with one assignment, so a query always sees one consistent
state; then every tracked route is re-judged on it. The executor is single-threaded: queries
are answered on the previous snapshot while a new one is built.
`snap_tolerance_m` and `max_top_layer_paths` may be changed at run time (security off): the
next request uses them.
"""

from __future__ import annotations

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node

from ccav_core.routing.facade import build_snapshot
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
from ccav_router.snapshot_builder import Built, SnapshotBuilder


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
        self._snapshot = build_snapshot(network, self.scenario.esm_speeds_mps)
        self._esm_speeds_mps = self._snapshot.esm_speeds_mps  # the last ESM handed in
        self._builder = SnapshotBuilder(
            self, self._snapshot, self.scenario.gamma_mbps, self._on_built
        )
        updates = MutuallyExclusiveCallbackGroup()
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
                lambda message, raw, topic_gamma=gamma_mbps: self._on_cells(
                    message, raw, topic_gamma
                ),
                MAP_QOS,
                with_bytes=True,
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

    def _on_built(self, built: Built) -> None:
        """A snapshot the builder finished: swapped in, the tracked routes re-judged on it."""
        if built.snapshot is None:
            self._diagnostics.increment("rejected_update")
            self.get_logger().error(f"kept the previous routing state: {built.error}")
            return
        added = set(built.snapshot.gammas_mbps) - set(self._snapshot.gammas_mbps)
        self._snapshot = built.snapshot  # one atomic assignment
        if added:
            self.get_logger().info(
                f"routing at gamma {', '.join(f'{g:g}' for g in sorted(added))} Mbit/s "
                f"(its snapshot built in {built.build_s:.2f} s)"
            )
        self._diagnostics.values["snapshot_build_s"] = f"{built.build_s:.4f}"
        self._diagnostics.values["esm_revision"] = str(self._snapshot.esm_revision)
        self.route_tracker.rejudge()

    def close(self) -> None:
        self._builder.close()

    def _on_cells(self, message: GammaCellMap, raw: bytes, topic_gamma_mbps: float) -> None:
        """A new map of the gamma of its topic (``raw``: its bytes, where the cells' revisions
        are read): only the cells it changed are converted and validated (all of them for a
        gamma the scenario does not list)."""
        try:
            check_topic("GammaCellMap", "gamma_mbps", message.gamma_mbps, topic_gamma_mbps)
        except InvalidInput as error:
            self._diagnostics.reject(error, f"cell map revision {message.revision}")
            return
        stream = self._cell_streams.get(message.gamma_mbps) or CellMapStream(
            self.scenario.network, self.scenario.bs_xy_m
        )
        try:
            cell_map = stream.accept(message, self._snap.bounds, raw)
        except (InvalidCellMap, InvalidInput) as error:
            self._diagnostics.increment("rejected_cell_map")
            self.get_logger().error(
                f"ignoring cell map revision {message.revision}: {error}", throttle_duration_sec=5.0
            )
            return
        self._diagnostics.values["cells_converted"] = str(stream.converted)
        self._builder.submit(cell_map=cell_map)

    def _on_esm(self, message: EffectiveSpeedMap) -> None:
        try:
            speeds = esm_from_msg(message, self.scenario.network.n_segments, self._esm_speeds_mps)
        except InvalidSpeedMap as error:
            self._diagnostics.increment("rejected_esm")
            self.get_logger().error(
                f"ignoring ESM revision {message.revision}: {error}", throttle_duration_sec=5.0
            )
            return
        self._esm_speeds_mps = speeds
        self._builder.submit(esm=(speeds, message.revision))


def main() -> None:
    raise SystemExit(run_nodes([RouterNode]))
