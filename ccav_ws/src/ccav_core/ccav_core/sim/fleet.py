"""A simulated AV fleet in simulated time: survey drives, routed trips, reports, results.

Pure simulation state (no ROS): the fleet node advances it tick by tick and publishes what a
tick produced. Every AV drives its whole route under the speeds it was given (the ESM when the
trip started), following Remark 3's speed profile (``sim.trip``: it slows down before a slower
segment and speeds up after it enters a faster one, at most ``acceleration_mps2``), reports
measured rates of its strongest BSs at every sample (every bin length), and, when it arrives,
yields its trip record with the ground-truth P_c.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ccav_core.cctc.traffic_geometry import one_way_roads
from ccav_core.model.radio import RadioModel
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.sim.trip import (
    REMARK3_ACCELERATION_MPS2,
    TripTrace,
    covered_fraction,
    drive,
    empty_trace,
    measure,
)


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

    @property
    def success(self) -> bool:
        return self.covered_fraction >= 1.0 - 1e-12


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
    reported: int = 0  # samples already reported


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
    ) -> None:
        self.network = network
        self.radio = radio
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
        self.active[av_id] = _ActiveTrip(
            av_id,
            trip_id,
            algorithm,
            start,
            goal,
            planned_duration_s,
            trace,
            t_s,
            covered_fraction(self.radio, trace, self.gamma_mbps, self.epsilon),
            segments,
            float(self.network.segment_length_m[list(segments)].sum()) if segments else 0.0,
        )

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
                    )
                )
            elif len(trip.trace):
                moving.append((trip, max(due - 1, 0)))
        samples = _concatenate(parts)
        m = measure(
            self.radio, samples, self.rng, self.bs_per_report, self.gps_noise_m
        )  # one radio call
        av_ids = [
            owner for owner in owners for _ in range(min(self.bs_per_report, self.radio.n_bs))
        ]
        return StepOutput(
            av_ids,
            m.bs_id,
            m.xy_m,
            m.speed_mps,
            m.rate_mbps,
            m.t_s,
            self._snapshots(moving),
            finished,
        )

    def _snapshots(self, moving: list[tuple[_ActiveTrip, int]]) -> list[AvSnapshot]:
        """Where the moving AVs are, their serving BS (the strongest, if it meets gamma) and rate."""
        if not moving:
            return []
        xy = np.array([trip.trace.xy_m[i] for trip, i in moving])
        speed = np.array([trip.trace.speed_mps[i] for trip, i in moving])
        segment = np.array([trip.trace.segment_id[i] for trip, i in moving])
        offset = np.array([trip.trace.offset_m[i] for trip, i in moving])
        tangent = self.network.heading_at(segment, offset)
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


def _slice(trace: TripTrace, start: int, stop: int) -> TripTrace:
    return TripTrace(
        trace.t_s[start:stop],
        trace.dt_s[start:stop],
        trace.segment_id[start:stop],
        trace.offset_m[start:stop],
        trace.xy_m[start:stop],
        trace.speed_mps[start:stop],
    )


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
