"""Driving a route: where an AV is and how fast, what it measures, and its coverage P_c.

A route (segment ids in order) is driven segment by segment; segment k's driven speed v_k (the
ESM's, paper section II-A) is the most the AV may drive there. The fleet drives Remark 3's speed
profile (``ccav_core.model.speed_profile``: braking before a slower segment, accelerating after
a faster one, with a bounded acceleration); ``acceleration_mps2=None`` (the default of
``drive``) steps the speed at segment boundaries instead (constant speed per segment, as the
routing algorithms plan and the routing experiment's per-speed-class P_c look-up needs).

The trip is sampled every `spacing_m` (the rate map's bin length): sample i sits at the middle of
its stretch, has the profile's speed there, and stands for `dt_s[i]`, the exact time the AV
takes over its stretch. P_c (paper, section III-B) is the share of driving time spent where, by
the radio model at the speed actually driven, some BS gives P(rate > gamma) >= 1 - epsilon.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.model.radio import RadioModel
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.model.speed_profile import SpeedProfile

COVERAGE_CHUNK = 2048  # samples per radio evaluation (bounds memory at K x K per sample)


@dataclass(frozen=True)
class TripTrace:
    """Samples along a driven route (time from the trip's start)."""

    t_s: NDArray[np.float64]
    dt_s: NDArray[np.float64]
    segment_id: NDArray[np.int64]
    offset_m: NDArray[np.float64]
    xy_m: NDArray[np.float64]
    speed_mps: NDArray[np.float64]

    @property
    def duration_s(self) -> float:
        return float(self.dt_s.sum())

    def __len__(self) -> int:
        return len(self.t_s)


def empty_trace() -> TripTrace:
    return TripTrace(
        np.zeros(0),
        np.zeros(0),
        np.zeros(0, dtype=np.int64),
        np.zeros(0),
        np.zeros((0, 2)),
        np.zeros(0),
    )


def drive(
    network: RoadNetwork,
    segment_ids,
    driven_speed_mps: NDArray[np.float64],
    spacing_m: float,
    acceleration_mps2: float | None = None,
) -> TripTrace:
    """Sample a route every ~`spacing_m`; `driven_speed_mps[s]` is the speed on segment s:
    constant per segment (None), or the cap of Remark 3's profile with acceleration bound
    `acceleration_mps2` (module docstring; the fleet's default, REMARK3_ACCELERATION_MPS2)."""
    segments = np.asarray(segment_ids, dtype=np.int64)
    if segments.size == 0:
        return empty_trace()
    length_m = network.segment_length_m[segments]
    per_segment = np.maximum(1, np.ceil(length_m / spacing_m).astype(np.int64))
    segment = np.repeat(segments, per_segment)
    step_m = np.repeat(length_m / per_segment, per_segment)
    first = np.repeat(np.cumsum(per_segment) - per_segment, per_segment)
    index = np.arange(len(segment)) - first
    offset_m = (index + 0.5) * step_m
    if acceleration_mps2 is None:
        speed_mps = driven_speed_mps[segment]
        dt_s = step_m / speed_mps
        t_s = np.cumsum(dt_s) - 0.5 * dt_s
    else:
        profile = SpeedProfile.of(length_m, driven_speed_mps[segments], acceleration_mps2)
        k = np.repeat(np.arange(len(segments)), per_segment)
        speed_mps = profile.speed_mps(k, offset_m)
        start_s = profile.time_s(k, index * step_m)
        end_s = profile.time_s(k, np.minimum((index + 1) * step_m, length_m[k]))
        dt_s = end_s - start_s
        t_s = profile.time_s(k, offset_m)
    return TripTrace(t_s, dt_s, segment, offset_m, network.point_at(segment, offset_m), speed_mps)


def best_coverage_probability(
    radio: RadioModel, xy_m: NDArray[np.float64], speed_mps: NDArray[np.float64], gamma_mbps: float
) -> NDArray[np.float64]:
    """max over BSs of P(rate > gamma) at each position and speed (exact, all BSs)."""
    result = np.zeros(len(xy_m))
    every_bs = np.arange(radio.n_bs)[None, :]
    for start in range(0, len(xy_m), COVERAGE_CHUNK):
        stop = start + COVERAGE_CHUNK
        probability = radio.coverage_probability(
            every_bs, xy_m[start:stop, None, :], speed_mps[start:stop, None], gamma_mbps
        )
        result[start:stop] = probability.max(axis=1)
    return result


def covered_fraction(
    radio: RadioModel, trace: TripTrace, gamma_mbps: float, epsilon: float
) -> float:
    """P_c: the time-weighted share of samples where some BS meets the requirement."""
    if len(trace) == 0:
        return 1.0
    covered = (
        best_coverage_probability(radio, trace.xy_m, trace.speed_mps, gamma_mbps) >= 1.0 - epsilon
    )
    return 1.0 - float(
        np.dot(~covered, trace.dt_s) / trace.dt_s.sum()
    )  # exactly 1 when all covered


@dataclass(frozen=True)
class Measurements:
    """Rate reports of one or more traces: one row per (sample, measured BS)."""

    bs_id: NDArray[np.int64]
    xy_m: NDArray[np.float64]
    speed_mps: NDArray[np.float64]
    rate_mbps: NDArray[np.float64]
    t_s: NDArray[np.float64]


def measure(
    radio: RadioModel,
    trace: TripTrace,
    rng: np.random.Generator,
    bs_per_sample: int = 2,
    gps_noise_m: float = 0.0,
) -> Measurements:
    """What the AV reports: at each sample, the measured rates of its `bs_per_sample` strongest
    BSs (serving cell and neighbours, as in LTE measurement reports), at its position (with
    optional GPS noise) and speed."""
    count = min(bs_per_sample, radio.n_bs)
    if len(trace) == 0:
        return Measurements(
            np.zeros(0, dtype=np.int64), np.zeros((0, 2)), np.zeros(0), np.zeros(0), np.zeros(0)
        )
    gain_db = radio.large_scale_gain_db(trace.xy_m)
    strongest = np.argsort(-gain_db, axis=1)[:, :count]
    rate = radio.sample_rate_mbps(
        strongest, trace.xy_m[:, None, :], trace.speed_mps[:, None], rng, gain_db[:, None, :]
    )
    xy = np.repeat(trace.xy_m, count, axis=0)
    if gps_noise_m > 0:
        xy = xy + rng.normal(0.0, gps_noise_m, xy.shape)
    return Measurements(
        strongest.ravel(),
        xy,
        np.repeat(trace.speed_mps, count),
        rate.ravel(),
        np.repeat(trace.t_s, count),
    )
