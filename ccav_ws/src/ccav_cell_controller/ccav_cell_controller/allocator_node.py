"""ccav_cell_controller allocator: channels across cells (Lemma 2) and the ESM.

Gathers every controller's /ccav/bs_<id>/cell_control and the cell map, solves Lemma 2 over
the one-way roads crossing the cells and every BS serving them, 0 channels or not
(ccav_core.cctc.traffic_geometry.lemma2_problem, ccav_core.cctc.channel_allocation, HiGHS) and
publishes /ccav/channel_allocation (parameter `objective`: Lemma 2's, or `equal_split`, the
paper's baseline B_0 / n, to drive the same traffic under both); builds the effective speed map from the controllers' v*
(ccav_core.cctc.esm), damped so that the loop cells -> v* -> ESM cannot oscillate (a segment
slows down at once and speeds up only after a hold that doubles on each reversal:
ccav_core.cctc.esm_damping), and publishes /ccav/esm with a new revision whenever it changes
(both revisions count on from a wall-clock floor, so a restarted allocator never goes back:
ccav_core.revision). Both topics are transient local, for late joiners (router, rate map,
controllers). Cell maps and cell controls are validated on arrival (ccav_core.trust.validation);
a bad one is ignored, counted as rejected_<reason> on /diagnostics and logged.
"""

from __future__ import annotations

import time

import numpy as np
from rclpy.node import Node

from ccav_core.cctc.cell_kpi import (
    CellGeometry,
    InvalidCctcParameters,
    cell_sum_flow_av_per_min,
    max_avs_per_channel,
)
from ccav_core.cctc.channel_allocation import (
    ALLOCATOR_OBJECTIVES,
    ChannelAllocationError,
    allocate,
)
from ccav_core.cctc.esm import effective_speed_map
from ccav_core.cctc.esm_damping import EsmDamper, EsmDamping, EsmDampingError
from ccav_core.cctc.traffic_geometry import lemma2_problem, roads_through_cells
from ccav_core.revision import revision_floor
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_core.trust.identities import ALLOCATOR_ROLE
from ccav_core.trust.validation import InvalidInput, MapBounds
from ccav_msgs.msg import CellControl, EffectiveSpeedMap, GammaCellMap
from ccav_msgs.msg import ChannelAllocation as ChannelAllocationMsg
from ccav_ros.conversions import (
    CellMapStream,
    cctc_parameters_from_msg,
    esm_to_msg,
    gamma_topic,
    verified_cell_control,
    verified_cell_map,
)
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.parameters import at_least, declare, one_of, positive
from ccav_ros.qos import MAP_QOS, tunable_publisher
from ccav_ros.runtime import main_for
from ccav_ros.scenario_param import declare_gamma, declare_scenario
from ccav_ros.security import Security


def flow_per_channel_av_per_min(control: CellControl) -> float:
    """phi_i: the cell's sum traffic flow with one channel at its v* (eq. flow, B = 1)."""
    parameters = cctc_parameters_from_msg(control.parameters)
    speed_mps = control.optimal_speed_mps
    return float(
        cell_sum_flow_av_per_min(
            max_avs_per_channel(speed_mps, parameters),
            speed_mps,
            CellGeometry(control.lanes, control.road_area_m2),
            parameters,
        )
    )


class AllocatorNode(Node):
    """The area's traffic control centre: Lemma 2 and the ESM."""

    def __init__(self, **node_options) -> None:
        super().__init__("allocator", **node_options)
        self.scenario = declare_scenario(self)
        self.gamma_mbps = declare_gamma(self, self.scenario)
        self.total_channels = declare(self, "total_channels", check=positive)
        self.objective = declare(self, "objective", check=one_of(list(ALLOCATOR_OBJECTIVES)))
        granularity = declare(self, "granularity_channels")
        self.granularity = granularity if granularity > 0 else None
        period_s = declare(self, "solve_period_s")
        rise_hold_s = declare(self, "esm_rise_hold_s")
        damping = EsmDamping(
            rise_hold_s,
            declare(self, "esm_max_rise_hold_s", check=at_least(rise_hold_s, "esm_rise_hold_s")),
        )
        self._esm_damper = EsmDamper(self.scenario.network.n_segments, damping)
        self._esm_proposal_mps: np.ndarray | None = None
        self._diagnostics = DiagnosticCounters(self)
        self._bounds = MapBounds.of(self.scenario.network, 0.0)
        self._security = Security(
            self,
            self._diagnostics,
            MessageSizeBounds.of(self.scenario.network, len(self.scenario.bs_xy_m)),
            ALLOCATOR_ROLE,
        )
        self._controls: dict[int, CellControl] = {}
        self._cell_map = None
        self._solved_inputs = None
        # never below what this node published before a restart (ccav_core.revision)
        self._allocation_revision = self._esm_revision = revision_floor(time.time())
        self._esm_speeds_mps: np.ndarray | None = None
        self._allocation = tunable_publisher(
            self, ChannelAllocationMsg, "channel_allocation", MAP_QOS
        )
        self._esm = tunable_publisher(self, EffectiveSpeedMap, "esm", MAP_QOS)
        self._cell_stream = CellMapStream(self.scenario.network, self.scenario.bs_xy_m)
        self._security.subscribe(
            GammaCellMap, gamma_topic(self.gamma_mbps), self._on_cells, MAP_QOS
        )
        for bs_id in range(len(self.scenario.bs_xy_m)):
            self._security.subscribe(
                CellControl,
                f"bs_{bs_id}/cell_control",
                lambda message, topic_bs=bs_id: self._on_control(message, topic_bs),
                MAP_QOS,
                bs_id=bs_id,
            )
        self.create_timer(period_s, self._solve)

    def _on_cells(self, message: GammaCellMap) -> None:
        cells = verified_cell_map(
            message,
            self.gamma_mbps,
            self.scenario,
            self._bounds,
            self._diagnostics,
            self._cell_stream,
        )
        if cells is not None:
            self._cell_map = cells

    def _on_control(self, message: CellControl, topic_bs_id: int) -> None:
        if not verified_cell_control(
            message, topic_bs_id, len(self.scenario.bs_xy_m), self._diagnostics
        ):
            return
        try:
            if (
                message.optimal_speed_mps > 0 and message.lanes > 0
            ):  # what _solve uses: it must compute
                with np.errstate(all="ignore"):
                    if not np.isfinite(flow_per_channel_av_per_min(message)):
                        raise InvalidInput(
                            "invalid_cell_control", "no finite flow at this operating point"
                        )
        except (InvalidInput, InvalidCctcParameters) as error:
            self._diagnostics.reject(error, f"cell control of BS {topic_bs_id}")
            return
        self._controls[message.bs_id] = message

    def _solve(self) -> None:
        if self._cell_map is None:
            return
        controls = {
            bs: c for bs, c in self._controls.items() if c.optimal_speed_mps > 0 and c.lanes > 0
        }
        inputs = (
            self._cell_map.revision,
            tuple(
                sorted(
                    (bs, c.optimal_speed_mps, flow_per_channel_av_per_min(c), c.lanes)
                    for bs, c in controls.items()
                )
            ),
        )
        if inputs != self._solved_inputs:
            self._solved_inputs = inputs
            self._esm_proposal_mps = effective_speed_map(
                self.scenario.network,
                self._cell_map,
                {bs: c.optimal_speed_mps for bs, c in controls.items()},
            )
            if controls:
                self._publish_allocation(controls)
        self._publish_esm()  # every period: a damped rise may have come due

    def _publish_esm(self) -> None:
        try:
            speeds = self._esm_damper.update(self._esm_proposal_mps, time.monotonic())
        except EsmDampingError as error:
            self._diagnostics.increment("error_esm")
            self.get_logger().error(f"ESM not updated: {error}", throttle_duration_sec=10.0)
            return
        self._diagnostics.values["esm_reversals"] = str(self._esm_damper.reversals)
        self._diagnostics.values["esm_rises_pending"] = str(self._esm_damper.pending_rises)
        if self._esm_speeds_mps is not None and np.array_equal(speeds, self._esm_speeds_mps):
            return
        self._esm_speeds_mps = speeds
        self._esm_revision += 1
        self._security.publish(
            self._esm, esm_to_msg(speeds, self._esm_revision, self.get_clock().now().to_msg())
        )
        self._diagnostics.values["esm_revision"] = str(self._esm_revision)

    def _publish_allocation(self, controls: dict[int, CellControl]) -> None:
        # L from this cell map (a controller may still hold an older one)
        cells, roads = lemma2_problem(
            roads_through_cells(self.scenario.network, self._cell_map),
            {bs: flow_per_channel_av_per_min(c) for bs, c in controls.items()},
        )
        try:
            result, objective = allocate(
                cells,
                roads,
                self.total_channels,
                objective=self.objective,
                granularity_channels=self.granularity,
            )
        except ChannelAllocationError as error:
            self._diagnostics.increment("error_allocation")
            self.get_logger().error(
                f"channel allocation failed: {error}", throttle_duration_sec=10.0
            )
            return
        self._allocation_revision += 1
        message = ChannelAllocationMsg(
            revision=self._allocation_revision,
            objective=objective,
            total_channels=self.total_channels,
            granularity=self.granularity or 0.0,
            bs_ids=[int(c.name) for c in cells],
            channels=[float(result.channels[c.name]) for c in cells],
            cell_flows_av_per_min=[
                float(result.flows.cell_flows_av_per_min[c.name]) for c in cells
            ],
            road_throughput_av_per_min=float(result.flows.throughput_av_per_min),
        )
        message.header.stamp = self.get_clock().now().to_msg()
        self._security.publish(self._allocation, message)
        self._diagnostics.values["allocation_revision"] = str(self._allocation_revision)


main = main_for(AllocatorNode)
