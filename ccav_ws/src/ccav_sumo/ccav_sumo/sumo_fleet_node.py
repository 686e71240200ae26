"""ccav_sumo fleet: ccav_sim's fleet node whose trips SUMO drives (docs/sumo.md).

Everything the kinematic fleet does stays as it is (ccav_sim.fleet_node: the survey, waiting for
the cells and ESM, the same random trips per algorithm over /ccav/get_routes, signed report
batches, AV states, trip results, the scenario); only the trips' motion comes from SUMO, through
ccav_core.sim.sumo_cosim.SumoFleet in lock step: each tick advances SUMO by `step_s` (= SUMO's
step length), so /clock (SUMO time + a fixed origin) is SUMO's clock, and every AV's reports,
state and P_c come from its SUMO position and speed. The clock stands still while routes are
being asked for, so the traffic does not depend on the router's latency (`_tick`). The survey
stays the kinematic drive of every road (the rate map's warm-up; SUMO starts with the first
trip).

Also here: the controllers' N (`max_controllable_avs` of /ccav/bs_<id>/cell_control) is each
BS's admission limit at departure (SumoFleet.set_admission_limit), over the road each BS serves
under the association rule on the current cell map (SumoFleet.set_association); a route SUMO rejects is
published as a trip without a route (`route_found` false), logged as an error and counted
(`sumo_rejected_routes`, /diagnostics), never replaced.
"""

from __future__ import annotations

import os
import pathlib
import tempfile

from ccav_core.cctc.association import serving_association
from ccav_core.cells.types import CellMap
from ccav_core.model.radio import RadioSchedule
from ccav_core.sim.sumo_cosim import SumoFleet, unrouted_record
from ccav_core.sim.sumo_network import RouteRejected
from ccav_core.sim.sumo_settings import SumoSettings
from ccav_msgs.msg import CellControl, GammaCellMap
from ccav_ros.parameters import declare
from ccav_ros.runtime import main_for
from ccav_sim.fleet_node import FleetNode


class _RejectingSumoFleet(SumoFleet):
    """A SumoFleet whose start_trip turns a rejected route into a rejection (take_rejections)
    instead of raising, so the fleet node's trip loop goes on."""

    def start_trip(self, av_id, trip_id, algorithm, start, goal, planned_duration_s, *args):
        try:
            super().start_trip(av_id, trip_id, algorithm, start, goal, planned_duration_s, *args)
        except RouteRejected as error:
            record = unrouted_record(av_id, trip_id, algorithm, start, goal, planned_duration_s)
            self._rejections.append((record, f"SUMO cannot drive the route: {error}"))


class SumoFleetNode(FleetNode):
    """The fleet node with SUMO driving the trips."""

    def __init__(self, **node_options) -> None:
        super().__init__(**node_options)
        gui = declare(self, "sumo_gui")
        if gui and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            self.get_logger().warn("sumo_gui: no display; running SUMO without its GUI")
            gui = False
        cache_dir = declare(self, "sumo_cache_dir")
        settings = SumoSettings(
            step_length_s=self.step_s,
            background_period_s=declare(self, "sumo_background_period_s"),
            background_end_s=declare(self, "sumo_background_end_s"),
            warmup_s=declare(self, "sumo_warmup_s"),
            time_to_teleport_s=declare(self, "sumo_time_to_teleport_s"),
            gui=gui,
            work_dir=pathlib.Path(cache_dir or pathlib.Path(tempfile.gettempdir(), "ccav_sumo")),
        )
        if self.radio_schedule.events:  # SUMO's fleet judges P_c on the nominal model only
            self.get_logger().warn("the scenario's scripted radio events are ignored under SUMO")
            self.radio_schedule = RadioSchedule(self.radio)
        self.fleet = _RejectingSumoFleet(
            self.scenario.network,
            self.scenario.network_file,
            self.radio,
            self.gamma_mbps,
            self.scenario.epsilon,
            int(self.get_parameter("seed").value),
            settings,
            self.fleet.bs_per_report,
            self.fleet.gps_noise_m,
        )
        self.get_logger().info(
            f"SUMO network {self.fleet.net.path} ({self.scenario.network.n_segments} edges), "
            f"background every {settings.background_period_s:g} s"
        )

    def _on_cells(self, message: GammaCellMap) -> CellMap | None:
        cells = super()._on_cells(message)
        if cells is not None:
            self.fleet.set_association(serving_association(self.scenario.network, cells))
        return cells

    def _on_control(self, message: CellControl, topic_bs_id: int) -> bool:
        accepted = super()._on_control(message, topic_bs_id)
        if accepted:
            self.fleet.set_admission_limit(message.bs_id, message.max_controllable_avs)
        return accepted

    def _publish_step(self, out) -> None:
        for record, reason in self.fleet.take_rejections():
            self.get_logger().error(f"{record.av_id}: route rejected: {reason}")
            self._diagnostics.increment("sumo_rejected_routes")
            self._record(record, route_found=False)
        super()._publish_step(out)
        if self.fleet.running:
            self._diagnostics.values.update(
                sumo_time_s=f"{self.fleet.sumo_time_s():.1f}",
                sumo_vehicles=str(self.fleet.vehicle_count()),
                sumo_av_teleports=str(self.fleet.teleports),
                sumo_changed_routes=str(self.fleet.changed_routes),
                sumo_admission_waits=str(self.fleet.admission_waits),
                sumo_off_road_samples=str(self.fleet.off_road_samples),
            )

    def destroy_node(self) -> None:
        self.fleet.close()
        super().destroy_node()


main = main_for(SumoFleetNode)
