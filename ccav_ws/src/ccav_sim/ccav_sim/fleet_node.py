"""ccav_sim fleet: simulated AVs that survey, request routes, drive them and report.

Simulated time: this node is the graph's only clock for simulated events. It advances
`step_s` of simulated time every `step_s / sim_rate` of wall time, publishes it on /clock
(rosgraph_msgs/Clock, so ROS tools may run with use_sim_time) and, signed, on /ccav/sim_clock
(what the router books by: /clock cannot carry a signature), and stamps every AvState,
rate report and TripResult with it; other nodes only react to those stamped messages.

Phases: survey (every directed road segment, both directions of a two-way road wherever they are
separate polylines, at every speed class, `min_samples` passes, so the rate map has enough reports
per bin; ccav_core.sim.fleet.survey_segments; batched on /ccav/rate_report_batches) -> wait until
the cell map and the ESM have converged (the rate map has received and judged every survey report,
by its /diagnostics; then a cell map at the latest ESM, neither changed for `settle_s`) -> trips:
the same random start/goal pairs (both inside the converged cells) for each algorithm, routed over
/ccav/get_routes (the trips that fit the free slots, in one batch on one routing snapshot), driven
at the ESM speeds (never above the v* that the controller of a segment's serving BS publishes
on /ccav/bs_<id>/cell_control), with /ccav/av_states, reports and, at the end,
/ccav/trip_results (P_c from the radio model at the speeds driven) -> done: the process exits 0 so
the launcher stops the graph.

Restarts: the launcher restarts a fleet that crashed (a signal, a non-zero status; not one that
refused its scenario, exit 78, or gave up without a cell map, exit 69). With `trip_journal_path`
(ccav launch sets it), the trip plan and every recorded trip are journaled
(ccav_core.sim.trip_journal): a restarted fleet skips the survey, waits for convergence again,
then drives only the planned trips without a result (those on the road at the crash from their
start; scripted radio events count from the restarted trips phase). Without a journal it starts
over, and the trips recorded before the crash are published again.

Scripted radio events (the scenario's ``events``): their times count from the start of the trips
phase; from each event's time on, the AVs measure, report and are judged under the changed
transmit power (ccav_core.sim.fleet), so their reports reshape the rate map's cells.

The node keeps the phases and wires its parts, each given what it needs: the survey
(ccav_sim.survey), the convergence check (ccav_sim.convergence), the trip plan
(ccav_sim.trip_plan), the route batch client with its retries (ccav_sim.route_requests), trips
held at their origin (ccav_sim.origin_holds), the TrackRoute client (ccav_sim.track_client),
the reports, AV states and trip results (ccav_sim.fleet_outputs) and the trip journal
(ccav_sim.fleet_journal)."""

from __future__ import annotations

import enum
import math

import numpy as np
from rclpy.duration import Duration
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from ccav_core.cells.types import CellMap
from ccav_core.model.scenario import require_usable, self_contained_yaml
from ccav_core.model.scenario_errors import UnusableNetworkError
from ccav_core.routing.facade import RouteResult, RouteStatus
from ccav_core.routing.registry import ALGORITHMS as ROUTING_ALGORITHMS
from ccav_core.sim.fleet import Fleet, StepOutput, TripRecord
from ccav_core.sim.route_retry import RouteRetryPolicy
from ccav_core.sim.trip_journal import JournalState
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_core.trust.identities import FLEET_ROLE
from ccav_core.trust.validation import MapBounds
from ccav_msgs.msg import CellControl, EffectiveSpeedMap, GammaCellMap, Scenario, SimClock
from ccav_ros.conversions import (
    InvalidSpeedMap,
    cell_map_from_msg,
    esm_from_msg,
    gamma_topic,
    verified_cell_control,
    verified_cell_map,
)
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.parameters import at_least, declare
from ccav_ros.qos import MAP_QOS
from ccav_ros.runtime import EXIT_CONFIGURATION_REFUSED, EXIT_GAVE_UP, main_for, request_stop
from ccav_ros.scenario_param import declare_gamma, declare_scenario
from ccav_ros.security import Security
from ccav_sim.convergence import Convergence, model_agreement
from ccav_sim.fleet_journal import JOURNAL_CLOCK_SLACK_S, FleetJournal
from ccav_sim.fleet_outputs import FleetOutputs, sim_stamp
from ccav_sim.origin_holds import OriginHolds
from ccav_sim.route_requests import RouteRequests
from ccav_sim.survey import Survey
from ccav_sim.track_client import TrackClient
from ccav_sim.trip_plan import PlannedTrip, plan_trips

ACK_TIMEOUT_S = 10.0
FLEET_BATCH_ROUTES = (
    1000  # trips routed per /ccav/get_routes call (the router's default bound: 10,000)
)


def _names(algorithms: list[str]) -> str | None:
    """The `algorithms` check: known routing algorithms, at least one."""
    unknown = [a for a in algorithms if a not in ROUTING_ALGORITHMS]
    if unknown or not algorithms:
        return f"unknown {unknown}; use some of {list(ROUTING_ALGORITHMS)}" if unknown else "empty"
    return None


class Phase(enum.Enum):
    SURVEY = "survey"
    CONVERGING = "converging"
    TRIPS = "trips"
    DONE = "done"


class FleetNode(Node):
    """Drives the simulation; the state lives in ccav_core.sim.fleet.Fleet."""

    def __init__(self, **node_options) -> None:
        super().__init__("fleet", **node_options)
        self.scenario = declare_scenario(self)
        self.gamma_mbps = declare_gamma(self, self.scenario)
        self._init_trip_parameters()
        self._init_simulation()
        self._init_trip_bookkeeping()
        self._diagnostics = DiagnosticCounters(self)
        self.holds = OriginHolds(
            self._diagnostics, self.max_capacity_retries, self.capacity_retry_s
        )
        self.journal = FleetJournal(
            declare(self, "trip_journal_path"), self._diagnostics, self.get_logger()
        )
        self._resume(self.journal.resumed)
        self._bounds = MapBounds.of(self.scenario.network, 0.0)
        self._size_bounds = MessageSizeBounds.of(self.scenario.network, len(self.scenario.bs_xy_m))
        self._security = Security(
            self, self._diagnostics, self._size_bounds, FLEET_ROLE, keyring=True
        )  # the AVs' and BSs' keys; its own signs the trip results
        self._init_outputs()
        self._init_inputs()
        self.create_timer(self.step_s / self.sim_rate, self._tick)
        try:
            require_usable(self.scenario)  # the CLI refuses such a scenario before starting us
        except UnusableNetworkError as error:
            self._refuse(error)

    def _init_trip_parameters(self) -> None:
        """The run's parameters: trips, pacing, survey, convergence, tracking, capacity and route
        retries."""
        self.algorithms = list(declare(self, "algorithms", check=_names))
        self.trips_per_algorithm = declare(self, "trips_per_algorithm")
        self.max_concurrent_trips = declare(self, "max_concurrent_trips")
        self.step_s = declare(self, "step_s")
        self.sim_rate = declare(self, "sim_rate")
        self.survey_passes = declare(self, "min_samples", default=self.scenario.min_samples)
        self.report_subscribers = declare(self, "report_subscribers")
        self.route_timeout_s = declare(self, "route_timeout_s")
        self.settle_s = declare(self, "settle_s")
        self.convergence_timeout_s = declare(self, "convergence_timeout_s")
        self.track_routes = declare(self, "track_routes")
        self.track_goal_timeout_s = declare(self, "track_goal_timeout_s")
        self.capacity_blind = declare(self, "capacity_blind")
        self.max_capacity_retries = declare(self, "max_capacity_retries")
        self.capacity_retry_s = declare(self, "capacity_retry_s")
        first_retry_s = declare(self, "route_retry_s")
        self._route_retry = RouteRetryPolicy(
            declare(self, "max_route_retries"),
            first_retry_s,
            declare(self, "route_retry_max_s", check=at_least(first_retry_s, "route_retry_s")),
        )
        self.exit_when_done = declare(self, "exit_when_done")

    def _init_simulation(self) -> None:
        """The simulated AVs (ccav_core.sim.fleet.Fleet), the radio and its scripted events, the
        simulated clock and the survey (ccav_sim.survey)."""
        seed = declare(self, "seed")
        bs_per_report = declare(self, "bs_per_report")
        gps_noise_m = declare(self, "gps_noise_m")
        self.radio = self.scenario.radio_model()
        self.radio_schedule = self.scenario.radio_schedule()  # scripted events over time
        self.fleet = Fleet(
            self.scenario.network,
            self.radio,
            self.gamma_mbps,
            self.scenario.epsilon,
            self.scenario.bin_length_m,
            seed,
            bs_per_report,
            gps_noise_m,
            schedule=self.radio_schedule,
        )
        self._radio_epoch = 0  # scripted radio events applied so far
        self.rng = np.random.default_rng(seed)
        self.t_s = self.get_clock().now().nanoseconds / 1e9  # simulated time starts at wall time
        self.phase = Phase.SURVEY
        self.survey = Survey(self.scenario, self.survey_passes, self.radio, self.report_subscribers)

    def _init_trip_bookkeeping(self) -> None:
        """What converging and the trips keep: the ESM and cells seen, the queued trips, the
        results."""
        self.esm_speeds_mps = np.array(self.scenario.esm_speeds_mps)
        self.esm_revision = 0
        self.cell_map: GammaCellMap | None = None
        self._queue: list[PlannedTrip] = []
        self.results: list[TripRecord] = []

    def _init_outputs(self) -> None:
        """Publishers (clock, reports, AV states, results, the scenario) and the router's clients:
        route batches (ccav_sim.route_requests) and tracked routes (ccav_sim.track_client)."""
        self._clock_publisher = self.create_publisher(Clock, "/clock", 10)
        self._sim_clock_publisher = self.create_publisher(SimClock, "sim_clock", 10)
        self.outputs = FleetOutputs(self, self._security, self._diagnostics, self.gamma_mbps)
        self.route_requests = RouteRequests(
            self,
            self._security,
            self._diagnostics,
            self._route_retry,
            self.route_timeout_s,
            self.gamma_mbps,
            self.capacity_blind,
            self._wall_s,
        )
        self.track_client = TrackClient(
            self,
            self._security,
            self._diagnostics,
            self.scenario.network,
            self.gamma_mbps,
            self.track_routes,
            self.outputs.credential,
            lambda av, segment_ids, reason: self.fleet.reroute(av, segment_ids, self.t_s, reason),
            lambda: sim_stamp(self.t_s),
            self._route_retry,
            self.track_goal_timeout_s,
            self._wall_s,
        )
        # the scenario itself, road network file and BS sites embedded, so that a recording
        # can be evaluated alone, anywhere (ccav eval)
        self._security.publish(
            self.create_publisher(Scenario, "scenario", MAP_QOS),
            Scenario(data=self_contained_yaml(self.scenario)),
        )

    def _init_inputs(self) -> None:
        """Subscriptions: the ESM, every BS's cell control (its v*; each segment's serving BS), the
        cell map and the rate map's /diagnostics."""
        self._security.subscribe(EffectiveSpeedMap, "esm", self._on_esm, MAP_QOS)
        # as real AVs: each listens to the controller of the BS serving it (its v*)
        self._controller_speed_mps = np.full(len(self.scenario.bs_xy_m), np.inf)
        self._control_points: dict[int, tuple[int, int]] = {}  # BS -> (N, lanes) last published
        network = self.scenario.network
        midpoints = network.point_at(np.arange(network.n_segments), network.segment_length_m / 2)
        self._serving_bs = np.argmax(
            self.radio.large_scale_gain_db(midpoints), axis=1
        )  # per segment
        for bs_id in range(len(self.scenario.bs_xy_m)):
            self._security.subscribe(
                CellControl,
                f"bs_{bs_id}/cell_control",
                lambda message, topic_bs=bs_id: self._on_control(message, topic_bs),
                MAP_QOS,
                bs_id=bs_id,
            )
        self._security.subscribe(
            GammaCellMap, gamma_topic(self.gamma_mbps), self._on_cells, MAP_QOS
        )
        self.convergence = Convergence(
            self, self._security, self._diagnostics, self._size_bounds, self.settle_s
        )

    def _refuse(self, error: UnusableNetworkError) -> None:
        """A scenario no trip can use: one logged error, no survey, exit status 78 (never
        restarted)."""
        self.get_logger().error(f"scenario: {error}; stopping without trips")
        self.phase = Phase.DONE
        request_stop(exit_status=EXIT_CONFIGURATION_REFUSED)

    def _resume(self, state: JournalState) -> None:
        """A fleet restarted with a plan in its journal resumes it: no survey; its clock after
        every stamp the crashed fleet signed."""
        if state.clock_s is not None:
            self.t_s = max(self.t_s, state.clock_s + JOURNAL_CLOCK_SLACK_S)
        if state.plan is not None:
            self.phase = Phase.CONVERGING
            self.get_logger().info(
                f"restarted: {len(state.plan) - len(state.remaining())} of {len(state.plan)} "
                f"trips recorded before; no survey, driving the {len(state.remaining())} others"
            )
            self._diagnostics.increment("fleet_resumed")

    # ------------------------------------------------------------------ inputs
    def _on_esm(self, message: EffectiveSpeedMap) -> None:
        try:
            self.esm_speeds_mps = esm_from_msg(
                message, self.scenario.network.n_segments, self.esm_speeds_mps
            )
        except InvalidSpeedMap as error:
            self._diagnostics.reject(error, f"ESM revision {message.revision}")
            return
        self.esm_revision = message.revision
        self.convergence.esm_changed_wall_s = self._wall_s()

    def _on_control(self, message: CellControl, topic_bs_id: int) -> bool:
        """Take a verified, valid cell control of BS ``topic_bs_id``'s topic; whether it was
        accepted."""
        if not verified_cell_control(
            message,
            topic_bs_id,
            len(self._controller_speed_mps),
            self._diagnostics,
        ):
            return False
        if message.optimal_speed_mps > 0:
            self._controller_speed_mps[message.bs_id] = message.optimal_speed_mps
        point = (message.max_controllable_avs, message.lanes)
        if self._control_points.get(message.bs_id) != point:
            self._control_points[message.bs_id] = point
            self.convergence.controls_changed_wall_s = self._wall_s()
        return True

    def driven_speeds_mps(self) -> np.ndarray:
        """The ESM speed of each segment, never above the v* its serving BS's controller publishes."""
        return np.minimum(self.esm_speeds_mps, self._controller_speed_mps[self._serving_bs])

    def _on_cells(self, message: GammaCellMap) -> CellMap | None:
        """Take a verified, valid cell map; the map, or None when it was refused."""
        cells = verified_cell_map(
            message, self.gamma_mbps, self.scenario, self._bounds, self._diagnostics
        )
        if cells is None:
            return None
        self.cell_map = message
        self.convergence.cells_changed_wall_s = self._wall_s()
        return cells

    def _wall_s(self) -> float:
        return self.get_clock().now().nanoseconds / 1e9

    # ------------------------------------------------------------------ the tick
    def _tick(self) -> None:
        """One step of simulated time; while routes are being asked for (a batch unanswered,
        trips waiting to be asked again, or the router not up) the clock stands still: every AV
        departs at the time its route was asked at, as the router booked it (capacity-aware
        admission), whatever the router's wall-clock latency or restarts (same seed, same
        traffic)."""
        requests = self.route_requests
        if self.phase is not Phase.TRIPS or not (
            requests.pending or (self._queue and not requests.router_ready())
        ):
            self.t_s += self.step_s
        self.journal.clock(self.t_s)
        stamp = sim_stamp(self.t_s)
        self._diagnostics.publish_on(self._clock_publisher, Clock(clock=stamp))
        self._security.publish(self._sim_clock_publisher, SimClock(clock=stamp), refresh=False)
        if self.phase is Phase.SURVEY:
            self._survey_tick()
        elif self.phase is Phase.CONVERGING:
            self._converging_tick()
        elif self.phase is Phase.TRIPS:
            self._trips_tick()
        # the run's progress (ccav_bringup.progress.fleet_status draws it on the CLI); a new
        # phase is published at once, so that even a phase shorter than the period is seen
        new_phase = self._diagnostics.values.get("phase") != self.phase.value
        self._diagnostics.values.update(
            phase=self.phase.value,
            survey_passes_done=str(self.survey.traces_done),
            survey_passes_total=str(self.survey.traces_total),
            survey_reports=str(self.survey.reports),
            ratemap_reports_judged=self.convergence.ratemap_status.get("reports_judged", "0"),
            quiet_s=f"{self.convergence.quiet_s:.1f}",
            settle_s=f"{self.settle_s:g}",
            trips_done=str(self._trips_done()),
            trips_total=str(self.trips_per_algorithm * len(self.algorithms)),
            active_avs=str(len(self.fleet.active)),
            held_avs=str(len(self.holds)),
            retrying_trips=str(len(self.route_requests.retrying)),
        )
        if new_phase:
            self._diagnostics.publish()

    def _survey_tick(self) -> None:
        if self.survey.drive(self.fleet, self.outputs, self.t_s):
            self.get_logger().info(
                f"survey done: {self.survey.reports} reports; waiting for the cells to converge"
            )
            self.phase = Phase.CONVERGING

    def _converging_tick(self) -> None:
        """Once converged (ccav_sim.convergence), or once nothing moved for
        `convergence_timeout_s` (no report judged, no new map, ESM or control): the trips
        are planned (or resumed) and start; without a cell map by then the fleet gives up."""
        now_s = self._wall_s()
        cells = self.cell_map
        if not self.convergence.settled(
            now_s, cells, self.esm_revision, self._control_points, self.survey.reports
        ):
            if now_s - self.convergence.progress_s < self.convergence_timeout_s:
                return
            if cells is None:
                self.get_logger().error("no cell map after the survey: stopping")
                self.phase = Phase.DONE
                request_stop(exit_status=EXIT_GAVE_UP)
                return
            self.get_logger().warn(
                "cells and ESM did not settle in time: starting the trips anyway"
            )
        estimated = cell_map_from_msg(cells, self.scenario.network.segment_length_m)
        agreement = model_agreement(
            self.scenario, self.radio, estimated, self.esm_speeds_mps, self.gamma_mbps
        )
        self.get_logger().info(
            f"cells converged (revision {cells.revision}, ESM revision {self.esm_revision}, "
            f"{cells.reports_used} reports); covered road length agreement with the "
            f"radio model's cells: {agreement:.1%}"
        )
        self._diagnostics.values["cell_agreement_with_model"] = f"{agreement:.4f}"
        if self.journal.resumed.plan is not None:
            self._queue = self.journal.resumed.remaining()
        else:
            try:
                self._queue = plan_trips(
                    self.scenario,
                    estimated,
                    self.trips_per_algorithm,
                    self.algorithms,
                    self.rng,
                    self.get_logger().info,
                )
            except UnusableNetworkError as error:
                self._refuse(error)
                return
            self.journal.plan(self._queue)
        self.radio_schedule.origin_s = self.t_s  # scripted radio events count from here
        self.phase = Phase.TRIPS

    def _trips_tick(self) -> None:
        self._depart_held()
        requests = self.route_requests
        self._queue[:0] = requests.due_retries()  # asked first, in one batch
        room = self.max_concurrent_trips - len(self.fleet.active) - len(self.holds)
        if not requests.pending and self._queue and room > 0 and requests.router_ready():
            planned = self._queue[: min(room, FLEET_BATCH_ROUTES)]
            del self._queue[: len(planned)]
            requests.request(planned)
        for trip, response in requests.collect():
            self._start_answered(trip, response)
        self.track_client.resend_unanswered()
        self._announce_radio_events()
        out = self.fleet.step(self.t_s)
        self._publish_step(out)
        if not (self._queue or requests.pending or self.fleet.active or self.holds):
            self.phase = Phase.DONE
            self.get_logger().info(f"all {self._trips_done()} trips done")
            if self.exit_when_done:
                outputs = self.outputs
                for publisher in (
                    outputs.results,
                    outputs.reports,
                    outputs.states,
                ):  # delivered before we exit
                    if not publisher.wait_for_all_acked(Duration(seconds=ACK_TIMEOUT_S)):
                        self.get_logger().warn(
                            f"{publisher.topic_name}: not every subscriber acknowledged"
                        )
                request_stop()

    def _announce_radio_events(self) -> None:
        """A log line and a counter for each scripted radio event whose time has come."""
        schedule = self.radio_schedule
        epoch = int(schedule.epoch(self.t_s))
        for event in schedule.events[self._radio_epoch : epoch]:
            self.get_logger().info(
                f"radio event at t = {event.t_s:g} s of the trips: BS {event.bs_id}'s transmit "
                f"power changes by {event.change_db:+g} dB"
            )
            self._diagnostics.increment("radio_events_applied")
        self._radio_epoch = max(self._radio_epoch, epoch)

    def _start_answered(self, trip: PlannedTrip, response: RouteResult | None) -> None:
        """A trip's final answer (ccav_sim.route_requests): departs on its route, or waits at its
        origin (a capacity-aware delay; NO_CAPACITY: asked again later), or is recorded as not
        routed."""
        av_id, trip_id, algorithm, start, goal = trip
        if response is not None and response.status is RouteStatus.OK:
            if response.departure_delay_s > 0:  # capacity-aware: wait at the origin
                self.holds.delay(trip, response, self.t_s)
            else:
                self._depart(trip, response)
            return
        if (
            response is not None
            and response.status is RouteStatus.NO_CAPACITY
            and self.holds.retry_no_capacity(trip, self.t_s)
        ):
            return
        reason = (
            "no response"
            if response is None
            else f"status {response.status.value}: {response.message}"
        ) + f" ({self.route_requests.retries_spent(trip)} retries)"
        self._record(
            TripRecord(av_id, trip_id, algorithm, start, goal, math.nan, math.nan, 0.0, 0.0, ()),
            route_found=False,
        )
        self._diagnostics.increment(f"no_route_{algorithm}")
        self.get_logger().debug(f"{av_id}: {reason}")

    def _depart(self, trip: PlannedTrip, response: RouteResult) -> None:
        """Starts a routed trip now (and has the router track it)."""
        av_id, trip_id, algorithm, start, goal = trip
        self.fleet.start_trip(
            av_id,
            trip_id,
            algorithm,
            start,
            goal,
            response.trip_duration_s,
            list(response.segment_ids),
            self.driven_speeds_mps(),
            self.t_s,
        )
        self.track_client.track(av_id, trip_id, algorithm, start, goal, response.segment_ids)

    def _depart_held(self) -> None:
        """Held trips whose time has come: depart on their answer, or are routed again."""
        for trip, response in self.holds.due(self.t_s):
            if response is None:
                self._queue.insert(0, trip)
            else:
                self._depart(trip, response)

    # ------------------------------------------------------------------ outputs
    def _publish_step(self, out: StepOutput) -> None:
        stamp = sim_stamp(self.t_s)
        self.outputs.publish_reports(
            out.report_av_ids,
            out.report_bs_id,
            out.report_xy_m,
            out.report_speed_mps,
            out.report_rate_mbps,
            out.report_t_s,
            stamp,
        )
        for snapshot in out.states:
            self.track_client.driving(self.outputs.publish_state(snapshot, stamp))
        for record in out.finished:
            self.track_client.arrived(record)
            self._record(record, route_found=True)

    def _trips_done(self) -> int:
        """Trips recorded in this run, those recorded before a restart included."""
        return len(self.journal.resumed.recorded) + len(self.results)

    def _record(self, record: TripRecord, route_found: bool) -> None:
        self.journal.recorded(record.av_id, record.trip_id)
        self.results.append(record)
        self.outputs.publish_result(
            record,
            route_found,
            self.track_client.ever_tracked(record.av_id),
            self.holds.waited_s(record.av_id, record.trip_id),
            sim_stamp(self.t_s),
        )
        done, total = self._trips_done(), self.trips_per_algorithm * len(self.algorithms)
        if done % max(1, total // 10) == 0 or done == total:
            self.get_logger().info(f"trips: {done}/{total} done")


main = main_for(FleetNode)
