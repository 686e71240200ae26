"""The router's routing inputs: the cell map of every configured gamma and the ESM, subscribed
through the node's Security (signature, freshness, size bound), validated
(ccav_core.trust.validation; refusals counted by reason on /diagnostics) and handed to a
SnapshotBuilder. Used by the router and by its warm standby (ccav_router.standby), which hands
what it holds (``Warm``) to the router it wakes as. ``interpreted`` (the standby): every kernel
they call (the initial build, the walk over a map's bytes, the builds) runs as Python
(ccav_core.kernels.interpreted: the same results without importing numba).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from rclpy.node import Node

from ccav_core.kernels import interpreted as interpreted_kernels
from ccav_core.model.scenario import Scenario
from ccav_core.routing.facade import RoutingSnapshot, build_snapshot
from ccav_core.trust.validation import InvalidInput, MapBounds, check_topic
from ccav_msgs.msg import EffectiveSpeedMap, GammaCellMap
from ccav_ros.conversions import (
    CellMapStream,
    InvalidCellMap,
    InvalidSpeedMap,
    esm_from_msg,
    gamma_topic,
)
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.qos import MAP_QOS
from ccav_ros.security import Security
from ccav_router.snapshot_builder import Built, SnapshotBuilder


@dataclass(frozen=True)
class Warm:
    """What a warm standby built: the last snapshot, each gamma's stream, the last ESM, and the
    digests of the messages they came from (``Security.subscribe``'s ``delivered``: the woken
    router neither decodes nor converts again the transient-local maps it receives anew)."""

    snapshot: RoutingSnapshot
    cell_streams: dict[float, CellMapStream]
    esm_speeds_mps: np.ndarray
    delivered: dict[str, bytes]


class RoutingInputs:
    """Subscribes, validates and builds the routing inputs (module docstring); each finished
    build goes to ``on_built`` on the executor."""

    def __init__(
        self,
        node: Node,
        scenario: Scenario,
        security: Security,
        diagnostics: DiagnosticCounters,
        snap_bounds: Callable[[], MapBounds],
        on_built: Callable[[Built], None],
        callback_group: MutuallyExclusiveCallbackGroup,
        warm: Warm | None = None,
        interpreted: bool = False,
    ) -> None:
        self._node, self._scenario, self._diagnostics = node, scenario, diagnostics
        self._snap_bounds = snap_bounds
        self._interpreted = interpreted
        network = scenario.network
        with self._kernels():
            self.initial = (
                build_snapshot(network, scenario.esm_speeds_mps) if warm is None else warm.snapshot
            )
        self._esm_speeds_mps = (  # the last ESM handed in
            self.initial.esm_speeds_mps if warm is None else warm.esm_speeds_mps
        )
        self.cell_streams = (  # the last map of each gamma (Security's stream: kind and gamma)
            {g: CellMapStream(network, scenario.bs_xy_m) for g in scenario.gamma_levels_mbps}
            if warm is None
            else warm.cell_streams
        )
        self._delivered = {} if warm is None else warm.delivered  # Security.subscribe's
        self.builder = SnapshotBuilder(
            node, self.initial, scenario.gamma_mbps, on_built, interpreted=interpreted
        )
        for gamma_mbps in scenario.gamma_levels_mbps:
            security.subscribe(
                GammaCellMap,
                gamma_topic(gamma_mbps),
                lambda message, raw, topic_gamma=gamma_mbps: self._on_cells(
                    message, raw, topic_gamma
                ),
                MAP_QOS,
                with_bytes=True,
                callback_group=callback_group,
                delivered=self._delivered,
            )
        security.subscribe(
            EffectiveSpeedMap,
            "esm",
            self._on_esm,
            MAP_QOS,
            callback_group=callback_group,
            delivered=self._delivered,
        )

    def _kernels(self) -> contextlib.AbstractContextManager:
        """Where this thread runs the kernels: as Python when ``interpreted``."""
        return interpreted_kernels() if self._interpreted else contextlib.nullcontext()

    def warm(self, snapshot: RoutingSnapshot) -> Warm:
        """Stop building; what is held, with ``snapshot`` the last one built. The digests of
        the messages taken in go with it only when ``snapshot`` holds all of them (the builder
        idle); else the woken router takes every map in again."""
        idle = not self.builder.busy
        self.builder.close()
        delivered = dict(self._delivered) if idle else {}
        return Warm(snapshot, self.cell_streams, self._esm_speeds_mps, delivered)

    def _on_cells(self, message: GammaCellMap, raw: bytes, topic_gamma_mbps: float) -> None:
        """A new map of the gamma of its topic (``raw``: its bytes, where the cells' revisions
        are read): only the cells it changed are converted and validated (all of them for a
        gamma the scenario does not list)."""
        try:
            check_topic("GammaCellMap", "gamma_mbps", message.gamma_mbps, topic_gamma_mbps)
        except InvalidInput as error:
            self._diagnostics.reject(error, f"cell map revision {message.revision}")
            return
        stream = self.cell_streams.get(message.gamma_mbps) or CellMapStream(
            self._scenario.network, self._scenario.bs_xy_m
        )
        try:
            with self._kernels():
                cell_map = stream.accept(message, self._snap_bounds(), raw)
        except (InvalidCellMap, InvalidInput) as error:
            self._diagnostics.increment("rejected_cell_map")
            self._node.get_logger().error(
                f"ignoring cell map revision {message.revision}: {error}", throttle_duration_sec=5.0
            )
            return
        self._diagnostics.values["cells_converted"] = str(stream.converted)
        self.builder.submit(cell_map=cell_map)

    def _on_esm(self, message: EffectiveSpeedMap) -> None:
        try:
            speeds = esm_from_msg(message, self._scenario.network.n_segments, self._esm_speeds_mps)
        except InvalidSpeedMap as error:
            self._diagnostics.increment("rejected_esm")
            self._node.get_logger().error(
                f"ignoring ESM revision {message.revision}: {error}", throttle_duration_sec=5.0
            )
            return
        self._esm_speeds_mps = speeds
        self.builder.submit(esm=(speeds, message.revision))
