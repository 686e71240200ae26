"""Remark 3's speed profile: how fast an AV drives along a route of segments with speed caps.

Remark 3 (paper, section IV-B: movement control "would foresee such situations to gradually slow
down or speed up AVs to avoid any abrupt change of speed when crossing cell boundaries") is
applied as a speed profile with a bounded acceleration a: the AV decelerates before it enters a
slower segment, so it crosses the boundary at the slower speed, and accelerates after it enters
a faster one. Along the route (position x, segment k on [X_k, X_k+1], cap v_k) the profile is
the largest speed with |d(v^2)/dx| <= 2a that never exceeds a segment's cap,

    v(x)^2 = min_j ( v_j^2 + 2 a dist(x, [X_j, X_j+1]) ),

so inside segment k, with the boundary speeds u_k = v(X_k),
v(x) = min(v_k, sqrt(u_k^2 + 2a (x - X_k)), sqrt(u_k+1^2 + 2a (X_k+1 - x))). The trip starts and
ends at its first and last segment's speed (Remark 3 concerns cell boundaries, not stops). Time
is the exact integral of dx / v(x) (closed form on each ramp).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.errors import CcavError

# Remark 3 profile's |dv/dt| bound: ISO 15622 (ACC) limits automatic acceleration to 2 m/s^2
REMARK3_ACCELERATION_MPS2 = 2.0


class SpeedProfileError(CcavError):
    """A route that cannot be driven: a speed cap or acceleration bound that is not > 0."""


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
            raise SpeedProfileError(
                f"acceleration_mps2: must be finite and > 0, got {acceleration_mps2}"
            )
        if not (np.isfinite(cap) & (cap > 0)).all():
            raise SpeedProfileError("cap_mps: speeds must be finite and > 0")
        # boundary speeds: u_b^2 = min_j (w_j + 2a |X_b - X_j|), w the tighter adjacent cap^2
        x = np.concatenate([[0.0], np.cumsum(length)])
        w = np.concatenate([cap[:1], np.minimum(cap[:-1], cap[1:]), cap[-1:]]) ** 2
        forward = np.minimum.accumulate(w - 2 * a * x) + 2 * a * x
        backward = np.minimum.accumulate((w + 2 * a * x)[::-1])[::-1] - 2 * a * x
        u = np.sqrt(np.minimum(forward, backward))
        u0, u1 = np.minimum(u[:-1], cap), np.minimum(u[1:], cap)
        rise_end, fall_start, top, within = _segment_shape(length, cap, u0, u1, a)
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


def _segment_shape(
    length_m: NDArray[np.float64],
    cap_mps: NDArray[np.float64],
    entry_mps: NDArray[np.float64],
    exit_mps: NDArray[np.float64],
    a: float,
) -> tuple[NDArray[np.float64], ...]:
    """Per segment, the profile between consistent boundary speeds (|exit^2 - entry^2| <=
    2a length, both <= the cap): where the rise ends, where the fall starts, the top speed and
    the time to drive it."""
    rise = (cap_mps**2 - entry_mps**2) / (2 * a)
    fall = length_m - (cap_mps**2 - exit_mps**2) / (2 * a)
    peak = np.clip(0.5 * length_m + (exit_mps**2 - entry_mps**2) / (4 * a), 0.0, length_m)
    short = rise > fall
    rise_end = np.where(short, peak, rise)
    fall_start = np.where(short, peak, fall)
    top = np.where(short, np.sqrt(np.minimum(entry_mps**2 + 2 * a * peak, cap_mps**2)), cap_mps)
    within_s = (top - entry_mps) / a + (fall_start - rise_end) / cap_mps + (top - exit_mps) / a
    return rise_end, fall_start, top, within_s


def segment_time_s(
    length_m: ArrayLike,
    cap_mps: ArrayLike,
    entry_bound_mps: ArrayLike,
    exit_bound_mps: ArrayLike,
    acceleration_mps2: float,
) -> NDArray[np.float64]:
    """Per segment, the time to drive it with Remark 3's profile when its boundary speeds are
    at most ``entry_bound_mps`` and ``exit_bound_mps`` (each at most the cap) and nothing else
    constrains it: v(x) = min(cap, sqrt(e^2 + 2ax), sqrt(f^2 + 2a(length - x))). A lower bound
    of its time inside any route whose boundary speeds obey those bounds, exact when they are
    the boundary speeds."""
    length = np.asarray(length_m, dtype=np.float64)
    cap = np.asarray(cap_mps, dtype=np.float64)
    e = np.asarray(entry_bound_mps, dtype=np.float64)
    f = np.asarray(exit_bound_mps, dtype=np.float64)
    a = float(acceleration_mps2)
    entry = np.minimum(e, np.sqrt(f**2 + 2 * a * length))  # the largest consistent pair
    exit_ = np.minimum(f, np.sqrt(e**2 + 2 * a * length))
    return _segment_shape(length, cap, entry, exit_, a)[3]
