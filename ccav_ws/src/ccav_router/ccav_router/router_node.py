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
Woken from a warm standby (whose kernels ran as Python: ccav_router.standby), it loads numba's
compiled kernels on a thread of its own (a route and a batch route on the handed snapshot) and
answers single routes with the kernels as Python until they are loaded.
`snap_tolerance_m` and `max_top_layer_paths` may be changed at run time (security off): the
next request uses them.
"""

from __future__ import annotations

import threading

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node

from ccav_core.routing.facade import route, route_many
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.parameters import declare
from ccav_ros.runtime import run_nodes
from ccav_ros.scenario_param import declare_scenario
from ccav_ros.security import Security
from ccav_router.capacity import RouterCapacity
from ccav_router.clients import RouteClients
from ccav_router.route_service import RouteService, Snap
from ccav_router.route_tracker import RouteTracker
from ccav_router.routing_inputs import RoutingInputs, Warm
from ccav_router.snapshot_builder import Built
from ccav_router.standby import RouterStandby


class RouterNode(Node):
    """Holds the latest routing snapshot; the route service and the route tracker use it."""

    STANDBY = RouterStandby  # what ccav_bringup.container runs while on standby

    def __init__(self, warm: Warm | None = None, **node_options) -> None:
        """``warm``: what a warm standby built (its snapshot is served at once)."""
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
        updates = MutuallyExclusiveCallbackGroup()
        self._inputs = RoutingInputs(
            self,
            self.scenario,
            self._security,
            self._diagnostics,
            lambda: self._snap.bounds,
            self._on_built,
            updates,
            warm,
        )
        self._snapshot = self._inputs.initial
        self._kernels_loaded = threading.Event()
        if warm is None:
            self._kernels_loaded.set()
        else:
            threading.Thread(target=self._load_kernels, name="kernel_loader", daemon=True).start()
        capacity = RouterCapacity(self, self._security, self._diagnostics, updates)
        clients = RouteClients(self, self._security, self._diagnostics)
        self.route_service = RouteService(
            self,
            network,
            lambda: (self._snapshot, self._snap),  # one consistent state per query
            self._diagnostics,
            clients,
            capacity,
            self._kernels_loaded,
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

    def _load_kernels(self) -> None:
        """numba's kernels of a route and of a batch route, from its cache (module docstring)."""
        gamma_mbps, goal = self.scenario.gamma_mbps, self.scenario.network.n_intersections - 1
        try:
            route(self._snapshot, 0, goal, gamma_mbps)
            route_many(self._snapshot, [(0, goal, gamma_mbps, "")])
        finally:  # the answers do not matter, and a failed load leaves each kernel to its call
            self._kernels_loaded.set()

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
        self._inputs.builder.close()


def main() -> None:
    raise SystemExit(run_nodes([RouterNode]))
