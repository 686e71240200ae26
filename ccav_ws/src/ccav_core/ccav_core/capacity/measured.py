"""Capacity as driven: AVs under each BS over time, from a run's samples (no ROS imports).

An AV's sample (time, road point) is under the BS serving that point (the association rule, as
for bookings and the controllers); consecutive samples of one AV under one BS, at most
``max_gap_s`` apart, are one stay [first sample, last sample + its sampling step). Occupancy of
a BS over time is the count of stays holding each instant (``bookings.Bookings``); against its
N it gives the peak ratio, its time-weighted p99, and the cell-seconds above N.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.capacity.bookings import BookingLimits, Bookings
from ccav_core.capacity.stays import Stay
from ccav_core.cctc.association import Association


@dataclass(frozen=True)
class CapacityMeasurement:
    peak_ratio: float  # max over BSs and time of AVs under the BS / N (inf: AVs under N = 0)
    p99_ratio: float  # time-weighted over every (BS, instant) with an AV or a booking
    seconds_above_n: float  # sum over BSs of the time with more AVs than N
    held_trips: int  # trips that waited at their origin
    median_wait_s: float  # of those (NaN when none)
    peak_bs: int  # the BS of the peak (-1 when none)


def measured_stays(
    association: Association,
    t_s: NDArray[np.float64],
    av_ids: Sequence[str],
    segment_ids: NDArray[np.int64],
    offsets_m: NDArray[np.float64],
    max_gap_s: float = 5.0,
) -> list[tuple[str, Stay]]:
    """Each AV's stays under each BS, from its samples in any order; a stay lasts until one
    sampling step (the median interval of an AV's consecutive samples) after its last sample."""
    av_ids, t_s = np.asarray(av_ids), np.asarray(t_s, dtype=np.float64)
    order = np.lexsort((t_s, av_ids))
    av, t = av_ids[order], t_s[order]
    bs = np.array(
        [association.bs_of(int(segment_ids[k]), float(offsets_m[k])) for k in order.tolist()],
        dtype=np.int64,
    )
    gaps = np.diff(t)
    same_av = av[1:] == av[:-1]
    intervals = gaps[same_av & (gaps > 0) & (gaps <= max_gap_s)]
    step_s = float(np.median(intervals)) if len(intervals) else 0.0
    cut = ~same_av | (bs[1:] != bs[:-1]) | (gaps > max_gap_s)
    firsts = np.flatnonzero(np.r_[True, cut])
    lasts = np.r_[firsts[1:], len(t)] - 1
    return [
        (str(av[a]), Stay(int(bs[a]), float(t[a]), float(t[b]) + step_s))
        for a, b in zip(firsts.tolist(), lasts.tolist())
        if bs[a] >= 0
    ]


def measure_capacity(
    stays: Sequence[tuple[str, Stay]],
    capacity_avs: Mapping[int, int],
    origin_waits_s: Sequence[float],
) -> CapacityMeasurement:
    """Peak and p99 of AVs / N, cell-seconds above N, trips held at their origin."""
    table = Bookings(BookingLimits(max_bookings=max(1, len(stays)), horizon_s=math.inf))
    for k, (_av, stay) in enumerate(stays):
        table.book(k, [stay], stay.exit_s + 1.0)
    peak, peak_bs, above_s = 0.0, -1, 0.0
    ratios, weights = [], []
    for bs_id in sorted({stay.bs_id for _av, stay in stays}):
        times, count = table.occupancy_steps(bs_id)
        durations = np.diff(times)
        count = count[:-1]
        n = capacity_avs.get(bs_id)
        if n is None:
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = (
                np.where(count > 0, count / n, 0.0) if n > 0 else np.where(count > 0, np.inf, 0.0)
            )
        held = durations > 0
        if held.any() and ratio[held].max() > peak:
            peak, peak_bs = float(ratio[held].max()), bs_id
        above_s += float(durations[count > n].sum())
        ratios.append(ratio[held & (count > 0)])
        weights.append(durations[held & (count > 0)])
    waits = [w for w in origin_waits_s if w > 0]
    return CapacityMeasurement(
        peak_ratio=peak,
        p99_ratio=_weighted_quantile(
            np.concatenate(ratios or [[]]), np.concatenate(weights or [[]]), 0.99
        ),
        seconds_above_n=above_s,
        held_trips=len(waits),
        median_wait_s=float(np.median(waits)) if waits else math.nan,
        peak_bs=peak_bs,
    )


def load_over_time(
    stays: Sequence[tuple[str, Stay]], capacity_avs: Mapping[int, int]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The highest AVs-under-BS / N over the BSs with a known N > 0, as a step function: event
    times and the ratio from each on."""
    table = Bookings(BookingLimits(max_bookings=max(1, len(stays)), horizon_s=math.inf))
    for k, (_av, stay) in enumerate(stays):
        table.book(k, [stay], stay.exit_s + 1.0)
    bs_ids = sorted({s.bs_id for _av, s in stays if capacity_avs.get(s.bs_id, 0) > 0})
    steps = [table.occupancy_steps(b) for b in bs_ids]
    times = np.unique(np.concatenate([t for t, _c in steps] or [np.zeros(0)]))
    ratio = np.zeros(len(times))
    for b, (t, count) in zip(bs_ids, steps):
        at = np.searchsorted(t, times, side="right") - 1  # the count in force at each time
        ratio = np.maximum(ratio, np.where(at >= 0, count[np.maximum(at, 0)], 0) / capacity_avs[b])
    return times, ratio


def _weighted_quantile(values: NDArray, weights: NDArray, q: float) -> float:
    if not len(values):
        return 0.0
    order = np.argsort(values)
    cumulative = np.cumsum(weights[order])
    return float(values[order][np.searchsorted(cumulative, q * cumulative[-1])])


def format_capacity(measurement: CapacityMeasurement) -> str:
    """``ccav eval``'s capacity line."""
    wait = f"{measurement.median_wait_s:.0f} s" if math.isfinite(measurement.median_wait_s) else "–"
    return (
        f"capacity: peak occupancy/N {measurement.peak_ratio:.2f}"
        f"{f' (BS {measurement.peak_bs})' if measurement.peak_bs >= 0 else ''}, p99 "
        f"{measurement.p99_ratio:.2f}, cell-seconds above N {measurement.seconds_above_n:.0f}, "
        f"held at origin {measurement.held_trips} trips (median wait {wait})"
    )
