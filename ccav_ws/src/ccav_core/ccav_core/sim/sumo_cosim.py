"""Lock-step SUMO co-simulation: CCAV's AVs driven by SUMO among SUMO background traffic
(docs/sumo.md).

``SumoFleet`` has the interface of ``ccav_core.sim.fleet.Fleet`` (``start_trip``, ``step``,
``active``), so the fleet node's logic (trip planning, routing, reports, results) is unchanged;
only who moves the AVs differs:

- **Network**: the scenario's own SUMO file, or the grid converted by netconvert
  (ccav_core.sim.sumo_network); SUMO's car following, lane changing and traffic lights apply.
- **Background traffic**: SUMO's ``randomTrips.py`` (seeded with the fleet's seed, one trip every
  ``background_period_s`` until ``background_end_s``, validated by duarouter), routed by SUMO;
  ``warmup_s`` of it is simulated before the first AV so the roads are not empty.
- **Routes**: an AV drives exactly the route CCAV gave. A route SUMO cannot drive (no connection
  between two consecutive edges in the network file SUMO runs; SUMO itself checks routes added
  over TraCI only for unknown edges) raises ``RouteRejected``; one ``vehicle.add`` refuses ends
  as a rejection (``take_rejections``); both are counted (``rejected_routes``), never replaced.
  A route SUMO changed on the way (it never should: no rerouting device is loaded) is counted in
  ``changed_routes``, and the result carries the route SUMO drove.
- **Speeds (ESM, v*)**: each AV's maximum speed (``vehicle.setMaxSpeed``, set every step) is
  its segment's driven speed (the ESM, capped by the v* of the segment's serving BS: the fleet
  node's ``driven_speeds_mps``), lowered before a slower next segment so that it arrives there at
  that speed (braking at ``AV_BRAKING_MPS2``); SUMO keeps it below the lane speed limit and the
  car ahead, and accelerates and brakes (AV type: speed factor 1, no deviation, no dawdling).
- **Admission (the controller's N)**: an AV departs only when the BS serving its start point (the
  start of its first segment) controls fewer than N of the fleet's AVs (``set_admission_limit``;
  the AVs a BS controls are those on the road it serves: ``set_association``, the association
  rule of ccav_core.cctc.association on the current cell map, the same as the controllers' L,
  C and N; an AV where no BS serves, or before any cell map, is held by none). Waiting AVs depart
  first come, first served; the wait is not part of the trip duration. AVs already driving are
  never stopped: a cell fills only at departures. A BS whose N is 0 (no channels: it controls no
  AV) holds nobody, or AVs starting there would wait forever.
- **Reports**: every ``step_length_s``, every AV on the road reports the measured rates of its
  ``bs_per_report`` strongest BSs (RadioModel) at its SUMO position and speed.
- **Trip results**: duration = SUMO arrival - SUMO departure; P_c = the time-weighted share of
  the trajectory's samples (one per step, each standing for one step from its time on) where some
  BS meets P(rate > gamma) >= 1 - epsilon at the SUMO speed (ccav_core.sim.trip.covered_fraction).

Time: SUMO time + ``origin_s`` is the fleet's simulated time; ``step(t_s)`` advances SUMO in
steps of ``step_length_s`` until it reaches ``t_s`` (lock step). Same seed, same results.
"""

from __future__ import annotations

import hashlib
import math
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ccav_core.cctc.association import Association
from ccav_core.errors import CcavError
from ccav_core.model.radio import RadioModel
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.sim.fleet import AvSnapshot, StepOutput, TripRecord
from ccav_core.sim.sumo_network import RouteRejected, SumoNet, sumo_binary, sumo_network, sumo_tool
from ccav_core.sim.sumo_settings import SumoSettings
from ccav_core.sim.trip import TripTrace, covered_fraction, empty_trace, measure

AV_TYPE = "ccav_av"
AV_BRAKING_MPS2 = 2.0  # planned deceleration before a slower segment (SUMO's default decel: 4.5)
BACKGROUND_PREFIX = "bg"
DEFAULT_SETTINGS = SumoSettings()


class SumoCosimError(CcavError):
    """SUMO could not be started or driven (the message has SUMO's reason)."""


@dataclass
class Trajectory:
    """One sample per SUMO step while the AV is on the road (times in fleet seconds). Sample k
    stands for the step after it; the first also for the insertion step before it (from the
    departure), so the weights add up to SUMO's trip duration."""

    depart_s: float = float("nan")
    t_s: list[float] = field(default_factory=list)
    xy_m: list[tuple[float, float]] = field(default_factory=list)
    speed_mps: list[float] = field(default_factory=list)
    segment_id: list[int] = field(default_factory=list)  # -1 inside a junction
    offset_m: list[float] = field(default_factory=list)

    def trace(self, step_length_s: float) -> TripTrace:
        n = len(self.t_s)
        dt_s = np.full(n, step_length_s)
        if n:
            dt_s[0] += self.t_s[0] - self.depart_s
        return TripTrace(
            np.array(self.t_s, dtype=np.float64),
            dt_s,
            np.array(self.segment_id, dtype=np.int64),
            np.array(self.offset_m, dtype=np.float64),
            np.array(self.xy_m, dtype=np.float64).reshape(n, 2),
            np.array(self.speed_mps, dtype=np.float64),
        )


@dataclass
class _SumoTrip:
    av_id: str
    trip_id: int
    algorithm: str
    start: int
    goal: int
    planned_duration_s: float
    segment_ids: tuple[int, ...]
    edges: list[str]
    driven_speed_mps: NDArray[np.float64]
    requested_s: float
    inserted: bool = False
    depart_s: float | None = None  # SUMO time
    segment_id: int = -1  # the last CCAV segment it was on
    driven_edges: tuple[str, ...] = ()
    trajectory: Trajectory = field(default_factory=Trajectory)
    reroute_reasons: list[int] = field(default_factory=list)  # of the re-routes taken

    def position(self) -> tuple[int, float]:
        """(segment, offset m) of its last sample (segment -1 inside a junction: on no road BSs
        serve); before its first sample, its start."""
        if not self.trajectory.segment_id:
            return self.segment_id, 0.0
        return self.trajectory.segment_id[-1], self.trajectory.offset_m[-1]


class SumoFleet:
    """AV trips driven by SUMO (see the module docstring); SUMO starts on the first use."""

    def __init__(
        self,
        network: RoadNetwork,
        network_file: Path | None,
        radio: RadioModel,
        gamma_mbps: float,
        epsilon: float,
        seed: int,
        settings: SumoSettings = DEFAULT_SETTINGS,
        bs_per_report: int = 2,
        gps_noise_m: float = 0.0,
    ) -> None:
        self.network = network
        self.radio = radio
        self.gamma_mbps = gamma_mbps
        self.epsilon = epsilon
        self.seed = int(seed)
        self.settings = settings
        self.bs_per_report = bs_per_report
        self.gps_noise_m = gps_noise_m
        self.rng = np.random.default_rng(seed)
        self._work = Path(settings.work_dir or tempfile.mkdtemp(prefix="ccav_sumo_"))
        self.net: SumoNet = sumo_network(network, network_file, self._work)
        self.active: dict[str, _SumoTrip] = {}  # waiting for admission or driving
        self.trajectories: dict[str, Trajectory] = {}  # finished trips
        self.rejected_routes = 0
        self.changed_routes = 0
        self.refused_reroutes = 0
        self.teleports = 0
        self.admission_waits = 0  # AV-steps spent waiting for admission
        self.off_road_samples = 0  # AV-steps SUMO reported no speed for (teleporting)
        self.association: Association | None = None  # who serves each road point (admission)
        self.admission_limit = np.full(radio.n_bs, np.inf)
        self.origin_s: float | None = None
        self._sumo = None
        self._route_count = 0
        self._reported: dict[str, int] = {}  # samples already reported, per AV
        self._rejections: list[tuple[TripRecord, str]] = []

    # ------------------------------------------------------------------ life cycle
    @property
    def running(self) -> bool:
        return self._sumo is not None

    def sumo_time_s(self) -> float:
        return float(self._sumo.simulation.getTime())

    def vehicle_count(self) -> int:
        """Vehicles on SUMO's roads now (AVs and background)."""
        return int(self._sumo.vehicle.getIDCount())

    def _ensure_started(self, t_s: float) -> None:
        if self._sumo is not None:
            return
        s = self.settings
        command = [
            sumo_binary("sumo-gui" if s.gui else "sumo"),
            "--net-file",
            str(self.net.path),
            "--step-length",
            repr(s.step_length_s),
            "--seed",
            str(self.seed),
            "--time-to-teleport",
            repr(s.time_to_teleport_s),
            "--no-step-log",
            "true",
            "--no-warnings",
            "true",
            "--duration-log.disable",
            "true",
        ]
        if s.background_period_s > 0:
            command += ["--route-files", str(self._background_trips())]
        if s.gui:
            import traci as sumo_api
        else:
            import libsumo as sumo_api
        try:
            sumo_api.start(command)
        except Exception as error:  # libsumo raises its own TraCIException / FatalTraCIError
            raise SumoCosimError(f"sumo: cannot start: {error}") from None
        self._sumo = sumo_api
        sumo_api.vehicletype.copy("DEFAULT_VEHTYPE", AV_TYPE)
        sumo_api.vehicletype.setSpeedFactor(AV_TYPE, 1.0)
        sumo_api.vehicletype.setSpeedDeviation(AV_TYPE, 0.0)
        sumo_api.vehicletype.setImperfection(AV_TYPE, 0.0)  # AVs do not dawdle (Krauss sigma)
        sumo_api.vehicletype.setColor(AV_TYPE, (255, 0, 0, 255))
        while self.sumo_time_s() < s.warmup_s - 1e-9:
            sumo_api.simulationStep()
        self.origin_s = t_s - self.sumo_time_s()

    def close(self) -> None:
        """Stop SUMO (idempotent)."""
        if self._sumo is not None:
            self._sumo.close()
            self._sumo = None

    def _background_trips(self) -> Path:
        s = self.settings
        key = f"{self.net.path.resolve()}\0{self.seed}\0{s.background_period_s!r}\0{s.background_end_s!r}"
        digest = hashlib.sha256(key.encode()).hexdigest()[:16]
        trips = self._work / f"background_{digest}.trips.xml"
        if trips.is_file():
            return trips
        partial = trips.with_suffix(".partial.xml")
        result = subprocess.run(
            [
                sys.executable,
                str(sumo_tool("randomTrips.py")),
                "--net-file",
                str(self.net.path),
                "--output-trip-file",
                str(partial),
                "--seed",
                str(self.seed),
                "--begin",
                "0",
                "--end",
                repr(s.background_end_s),
                "--period",
                repr(s.background_period_s),
                "--prefix",
                BACKGROUND_PREFIX,
                "--vehicle-class",
                "passenger",
                "--validate",
                "--trip-attributes",
                'departLane="best" departSpeed="max"',
            ],
            capture_output=True,
            text=True,
            env={**os.environ, "SUMO_HOME": str(Path(sumo_binary("sumo")).parents[1])},
            cwd=self._work,
        )
        if result.returncode != 0:
            raise SumoCosimError(
                f"randomTrips: background demand failed: {result.stderr.strip()[-500:]}"
            )
        partial.replace(trips)
        return trips

    # ------------------------------------------------------------------ trips
    def set_association(self, association: Association) -> None:
        """The BS serving each road point, for admission (of the cell map in force)."""
        self.association = association

    def serving_bs(self, segment_id: int, offset_m: float) -> int:
        """The BS whose N gates an AV at this point (-1: none)."""
        association = self.association
        return -1 if association is None else association.bs_of(segment_id, offset_m)

    def set_admission_limit(self, bs_id: int, max_avs: float) -> None:
        """The controller's N for BS ``bs_id``; N <= 0 (a BS without channels controls no AV)
        holds no departure: no limit, like inf."""
        self.admission_limit[bs_id] = max_avs if max_avs > 0 else np.inf

    def start_trip(
        self,
        av_id: str,
        trip_id: int,
        algorithm: str,
        start: int,
        goal: int,
        planned_duration_s: float,
        segment_ids,
        driven_speed_mps: NDArray[np.float64],
        t_s: float,
    ) -> None:
        """Queue an AV for departure on exactly ``segment_ids``; RouteRejected (counted) when
        SUMO cannot drive it."""
        self._ensure_started(t_s)
        try:
            edges = self.net.check_route(segment_ids)
        except RouteRejected:
            self.rejected_routes += 1
            raise
        self.active[av_id] = _SumoTrip(
            av_id,
            trip_id,
            algorithm,
            start,
            goal,
            planned_duration_s,
            tuple(int(s) for s in segment_ids),
            edges,
            np.array(driven_speed_mps, dtype=np.float64),
            t_s,
        )

    def reroute(self, av_id: str, continuation, t_s: float, reason: int = 0) -> bool:
        """Replace the rest of a driving AV's route (a TrackRoute re-route): ``continuation``
        starts with the RS the AV is on, and SUMO's ``vehicle.setRoute`` takes it from there.
        False, route kept, when the AV is not driving or no longer on that RS (e.g. inside a
        junction), or SUMO refuses the route (counted in ``refused_reroutes``)."""
        trip = self.active.get(av_id)
        tail = tuple(int(s) for s in continuation)
        if trip is None or trip.depart_s is None or not tail or trip.segment_id != tail[0]:
            return False
        api = self._sumo
        try:
            edges = self.net.check_route(tail)
            driven = list(trip.driven_edges[: int(api.vehicle.getRouteIndex(av_id))])
            api.vehicle.setRoute(av_id, edges)
        except (RouteRejected, api.TraCIException):
            self.refused_reroutes += 1
            return False
        trip.driven_edges = tuple(driven + edges)
        trip.edges = list(trip.driven_edges)
        trip.segment_ids = (*trip.segment_ids[: len(driven)], *tail)
        trip.reroute_reasons.append(int(reason))
        return True

    def take_rejections(self) -> list[tuple[TripRecord, str]]:
        """Trips whose route SUMO's ``vehicle.add`` refused since the last call, with SUMO's
        reason; each is counted in ``rejected_routes``."""
        rejections, self._rejections = self._rejections, []
        return rejections

    def _reject(self, trip: _SumoTrip, reason: str) -> None:
        self.rejected_routes += 1
        del self.active[trip.av_id]
        record = unrouted_record(
            trip.av_id, trip.trip_id, trip.algorithm, trip.start, trip.goal, trip.planned_duration_s
        )
        self._rejections.append((record, reason))

    def _admit(self) -> None:
        """Insert the waiting AVs their first cell admits (first come, first served)."""
        serving = [
            self.serving_bs(*trip.position()) for trip in self.active.values() if trip.inserted
        ]
        controlled = np.bincount([bs for bs in serving if bs >= 0], minlength=self.radio.n_bs)
        for trip in list(self.active.values()):
            if trip.inserted:
                continue
            bs = self.serving_bs(trip.segment_ids[0], 0.0)
            if bs >= 0 and controlled[bs] >= self.admission_limit[bs]:
                self.admission_waits += 1
                continue
            route_id = f"ccav_route_{self._route_count}"
            self._route_count += 1
            try:
                self._sumo.route.add(route_id, trip.edges)
                self._sumo.vehicle.add(
                    trip.av_id, route_id, AV_TYPE, depart="now", departLane="best"
                )
            except self._sumo.TraCIException as error:
                self._reject(trip, f"SUMO refused the route: {error}")
                continue
            trip.inserted = True
            trip.segment_id = trip.segment_ids[0]
            if bs >= 0:
                controlled[bs] += 1
            self._sumo.vehicle.setMaxSpeed(
                trip.av_id, float(trip.driven_speed_mps[trip.segment_id])
            )

    def step(self, t_s: float) -> StepOutput:
        """Advance SUMO to fleet time ``t_s``: the reports, AV states (at the last step) and
        finished trips of the way."""
        self._ensure_started(t_s)
        self._admit()
        api = self._sumo
        finished: list[TripRecord] = []
        reporting: dict[str, Trajectory] = {}
        headings: dict[str, float] = {}
        while self.origin_s + self.sumo_time_s() < t_s - 1e-9:
            api.simulationStep()
            now_s = self.sumo_time_s()
            self.teleports += len(
                set(api.simulation.getStartingTeleportIDList()) & self.active.keys()
            )
            for av_id in api.simulation.getArrivedIDList():
                if av_id in self.active:
                    trip = self.active.pop(av_id)
                    finished.append(self._finish(trip, now_s))
            for av_id in api.simulation.getDepartedIDList():
                if av_id in self.active:
                    trip = self.active[av_id]
                    trip.depart_s = float(api.vehicle.getDeparture(av_id))
                    trip.trajectory.depart_s = self.origin_s + trip.depart_s
                    trip.driven_edges = tuple(api.vehicle.getRoute(av_id))
            for trip in self.active.values():
                if trip.depart_s is not None:
                    headings[trip.av_id] = self._sample(trip, self.origin_s + now_s)
                    reporting[trip.av_id] = trip.trajectory
        for record in finished:
            reporting[record.av_id] = self.trajectories[record.av_id]
        return self._output(reporting, headings, finished)

    def _sample(self, trip: _SumoTrip, t_s: float) -> float:
        """Append the AV's SUMO position, speed and segment to its trajectory and set its maximum
        speed for the next step; its heading (rad from +x)."""
        api, av = self._sumo, trip.av_id
        speed_mps = float(api.vehicle.getSpeed(av))
        if not (math.isfinite(speed_mps) and speed_mps >= 0):  # off the road (teleporting):
            self.off_road_samples += 1  # TraCI's invalid value; no sample this step
            return float(np.radians(90.0 - api.vehicle.getAngle(av)))
        segment = self.net.edge_map.segment(api.vehicle.getRoadID(av))
        offset_m = float("nan")
        lane_length_m = lane_position_m = 0.0  # inside a junction: at the end of the segment
        if segment >= 0:
            trip.segment_id = segment
            lane_length_m = api.lane.getLength(api.vehicle.getLaneID(av))
            lane_position_m = api.vehicle.getLanePosition(av)
            fraction = min(1.0, lane_position_m / lane_length_m)
            offset_m = float(fraction * self.network.segment_length_m[segment])
        api.vehicle.setMaxSpeed(
            av, self._speed_limit_mps(trip, speed_mps, lane_length_m - lane_position_m)
        )
        x, y = api.vehicle.getPosition(av)
        trajectory = trip.trajectory
        trajectory.t_s.append(t_s)
        trajectory.xy_m.append((float(x), float(y)))
        trajectory.speed_mps.append(speed_mps)
        trajectory.segment_id.append(segment)
        trajectory.offset_m.append(offset_m)
        return float(np.radians(90.0 - api.vehicle.getAngle(av)))

    def _speed_limit_mps(self, trip: _SumoTrip, speed_mps: float, remaining_m: float) -> float:
        """The AV's maximum speed for the next step: its segment's driven speed, and, before a
        slower next segment, the speed from which it brakes (at ``AV_BRAKING_MPS2``) to that
        segment's speed by the time it gets there."""
        index = int(self._sumo.vehicle.getRouteIndex(trip.av_id))
        speeds = trip.driven_speed_mps
        limit = float(speeds[trip.segment_ids[index]])
        if index + 1 < len(trip.segment_ids):
            after_step_m = max(0.0, remaining_m - speed_mps * self.settings.step_length_s)
            following = float(speeds[trip.segment_ids[index + 1]])
            limit = min(limit, float(np.sqrt(following**2 + 2.0 * AV_BRAKING_MPS2 * after_step_m)))
        return limit

    def _finish(self, trip: _SumoTrip, arrival_s: float) -> TripRecord:
        self.trajectories[trip.av_id] = trip.trajectory
        if list(trip.driven_edges) != trip.edges:
            self.changed_routes += 1
        segments = tuple(self.net.edge_map.segment(e) for e in trip.driven_edges)
        trace = trip.trajectory.trace(self.settings.step_length_s)
        return TripRecord(
            trip.av_id,
            trip.trip_id,
            trip.algorithm,
            trip.start,
            trip.goal,
            trip.planned_duration_s,
            arrival_s - trip.depart_s,
            float(self.network.segment_length_m[list(segments)].sum()),
            covered_fraction(self.radio, trace, self.gamma_mbps, self.epsilon),
            segments,
            reroutes=len(trip.reroute_reasons),
            reroute_reasons=tuple(trip.reroute_reasons),
        )

    def _output(
        self,
        reporting: dict[str, Trajectory],
        headings: dict[str, float],
        finished: list[TripRecord],
    ) -> StepOutput:
        """Reports of every sample not yet reported (one radio call), states of the AVs driving."""
        owners, parts = [], []
        for av_id, trajectory in reporting.items():
            done = self._reported.get(av_id, 0)
            trace = trajectory.trace(self.settings.step_length_s)
            parts.append(_tail(trace, done))
            owners += [av_id] * (len(trace) - done)
            self._reported[av_id] = len(trace)
        for record in finished:
            self._reported.pop(record.av_id, None)
        samples = _concatenate(parts)
        m = measure(self.radio, samples, self.rng, self.bs_per_report, self.gps_noise_m)
        count = min(self.bs_per_report, self.radio.n_bs)
        av_ids = [owner for owner in owners for _ in range(count)]
        return StepOutput(
            av_ids,
            m.bs_id,
            m.xy_m,
            m.speed_mps,
            m.rate_mbps,
            m.t_s,
            self._snapshots(headings),
            finished,
        )

    def _snapshots(self, headings: dict[str, float]) -> list[AvSnapshot]:
        """The AVs still driving at their last sample: position, serving BS (the strongest, if
        it meets gamma) and mean rate."""
        trips = [self.active[av] for av in headings if av in self.active]
        if not trips:
            return []
        xy = np.array([trip.trajectory.xy_m[-1] for trip in trips])
        speed = np.array([trip.trajectory.speed_mps[-1] for trip in trips])
        strongest = np.argmax(self.radio.large_scale_gain_db(xy), axis=1)
        rate = self.radio.rate_mbps(strongest, xy, speed)
        meets = (
            self.radio.coverage_probability(strongest, xy, speed, self.gamma_mbps)
            >= 1.0 - self.epsilon
        )
        return [
            AvSnapshot(
                trip.av_id,
                trip.trip_id,
                (float(xy[k, 0]), float(xy[k, 1])),
                headings[trip.av_id],
                trip.segment_id,
                float(np.nan_to_num(trip.trajectory.offset_m[-1])),
                float(speed[k]),
                int(strongest[k]) if meets[k] else -1,
                float(rate[k]),
            )
            for k, trip in enumerate(trips)
        ]


def unrouted_record(
    av_id: str, trip_id: int, algorithm: str, start: int, goal: int, planned_duration_s: float
) -> TripRecord:
    """The record of a trip that never drove (its route was rejected)."""
    nan = float("nan")
    return TripRecord(av_id, trip_id, algorithm, start, goal, planned_duration_s, nan, 0.0, 0.0, ())


def _tail(trace: TripTrace, start: int) -> TripTrace:
    return TripTrace(
        trace.t_s[start:],
        trace.dt_s[start:],
        trace.segment_id[start:],
        trace.offset_m[start:],
        trace.xy_m[start:],
        trace.speed_mps[start:],
    )


def _concatenate(traces: list[TripTrace]) -> TripTrace:
    if not traces:
        return empty_trace()
    return TripTrace(
        *(
            np.concatenate([getattr(t, name) for t in traces])
            for name in TripTrace.__dataclass_fields__
        )
    )
