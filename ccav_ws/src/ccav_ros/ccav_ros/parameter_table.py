"""Every parameter a CCAV node declares, in one table: name, type (that of the default),
default, unit, range, description and node. It is the one source of

- the declarations (``ccav_ros.parameters.declare`` takes each from here: a node names the
  parameter and adds only its run-time hooks, or the default of a FROM_SCENARIO row),
- ``ccav_bringup/config/ccav.params.yaml`` (``params_yaml``; a test fails when the file drifts),
- ``ccav params [NODE]`` (``listing``).

``node`` is the node's name (``*``: every node that declares it); pure data, no rclpy.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

from ccav_core.capacity.arrival_margin import ArrivalMargin
from ccav_core.capacity.bookings import BookingLimits
from ccav_core.capacity.planner import CapacitySettings
from ccav_core.cctc.cell_kpi import CONTROLLER_DEFAULTS
from ccav_core.cctc.channel_allocation import (
    ALLOCATOR_OBJECTIVES,
    DEFAULT_TOTAL_CHANNELS,
    Objective,
)
from ccav_core.cctc.esm_damping import EsmDamping
from ccav_core.routing.client_budget import WorkBudget
from ccav_core.routing.facade import DEFAULT_MAX_TOP_LAYER_PATHS
from ccav_core.routing.registry import PAPER_COMPARISON
from ccav_core.sim.route_retry import RouteRetryPolicy
from ccav_core.sim.sumo_settings import SumoSettings
from ccav_core.trust.validation import DEFAULT_MAX_BATCH_REPORTS

FROM_SCENARIO = "the scenario's"  # a default the node takes from its scenario at start-up
EVERY_NODE = "*"


@dataclass(frozen=True)
class ParameterSpec:
    """One declared parameter (ranges inclusive; read_only: read once at start-up)."""

    node: str
    name: str
    default: Any
    unit: str
    description: str
    min: float | None = None
    max: float | None = None
    read_only: bool = True
    per_run: bool = False  # set for each run by the launcher (ccav_bringup.graph), not in the file

    @property
    def type_name(self) -> str:
        """The ROS type: that of the default (of the range's bound for a FROM_SCENARIO row)."""
        default = self.min if self.default == FROM_SCENARIO else self.default
        for kind, name in ((bool, "bool"), (int, "integer"), (float, "double"), (str, "string")):
            if isinstance(default, kind):
                return name
        return "string_array"


P = ParameterSpec
TABLE: tuple[ParameterSpec, ...] = (
    P(
        "*",
        "scenario",
        "",
        "",
        'scenario YAML file (road network, BSs, radio, gamma levels, min_samples, ...); "" '
        "= the packaged default (Manhattan). The scenario is the one source of scenario-"
        "level settings",
    ),
    P(
        "*",
        "security",
        "off",
        "",
        'message authentication: "on" (signed maps, authenticated reports, parameters fixed'
        ' at start-up) or "off"',
    ),
    P(
        "*",
        "keys_dir",
        "",
        "",
        "directory of the key files (ccav keys generate --out DIR); needed when security is on",
    ),
    *(  # every node that signs (ccav_ros.security.Security with a role)
        P(
            node,
            "signature_lifetime_s",
            600.0,
            "s",
            f"with security on, {what} this node signs expires this long after it is signed [s] "
            "(receivers then refuse it as a replay)"
            + (
                "; the scenario is signed and published again every half lifetime"
                if node == "fleet"
                else "; it is signed and published again every half lifetime"
            ),
            min=2.0,
            max=86400.0,
        )
        for node, what in (
            ("fleet", "a trip result, AV state, clock tick or scenario"),
            ("ratemap", "a map"),
            ("allocator", "a map"),
            ("cell_controller", "a map"),
        )
    ),
    P(
        "ratemap",
        "recompute_period_s",
        1.0,
        "s",
        "debounce [s]: cells are recomputed at most this often, after new reports or a new ESM",
        min=0.001,
        max=3600.0,
    ),
    P(
        "ratemap",
        "min_samples",
        FROM_SCENARIO,
        "reports",
        "reports per bin, BS and speed class before a bin is known [reports]; default: the "
        "scenario's min_samples (set it there, so the live graph and the offline commands "
        "agree)",
        min=1,
        max=1000000,
    ),
    P(
        "ratemap",
        "trim_senders",
        0,
        "senders",
        "lowest and highest sender votes left out of each bin's estimate [senders] (k: k lying"
        " AVs per bin can neither uncover nor cover it past the honest votes' own trimmed"
        " estimates)",
        min=0,
        max=1000,
    ),
    P(
        "ratemap",
        "sender_rate_per_s",
        1000.0,
        "reports/s",
        "token-bucket refill per AV [reports/s]",
        min=1e-06,
        max=1000000000.0,
    ),
    P(
        "ratemap",
        "sender_burst",
        100000.0,
        "reports",
        "token-bucket size per AV [reports]",
        min=1.0,
        max=1000000000000.0,
    ),
    P(
        "ratemap",
        "max_batch_reports",
        DEFAULT_MAX_BATCH_REPORTS,
        "reports",
        "larger RateReportArray messages are refused whole (counted) [reports]; applied at "
        "run time",
        min=1,
        max=100000000,
        read_only=False,
    ),
    P(
        "ratemap",
        "ingest_slice_reports",
        10000,
        "reports",
        "reports ingested per work step (bounds how long one step holds the node) "
        "[reports]; applied at run time",
        min=1,
        max=100000000,
        read_only=False,
    ),
    P(
        "ratemap",
        "max_queued_reports",
        2000000,
        "reports",
        "reports waiting for ingestion; beyond, messages are dropped (counted) [reports]",
        min=1,
        max=1000000000,
    ),
    P(
        "ratemap",
        "checkpoint_path",
        "",
        "",
        'estimator checkpoint file, restored at start ("": no checkpoints; ccav launch sets'
        " <run state dir>/ratemap_estimator.ckpt)",
        per_run=True,
    ),
    P(
        "ratemap",
        "checkpoint_period_s",
        5.0,
        "s",
        "estimator checkpoint period [s]: a crash loses at most the reports of this last period",
        min=0.01,
        max=86400.0,
    ),
    P(
        "router",
        "snap_tolerance_m",
        50.0,
        "m",
        "request positions farther than this from every RI are refused, and so are cell "
        "maps reaching outside the road network's bounding box grown by it [m]; applied at "
        "run time",
        min=0.0,
        max=1000000.0,
        read_only=False,
    ),
    P(
        "router",
        "max_top_layer_paths",
        DEFAULT_MAX_TOP_LAYER_PATHS,
        "paths",
        "enumeration bound of two_layer_paper, the cap on a request's own bound [paths]; "
        "applied at run time",
        min=1,
        max=10000000,
        read_only=False,
    ),
    P(
        "router",
        "max_batch_routes",
        10000,
        "requests",
        "largest /ccav/get_routes batch answered; larger ones are refused whole [requests]; "
        "at most the request type's bound, 10,000",
        min=1,
        max=10000,
    ),
    P(
        "router",
        "max_batch_work_s",
        10.0,
        "s",
        "work bound of one /ccav/get_routes batch [s]: once its routing has taken this long, "
        "its remaining requests answer STATUS_DEFERRED (send them again), so one costly batch "
        "(e.g. 2,000 two_layer_paper requests) holds the service at most this long; at least "
        "one request of a batch is always routed",
        min=0.0,
        max=86400.0,
    ),
    P(
        "router",
        "max_queued_calls",
        1_000,
        "",
        "calls of one route client queued per service (/ccav/get_route, /ccav/get_routes; "
        "callers are answered in turn); a call beyond it is dropped unanswered and counted "
        "(dropped_queue_full_<service>)",
        min=1,
        max=100_000,
    ),
    P(
        "router",
        "anonymous_clients",
        False,
        "",
        "with security on, also answer GetRoute(s) requests that carry no route-client"
        " signature (they share one routing budget; a failed signature is refused"
        " whatever this says)",
    ),
    P(
        "router",
        "client_work_rate",
        WorkBudget.rate,
        "s/s",
        "routing seconds each route client's budget regains per second [s/s] (its long-run"
        " share of the router; requests beyond its budget answer STATUS_DEFERRED)",
        min=0.001,
        max=1000.0,
    ),
    P(
        "router",
        "client_work_burst_s",
        WorkBudget.burst_s,
        "s",
        "routing seconds a route client's budget holds at most [s]: how long one client's"
        " batch can hold the service before another client's is served",
        min=0.001,
        max=86400.0,
    ),
    P(
        "router",
        "reroute_min_saving_fraction",
        0.1,
        "1",
        "a tracked route is replaced by a faster feasible one only when it saves more than "
        "this share of the remaining trip time [1]",
        min=0.0,
        max=1.0,
    ),
    P(
        "router",
        "progress_timeout_s",
        400.0,
        "s, sim time",
        "a tracked route ends (PROGRESS_TIMEOUT) after this long without an AvState of its "
        "AV, on the fleet's signed /ccav/sim_clock (the system clock without one; longer than "
        "SUMO's time_to_teleport, after which a jammed AV moves on) [s, sim time]",
        min=0.1,
        max=1000000.0,
    ),
    P(
        "router",
        "capacity_aware",
        True,
        "",
        "answer two_layer requests capacity-aware (no BS above capacity_fraction x N; a "
        "request's capacity_blind opts out); false: the paper's capacity-blind routing",
    ),
    P(
        "router",
        "capacity_fraction",
        CapacitySettings.capacity_fraction,
        "1",
        "share of a BS's N (its cell control's max_controllable_avs) that bookings may fill [1]",
        min=0.0,
        max=1.0,
    ),
    P(
        "router",
        "max_departure_delay_s",
        CapacitySettings.max_departure_delay_s,
        "s",
        "a capacity-aware route arrives at most this much later than the capacity-blind one "
        "(held at the origin and detours); beyond it NO_CAPACITY [s]",
        min=0.0,
        max=86400.0,
    ),
    P(
        "router",
        "departure_step_s",
        CapacitySettings.departure_step_s,
        "s",
        "held departures are multiples of this [s]",
        min=0.1,
        max=3600.0,
    ),
    P(
        "router",
        "capacity_max_labels",
        CapacitySettings.max_labels,
        "labels",
        "bound of one capacity-aware search; beyond it NO_CAPACITY, counted [labels]",
        min=1,
        max=100000000,
    ),
    P(
        "router",
        "booking_hold_s",
        CapacitySettings.hold_s,
        "s, sim time",
        "an answered capacity-aware route stays booked this long past its departure until a "
        "tracked goal drives it [s, sim time]",
        min=0.0,
        max=86400.0,
    ),
    P(
        "router",
        "booking_ttl_s",
        CapacitySettings.booking_ttl_s,
        "s, sim time",
        "a tracked route's booking outlives its planned arrival this long (an AV later than "
        "that is booked again from its next progress) [s, sim time]",
        min=0.1,
        max=86400.0,
    ),
    P(
        "router",
        "booking_margin_s",
        CapacitySettings.margin_s,
        "s, sim time",
        "every booked stay is held this much longer at each end (headway, sampling): two AVs "
        "booked into a full BS one after the other are twice this apart [s, sim time]",
        min=0.0,
        max=600.0,
    ),
    P(
        "router",
        "booking_early_per_s",
        ArrivalMargin.early_per_s,
        "s/s",
        "a booked stay begins this much earlier per second it lies ahead (AVs running early: "
        "the measured arrival error) [s/s]",
        min=0.0,
        max=10.0,
    ),
    P(
        "router",
        "booking_late_per_s",
        ArrivalMargin.late_per_s,
        "s/s",
        "a booked stay ends this much later per second it lies ahead (AVs running late: lights, "
        "queues; the measured arrival error) [s/s]",
        min=0.0,
        max=10.0,
    ),
    P(
        "router",
        "max_bookings",
        BookingLimits.max_bookings,
        "bookings",
        "bookings (tracked routes and held answers) at once; beyond it a booking is refused, "
        "counted [bookings]",
        min=1,
        max=10000000,
    ),
    P(
        "router",
        "max_tracked_routes",
        10000,
        "goals",
        "tracked routes at once; a goal beyond it ends with TOO_MANY_GOALS [goals]",
        min=1,
        max=1000000,
    ),
    P(
        "router",
        "track_goal_rate",
        1.0,
        "goals/s",
        "with security on, TrackRoute goals each keyring AV may send per second over time"
        " [goals/s]; goals beyond its bucket are rejected (rejected_track_goal_rate_limited)",
        min=0.001,
        max=1000.0,
    ),
    P(
        "router",
        "max_queued_goals",
        1_000,
        "",
        "TrackRoute goals of one sender queued (senders are answered in turn; the refused "
        "senders share one queue); a goal beyond it is dropped unanswered and counted "
        "(dropped_queue_full_<action>)",
        min=1,
        max=100_000,
    ),
    P(
        "router",
        "track_goal_burst",
        10.0,
        "goals",
        "with security on, TrackRoute goals a keyring AV may send at once [goals]",
        min=1.0,
        max=100000.0,
    ),
    P(
        "allocator",
        "total_channels",
        DEFAULT_TOTAL_CHANNELS,
        "channels",
        "B_0, total channels shared by the cells [channels]",
        min=0.0,
        max=1000000.0,
    ),
    P(
        "allocator",
        "objective",
        Objective.MAX_TOTAL_THROUGHPUT.value,
        "",
        f"Lemma 2's objective, one of {list(ALLOCATOR_OBJECTIVES)} (equal_split: B_0 / n per "
        "BS, the paper's baseline, not Lemma 2)",
    ),
    P(
        "allocator",
        "granularity_channels",
        0.0,
        "channels",
        "allocation step [channels]: 0 = continuous, 1.0 = whole channels (MILP)",
        min=0.0,
        max=1000000.0,
    ),
    P(
        "allocator",
        "solve_period_s",
        1.0,
        "s",
        "Lemma 2 / ESM solve period [s] (solved only when the inputs changed)",
        min=0.001,
        max=3600.0,
    ),
    P(
        "allocator",
        "esm_rise_hold_s",
        EsmDamping.rise_hold_s,
        "wall s",
        "steady time a segment's proposed ESM speed must stay higher before it rises [wall s]"
        " (falls are at once; ccav_core.cctc.esm_damping)",
        min=0.0,
        max=86400.0,
    ),
    P(
        "allocator",
        "esm_max_rise_hold_s",
        EsmDamping.max_rise_hold_s,
        "wall s",
        "longest rise hold [wall s]: each reversal (a fall within the hold after a rise) doubles"
        " a segment's hold up to it",
        min=0.0,
        max=86400.0,
    ),
    P(
        "cell_controller",
        "bs_id",
        -1,
        "",
        "the BS this controller runs (index into the scenario's BSs)",
        min=-1,
        per_run=True,
    ),
    P(
        "cell_controller",
        "total_channels",
        DEFAULT_TOTAL_CHANNELS,
        "channels",
        "B_0, total channels of the area [channels], for the equal share used until an "
        "allocation arrives",
        min=0.0,
        max=1000000.0,
    ),
    P(
        "cell_controller",
        "publish_period_s",
        1.0,
        "s",
        "re-check period (AV timeouts) [s]; published only on change",
        min=0.001,
        max=3600.0,
    ),
    P(
        "cell_controller",
        "carrier_frequency_hz",
        FROM_SCENARIO,
        "Hz",
        "carrier frequency f_c [Hz]; default: the scenario's radio",
        min=0.0,
        read_only=False,
    ),
    P(
        "cell_controller",
        "alpha",
        CONTROLLER_DEFAULTS["alpha"],
        "1",
        "pilot-rate scaling: T_v = 1 / (alpha f_D(v)) [1], > 1; applied at run time",
        min=1.0,
        read_only=False,
    ),
    P(
        "cell_controller",
        "t_pilot_s",
        CONTROLLER_DEFAULTS["t_pilot_s"],
        "s",
        "pilot duration T_pilot [s], > 0; applied at run time",
        min=0.0,
        read_only=False,
    ),
    P(
        "cell_controller",
        "t_slot_s",
        CONTROLLER_DEFAULTS["t_slot_s"],
        "s",
        "slot duration T_slot [s], > 0; applied at run time",
        min=0.0,
        read_only=False,
    ),
    P(
        "cell_controller",
        "message_rate_hz",
        CONTROLLER_DEFAULTS["message_rate_hz"],
        "Hz",
        "safety-message rate lambda_m [Hz], lambda_m T_m < 1; applied at run time",
        min=0.0,
        read_only=False,
    ),
    P(
        "cell_controller",
        "t_message_s",
        CONTROLLER_DEFAULTS["t_message_s"],
        "s",
        "safety-message duration T_m [s], > 0; applied at run time",
        min=0.0,
        read_only=False,
    ),
    P(
        "cell_controller",
        "mimo_users",
        CONTROLLER_DEFAULTS["mimo_users"],
        "AVs",
        "AVs served per channel by MIMO, L [AVs]; applied at run time",
        min=1,
        read_only=False,
    ),
    P(
        "cell_controller",
        "lane_width_m",
        CONTROLLER_DEFAULTS["lane_width_m"],
        "m",
        "lane width W [m], > 0; applied at run time",
        min=0.0,
        read_only=False,
    ),
    P(
        "cell_controller",
        "min_headway_m",
        CONTROLLER_DEFAULTS["min_headway_m"],
        "m",
        "minimum headway D(v) [m]; 0 = neglected (eq. flow); applied at run time",
        min=0.0,
        read_only=False,
    ),
    P(
        "cell_controller",
        "speed_limit_mps",
        CONTROLLER_DEFAULTS["speed_limit_mps"],
        "m/s",
        "speed limit v_l [m/s], > 0; applied at run time",
        min=0.0,
        read_only=False,
    ),
    P(
        "fleet",
        "algorithms",
        list(PAPER_COMPARISON),
        "",
        "routing algorithms compared, each over the same trips (ccav_core.routing.facade names)",
    ),
    P(
        "fleet",
        "trips_per_algorithm",
        25,
        "trips",
        "trips per algorithm [trips]",
        min=0,
        max=1000000,
    ),
    P(
        "fleet",
        "max_concurrent_trips",
        50,
        "trips",
        "trips driven at once [trips]",
        min=1,
        max=1000000,
    ),
    P("fleet", "step_s", 1.0, "s", "simulated time per tick [s]", min=0.001, max=60.0),
    P(
        "fleet",
        "sim_rate",
        100.0,
        "1",
        "simulated seconds per wall second [1]",
        min=0.001,
        max=1000000.0,
    ),
    P(
        "fleet",
        "min_samples",
        FROM_SCENARIO,
        "passes",
        "survey passes per speed class [passes] (= the rate map's min_samples, reports per "
        "bin, BS and speed class); default: the scenario's min_samples",
        min=1,
        max=1000000,
    ),
    P(
        "fleet",
        "report_subscribers",
        1,
        "subscribers",
        "rate-report subscribers to wait for before the survey [subscribers]",
        min=0,
        max=1000,
        per_run=True,
    ),
    P(
        "fleet",
        "route_timeout_s",
        30.0,
        "s",
        "time for a route answer before a retry [s]",
        min=0.001,
        max=3600.0,
    ),
    P(
        "fleet",
        "trip_journal_path",
        "",
        "",
        "trip journal (ccav_core.sim.trip_journal): a restarted fleet drives only the trips "
        'without a result ("": it starts over; ccav launch sets <run state dir>/'
        "fleet_trips_<run>.jsonl)",
        per_run=True,
    ),
    P(
        "fleet",
        "max_route_retries",
        RouteRetryPolicy.max_retries,
        "requests",
        "a trip answered NO_CELL_MAP or GAMMA_UNAVAILABLE, or not answered (the router "
        "restarting), is asked again at most this many times, then recorded as not routed "
        "(a DEFERRED one is asked again until routed) [requests]",
        min=0,
        max=1000,
    ),
    P(
        "fleet",
        "route_retry_s",
        RouteRetryPolicy.initial_delay_s,
        "wall s",
        "wait before the first such retry; each next one waits twice as long, at most "
        "route_retry_max_s [wall s]",
        min=0.0,
        max=3600.0,
    ),
    P(
        "fleet",
        "route_retry_max_s",
        RouteRetryPolicy.max_delay_s,
        "wall s",
        "longest wait between two such retries (>= route_retry_s) [wall s]",
        min=0.0,
        max=3600.0,
    ),
    P(
        "fleet",
        "settle_s",
        3.0,
        "wall s",
        "the cell map and ESM must be unchanged this long before trips start [wall s]",
        min=0.0,
        max=3600.0,
    ),
    P(
        "fleet",
        "convergence_timeout_s",
        120.0,
        "wall s",
        "longest wait without progress for the cell map and ESM to converge [wall s]: the"
        " rate map receiving or judging reports or building cells, a new cell map, ESM or"
        " cell control restart"
        " it, up to 10 times it in all; then the trips start unsettled",
        min=0.0,
        max=86400.0,
    ),
    P(
        "fleet",
        "track_routes",
        True,
        "",
        "CC trips are tracked over /ccav/track_route and drive the re-routes it sends",
    ),
    P(
        "fleet",
        "track_goal_timeout_s",
        5.0,
        "wall s",
        "time for a TrackRoute goal's response before the goal is sent again, with the route "
        "retries' backoff and bound [wall s]",
        min=0.001,
        max=3600.0,
    ),
    P(
        "fleet",
        "capacity_blind",
        False,
        "",
        "ask the router for capacity-blind routes (the paper's routing; `ccav demo "
        "--capacity-blind`); false: capacity-aware, an AV held at its origin when the router "
        "says so",
    ),
    P(
        "fleet",
        "max_capacity_retries",
        10,
        "requests",
        "a trip answered NO_CAPACITY is asked again this many times, capacity_retry_s apart "
        "[requests]",
        min=0,
        max=1000,
    ),
    P(
        "fleet",
        "capacity_retry_s",
        60.0,
        "s, sim time",
        "wait before a trip answered NO_CAPACITY is asked again [s, sim time]",
        min=0.0,
        max=86400.0,
    ),
    P(
        "fleet",
        "exit_when_done",
        True,
        "",
        "exit 0 when every trip is done (the launcher then stops the graph)",
    ),
    P(
        "fleet",
        "seed",
        7,
        "",
        "seed of the trips and the AVs' measurement noise",
        min=0,
        max=2**32 - 1,
    ),
    P(
        "fleet",
        "bs_per_report",
        4,  # LTE reports up to 8; under channel reuse 3 a BS meets gamma where it is 3rd or 4th
        "BSs",
        "strongest BSs each AV measures per sample [BSs]",
        min=1,
        max=1000,
    ),
    P(
        "fleet",
        "gps_noise_m",
        0.0,
        "m",
        "standard deviation of the reported positions [m]",
        min=0.0,
        max=10000.0,
    ),
    P("fleet", "sumo_gui", False, "", "run sumo-gui (needs a display) instead of libsumo"),
    P(
        "fleet",
        "sumo_cache_dir",
        "",
        "",
        "where the SUMO network generated from a grid and the background demand are kept "
        "(empty: <tmp>/ccav_sumo)",
    ),
    P(
        "fleet",
        "sumo_background_period_s",
        SumoSettings.background_period_s,
        "s",
        "one SUMO background trip (randomTrips.py) every this many SUMO seconds; 0: no "
        "background traffic [s]",
        min=0.0,
        max=3600.0,
    ),
    P(
        "fleet",
        "sumo_background_end_s",
        SumoSettings.background_end_s,
        "SUMO s",
        "last departure of the background traffic [SUMO s]",
        min=0.0,
        max=1000000.0,
    ),
    P(
        "fleet",
        "sumo_warmup_s",
        SumoSettings.warmup_s,
        "s",
        "background traffic simulated before the first AV departs [s]",
        min=0.0,
        max=100000.0,
    ),
    P(
        "fleet",
        "sumo_time_to_teleport_s",
        SumoSettings.time_to_teleport_s,
        "s",
        "SUMO's --time-to-teleport for jammed vehicles; AV teleports are counted [s]",
        min=-1.0,
        max=1000000.0,
    ),
    P(
        "recorder",
        "output",
        "",
        "",
        'MCAP file to write (a split suffix _<n> is added when it exists); "" = a '
        "timestamped file in output_dir",
        per_run=True,
    ),
    P(
        "recorder",
        "output_dir",
        "bags",
        "",
        'directory of the timestamped recordings (when output is "")',
    ),
    P("recorder", "topic_prefix", "/ccav", "", "topics under this namespace are recorded"),
    P(
        "recorder",
        "extra_topics",
        ["/diagnostics", "/clock"],
        "",
        "topics recorded besides those under topic_prefix",
    ),
    P(
        "recorder",
        "discovery_period_s",
        0.25,
        "s",
        "period of the topic discovery [s]",
        min=0.001,
        max=3600.0,
    ),
    P(
        "recorder",
        "flush_period_s",
        1.0,
        "s",
        "the MCAP file is flushed this often [s]: a crash loses at most this last period",
        min=0.001,
        max=3600.0,
    ),
    P(
        "recorder",
        "max_message_bytes",
        64 * 2**20,
        "bytes",
        "larger messages are not recorded (counted as skipped_oversized) [bytes]",
        min=1,
        max=2**31 - 1,
    ),
    P(
        "recorder",
        "max_service_event_bytes",
        2**20,
        "bytes",
        "larger service events (a request or response) are not recorded (counted) [bytes]",
        min=1,
        max=2**31 - 1,
    ),
    P(
        "recorder",
        "queue_depth",
        5_000,  # Fast DDS's default max_samples of a reader
        "msgs",
        "history depth of each recorded topic's reader (a burst beyond it is lost; Fast DDS"
        " caps it at 5,000 unless a profile raises its max_samples) [msgs]",
        min=1,
        max=1000000,
    ),
    P(
        "recorder",
        "max_batch",
        10000,
        "msgs",
        "messages taken from one reader per wake-up at most (bounds a callback) [msgs]",
        min=1,
        max=1000000,
    ),
    P(
        "fleet",
        "gamma_mbps",
        FROM_SCENARIO,
        "Mbit/s",
        "the rate requirement of the trips [Mbit/s]; one of the scenario's "
        "gamma_levels_mbps, default its gamma_mbps",
        min=0.0,
    ),
    P(
        "cell_controller",
        "gamma_mbps",
        FROM_SCENARIO,
        "Mbit/s",
        "the rate requirement whose cell map it follows [Mbit/s]; one of the scenario's "
        "gamma_levels_mbps, default its gamma_mbps",
        min=0.0,
    ),
    P(
        "allocator",
        "gamma_mbps",
        FROM_SCENARIO,
        "Mbit/s",
        "the rate requirement whose cell map is allocated [Mbit/s]; one of the scenario's "
        "gamma_levels_mbps, default its gamma_mbps",
        min=0.0,
    ),
    P(
        "view",
        "scenario",
        "",
        "",
        "scenario YAML file the web view draws (the file's /** section, or the launcher's "
        '--scenario); "" = the packaged default (Manhattan)',
        per_run=True,
    ),
    P(
        "view",
        "security",
        "off",
        "",
        '"on": the view draws only maps, cell controls and AV states signed by their owner (it '
        'holds the trust file only, no secret key); "off": it draws whatever arrives',
    ),
    P(
        "view",
        "keys_dir",
        "",
        "",
        "directory of the trust file (trust.json) the view verifies with; needed when security "
        "is on",
    ),
    P(
        "view",
        "gamma_mbps",
        FROM_SCENARIO,
        "Mbit/s",
        "the rate requirement whose cells the web view draws [Mbit/s]; one of the scenario's "
        "gamma_levels_mbps, default its gamma_mbps",
        min=0.0,
    ),
    P("view", "host", "127.0.0.1", "", "address the web view is served on (loopback by default)"),
    P(
        "view",
        "port",
        8765,
        "",
        "TCP port of the web view's page (0: any free port; ccav launch|demo --view sets it)",
        min=0,
        max=65535,
    ),
    P(
        "view",
        "max_viewers",
        128,
        "viewers",
        "web view viewers beyond this are refused [viewers]",
        min=1,
        max=10_000,
    ),
    P(
        "view",
        "publish_period_s",
        0.25,
        "s",
        "the web view's page is updated this often [s]",
        min=0.02,
        max=60.0,
    ),
    P(
        "foxglove_bridge",
        "scenario",
        "",
        "",
        "scenario YAML file whose message size bounds the bridge applies to signed kinds (the "
        'launcher\'s --scenario); "" = the packaged default (Manhattan)',
        per_run=True,
    ),
    P(
        "foxglove_bridge",
        "security",
        "off",
        "",
        '"on": the bridge sends only maps, cell controls, trip results, AV states and scenarios '
        'signed by their owner (it holds the trust file only); "off": whatever arrives',
    ),
    P(
        "foxglove_bridge",
        "keys_dir",
        "",
        "",
        "directory of the trust file (trust.json) the bridge verifies with; needed when "
        "security is on",
    ),
    P(
        "foxglove_bridge",
        "host",
        "127.0.0.1",
        "",
        "address the Foxglove WebSocket server binds (loopback by default)",
    ),
    P(
        "foxglove_bridge",
        "port",
        8766,
        "",
        "TCP port of the Foxglove WebSocket server (0: any free port; ccav launch|demo "
        "--foxglove sets it)",
        min=0,
        max=65535,
    ),
    P("foxglove_bridge", "topic_prefix", "/ccav", "", "topics under this namespace are served"),
    P(
        "foxglove_bridge",
        "extra_topics",
        ["/diagnostics", "/clock"],
        "",
        "topics served besides those under topic_prefix",
    ),
    P(
        "foxglove_bridge",
        "discovery_period_s",
        1.0,
        "s",
        "period of the topic discovery [s]",
        min=0.01,
        max=3600.0,
    ),
    P(
        "foxglove_bridge",
        "drain_period_s",
        0.05,
        "s",
        "the messages of the subscribed topics are taken and sent this often [s]",
        min=0.001,
        max=60.0,
    ),
    P(
        "foxglove_bridge",
        "queue_depth",
        2_000,
        "msgs",
        "history depth of each served topic's reader (older messages are overwritten) [msgs]",
        min=1,
        max=1000000,
    ),
    P(
        "foxglove_bridge",
        "max_batch",
        10000,
        "msgs",
        "messages taken from one reader per period at most [msgs]",
        min=1,
        max=1000000,
    ),
    P(
        "foxglove_bridge",
        "max_message_bytes",
        16 * 2**20,
        "bytes",
        "larger messages are not sent (counted as skipped_oversized) [bytes]",
        min=1,
        max=2**31 - 1,
    ),
    P(
        "foxglove_bridge",
        "message_backlog_size",
        1024,
        "msgs",
        "messages queued per client at most; the oldest is dropped when it fills [msgs]",
        min=1,
        max=1000000,
    ),
)
NODES = (
    "ratemap",
    "router",
    "allocator",
    "cell_controller",
    "fleet",
    "recorder",
    "view",
    "foxglove_bridge",
)
# The nodes that declare the EVERY_NODE rows (the recorder holds no scenario and no keys).
SHARED_BY = ("ratemap", "router", "allocator", "cell_controller", "fleet")


class UnknownParameter(KeyError):
    """A declaration of a parameter the table does not hold (add its row)."""


def spec(node: str, name: str) -> ParameterSpec:
    """The row of parameter `name` of node `node` (its own, else an EVERY_NODE row)."""
    for row in TABLE:
        if row.name == name and (
            row.node == node or (row.node == EVERY_NODE and node in SHARED_BY)
        ):
            return row
    raise UnknownParameter(f"{node}: {name} is not in ccav_ros.parameter_table.TABLE")


def node_parameters(node: str) -> list[ParameterSpec]:
    """Every row node `node` declares, the shared ones first."""
    return [r for r in TABLE if r.node == node or (r.node == EVERY_NODE and node in SHARED_BY)]


def range_text(row: ParameterSpec) -> str:
    """'[min, max]' (inclusive; an open end as -inf / inf), or '' without a range."""
    if row.min is None and row.max is None:
        return ""

    def bound(value: float | None, infinite: str) -> str:
        if value is None:
            return infinite
        return str(int(value)) if float(value).is_integer() else repr(value)

    return f"[{bound(row.min, '-inf')}, {bound(row.max, 'inf')}]"


def listing(node: str | None = None) -> list[str]:
    """`ccav params [NODE]`: one parameter per line, its name first (node.name), then type,
    default, unit, range, read-only or run-time, description."""
    nodes = NODES if node is None else (node,)
    lines = []
    for name in nodes:
        for row in node_parameters(name):
            lines.append(
                "  ".join(
                    [
                        f"{name}.{row.name}",
                        row.type_name,
                        f"default={_yaml_value(row.default)}",
                        f"unit={row.unit or '-'}",
                        f"range={range_text(row) or '-'}",
                        "read-only" if row.read_only else "run-time",
                        row.description,
                    ]
                )
            )
    return lines


def _yaml_value(value: Any) -> str:
    if value == FROM_SCENARIO:
        return "(scenario)"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, list):
        return "[" + ", ".join(value) + "]"
    return repr(value)


YAML_SECTIONS = {  # node -> the parameter file's key for it
    EVERY_NODE: "/**",
    "ratemap": "/ccav/ratemap",
    "router": "/ccav/router",
    "allocator": "/ccav/allocator",
    "cell_controller": "/**/cell_controller",
    "fleet": "/ccav/fleet",
    "recorder": "/ccav/recorder",
    "view": "/ccav/view",
    "foxglove_bridge": "/ccav/foxglove_bridge",
}
YAML_HEADER = """\
# CCAV node parameters, in the standard ROS 2 parameter-file format: the same file works with
# `--ros-args --params-file` on a full ROS install. Nodes live in the /ccav namespace; the
# cell controllers in /ccav/bs_<id>. A node reads only the parameters it declares.
# GENERATED from ccav_ros/parameter_table.py (`ccav params --yaml`): edit the table, not this
# file (a test fails when they differ). Every parameter is listed at its default; those whose
# default is the scenario's (gamma_mbps, min_samples, carrier_frequency_hz) are left out, so
# the scenario file stays their one source, and so are those the launcher sets for each run
# (bs_id, checkpoint_path, output, report_subscribers, trip_journal_path). `ccav params` lists units, ranges and
# descriptions.
"""


def params_yaml(rows: Iterable[ParameterSpec] = TABLE) -> str:
    """ccav.params.yaml: every row neither taken from the scenario nor set per run, at its
    default, with its unit and range as a comment, one section per node."""
    sections: dict[str, list[str]] = {}
    for row in rows:
        if row.default == FROM_SCENARIO or row.per_run:
            continue
        note = ", ".join(x for x in (row.unit if row.unit != "1" else "", range_text(row)) if x)
        value = f"{row.name}: {_yaml_value(row.default)}"
        sections.setdefault(row.node, []).append(
            f"    {value:<40}# {note}".rstrip() if note else f"    {value}"
        )
    text = [YAML_HEADER]
    for node, key in YAML_SECTIONS.items():
        if node in sections:
            text.append(f"{key}:\n  ros__parameters:\n" + "\n".join(sections[node]) + "\n")
    return "\n".join(text)
