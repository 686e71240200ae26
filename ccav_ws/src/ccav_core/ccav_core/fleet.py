"""A simulated AV fleet in simulated time: survey drives, routed trips, reports, results.

Pure simulation state (no ROS): the fleet node advances it tick by tick and publishes what a
tick produced. Every AV drives its whole route at the speeds it was given (the ESM when the
trip started), reports measured rates of its strongest BSs at every sample (every bin length),
and, when it arrives, yields its trip record with the ground-truth P_c.
"""
from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .radio import RadioModel
from .roadnet import RoadNetwork
from .traffic_geometry import one_way_roads
from .trip import TripTrace, best_coverage_probability, covered_fraction, drive, measure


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
    serving_bs_id: int  # strongest BS meeting the requirement, or -1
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

    def __init__(self, network: RoadNetwork, radio: RadioModel, gamma_mbps: float, epsilon: float,
                 spacing_m: float, seed: int, bs_per_report: int = 2, gps_noise_m: float = 0.0) -> None:
        self.network = network
        self.radio = radio
        self.gamma_mbps = gamma_mbps
        self.epsilon = epsilon
        self.spacing_m = spacing_m
        self.bs_per_report = bs_per_report
        self.gps_noise_m = gps_noise_m
        self.rng = np.random.default_rng(seed)
        self.active: dict[str, _ActiveTrip] = {}

    def start_trip(self, av_id: str, trip_id: int, algorithm: str, start: int, goal: int,
                   planned_duration_s: float, segment_ids, driven_speed_mps: NDArray[np.float64],
                   t_s: float) -> None:
        trace = drive(self.network, segment_ids, driven_speed_mps, self.spacing_m)
        segments = tuple(int(s) for s in segment_ids)
        self.active[av_id] = _ActiveTrip(
            av_id, trip_id, algorithm, start, goal, planned_duration_s, trace, t_s,
            covered_fraction(self.radio, trace, self.gamma_mbps, self.epsilon), segments,
            float(self.network.segment_length_m[list(segments)].sum()) if segments else 0.0)

    def step(self, t_s: float) -> StepOutput:
        av_ids: list[str] = []
        rows = []
        states, finished = [], []
        for trip in list(self.active.values()):
            elapsed_s = t_s - trip.t_start_s
            due = int(np.searchsorted(trip.trace.t_s, elapsed_s, side="right"))
            if due > trip.reported:
                part = _slice(trip.trace, trip.reported, due)
                m = measure(self.radio, part, self.rng, self.bs_per_report, self.gps_noise_m)
                rows.append((m.bs_id, m.xy_m, m.speed_mps, m.rate_mbps, m.t_s + trip.t_start_s))
                av_ids += [trip.av_id] * len(m.bs_id)
                trip.reported = due
            if elapsed_s >= trip.trace.duration_s:
                del self.active[trip.av_id]
                finished.append(TripRecord(trip.av_id, trip.trip_id, trip.algorithm, trip.start, trip.goal,
                                           trip.planned_duration_s, trip.trace.duration_s, trip.length_m,
                                           trip.covered_fraction, trip.segment_ids))
            elif len(trip.trace):
                states.append(self._snapshot(trip, max(due - 1, 0)))
        if rows:
            bs, xy, speed, rate, stamp = (np.concatenate(c) for c in zip(*rows))
        else:
            bs, xy, speed, rate, stamp = (np.zeros(0, dtype=np.int64), np.zeros((0, 2)), np.zeros(0),
                                          np.zeros(0), np.zeros(0))
        return StepOutput(av_ids, bs, xy, speed, rate, stamp, states, finished)

    def _snapshot(self, trip: _ActiveTrip, sample: int) -> AvSnapshot:
        trace = trip.trace
        xy, speed = trace.xy_m[sample], trace.speed_mps[sample]
        segment, offset = int(trace.segment_id[sample]), float(trace.offset_m[sample])
        tangent = self.network.heading_at(segment, offset)
        heading = float(np.arctan2(tangent[1], tangent[0]))
        probability = best_coverage_probability(self.radio, xy[None, :], np.array([speed]), self.gamma_mbps)[0]
        gain_db = self.radio.large_scale_gain_db(xy[None, :])[0]
        strongest = int(np.argmax(gain_db))
        rate = float(self.radio.rate_mbps(np.array([strongest]), xy[None, :], np.array([speed]))[0])
        serving = strongest if probability >= 1.0 - self.epsilon else -1
        return AvSnapshot(trip.av_id, trip.trip_id, (float(xy[0]), float(xy[1])), heading, segment, offset,
                          float(speed), serving, rate)


def _slice(trace: TripTrace, start: int, stop: int) -> TripTrace:
    return TripTrace(trace.t_s[start:stop], trace.dt_s[start:stop], trace.segment_id[start:stop],
                     trace.offset_m[start:stop], trace.xy_m[start:stop], trace.speed_mps[start:stop])


def survey_traces(network: RoadNetwork, speeds_mps, passes: int, spacing_m: float) -> Iterator[TripTrace]:
    """Warm-up survey: every one-way road driven end to end `passes` times at each speed.

    Reports carry GPS positions only, so each drive also credits the coincident opposite
    direction (ccav_core.gamma_cells map-matching); roads are driven in one direction where
    the reverse exists, to halve the survey. Yields one trace per (pass, speed): all roads.
    """
    reverse = network.segment_reverse
    segments = np.array([s for road in one_way_roads(network) for s in road
                         if reverse[s] < 0 or s < reverse[s]], dtype=np.int64)
    for _pass in range(passes):
        for speed_mps in speeds_mps:
            yield drive(network, segments, np.full(network.n_segments, float(speed_mps)), spacing_m)
