"""ccav_cell_controller: the traffic controller of one BS (parameter `bs_id`).

Knows the road it serves (from /ccav/cell_maps/gamma_<g>: the covered road points its BS serves
under the association rule of ccav_core.cctc.association, whichever of its cells hold them),
hence its lanes L and road area C; applies its channels from /ccav/channel_allocation (an equal
share until one arrives); counts the AVs on the road it serves (/ccav/av_states, by their
segment and offset under the same rule); publishes /ccav/bs_<id>/cell_control with the
flow-maximising speed v* (Lemma 1, on one channel: exact numeric optimum, equal to the closed
form where its assumptions hold), L, C, N = N(B), B, F_m* and its admission state, whenever
it changes (checked on every input and every `publish_period_s`, when AVs time out; transient
local, so a late joiner gets the last one). v*, L and C are published whatever its channels, 0
included: the allocator needs them to give it channels again. Model parameters are ROS parameters, validated in
a parameter callback: a bad value is refused with its reason and the previous value stays.
Composed with the other controllers in one process, it shares one subscription of each input
topic with them (ccav_ros.shared_subscription). Every input message is validated first
(ccav_core.trust.validation); a bad one is ignored, counted as rejected_<reason> on
/diagnostics and logged.
"""

from __future__ import annotations

import copy

from rclpy.node import Node
from rclpy.parameter import Parameter

from ccav_core.cctc.association import Association, serving_association
from ccav_core.cctc.cell_kpi import (
    CctcParameters,
    InvalidCctcParameters,
    cell_admission,
    controller_operating_point,
)
from ccav_core.cctc.channel_allocation import Road
from ccav_core.cctc.traffic_geometry import cell_geometry, roads_through_cells
from ccav_core.cells.types import CellMap
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_core.trust.identities import controller_role
from ccav_core.trust.validation import (
    InvalidInput,
    MapBounds,
    bounded_name,
    check_allocation,
)
from ccav_msgs.msg import AvState, CellControl, ChannelAllocation, GammaCellMap
from ccav_ros.conversions import (
    CellMapStream,
    cctc_parameters_to_msg,
    gamma_topic,
    verified_cell_map,
)
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.parameters import declare, parameters_of, positive
from ccav_ros.qos import MAP_QOS, STREAM_QOS, tunable_publisher
from ccav_ros.runtime import main_for
from ccav_ros.scenario_param import declare_gamma, declare_scenario
from ccav_ros.security import Security
from ccav_ros.shared_subscription import create_shared_subscription

# ROS parameter name -> (default, description, minimum); the names are CctcParameters' fields
# (ccav_msgs/CctcParameters), checked together by CctcParameters on every change
# Lemma 1's model, applied at run time (rows of ccav_ros.parameter_table; ranges: bounds of each
# alone; CctcParameters checks the strict ones and lambda_m T_m < 1)
MODEL_PARAMETERS = (
    "alpha",
    "t_pilot_s",
    "t_slot_s",
    "message_rate_hz",
    "t_message_s",
    "mimo_users",
    "lane_width_m",
    "min_headway_m",
    "speed_limit_mps",
)
AV_STATE_TIMEOUT_S = 5.0


class CellControllerNode(Node):
    """One BS's CCTC: Lemma 1 on its own cell, with the channels Lemma 2 gave it."""

    def __init__(self, **node_options) -> None:
        super().__init__("cell_controller", **node_options)
        self.scenario = declare_scenario(self)
        self.bs_id = declare(self, "bs_id", max=len(self.scenario.bs_xy_m) - 1)
        if not 0 <= self.bs_id < len(self.scenario.bs_xy_m):
            raise ValueError(f"bs_id {self.bs_id} is not a BS of scenario {self.scenario.name!r}")
        self.gamma_mbps = declare_gamma(self, self.scenario)
        self.total_channels = declare(self, "total_channels", check=positive)
        period_s = declare(self, "publish_period_s")
        declare(self, "carrier_frequency_hz", default=self.scenario.radio.carrier_frequency_hz)
        for name in MODEL_PARAMETERS:
            declare(self, name)
        self._diagnostics = DiagnosticCounters(self, hardware_id=f"bs_{self.bs_id}")
        self._security = Security(
            self,
            self._diagnostics,
            MessageSizeBounds.of(self.scenario.network, len(self.scenario.bs_xy_m)),
            controller_role(self.bs_id),
        )
        parameters_of(self).guard(self._check_model)
        self.parameters = self._model_parameters({})
        self._bounds = MapBounds.of(self.scenario.network, 0.0)
        self._geometry = None
        self._association: Association | None = None
        self._channels = self.total_channels / len(self.scenario.bs_xy_m)
        self._av_seen_s: dict[str, float] = {}
        self._last: CellControl | None = None
        self._publisher = tunable_publisher(self, CellControl, "cell_control", MAP_QOS)
        self._cell_stream = CellMapStream(self.scenario.network, self.scenario.bs_xy_m)
        # The controllers are composed in one process: one subscription of each topic there.
        for message_type, topic, callback, qos in (
            (GammaCellMap, f"/ccav/{gamma_topic(self.gamma_mbps)}", self._on_cells, MAP_QOS),
            (ChannelAllocation, "/ccav/channel_allocation", self._on_allocation, MAP_QOS),
            (AvState, "/ccav/av_states", self._on_av_state, STREAM_QOS),
        ):
            create_shared_subscription(self, message_type, topic, callback, qos, self._security)
        self.create_timer(period_s, self._update)  # expires AVs; publishes only what changed
        self.add_post_set_parameters_callback(lambda _parameters: self._update())  # a model change

    def _model_parameters(self, changes: dict) -> CctcParameters:
        values = {
            p.name: p.value
            for p in self.get_parameters(["carrier_frequency_hz", *MODEL_PARAMETERS])
        }
        values.update(changes)
        return CctcParameters(**values)

    def _check_model(self, parameters: list[Parameter]) -> str | None:
        """The ccav_ros.parameters guard: the changed model must be a valid CctcParameters."""
        model = {
            p.name: p.value
            for p in parameters
            if p.name in MODEL_PARAMETERS or p.name == "carrier_frequency_hz"
        }
        try:
            if model:
                self._model_parameters(model)
        except InvalidCctcParameters as error:
            return str(error)
        return None

    def _on_cells(self, message: GammaCellMap) -> None:
        cells = verified_cell_map(
            message,
            self.gamma_mbps,
            self.scenario,
            self._bounds,
            self._diagnostics,
            self._cell_stream,
        )
        if cells is None:
            return
        self._association, roads = _served_roads(message, self.scenario.network, cells)
        self._geometry = cell_geometry(
            self.scenario.network,
            cells,
            self.bs_id,
            self.parameters.lane_width_m,
            roads,
            self._association,
        )
        self._update()

    def _on_allocation(self, message: ChannelAllocation) -> None:
        try:
            channels = check_allocation(
                list(message.bs_ids),
                list(message.channels),
                len(self.scenario.bs_xy_m),
                self.total_channels,
            )
        except InvalidInput as error:
            self._diagnostics.reject(error, f"channel allocation revision {message.revision}")
            return
        if self.bs_id in channels:
            self._channels = channels[self.bs_id]
            self._update()

    def _on_av_state(self, state: AvState) -> None:
        try:
            av_id = bounded_name(state.av_id, "av_id")
        except InvalidInput as error:
            self._diagnostics.reject(error, "an AV state")
            return
        association = self._association
        serving = -1 if association is None else association.bs_of(state.segment_id, state.offset_m)
        if serving == self.bs_id:  # the clock read only here: 1 of 21 controllers
            self._av_seen_s[av_id] = self.get_clock().now().nanoseconds / 1e9
        else:
            self._av_seen_s.pop(av_id, None)

    def _update(self) -> None:
        self.parameters = self._model_parameters({})
        message = CellControl(
            bs_id=self.bs_id,
            allocated_channels=self._channels,
            parameters=cctc_parameters_to_msg(self.parameters),
        )
        now_s = self.get_clock().now().nanoseconds / 1e9
        self._av_seen_s = {
            av: t for av, t in self._av_seen_s.items() if now_s - t <= AV_STATE_TIMEOUT_S
        }
        message.active_avs = len(self._av_seen_s)
        if self._geometry is not None:  # whatever its channels: Lemma 2 needs v*, L and C
            try:
                point = controller_operating_point(self.parameters, self._geometry, self._channels)
                admission = cell_admission(point.controllable_avs, message.active_avs)
            except InvalidCctcParameters as error:
                self.get_logger().warn(f"no operating point: {error}", throttle_duration_sec=10.0)
            else:
                message.optimal_speed_mps = point.speed_mps
                message.max_controllable_avs = point.controllable_avs
                message.cell_sum_flow_av_per_min = point.flow_av_per_min
                message.lanes = self._geometry.lanes
                message.road_area_m2 = self._geometry.road_area_m2
                message.admission_remaining = admission.remaining_avs
        if (
            message != self._last
        ):  # compared before stamping: content only (transient local keeps it)
            self._last = copy.deepcopy(message)
            message.header.stamp = self.get_clock().now().to_msg()
            self._security.publish(self._publisher, message)
            self._diagnostics.values["optimal_speed_mps"] = f"{message.optimal_speed_mps:.3f}"


# The association and Lemma 2's roads of the last cell map message, shared by the controllers
# of one process: a shared subscription hands them the same message object, and each controller's
# conversion of it is the same cell map, so the work is done once per map, not once per BS.
_last_served: list[tuple[GammaCellMap, Association, list[Road]]] = []


def _served_roads(
    message: GammaCellMap, network: RoadNetwork, cells: CellMap
) -> tuple[Association, list[Road]]:
    """``serving_association`` and ``roads_through_cells`` of ``cells`` (converted from
    ``message``), computed once per message object in this process."""
    if _last_served and _last_served[0][0] is message:
        return _last_served[0][1], _last_served[0][2]
    association = serving_association(network, cells)
    roads = roads_through_cells(network, cells, association)
    _last_served[:] = [(message, association, roads)]
    return association, roads


main = main_for(CellControllerNode)
