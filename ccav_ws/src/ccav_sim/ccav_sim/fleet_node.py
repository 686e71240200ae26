"""ccav_sim fleet: simulated AVs that survey, request routes, drive them and report.

Simulated time: this node is the graph's only clock for simulated events. It advances
`step_s` of simulated time every `step_s / sim_rate` of wall time, publishes it on /clock
(rosgraph_msgs/Clock, so any node may run with use_sim_time), and stamps every AvState,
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
transmit power (ccav_core.sim.fleet), so their reports reshape the rate map's cells."""

from __future__ import annotations

import contextlib
import enum
import math
import pathlib
from collections.abc import Callable

import numpy as np
from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.action import ActionClient
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String

from ccav_core.cells.model_cells import cells_from_model
from ccav_core.cells.types import CellMap, covered_length_agreement
from ccav_core.model.scenario import MIN_TRIP_RIS, require_usable, self_contained_yaml
from ccav_core.model.scenario_errors import UnusableNetworkError
from ccav_core.routing.batch import InvalidBatch
from ccav_core.routing.facade import RouteStatus
from ccav_core.routing.registry import ALGORITHMS as ROUTING_ALGORITHMS
from ccav_core.routing.tracking import track_status_name
from ccav_core.sim.fleet import Fleet, StepOutput, TripRecord, survey_traces
from ccav_core.sim.route_retry import RouteRetryPolicy, is_transient
from ccav_core.sim.trip import measure
from ccav_core.sim.trip_journal import JournalState, TripJournal, read_journal
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_core.trust.identities import FLEET_CLIENT, FLEET_ROLE, RATEMAP_ROLE
from ccav_core.trust.validation import MapBounds
from ccav_msgs.action import TrackRoute
from ccav_msgs.msg import (
    AvState,
    CellControl,
    EffectiveSpeedMap,
    GammaCellMap,
    RateReport,
    RateReportArray,
    TripResult,
)
from ccav_msgs.srv import GetRoutes
from ccav_ros.bounded import create_bounded_subscription
from ccav_ros.conversions import (
    InvalidSpeedMap,
    cell_map_from_msg,
    esm_from_msg,
    gamma_topic,
    verified_cell_control,
    verified_cell_map,
)
from ccav_ros.diagnostics import DIAGNOSTICS_TOPIC, DiagnosticCounters
from ccav_ros.message_signing import relay_of
from ccav_ros.parameters import at_least, declare
from ccav_ros.qos import MAP_QOS, REPORT_QOS, SERVICE_QOS, STREAM_QOS, tunable_publisher
from ccav_ros.route_batch import columns_of_response, request_columns
from ccav_ros.runtime import EXIT_CONFIGURATION_REFUSED, EXIT_GAVE_UP, main_for, request_stop
from ccav_ros.scenario_param import declare_gamma, declare_scenario
from ccav_ros.security import Security
from ccav_ros.service_calls import CALL_ATTEMPTS

ACK_TIMEOUT_S = 10.0
JOURNAL_CLOCK_SLACK_S = 10.0  # sim s: the journaled clock is never further behind than this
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


def sim_stamp(t_s: float) -> Time:
    seconds = math.floor(t_s)
    return Time(sec=int(seconds), nanosec=int(round((t_s - seconds) * 1e9)) % 1_000_000_000)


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
        self._journal, self._resumed = self._open_journal(declare(self, "trip_journal_path"))
        self._journaled_s = -math.inf  # the simulated time last journaled
        self._bounds = MapBounds.of(self.scenario.network, 0.0)
        self._size_bounds = MessageSizeBounds.of(self.scenario.network, len(self.scenario.bs_xy_m))
        self._security = Security(
            self, self._diagnostics, self._size_bounds, FLEET_ROLE, keyring=True
        )  # the AVs' and BSs' keys; its own signs the trip results
        self._credentials: dict[str, str] = {}  # simulated AV -> the keyring AV id it reports as
        self._init_outputs()
        self._init_inputs()
        self.create_timer(self.step_s / self.sim_rate, self._tick)
        try:
            require_usable(self.scenario)  # the CLI refuses such a scenario before starting us
        except UnusableNetworkError as error:
            self._refuse(error)

    def _init_trip_parameters(self) -> None:
        """The run's parameters (trips, pacing, survey, convergence, tracking, capacity and route
        retries) and the route-retry state."""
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
        self._converging_since_s: float | None = None
        self.track_routes = declare(self, "track_routes")
        self.capacity_blind = declare(self, "capacity_blind")
        self.max_capacity_retries = declare(self, "max_capacity_retries")
        self.capacity_retry_s = declare(self, "capacity_retry_s")
        first_retry_s = declare(self, "route_retry_s")
        self._route_retry = RouteRetryPolicy(
            declare(self, "max_route_retries"),
            first_retry_s,
            declare(self, "route_retry_max_s", check=at_least(first_retry_s, "route_retry_s")),
        )
        self._route_retries: dict[tuple[str, int], int] = {}  # trip -> transient answers retried
        self._retrying: list[tuple[str, int, str, int, int]] = []  # asked again at the due time
        self._retry_due_wall_s = 0.0
        self.exit_when_done = declare(self, "exit_when_done")

    def _init_simulation(self) -> None:
        """The simulated AVs (ccav_core.sim.fleet.Fleet), the radio and its scripted events, the
        simulated clock and the survey's traces."""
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
        self._survey = survey_traces(
            self.scenario.network,
            self.scenario.speed_classes_mps,
            self.survey_passes,
            self.scenario.bin_length_m,
        )
        self.survey_reports = 0
        self._survey_traces = 0
        self._survey_traces_total = self.survey_passes * len(self.scenario.speed_classes_mps)

    def _init_trip_bookkeeping(self) -> None:
        """What converging and the trips keep: the ESM and cells seen, the queued, held and
        in-flight trips, the results."""
        self._quiet_s = 0.0  # converging: how long the cells, ESM and controls have been still
        self.esm_speeds_mps = np.array(self.scenario.esm_speeds_mps)
        self.esm_revision = 0
        self._esm_changed_wall_s = None
        self.cell_map: GammaCellMap | None = None
        self._cells_changed_wall_s = 0.0
        self._queue: list[tuple[str, int, str, int, int]] = []
        # capacity-aware admission: trips held at their origin (departure s, trip, route answer)
        self._held: list[tuple[float, tuple[str, int, str, int, int], object]] = []
        self._origin_wait_s: dict[tuple[str, int], float] = {}  # trip -> held at origin [s]
        self._capacity_retries: dict[tuple[str, int], int] = {}
        self._batch: tuple | None = None  # (trips, future, sent wall s, attempt) in flight
        self.results: list[TripRecord] = []

    def _init_outputs(self) -> None:
        """Publishers (clock, reports, AV states, progress, results, the scenario) and the router's
        clients."""
        self._clock_publisher = self.create_publisher(Clock, "/clock", 10)
        self._reports = tunable_publisher(self, RateReportArray, "rate_report_batches", REPORT_QOS)
        self._states = tunable_publisher(self, AvState, "av_states", STREAM_QOS)
        # tracked AVs' progress for the router: on entering each RS and at arrival only
        self._progress = self.create_publisher(AvState, "track_progress", STREAM_QOS)
        self._progress_segment: dict[str, int] = {}  # tracked AV -> RS last announced
        self._results = self.create_publisher(TripResult, "trip_results", STREAM_QOS)
        self._router = self.create_client(GetRoutes, "get_routes", qos_profile=SERVICE_QOS)
        self._tracker = ActionClient(self, TrackRoute, "track_route")
        self._tracked: dict[str, object] = {}  # av_id -> its goal handle once accepted
        self._ever_tracked: set[str] = set()  # trips whose goal was sent (TripResult.tracked)
        # the scenario itself, road network file and BS sites embedded, so that a recording
        # can be evaluated alone, anywhere (ccav eval)
        self.create_publisher(String, "scenario", MAP_QOS).publish(
            String(data=self_contained_yaml(self.scenario))
        )

    def _init_inputs(self) -> None:
        """Subscriptions: the ESM, every BS's cell control (its v*; each segment's serving BS), the
        cell map and the rate map's /diagnostics."""
        self._security.subscribe(EffectiveSpeedMap, "esm", self._on_esm, MAP_QOS)
        # as real AVs: each listens to the controller of the BS serving it (its v*)
        self._controller_speed_mps = np.full(len(self.scenario.bs_xy_m), np.inf)
        self._control_points: dict[int, tuple[int, int]] = {}  # BS -> (N, lanes) last published
        self._controls_changed_wall_s = 0.0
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
        self._ratemap_status: dict[str, str] = {}  # the rate map's last /diagnostics values
        self._ratemap_drained_wall_s: float | None = None
        self._ratemap_status_genuine = self._security.status_checker(RATEMAP_ROLE)
        create_bounded_subscription(
            self,
            DiagnosticArray,
            DIAGNOSTICS_TOPIC,
            self._on_diagnostics,
            STREAM_QOS,
            self._size_bounds.max_bytes("DiagnosticArray"),
            self._diagnostics,
        )

    def _refuse(self, error: UnusableNetworkError) -> None:
        """A scenario no trip can use: one logged error, no survey, exit status 78 (never
        restarted)."""
        self.get_logger().error(f"scenario: {error}; stopping without trips")
        self.phase = Phase.DONE
        request_stop(exit_status=EXIT_CONFIGURATION_REFUSED)

    def _open_journal(self, path: str) -> tuple[TripJournal | None, JournalState]:
        """The trip journal and what it holds; a fleet restarted with a plan there resumes it:
        no survey. An unreadable journal is counted, logged and replaced (the trips start over)."""
        if not path:
            return None, JournalState()
        try:
            state = read_journal(pathlib.Path(path))
        except (OSError, ValueError) as error:
            self._diagnostics.increment("rejected_trip_journal")
            self.get_logger().error(f"ignoring the trip journal: {error}; starting over")
            with contextlib.suppress(OSError):
                pathlib.Path(path).unlink(missing_ok=True)
            state = JournalState()
        try:
            journal = TripJournal(pathlib.Path(path))
        except OSError as error:
            self._diagnostics.increment("error_trip_journal")
            self.get_logger().error(f"trip journal: {error}; a restart will start over")
            journal = None
        if state.clock_s is not None:  # after every stamp the crashed fleet signed
            self.t_s = max(self.t_s, state.clock_s + JOURNAL_CLOCK_SLACK_S)
        if state.plan is not None:
            self.phase = Phase.CONVERGING
            self.get_logger().info(
                f"restarted: {len(state.plan) - len(state.remaining())} of {len(state.plan)} "
                f"trips recorded before; no survey, driving the {len(state.remaining())} others"
            )
            self._diagnostics.increment("fleet_resumed")
        return journal, state

    # ------------------------------------------------------------------ inputs
    def _plan_trips(self, cells: CellMap) -> list[tuple[str, int, str, int, int]]:
        """The same random start/goal pairs for every algorithm (a fair comparison), drawn among
        the intersections inside the converged cells and inside the road network's largest
        strongly connected component: trips that start and end in coverage, and that the road
        network always joins (turn rules included). UnusableNetworkError when that component
        holds fewer than two RIs (no trip is possible)."""
        joined = set(self.scenario.network.largest_component.tolist())
        if len(joined) < MIN_TRIP_RIS:
            raise UnusableNetworkError(
                f"network: no trip is possible: its largest strongly connected component holds "
                f"{len(joined)} of {self.scenario.network.n_intersections} RIs"
            )
        self.get_logger().info(
            f"trip pairs drawn inside the largest strongly connected component of the road "
            f"network: {len(joined)} of {self.scenario.network.n_intersections} RIs"
        )
        covered = sorted(joined & set().union(*(cell.intersections for cell in cells.cells)))
        if len(covered) < 2:
            covered = sorted(joined)
        starts, goals = covered, covered
        demand = self.scenario.demand
        for name, region in (
            ("origins", demand and demand.origins),
            ("goals", demand and demand.goals),
        ):
            if region is not None:
                inside = region.intersections(self.scenario.network, covered)
                if not inside:
                    raise UnusableNetworkError(
                        f"demand.{name}: no covered RI of the largest strongly connected "
                        f"component within {region.radius_m:g} m of {list(region.center_m)}"
                    )
                starts, goals = (inside, goals) if name == "origins" else (starts, inside)
        if len(set(starts) | set(goals)) < 2:
            raise UnusableNetworkError("demand: origins and goals hold a single RI")
        pairs = []
        while len(pairs) < self.trips_per_algorithm:
            if starts is goals:  # anywhere covered: one draw of both (the paper's trips)
                start, goal = (starts[int(i)] for i in self.rng.integers(0, len(starts), size=2))
            else:
                start = starts[int(self.rng.integers(0, len(starts)))]
                goal = goals[int(self.rng.integers(0, len(goals)))]
            if start != goal:
                pairs.append((start, goal))
        return [
            (f"{algorithm}_{i}", i, algorithm, start, goal)
            for i, (start, goal) in enumerate(pairs)
            for algorithm in self.algorithms
        ]

    def _on_esm(self, message: EffectiveSpeedMap) -> None:
        try:
            self.esm_speeds_mps = esm_from_msg(
                message, self.scenario.network.n_segments, self.esm_speeds_mps
            )
        except InvalidSpeedMap as error:
            self._diagnostics.reject(error, f"ESM revision {message.revision}")
            return
        self.esm_revision = message.revision
        self._esm_changed_wall_s = self._wall_s()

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
            self._controls_changed_wall_s = self._wall_s()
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
        self._cells_changed_wall_s = self._wall_s()
        return cells

    def _on_diagnostics(self, message: DiagnosticArray) -> None:
        """The rate map's status, taken only when signed by the rate map (security on): a forged
        one cannot start the trips early (rejected_<reason>_DiagnosticStatus)."""
        for status in message.status:
            if status.name == f"{self.get_namespace().rstrip('/')}/ratemap" and (
                self._ratemap_status_genuine(DIAGNOSTICS_TOPIC, status)
            ):
                self._ratemap_status = {kv.key: kv.value for kv in status.values}

    def _ratemap_has_judged_the_survey(self) -> bool:
        """The rate map received every survey report, has none queued, and its cell maps reflect
        every report it accepted (its /diagnostics: reports_received, queued_reports, reports_judged;
        a rate map restarted since it last received a report has no reports_received: 0, which
        only a fleet resumed without a survey of its own accepts)."""
        status = self._ratemap_status
        try:
            return (
                int(status.get("reports_received", "0")) >= self.survey_reports
                and status["queued_reports"] == "0"
                and status["reports_judged"] == str(status.get("reports_accepted"))
            )
        except (KeyError, ValueError):
            return False

    def _wall_s(self) -> float:
        return self.get_clock().now().nanoseconds / 1e9

    # ------------------------------------------------------------------ the tick
    def _tick(self) -> None:
        """One step of simulated time; while routes are being asked for (a batch unanswered,
        trips waiting to be asked again, or the router not up) the clock stands still: every AV
        departs at the time its route was asked at, as the router booked it (capacity-aware
        admission), whatever the router's wall-clock latency or restarts (same seed, same
        traffic)."""
        if self.phase is not Phase.TRIPS or not (
            self._batch is not None
            or self._retrying
            or (self._queue and not self._router.service_is_ready())
        ):
            self.t_s += self.step_s
        if self._journal is not None and self.t_s > self._journaled_s + JOURNAL_CLOCK_SLACK_S:
            self._journaled_s = self.t_s  # before anything is stamped with it
            self._journal_write(TripJournal.write_clock, self.t_s)
        self._diagnostics.publish_on(self._clock_publisher, Clock(clock=sim_stamp(self.t_s)))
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
            survey_passes_done=str(self._survey_traces),
            survey_passes_total=str(self._survey_traces_total),
            survey_reports=str(self.survey_reports),
            ratemap_reports_judged=self._ratemap_status.get("reports_judged", "0"),
            quiet_s=f"{self._quiet_s:.1f}",
            settle_s=f"{self.settle_s:g}",
            trips_done=str(self._trips_done()),
            trips_total=str(self.trips_per_algorithm * len(self.algorithms)),
            active_avs=str(len(self.fleet.active)),
            held_avs=str(len(self._held)),
            retrying_trips=str(len(self._retrying)),
        )
        if new_phase:
            self._diagnostics.publish()

    def _survey_tick(self) -> None:
        if self._reports.get_subscription_count() < self.report_subscribers:
            return  # the rate map (and the recorder) must hear the survey from its first report
        trace = next(self._survey, None)
        if trace is None:
            self.get_logger().info(
                f"survey done: {self.survey_reports} reports; waiting for the cells to converge"
            )
            self.phase = Phase.CONVERGING
            return
        m = measure(
            self.radio, trace, self.fleet.rng, self.fleet.bs_per_report, self.fleet.gps_noise_m
        )
        self._survey_traces += 1  # one survey AV per trace (pass and speed): one vote per bin each
        self._publish_reports(
            [f"survey_{self._survey_traces}"] * len(m.bs_id),
            m.bs_id,
            m.xy_m,
            m.speed_mps,
            m.rate_mbps,
            m.t_s + self.t_s,
        )
        self.survey_reports += len(m.bs_id)

    def _converging_tick(self) -> None:
        """Converged: the rate map has judged the whole survey, a cell map at the latest ESM,
        every BS of the map has a cell control (N: capacity-aware routes), and none of them has
        changed for `settle_s` since."""
        now_s = self._wall_s()
        if self._converging_since_s is None:
            self._converging_since_s = now_s
        cells = self.cell_map
        if self._ratemap_drained_wall_s is None and self._ratemap_has_judged_the_survey():
            self._ratemap_drained_wall_s = (
                now_s  # under load, ingestion can lag the survey by minutes
            )
        quiet_since_s = max(
            self._converging_since_s,
            self._esm_changed_wall_s or 0.0,
            self._cells_changed_wall_s,
            self._controls_changed_wall_s,
            self._ratemap_drained_wall_s or math.inf,
        )
        self._quiet_s = max(0.0, now_s - quiet_since_s)
        converged = (
            cells is not None
            and cells.esm_revision == self.esm_revision
            and all(c.bs_id in self._control_points for c in cells.cells)
            and self._esm_changed_wall_s is not None
            and now_s - quiet_since_s >= self.settle_s
        )
        if not converged:
            if now_s - self._converging_since_s < self.convergence_timeout_s:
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
        model = cells_from_model(
            self.scenario.network,
            self.radio,
            self.scenario.bs_xy_m,
            self.esm_speeds_mps,
            self.gamma_mbps,
            self.scenario.epsilon,
            self.scenario.bin_length_m,
            cell_rule=self.scenario.cell_rule,
            handover_tolerance_m=self.scenario.handover_tolerance_m,
        )
        agreement = covered_length_agreement(self.scenario.network, estimated, model)
        self.get_logger().info(
            f"cells converged (revision {cells.revision}, ESM revision {self.esm_revision}, "
            f"{cells.reports_used} reports); covered road length agreement with the "
            f"radio model's cells: {agreement:.1%}"
        )
        self._diagnostics.values["cell_agreement_with_model"] = f"{agreement:.4f}"
        if self._resumed.plan is not None:
            self._queue = self._resumed.remaining()
        else:
            try:
                self._queue = self._plan_trips(estimated)
            except UnusableNetworkError as error:
                self._refuse(error)
                return
            self._journal_write(TripJournal.write_plan, self._queue)
        self.radio_schedule.origin_s = self.t_s  # scripted radio events count from here
        self.phase = Phase.TRIPS

    def _trips_tick(self) -> None:
        self._depart_held()
        if self._retrying and self._wall_s() >= self._retry_due_wall_s:
            self._queue[:0], self._retrying = self._retrying, []  # asked first, in one batch
        room = self.max_concurrent_trips - len(self.fleet.active) - len(self._held)
        if (
            self._batch is None
            and not self._retrying
            and self._queue
            and room > 0
            and self._router.service_is_ready()
        ):
            planned = self._queue[: min(room, FLEET_BATCH_ROUTES)]
            del self._queue[: len(planned)]
            self._request_routes(planned, attempt=1)
        if self._batch is not None:
            self._collect_routes()
        self._announce_radio_events()
        out = self.fleet.step(self.t_s)
        self._publish_step(out)
        if not (self._queue or self._batch or self._retrying or self.fleet.active or self._held):
            self.phase = Phase.DONE
            self.get_logger().info(f"all {self._trips_done()} trips done")
            if self.exit_when_done:
                for publisher in (
                    self._results,
                    self._reports,
                    self._states,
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

    def _request_routes(self, planned: list[tuple[str, int, str, int, int]], attempt: int) -> None:
        """One /ccav/get_routes batch for these trips: all routed on one routing snapshot."""
        _avs, trip_ids, algorithms, starts, goals = zip(*planned)
        requests = request_columns(
            starts,
            goals,
            [self.gamma_mbps] * len(planned),
            algorithms,
            seeds=trip_ids,
            capacity_blind=[self.capacity_blind] * len(planned),
        )
        request = self._security.sign_client_request(
            GetRoutes.Request(requests=requests, omit_paths=True),
            FLEET_CLIENT,
            self.resolve_service_name("get_routes"),
        )
        future = self._diagnostics.send("a route batch", lambda: self._router.call_async(request))
        if future is None:  # refused by rmw: resent at the next check, as an unanswered one
            self._batch = (planned, Future(), -math.inf, attempt)
            return
        self._batch = (planned, future, self._wall_s(), attempt)

    def _collect_routes(self) -> None:
        """Starts the trips of an answered batch; resends a batch without an answer in time
        (the reply path may still be being discovered), and gives up on it at once when the
        router has left the graph: its trips are then asked again later (`_retry_later`)."""
        planned, future, sent_s, attempt = self._batch
        router_up = self._router.service_is_ready()
        if future.done():
            answer = future.result()
        elif router_up and self._wall_s() - sent_s <= self.route_timeout_s:
            return
        else:
            self._router.remove_pending_request(future)
            if router_up and attempt < CALL_ATTEMPTS:
                self._diagnostics.increment("route_request_retries")
                self._request_routes(planned, attempt + 1)
                return
            answer = None
        self._batch = None
        refused = answer is not None and answer.status != GetRoutes.Response.STATUS_OK
        if refused:  # final: the same batch would be refused again
            self.get_logger().error(f"route batch refused: {answer.message}")
        responses = [None] * len(planned)
        if answer is not None and not refused:
            refused = True  # a malformed answer is as final, unless its answers fit
            try:
                results = columns_of_response(answer.responses).results()
            except (InvalidBatch, ValueError) as error:
                self._diagnostics.increment("rejected_route_batch")
                self.get_logger().error(f"malformed route batch answer: {error}")
            else:
                if len(results) == len(planned):
                    responses, refused = results, False
                else:
                    self._diagnostics.increment("rejected_route_batch")
                    self.get_logger().error(f"{len(results)} answers to {len(planned)} trips")
        for trip, response in zip(planned, responses):
            av_id, trip_id, algorithm, start, goal = trip
            if response is not None and response.status is RouteStatus.OK:
                self._route_retries.pop((av_id, trip_id), None)
                if response.departure_delay_s > 0:  # capacity-aware: wait at the origin
                    self._wait((av_id, trip_id), response.departure_delay_s)
                    self._held.append((self.t_s + response.departure_delay_s, trip, response))
                    self._diagnostics.increment("trips_held_at_origin")
                else:
                    self._depart(trip, response)
                continue
            status = None if response is None else response.status
            if not refused and self._retry_later(trip, status):
                continue
            retries = self._capacity_retries.get((av_id, trip_id), 0)
            if (
                response is not None
                and response.status is RouteStatus.NO_CAPACITY
                and retries < self.max_capacity_retries
            ):  # every BS on the way full within the delay bound: asked again later
                self._capacity_retries[(av_id, trip_id)] = retries + 1
                self._wait((av_id, trip_id), self.capacity_retry_s)
                self._held.append((self.t_s + self.capacity_retry_s, trip, None))
                self._diagnostics.increment("trips_no_capacity_retried")
                continue
            reason = (
                "no response"
                if response is None
                else f"status {response.status.value}: {response.message}"
            ) + f" ({self._route_retries.pop((av_id, trip_id), 0)} retries)"
            self._record(
                TripRecord(
                    av_id, trip_id, algorithm, start, goal, math.nan, math.nan, 0.0, 0.0, ()
                ),
                route_found=False,
            )
            self._diagnostics.increment(f"no_route_{algorithm}")
            self.get_logger().debug(f"{av_id}: {reason}")

    def _retry_later(
        self, trip: tuple[str, int, str, int, int], status: RouteStatus | None
    ) -> bool:
        """A transient answer (no map yet, no answer: ccav_core.sim.route_retry) within the
        trip's retry bound: the trip is asked again after the policy's backoff (with every trip
        waiting then); whether it will be. Counted: route_retries, route_retries_exhausted."""
        key = trip[:2]
        done = self._route_retries.get(key, 0)
        delay_s = self._route_retry.next_delay_s(status, done)
        if delay_s is None:
            if is_transient(status):
                self._diagnostics.increment("route_retries_exhausted")
            return False
        self._route_retries[key] = done + 1
        self._retrying.append(trip)
        self._retry_due_wall_s = max(self._retry_due_wall_s, self._wall_s() + delay_s)
        self._diagnostics.increment("route_retries")
        return True

    def _depart(self, trip: tuple[str, int, str, int, int], response) -> None:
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
        self._track(av_id, trip_id, algorithm, start, goal, response.segment_ids)

    def _wait(self, trip: tuple[str, int], wait_s: float) -> None:
        self._origin_wait_s[trip] = self._origin_wait_s.get(trip, 0.0) + wait_s

    def _depart_held(self) -> None:
        """Held trips whose time has come: depart on their answer, or are routed again."""
        due = [h for h in self._held if h[0] <= self.t_s]
        if not due:
            return
        self._held = [h for h in self._held if h[0] > self.t_s]
        for _due_s, trip, response in due:
            if response is None:
                self._queue.insert(0, trip)
            else:
                self._depart(trip, response)

    # ------------------------------------------------------------------ tracked routes
    def _track(
        self, av_id: str, trip_id: int, algorithm: str, start: int, goal: int, segment_ids
    ) -> None:
        """Has the router track a CC trip's route (the batch answer it drives) over
        /ccav/track_route; its progress: our AvStates."""
        if not (
            self.track_routes
            and ROUTING_ALGORITHMS[algorithm].is_cc
            and self._tracker.server_is_ready()
        ):
            return
        goal_message = TrackRoute.Goal(
            start_intersection=start,
            goal_intersection=goal,
            gamma_mbps=self.gamma_mbps,
            algorithm=algorithm,
            av_id=self._credential(av_id),  # with security on, the router binds it to the key
            trip_id=trip_id,
            segment_ids=segment_ids,
        )
        self._security.sign_av_message(goal_message, goal_message.av_id)
        self._tracked[av_id] = None
        self._ever_tracked.add(av_id)
        sent = self._diagnostics.send(
            f"{av_id}'s TrackRoute goal",
            lambda: self._tracker.send_goal_async(
                goal_message,
                feedback_callback=lambda m, av=av_id: self._on_reroute(av, m.feedback),
            ),
        )
        if sent is None:  # refused by rmw: the trip drives untracked
            self._tracked.pop(av_id, None)
            return
        sent.add_done_callback(lambda future, av=av_id: self._on_track_accepted(av, future))
        self._diagnostics.increment("tracked_trips")

    def _on_track_accepted(self, av_id: str, future) -> None:
        handle = future.result()
        if handle is None or not handle.accepted or av_id not in self._tracked:
            if handle is not None and handle.accepted:  # the trip ended meanwhile
                self._cancel(av_id, handle)
            self._tracked.pop(av_id, None)
            return
        self._tracked[av_id] = handle
        result = self._diagnostics.send(
            f"{av_id}'s TrackRoute result request", handle.get_result_async
        )
        if result is not None:  # else the track goes on, its result uncounted
            result.add_done_callback(
                lambda result: self._diagnostics.increment(
                    f"track_result_{track_status_name(result.result().result.status).lower()}"
                )
            )

    def _cancel(self, av_id: str, handle) -> None:
        """Cancel a track (refused by rmw: the router ends it once the AV's progress stops)."""
        self._diagnostics.send(f"{av_id}'s TrackRoute cancel", handle.cancel_goal_async)

    def _on_reroute(self, av_id: str, feedback: TrackRoute.Feedback) -> None:
        """Drives a re-route: the rest of the trip from the AV's current RS (feedback's first)."""
        if feedback.reason == TrackRoute.Feedback.REASON_INITIAL:
            return
        if self.fleet.reroute(av_id, list(feedback.segment_ids), self.t_s, feedback.reason):
            self._diagnostics.increment("reroutes_taken")
            self.get_logger().info(f"{av_id}: re-routed ({feedback.message})")
            return
        self._diagnostics.increment("reroutes_too_late")  # the AV has left that RS: stop tracking
        handle = self._tracked.pop(av_id, None)
        if handle is not None:
            self._cancel(av_id, handle)

    def _arrived(self, record: TripRecord) -> None:
        """A tracked trip's last progress: at the end of its last RS, so the router sees it arrive."""
        self._progress_segment.pop(record.av_id, None)
        if self._tracked.pop(record.av_id, False) is False or not record.segment_ids:
            return
        last = record.segment_ids[-1]
        state = AvState(
            av_id=record.av_id,
            trip_id=record.trip_id,
            segment_id=last,
            offset_m=float(self.scenario.network.segment_length_m[last]),
            serving_bs_id=-1,
        )
        state.header.stamp = sim_stamp(self.t_s)
        state.header.frame_id = "map"
        state.pose.position.x, state.pose.position.y = self.scenario.network.point_at(
            last, state.offset_m
        ).tolist()
        self._publish_progress(state)

    def _publish_progress(self, state: AvState) -> None:
        """A tracked AV's progress under the identity and key its TrackRoute goal named."""
        state.av_id = self._credential(state.av_id)
        self._diagnostics.publish_on(
            self._progress, self._security.sign_av_message(state, state.av_id)
        )

    # ------------------------------------------------------------------ outputs
    def _credential(self, av: str) -> str:
        """The AV id a simulated AV reports under: with security on, a keyring AV of its own
        (in order of first use; reused cyclically when the keyring has fewer AVs, with a warning)."""
        if self._security.keyring is None:
            return av
        credential = self._credentials.get(av)
        if credential is None:
            ids = sorted(self._security.keyring.avs)
            if not ids:  # every AV revoked: unsigned, refused by its receivers
                return av
            if len(self._credentials) == len(ids):
                self.get_logger().warn(
                    f"more simulated AVs than the keyring's {len(ids)}: reusing ids", once=True
                )
            credential = self._credentials[av] = ids[len(self._credentials) % len(ids)]
        return credential

    def _publish_reports(self, av_ids, bs, xy, speed, rate, t_s) -> None:
        credentials = [self._credential(av) for av in av_ids]
        revoked = self._security.revoked(credentials)
        if revoked.any():  # as a BS relay would: a revoked AV's rows are not relayed
            self._diagnostics.increment("dropped_revoked_av_reports", int(revoked.sum()))
            kept = ~revoked
            credentials = [c for c, keep in zip(credentials, kept) if keep]
            bs, xy, speed, rate, t_s = bs[kept], xy[kept], speed[kept], rate[kept], t_s[kept]
        if not len(bs):
            return
        batch = RateReportArray(
            av_ids=credentials,
            bs_ids=bs.astype(np.int32).tolist(),
            x_m=xy[:, 0].tolist(),
            y_m=xy[:, 1].tolist(),
            segment_ids=[RateReport.NO_SEGMENT] * len(bs),
            offsets_m=[math.nan] * len(bs),
            speeds_mps=speed.tolist(),
            rates_mbps=rate.tolist(),
            stamps_ns=(t_s * 1e9).astype(np.int64).tolist(),
        )
        batch.header.stamp = sim_stamp(self.t_s)
        batch.header.frame_id = "map"
        self._diagnostics.publish_on(
            self._reports, self._security.sign_batch(batch, relay_of(batch.bs_ids))
        )
        self._diagnostics.increment("reports_published", len(bs))

    def _publish_step(self, out: StepOutput) -> None:
        self._publish_reports(
            out.report_av_ids,
            out.report_bs_id,
            out.report_xy_m,
            out.report_speed_mps,
            out.report_rate_mbps,
            out.report_t_s,
        )
        stamp = sim_stamp(self.t_s)
        for s in out.states:
            state = AvState(
                av_id=s.av_id,
                trip_id=s.trip_id,
                segment_id=s.segment_id,
                offset_m=s.offset_m,
                speed_mps=s.speed_mps,
                serving_bs_id=s.serving_bs_id,
                rate_mbps=s.rate_mbps,
            )
            state.header.stamp = stamp
            state.header.frame_id = "map"
            state.pose.position.x, state.pose.position.y = s.xy_m
            state.pose.orientation.z = math.sin(s.heading_rad / 2)
            state.pose.orientation.w = math.cos(s.heading_rad / 2)
            self._diagnostics.publish_on(self._states, state)
            if s.av_id in self._tracked and self._progress_segment.get(s.av_id) != s.segment_id:
                self._progress_segment[s.av_id] = s.segment_id
                self._publish_progress(state)
        for record in out.finished:
            self._arrived(record)
            self._record(record, route_found=True)

    def _trips_done(self) -> int:
        """Trips recorded in this run, those recorded before a restart included."""
        return len(self._resumed.recorded) + len(self.results)

    def _journal_write(self, write: Callable[..., None], *arguments: object) -> None:
        """One journal line; a failed write is logged and ends the journal (the fleet goes on)."""
        if self._journal is None:
            return
        try:
            write(self._journal, *arguments)
        except OSError as error:
            self._diagnostics.increment("error_trip_journal")
            self.get_logger().error(f"trip journal: {error}; not journaling any more")
            self._journal = None

    def _record(self, record: TripRecord, route_found: bool) -> None:
        self._journal_write(TripJournal.write_recorded, record.av_id, record.trip_id)
        self.results.append(record)
        result = TripResult(
            av_id=record.av_id,
            trip_id=record.trip_id,
            algorithm=record.algorithm,
            start_intersection=record.start,
            goal_intersection=record.goal,
            gamma_mbps=self.gamma_mbps,
            route_found=route_found,
            planned_duration_s=record.planned_duration_s,
            trip_duration_s=record.trip_duration_s,
            length_m=record.length_m,
            covered_fraction=record.covered_fraction,
            success=route_found and record.success,
            segment_ids=list(record.segment_ids),
            reroutes=record.reroutes,
            first_route_covered_fraction=record.first_route_covered_fraction,
            tracked=record.av_id in self._ever_tracked,
            origin_wait_s=self._origin_wait_s.pop((record.av_id, record.trip_id), 0.0),
            reroute_reasons=list(record.reroute_reasons),
        )
        result.header.stamp = sim_stamp(self.t_s)
        self._security.publish(self._results, result, refresh=False)
        done, total = self._trips_done(), self.trips_per_algorithm * len(self.algorithms)
        if done % max(1, total // 10) == 0 or done == total:
            self.get_logger().info(f"trips: {done}/{total} done")


main = main_for(FleetNode)
