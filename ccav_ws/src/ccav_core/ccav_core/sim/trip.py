"""Driving a route: where an AV is and how fast, what it measures, and its coverage P_c.

A route (segment ids in order) is driven segment by segment; segment k's driven speed v_k (the
ESM's, paper section II-A) is the most the AV may drive there. Remark 3 (paper, section IV-B:
movement control "would foresee such situations to gradually slow down or speed up AVs to avoid
any abrupt change of speed when crossing cell boundaries") is applied as a speed profile with a
bounded acceleration a: the AV decelerates before it enters a slower segment, so it crosses the
boundary at the slower speed, and accelerates after it enters a faster one. Along the route
(position x, segment k on [X_k, X_k+1]) the profile is the largest speed with |d(v^2)/dx| <= 2a
that never exceeds a segment's cap,

    v(x)^2 = min_j ( v_j^2 + 2 a dist(x, [X_j, X_j+1]) ),

so inside segment k, with the boundary speeds u_k = v(X_k),
v(x) = min(v_k, sqrt(u_k^2 + 2a (x - X_k)), sqrt(u_k+1^2 + 2a (X_k+1 - x))). The trip starts and
ends at its first and last segment's speed (Remark 3 concerns cell boundaries, not stops). Time
is the exact integral of dx / v(x) (closed form on each ramp). ``acceleration_mps2=None`` (the
default of ``drive``) steps the speed at segment boundaries instead (constant speed per segment,
as the routing algorithms plan and the routing experiment's per-speed-class P_c look-up
needs); the fleet drives the profile.

The trip is sampled every `spacing_m` (the rate map's bin length): sample i sits at the middle of
its stretch, has the profile's speed there, and stands for `dt_s[i]`, the exact time the AV
takes over its stretch. P_c (paper, section III-B) is the share of driving time spent where, by
the radio model at the speed actually driven, some BS gives P(rate > gamma) >= 1 - epsilon.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.errors import CcavError
from ccav_core.model.radio import RadioModel
from ccav_core.model.roadnet import RoadNetwork

COVERAGE_CHUNK = 2048  # samples per radio evaluation (bounds memory at K x K per sample)
# Remark 3 profile's |dv/dt| bound: ISO 15622 (ACC) limits automatic acceleration to 2 m/s^2
REMARK3_ACCELERATION_MPS2 = 2.0


class TripError(CcavError):
    """A route that cannot be driven: a speed cap or acceleration bound that is not > 0."""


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


@dataclass(frozen=True)
class SpeedProfile:
    """Remark 3's speed profile over a route's segments k (module docstring): cap ``cap_mps[k]``,
    boundary speeds ``entry_mps[k]`` / ``exit_mps[k]``, acceleration bound a; inside segment k
    the speed rises from the entry speed, cruises at ``top_mps[k]`` (the cap, or the peak of a
    segment too short to reach it) on [``rise_end_m[k]``, ``fall_start_m[k]``] and falls to the
    exit speed."""

    length_m: NDArray[np.float64]
    cap_mps: NDArray[np.float64]
    entry_mps: NDArray[np.float64]
    exit_mps: NDArray[np.float64]
    acceleration_mps2: float
    rise_end_m: NDArray[np.float64]
    fall_start_m: NDArray[np.float64]
    top_mps: NDArray[np.float64]
    start_s: NDArray[np.float64]  # time at which the AV enters segment k

    @classmethod
    def of(cls, length_m: ArrayLike, cap_mps: ArrayLike, acceleration_mps2: float) -> SpeedProfile:
        """The profile of segments of ``length_m`` (route order) capped at ``cap_mps``."""
        length = np.asarray(length_m, dtype=np.float64)
        cap = np.asarray(cap_mps, dtype=np.float64)
        a = float(acceleration_mps2)
        if not (np.isfinite(a) and a > 0):
            raise TripError(f"acceleration_mps2: must be finite and > 0, got {acceleration_mps2}")
        if not (np.isfinite(cap) & (cap > 0)).all():
            raise TripError("cap_mps: speeds must be finite and > 0")
        # boundary speeds: u_b^2 = min_j (w_j + 2a |X_b - X_j|), w the tighter adjacent cap^2
        x = np.concatenate([[0.0], np.cumsum(length)])
        w = np.concatenate([cap[:1], np.minimum(cap[:-1], cap[1:]), cap[-1:]]) ** 2
        forward = np.minimum.accumulate(w - 2 * a * x) + 2 * a * x
        backward = np.minimum.accumulate((w + 2 * a * x)[::-1])[::-1] - 2 * a * x
        u = np.sqrt(np.minimum(forward, backward))
        u0, u1 = np.minimum(u[:-1], cap), np.minimum(u[1:], cap)
        rise = (cap**2 - u0**2) / (2 * a)
        fall = length - (cap**2 - u1**2) / (2 * a)
        peak = np.clip(0.5 * length + (u1**2 - u0**2) / (4 * a), 0.0, length)
        short = rise > fall
        rise_end = np.where(short, peak, rise)
        fall_start = np.where(short, peak, fall)
        top = np.where(short, np.sqrt(np.minimum(u0**2 + 2 * a * peak, cap**2)), cap)
        within = (top - u0) / a + (fall_start - rise_end) / cap + (top - u1) / a
        start = np.concatenate([[0.0], np.cumsum(within)[:-1]])
        return cls(length, cap, u0, u1, a, rise_end, fall_start, top, start)

    @property
    def duration_s(self) -> float:
        """Time to drive the whole route: the integral of dx / v(x)."""
        return float(self.time_s(len(self.length_m) - 1, self.length_m[-1]))

    def speed_mps(self, k: ArrayLike, offset_m: ArrayLike) -> NDArray[np.float64]:
        """v at ``offset_m`` into route segment ``k``."""
        a, s = self.acceleration_mps2, np.asarray(offset_m, dtype=np.float64)
        rising = np.sqrt(self.entry_mps[k] ** 2 + 2 * a * s)
        falling = np.sqrt(self.exit_mps[k] ** 2 + 2 * a * np.maximum(self.length_m[k] - s, 0.0))
        return np.minimum(self.cap_mps[k], np.minimum(rising, falling))

    def time_s(self, k: ArrayLike, offset_m: ArrayLike) -> NDArray[np.float64]:
        """Time from the route's start to ``offset_m`` into route segment ``k`` (exact)."""
        a, s = self.acceleration_mps2, np.asarray(offset_m, dtype=np.float64)
        u0, u1, top = self.entry_mps[k], self.exit_mps[k], self.top_mps[k]
        rise_end, fall_start = self.rise_end_m[k], self.fall_start_m[k]
        rising = (np.sqrt(np.minimum(u0**2 + 2 * a * np.minimum(s, rise_end), top**2)) - u0) / a
        cruising = (np.clip(s, rise_end, fall_start) - rise_end) / self.cap_mps[k]
        remaining = np.maximum(self.length_m[k] - np.maximum(s, fall_start), 0.0)
        falling = (top - np.sqrt(np.minimum(u1**2 + 2 * a * remaining, top**2))) / a
        return self.start_s[k] + rising + cruising + falling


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
