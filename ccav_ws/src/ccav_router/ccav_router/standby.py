"""The router's warm standby: warm in state, not only in imports.

A launcher's standby process (ccav_bringup.container --standby) runs this node until it is
woken. It takes the router's parameters (scenario, security, keys, snap tolerance) under its
own name, subscribes the cell maps and the ESM through the same Security and validation as the
router (ccav_router.routing_inputs: the same keys, the same refusals, counted on its own
/diagnostics) and builds their routing snapshot on its builder thread, its kernels run as Python
(ccav_core.kernels.interpreted: the same snapshot, about as fast on Manhattan, and no numba in
the waiting process, about 100 MiB of resident set; the woken router loads it). It serves no service or
action (not even parameter services). Its /diagnostics values say what it holds: `gammas_mbps`
(the snapshot's gammas), `esm_revision` and `warm` ("true" once the snapshot holds every gamma
the scenario lists: from then on a wake pays off; scripts/bench_router_restart.py waits for it).
Woken, it hands what it holds to the router (``handover``), which answers on that snapshot at
once while it receives the transient-local maps again itself: a map's build (seconds on
Manhattan) is done before the wake, not after.
"""

from __future__ import annotations

from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node
from rclpy.parameter import Parameter

from ccav_core.trust.envelope import MessageSizeBounds
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.parameters import declare
from ccav_ros.scenario_param import declare_scenario
from ccav_ros.security import Security
from ccav_router.route_service import Snap
from ccav_router.routing_inputs import RoutingInputs, Warm
from ccav_router.snapshot_builder import Built

STANDBY_NODE_NAME = "router_standby"


class RouterStandby(Node):
    """Builds the router's routing snapshots before the router exists (module docstring)."""

    PARAMETER_TABLE_NODE = "router"  # it declares the router's parameters

    def __init__(self, namespace: str, parameters: list[Parameter], **node_options) -> None:
        super().__init__(
            STANDBY_NODE_NAME,
            namespace=namespace,
            parameter_overrides=parameters,
            use_global_arguments=False,
            start_parameter_services=False,
            **node_options,
        )
        self.scenario = declare_scenario(self)
        snap = Snap.of(self.scenario.network, declare(self, "snap_tolerance_m"))
        self.diagnostics = diagnostics = DiagnosticCounters(self)  # its refusals, counted
        security = Security(
            self,
            diagnostics,
            MessageSizeBounds.of(self.scenario.network, len(self.scenario.bs_xy_m)),
            keyring=True,
        )
        self._inputs = RoutingInputs(
            self,
            self.scenario,
            security,
            diagnostics,
            lambda: snap.bounds,
            self._on_built,
            MutuallyExclusiveCallbackGroup(),
            interpreted=True,
        )
        self.snapshot = self._inputs.initial
        self._report()

    def _report(self) -> None:
        """The held snapshot on /diagnostics (module docstring)."""
        gammas = self.snapshot.gammas_mbps
        values = self.diagnostics.values
        values["gammas_mbps"] = " ".join(f"{g:g}" for g in gammas)
        values["esm_revision"] = str(self.snapshot.esm_revision)
        values["warm"] = str(set(self.scenario.gamma_levels_mbps) <= set(gammas)).lower()

    def _on_built(self, built: Built) -> None:
        if built.snapshot is None:
            self.diagnostics.increment("rejected_update")
            self.get_logger().error(f"kept the previous routing state: {built.error}")
            return
        self.snapshot = built.snapshot
        self._report()
        self.get_logger().info(
            "warm: routing snapshot at gamma "
            f"{', '.join(f'{g:g}' for g in self.snapshot.gammas_mbps)} Mbit/s, ESM revision "
            f"{self.snapshot.esm_revision} (built in {built.build_s:.2f} s)"
        )

    def handover(self) -> Warm:
        """Stop building; the last snapshot built, the streams and ESM, for the router."""
        return self._inputs.warm(self.snapshot)
