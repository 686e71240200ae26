"""A simulated AV fleet in simulated time: survey drives, routed trips, reports, results.

Pure simulation state (no ROS): the fleet node advances it tick by tick and publishes what a
tick produced. Every AV drives its whole route under the speeds it was given (the ESM when the
trip started), following Remark 3's speed profile (``sim.trip``: it slows down before a slower
segment and speeds up after it enters a faster one, at most ``acceleration_mps2``), reports
measured rates of its strongest BSs at every sample (every bin length), and, when it arrives,
yields its trip record with the ground-truth P_c.

The radio is a ``RadioSchedule``: scripted events (a BS's transmit power changing at a simulated
time) apply to every sample at or after their time, in the AVs' reports, their states and P_c.
P_c of a route is judged over the samples' own times, so the P_c a re-routed trip would have had
on its first route (``first_route_covered_fraction``) is that route driven at the same speeds
through the same events.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ccav_core.cctc.traffic_geometry import one_way_roads
from ccav_core.model.radio import RadioModel, RadioSchedule
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.model.speed_profile import REMARK3_ACCELERATION_MPS2
from ccav_core.sim.trip import (
    Measurements,
    TripTrace,
    covered_fraction,
    drive,
    empty_trace,
    measure,
)


def is_success(covered_fraction: float) -> bool:
    """A trip succeeds when it is covered all the way (P_c = 100 %, to rounding)."""
    return covered_fraction >= 1.0 - 1e-12


@dataclass(frozen=True)
class TripRecord:
    """A finished trip."""

    av_id: str
    trip_id: int
    algorithm: str
    start: int
    goal: int
    planned_duration_s: float
    trip_duration_s: float
    length_m: float
    covered_fraction: float  # P_c
    segment_ids: tuple[int, ...]
    reroutes: int = 0  # routes replaced while driving (TrackRoute re-routes taken)
    first_route_covered_fraction: float = float("nan")  # P_c had it kept its first route
    reroute_reasons: tuple[int, ...] = ()  # the reason code of each re-route taken, in order

    @property
    def success(self) -> bool:
        return is_success(self.covered_fraction)


@dataclass(frozen=True)
class AvSnapshot:
    av_id: str
    trip_id: int
    xy_m: tuple[float, float]
    heading_rad: float
    segment_id: int
    offset_m: float
    speed_mps: float
    serving_bs_id: int  # the strongest BS when it meets the requirement, else -1
    rate_mbps: float


@dataclass
class _ActiveTrip:
    av_id: str
    trip_id: int
    algorithm: str
    start: int
    goal: int
    planned_duration_s: float
    trace: TripTrace
    t_start_s: float
    covered_fraction: float
    segment_ids: tuple[int, ...]
    length_m: float
    driven_speed_mps: NDArray[np.float64]
    first_covered_fraction: float
    reported: int = 0  # samples already reported
    reroute_reasons: list[int] = field(default_factory=list)


@dataclass(frozen=True)
class StepOutput:
    """What one tick produced: reports (rows), AV states, finished trips."""

    report_av_ids: list[str]
    report_bs_id: NDArray[np.int64]
    report_xy_m: NDArray[np.float64]
    report_speed_mps: NDArray[np.float64]
    report_rate_mbps: NDArray[np.float64]
    report_t_s: NDArray[np.float64]
    states: list[AvSnapshot] = field(default_factory=list)
    finished: list[TripRecord] = field(default_factory=list)


class Fleet:
    """Trips in simulated seconds; `step(t_s)` advances every active AV to time t_s."""

    def __init__(
        self,
        network: RoadNetwork,
        radio: RadioModel,
        gamma_mbps: float,
        epsilon: float,
        spacing_m: float,
        seed: int,
        bs_per_report: int = 2,
        gps_noise_m: float = 0.0,
        acceleration_mps2: float | None = REMARK3_ACCELERATION_MPS2,
        schedule: RadioSchedule | None = None,
    ) -> None:
        """``radio``: the nominal model; ``schedule`` (its events over time) defaults to none."""
        self.network = network
        self.radio = radio
        self.schedule = RadioSchedule(radio) if schedule is None else schedule
        self.gamma_mbps = gamma_mbps
        self.epsilon = epsilon
        self.spacing_m = spacing_m
        self.bs_per_report = bs_per_report
        self.gps_noise_m = gps_noise_m
        self.acceleration_mps2 = acceleration_mps2
        self.rng = np.random.default_rng(seed)
        self.active: dict[str, _ActiveTrip] = {}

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
        trace = drive(
            self.network, segment_ids, driven_speed_mps, self.spacing_m, self.acceleration_mps2
        )
        segments = tuple(int(s) for s in segment_ids)
        covered = self.covered_fraction(trace, t_s)
        self.active[av_id] = _ActiveTrip(
            av_id,
            trip_id,
            algorithm,
            start,
            goal,
            planned_duration_s,
            trace,
            t_s,
            covered,
            segments,
            float(self.network.segment_length_m[list(segments)].sum()) if segments else 0.0,
            driven_speed_mps,
            covered,
        )

    def reroute(self, av_id: str, continuation, t_s: float, reason: int = 0) -> bool:
        """Replace the rest of an active trip's route at time ``t_s`` (a re-route, for the
        caller's ``reason`` code): the RSs ``continuation`` start with the RS the AV is on and are
        driven at the trip's speeds. False, route kept, when the AV is not on a trip or no longer
        on that first RS."""
        trip = self.active.get(av_id)
        tail = tuple(int(s) for s in continuation)
        if trip is None or not len(trip.trace) or not tail:
            return False
        sample = min(
            max(int(np.searchsorted(trip.trace.t_s, t_s - trip.t_start_s, side="right")) - 1, 0),
            len(trip.trace) - 1,
        )
        length_m = self.network.segment_length_m[list(trip.segment_ids)]
        per_segment = np.maximum(1, np.ceil(length_m / self.spacing_m).astype(np.int64))
        index = int(np.searchsorted(np.cumsum(per_segment), sample, side="right"))
        if trip.segment_ids[index] != tail[0]:
            return False
        new = (*trip.segment_ids[:index], *tail)
        trip.trace = drive(
            self.network, new, trip.driven_speed_mps, self.spacing_m, self.acceleration_mps2
        )  # the same profile as at the start: the samples driven so far are unchanged
        trip.segment_ids = new
        trip.length_m = float(self.network.segment_length_m[list(new)].sum())
        trip.covered_fraction = self.covered_fraction(trip.trace, trip.t_start_s)
        trip.reroute_reasons.append(int(reason))
        return True

    def covered_fraction(self, trace: TripTrace, t_start_s: float) -> float:
        """P_c of a trace started at simulated time ``t_start_s``: the time-weighted share of
        its samples where some BS meets the requirement under the radio model in force at the
        sample's time."""
        if len(trace) == 0:
            return 1.0
        epochs = self.schedule.epoch(trace.t_s + t_start_s)
        uncovered_s = 0.0
        for epoch in np.unique(epochs):
            part = _slice(trace, np.flatnonzero(epochs == epoch))
            covered = covered_fraction(
                self.schedule.model(epoch), part, self.gamma_mbps, self.epsilon
            )
            uncovered_s += (1.0 - covered) * float(part.dt_s.sum())
        return 1.0 - uncovered_s / trace.duration_s  # exactly 1 when all covered

    def step(self, t_s: float) -> StepOutput:
        parts, owners = [], []
        moving, finished = [], []
        for trip in list(self.active.values()):
            elapsed_s = t_s - trip.t_start_s
            due = int(np.searchsorted(trip.trace.t_s, elapsed_s, side="right"))
            if due > trip.reported:  # samples passed since the last tick: report them
                part = _slice(trip.trace, trip.reported, due)
                parts.append(dataclasses.replace(part, t_s=part.t_s + trip.t_start_s))
                owners += [trip.av_id] * len(part)
                trip.reported = due
            if elapsed_s >= trip.trace.duration_s:
                del self.active[trip.av_id]
                finished.append(
                    TripRecord(
                        trip.av_id,
                        trip.trip_id,
                        trip.algorithm,
                        trip.start,
                        trip.goal,
                        trip.planned_duration_s,
                        trip.trace.duration_s,
                        trip.length_m,
                        trip.covered_fraction,
                        trip.segment_ids,
                        len(trip.reroute_reasons),
                        trip.first_covered_fraction,
                        tuple(trip.reroute_reasons),
                    )
                )
            elif len(trip.trace):
                moving.append((trip, max(due - 1, 0)))
        m, av_ids = self._measure(_concatenate(parts), owners)
        return StepOutput(
            av_ids,
            m.bs_id,
            m.xy_m,
            m.speed_mps,
            m.rate_mbps,
            m.t_s,
            self._snapshots(moving, self.schedule.at(t_s)),
            finished,
        )

    def _measure(self, samples: TripTrace, owners: list[str]) -> tuple[Measurements, list[str]]:
        """The reports of these samples (one radio call per radio epoch among their times) and
        the AV of each report row."""
        per_sample = min(self.bs_per_report, self.radio.n_bs)
        if not len(samples):
            return measure(self.radio, samples, self.rng), []
        epochs = self.schedule.epoch(samples.t_s)
        parts, av_ids = [], []
        for epoch in np.unique(epochs):
            at = np.flatnonzero(epochs == epoch)
            model = self.schedule.model(epoch)
            parts.append(
                measure(model, _slice(samples, at), self.rng, self.bs_per_report, self.gps_noise_m)
            )
            av_ids += [owners[i] for i in at for _ in range(per_sample)]
        return _concatenate_measurements(parts), av_ids

    def _snapshots(
        self, moving: list[tuple[_ActiveTrip, int]], radio: RadioModel
    ) -> list[AvSnapshot]:
        """Where the moving AVs are, their serving BS (the strongest, if it meets gamma) and rate
        under ``radio``, the model in force now."""
        if not moving:
            return []
        xy = np.array([trip.trace.xy_m[i] for trip, i in moving])
        speed = np.array([trip.trace.speed_mps[i] for trip, i in moving])
        segment = np.array([trip.trace.segment_id[i] for trip, i in moving])
        offset = np.array([trip.trace.offset_m[i] for trip, i in moving])
        tangent = self.network.heading_at(segment, offset)
        strongest = np.argmax(radio.large_scale_gain_db(xy), axis=1)
        rate = radio.rate_mbps(strongest, xy, speed)
        meets = (
            radio.coverage_probability(strongest, xy, speed, self.gamma_mbps) >= 1.0 - self.epsilon
        )
        return [
            AvSnapshot(
                trip.av_id,
                trip.trip_id,
                (float(xy[k, 0]), float(xy[k, 1])),
                float(np.arctan2(tangent[k, 1], tangent[k, 0])),
                int(segment[k]),
                float(offset[k]),
                float(speed[k]),
                int(strongest[k]) if meets[k] else -1,
                float(rate[k]),
            )
            for k, (trip, _i) in enumerate(moving)
        ]


def _concatenate(traces: list[TripTrace]) -> TripTrace:
    if not traces:
        return empty_trace()
    return TripTrace(
        *(
            np.concatenate([getattr(t, f.name) for t in traces])
            for f in dataclasses.fields(TripTrace)
        )
    )


def _concatenate_measurements(parts: list[Measurements]) -> Measurements:
    if len(parts) == 1:
        return parts[0]
    return Measurements(
        *(
            np.concatenate([getattr(m, f.name) for m in parts])
            for f in dataclasses.fields(Measurements)
        )
    )


def _slice(trace: TripTrace, start: int | NDArray[np.int64], stop: int | None = None) -> TripTrace:
    """Samples ``start:stop`` of a trace, or the samples at the indices ``start``."""
    at = start if stop is None else slice(start, stop)
    return TripTrace(*(getattr(trace, f.name)[at] for f in dataclasses.fields(TripTrace)))


def survey_segments(network: RoadNetwork) -> NDArray[np.int64]:
    """The segments a survey drives, chained along the one-way roads: every directed RS, except
    the higher id of each pair whose two directions share one centre line (the grid's two-way
    roads), since reports carry GPS positions only and map-matching credits such a pair's both
    directions (ccav_core.cells). Where the two directions are separate polylines (SUMO
    networks draw each on its own side), both are driven: a report matches only the direction
    it was measured on."""
    reverse, shared = network.segment_reverse, network.coincides_with_reverse
    return np.array(
        [s for road in one_way_roads(network) for s in road if not shared[s] or s < reverse[s]],
        dtype=np.int64,
    )


def survey_traces(
    network: RoadNetwork, speeds_mps, passes: int, spacing_m: float
) -> Iterator[TripTrace]:
    """Warm-up survey: the `survey_segments` driven end to end `passes` times at each speed, so
    that every bin of every directed RS gets `passes` reports per speed class. Yields one trace
    per (pass, speed): all roads."""
    segments = survey_segments(network)
    for _pass in range(passes):
        for speed_mps in speeds_mps:
            yield drive(network, segments, np.full(network.n_segments, float(speed_mps)), spacing_m)
