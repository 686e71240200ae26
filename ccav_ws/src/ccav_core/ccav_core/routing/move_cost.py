"""The time Remark 3's speed profile adds at each move (segment s -> segment t), as a move cost.

Trips are driven with Remark 3's profile (``model.speed_profile.SpeedProfile``): the AV brakes before a
slower segment and accelerates after entering a faster one, |d(v^2)/dx| <= 2a, crossing the
boundary at the slower cap. On a boundary between caps v_hi > v_lo the ramp lies on the fast
side, (v_hi^2 - v_lo^2) / (2a) long, and costs (v_hi - v_lo)^2 / (2 a v_hi) more than cruising
at v_hi over it. The exact profile is global (v(x)^2 = min_j (v_j^2 + 2a dist(x, segment j))):
with short segments ramps overlap and propagate, so no cost of the move alone is exact.

The move cost is the extra time of the single-boundary ramp integrated over the half of the fast
segment nearest the boundary only (``move_ramp_s``): for a ramp of length r > h = half the
fast segment, (sqrt(v_lo^2 + 2a h) - v_lo) / a - h / v_hi. Each half segment of a route belongs
to one boundary, and the driven speed there is at most that boundary's ramp, so a route's
cruise time plus its moves' costs (``planned_duration_s``) is a lower bound of its driven time,
exact when every ramp of the route fits in its half segment (``ramp_fits``). A route planned
on these costs whose bound is exact on it is therefore the fastest as driven.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.model.roadnet import RoadNetwork
from ccav_core.model.speed_profile import REMARK3_ACCELERATION_MPS2, SpeedProfile


def _ramp_s(
    length_m: NDArray[np.float64],
    speed_mps: NDArray[np.float64],
    from_segment: NDArray[np.int64],
    to_segment: NDArray[np.int64],
    acceleration_mps2: float,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """Per move: the ramp's extra time over the fast segment's near half, and whether the ramp
    fits in that half."""
    v_from, v_to = speed_mps[from_segment], speed_mps[to_segment]
    fast_is_from = v_from >= v_to
    v_hi = np.where(fast_is_from, v_from, v_to)
    v_lo = np.where(fast_is_from, v_to, v_from)
    half_m = 0.5 * length_m[np.where(fast_is_from, from_segment, to_segment)]
    ramp_m = (v_hi**2 - v_lo**2) / (2 * acceleration_mps2)
    within_m = np.minimum(ramp_m, half_m)
    end_mps = np.sqrt(v_lo**2 + 2 * acceleration_mps2 * within_m)
    with np.errstate(divide="ignore", invalid="ignore"):
        extra_s = np.where(
            v_lo > 0, (end_mps - v_lo) / acceleration_mps2 - within_m / v_hi, 0.0
        )  # a move touching an undrivable segment is no route's: cost 0, dropped by the callers
    return np.maximum(extra_s, 0.0), ramp_m <= half_m


def move_ramp_s(
    network: RoadNetwork,
    speed_mps: ArrayLike,
    from_segment: ArrayLike,
    to_segment: ArrayLike,
    acceleration_mps2: float = REMARK3_ACCELERATION_MPS2,
) -> NDArray[np.float64]:
    """The move cost (module docstring) of each move ``from_segment[i] -> to_segment[i]`` at the
    segment caps ``speed_mps`` (the ESM speeds), in seconds (0 between equal caps)."""
    return _ramp_s(
        network.segment_length_m,
        np.asarray(speed_mps, dtype=np.float64),
        np.asarray(from_segment, dtype=np.int64),
        np.asarray(to_segment, dtype=np.int64),
        acceleration_mps2,
    )[0]


def ramp_fits(
    network: RoadNetwork,
    speed_mps: ArrayLike,
    from_segment: ArrayLike,
    to_segment: ArrayLike,
    acceleration_mps2: float = REMARK3_ACCELERATION_MPS2,
) -> NDArray[np.bool_]:
    """Per move: whether its ramp fits in the fast segment's half nearest the boundary (where
    ``move_ramp_s`` is the profile's exact extra, given the same of the neighbouring moves)."""
    return _ramp_s(
        network.segment_length_m,
        np.asarray(speed_mps, dtype=np.float64),
        np.asarray(from_segment, dtype=np.int64),
        np.asarray(to_segment, dtype=np.int64),
        acceleration_mps2,
    )[1]


def planned_duration_s(
    network: RoadNetwork,
    segment_ids: ArrayLike,
    speed_mps: ArrayLike,
    acceleration_mps2: float = REMARK3_ACCELERATION_MPS2,
) -> float:
    """A route's planned time: its cruise time (length / cap) plus the cost of each of its
    moves; a lower bound of its time driven with Remark 3's profile (module docstring)."""
    segments = np.asarray(segment_ids, dtype=np.int64)
    speed = np.asarray(speed_mps, dtype=np.float64)
    cruise_s = float(np.sum(network.segment_length_m[segments] / speed[segments]))
    moves_s = move_ramp_s(network, speed, segments[:-1], segments[1:], acceleration_mps2)
    return cruise_s + float(moves_s.sum())


def driven_duration_s(
    network: RoadNetwork,
    segment_ids: ArrayLike,
    speed_mps: ArrayLike,
    acceleration_mps2: float = REMARK3_ACCELERATION_MPS2,
) -> float:
    """A route's trip duration driven with Remark 3's speed profile (``speed_profile.SpeedProfile``, as
    the fleet drives it): the ESM speed caps each segment, and the AV brakes before a slower
    segment and accelerates after it at ``acceleration_mps2``; 0 for a route of no segment."""
    segments = np.asarray(segment_ids, dtype=np.int64)
    if not len(segments):
        return 0.0
    return SpeedProfile.of(
        network.segment_length_m[segments],
        np.asarray(speed_mps, dtype=np.float64)[segments],
        acceleration_mps2,
    ).duration_s
