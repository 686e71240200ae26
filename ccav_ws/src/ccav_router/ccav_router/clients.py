"""The router's route clients: who asks (authenticated), and how much routing each may take.

With security on, a GetRoute or GetRoutes request must carry a keyring route client's HMAC
(`key_id`, `sequence`, `signature`: ccav_core.trust.authenticators.ClientAuthenticator); an
unsigned one is answered STATUS_UNAUTHENTICATED unless `anonymous_clients` is true (then every
anonymous caller shares one budget), and a request whose signature fails is refused whatever
that setting. With security off the claimed `key_id` names the budget (unchecked). Each client's
routing work is bounded by its token bucket of routing seconds (`client_work_rate`,
`client_work_burst_s`: ccav_core.routing.client_budget). Counters on /diagnostics:
`rejected_client_<reason>`, `deferred_client_budget`.
"""

from __future__ import annotations

import threading
import time

from rclpy.node import Node

from ccav_core.routing.client_budget import ANONYMOUS, ClientBudgets, WorkBudget
from ccav_core.trust import authenticators
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.message_signing import canonical_bytes
from ccav_ros.parameters import declare
from ccav_ros.security import Security


class RouteClients:
    """Authentication and work budgets of the router's route requests; thread-safe."""

    def __init__(self, node: Node, security: Security, diagnostics: DiagnosticCounters) -> None:
        self._node, self._security, self._diagnostics = node, security, diagnostics
        self.anonymous_allowed = declare(node, "anonymous_clients")
        self._budgets = ClientBudgets(
            WorkBudget(declare(node, "client_work_rate"), declare(node, "client_work_burst_s"))
        )
        self._lock = threading.Lock()
        self._authenticator = (
            authenticators.ClientAuthenticator(security.keyring) if security.enabled else None
        )
        if self._authenticator is not None:  # rotated or revoked client keys, live
            security.on_keys_changed(lambda: self._authenticator.set_keyring(security.keyring))

    def client_of(self, request, service: str) -> str | None:
        """The budget ``request`` (GetRoute or GetRoutes) is served from, or None when it is
        refused (counted as rejected_client_<reason>, logged)."""
        if self._authenticator is None:
            return request.key_id or ANONYMOUS
        signed = bool(request.key_id or len(request.signature))
        if not signed and self.anonymous_allowed:
            return ANONYMOUS
        with self._lock:
            reason = self._authenticator.check(
                service,
                request.key_id,
                canonical_bytes(request),
                bytes(request.signature),
                request.sequence,
                time.time_ns(),
            )
        if reason is None:
            return request.key_id
        self._diagnostics.increment(f"rejected_client_{reason}")
        self._node.get_logger().warn(
            f"refused a {service} request from {request.key_id!r:.40}: {reason}",
            throttle_duration_sec=5.0,
        )
        return None

    def refusal(self) -> str:
        """The message of a refused request."""
        hint = (
            "sign it with a keyring route client's key (ccav route --live --keys DIR)"
            if not self.anonymous_allowed
            else "its client signature failed"
        )
        return f"unauthenticated: {hint}"

    def available_s(self, client: str) -> float:
        """Routing seconds ``client`` may use now (<= 0: defer its requests)."""
        with self._lock:
            return self._budgets.available_s(client, time.monotonic())

    def wait_s(self, client: str) -> float:
        with self._lock:
            return self._budgets.wait_s(client, time.monotonic())

    def spend(self, client: str, work_s: float) -> None:
        with self._lock:
            self._budgets.spend(client, work_s, time.monotonic())
            self._diagnostics.values["route_clients"] = str(self._budgets.clients)

    def deferred(self, count: int) -> None:
        self._diagnostics.increment("deferred_client_budget", count)
