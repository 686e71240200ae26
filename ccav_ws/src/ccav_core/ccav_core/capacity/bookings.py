"""Bookings: the planned stays of every tracked route, per BS, over time (no ROS imports).

A booking is one goal's stays (``stays.Stay``: BS, entry, exit), replaced whole when the goal's
route or progress changes, released when it ends, and expiring on its own at ``expires_s`` (an
AV gone silent). Occupancy of BS b at time t = the bookings with a stay of b holding t (stays
are half-open, [entry_s, exit_s)); b is *full* where that reaches its capacity (N, or a fraction
of it): a new route may not be under b there. Hostile input is bounded: a table holds at most
``max_bookings`` goals of at most ``max_stays`` stays each, every stay within ``horizon_s`` of
now; a clock that jumps back by more than ``max_clock_jump_s`` is refused.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.capacity.stays import Stay
from ccav_core.errors import CcavError

Intervals = tuple[NDArray[np.float64], NDArray[np.float64]]  # sorted disjoint [start, end)
ALWAYS: Intervals = (np.array([-math.inf]), np.array([math.inf]))  # an N = 0 BS is always full


class BookingRefused(CcavError):
    """A booking refused whole; ``reason`` is its diagnostics counter key."""

    def __init__(self, reason: str, message: str) -> None:
        super().__init__(message)
        self.reason = reason


@dataclass(frozen=True)
class BookingLimits:
    max_bookings: int = 20_000  # goals (tracked routes and held answers) at once
    max_stays: int = 10_000  # per booking
    horizon_s: float = 4 * 3600.0  # every stay lies in [now - horizon_s, now + horizon_s]
    max_clock_jump_s: float = 60.0  # how far back `now` may go (message reordering)


@dataclass(frozen=True)
class _Booking:
    stays: tuple[Stay, ...]
    expires_s: float


class _StayColumns:
    """One BS's stays as two growable columns (entry, exit); a released row is NaN, reused."""

    def __init__(self) -> None:
        self.entry = np.full(16, np.nan)
        self.exit = np.full(16, np.nan)
        self.size = 0
        self.free: list[int] = []

    def add(self, entry_s: float, exit_s: float) -> int:
        if self.free:
            row = self.free.pop()
        else:
            if self.size == len(self.entry):
                self.entry = np.concatenate([self.entry, np.full(self.size, np.nan)])
                self.exit = np.concatenate([self.exit, np.full(self.size, np.nan)])
            row, self.size = self.size, self.size + 1
        self.entry[row], self.exit[row] = entry_s, exit_s
        return row

    def remove(self, row: int) -> None:
        self.entry[row] = self.exit[row] = np.nan
        self.free.append(row)

    def live(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        entries = self.entry[: self.size]
        kept = ~np.isnan(entries)
        return entries[kept], self.exit[: self.size][kept]


class Bookings:
    """Per-BS occupancy over time of the routes booked so far."""

    def __init__(self, limits: BookingLimits = BookingLimits()) -> None:
        self.limits = limits
        self._bookings: dict[Hashable, _Booking] = {}
        self._columns: dict[int, _StayColumns] = {}
        self._rows: dict[Hashable, list[tuple[int, int]]] = {}  # goal -> its (BS, row)s
        self._arrays: dict[int, tuple[NDArray[np.float64], NDArray[np.float64]]] = {}
        self._steps: dict[tuple[int, float], tuple[NDArray[np.float64], NDArray[np.int64]]] = {}
        self.now_s = -math.inf

    def __len__(self) -> int:
        return len(self._bookings)

    def __contains__(self, key: Hashable) -> bool:
        return key in self._bookings

    def stays(self, key: Hashable) -> tuple[Stay, ...]:
        return self._bookings[key].stays

    def advance(self, now_s: float) -> list[Hashable]:
        """Move the clock to ``now_s`` and drop what expired or ended; the dropped keys."""
        if not math.isfinite(now_s):
            raise BookingRefused("booking_bad_clock", f"clock {now_s!r} is not finite")
        if now_s < self.now_s - self.limits.max_clock_jump_s:
            raise BookingRefused(
                "booking_clock_jump",
                f"clock went back {self.now_s - now_s:.1f} s (more than "
                f"{self.limits.max_clock_jump_s:g} s)",
            )
        self.now_s = max(self.now_s, now_s)
        gone = [
            key
            for key, booking in self._bookings.items()
            if booking.expires_s <= self.now_s
            or not booking.stays
            or booking.stays[-1].exit_s <= self.now_s
        ]
        for key in gone:
            self.release(key)
        return gone

    def book(self, key: Hashable, stays: Sequence[Stay], expires_s: float) -> None:
        """Book (or re-book) goal ``key``'s stays; BookingRefused leaves the table unchanged."""
        limits = self.limits
        if key not in self._bookings and len(self._bookings) >= limits.max_bookings:
            raise BookingRefused(
                "booking_table_full", f"{limits.max_bookings} bookings held already"
            )
        if len(stays) > limits.max_stays:
            raise BookingRefused(
                "booking_too_long", f"{len(stays)} stays (at most {limits.max_stays})"
            )
        if not math.isfinite(expires_s):
            raise BookingRefused("booking_bad_time", "expiry is not finite")
        now_s = self.now_s if math.isfinite(self.now_s) else stays[0].entry_s if stays else 0.0
        for stay in stays:
            if not (math.isfinite(stay.entry_s) and math.isfinite(stay.exit_s)):
                raise BookingRefused("booking_bad_time", "a stay time is not finite")
            if stay.exit_s < stay.entry_s:
                raise BookingRefused("booking_bad_time", "a stay ends before it starts")
            if abs(stay.entry_s - now_s) > limits.horizon_s or (
                abs(stay.exit_s - now_s) > limits.horizon_s
            ):
                raise BookingRefused(
                    "booking_out_of_horizon",
                    f"a stay at {stay.entry_s:.0f}..{stay.exit_s:.0f} s is more than "
                    f"{limits.horizon_s:g} s from now ({now_s:.0f} s)",
                )
        self.release(key)
        self._bookings[key] = _Booking(tuple(stays), float(expires_s))
        rows = self._rows[key] = []
        for stay in stays:
            columns = self._columns.setdefault(stay.bs_id, _StayColumns())
            rows.append((stay.bs_id, columns.add(stay.entry_s, stay.exit_s)))
            self._arrays.pop(stay.bs_id, None)
            self._forget_steps(stay.bs_id)

    def release(self, key: Hashable) -> bool:
        """Drop goal ``key``'s booking; whether it had one."""
        if self._bookings.pop(key, None) is None:
            return False
        for bs_id, row in self._rows.pop(key):
            self._columns[bs_id].remove(row)
            self._arrays.pop(bs_id, None)
            self._forget_steps(bs_id)
        return True

    def _forget_steps(self, bs_id: int) -> None:
        for key in [k for k in self._steps if k[0] == bs_id]:
            del self._steps[key]

    def _stay_arrays(self, bs_id: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """(entries, exits) of every stay of BS ``bs_id``, cached until its bookings change."""
        cached = self._arrays.get(bs_id)
        if cached is None:
            columns = self._columns.get(bs_id)
            cached = self._arrays[bs_id] = (
                columns.live() if columns is not None else (np.zeros(0), np.zeros(0))
            )
        return cached

    def occupancy(self, bs_id: int, t_s: float) -> int:
        """Booked AVs under BS ``bs_id`` at ``t_s``."""
        entries, exits = self._stay_arrays(bs_id)
        return int(np.count_nonzero((entries <= t_s) & (t_s < exits)))

    def occupancy_steps(
        self, bs_id: int, exclude: Hashable | None = None, held_s: float = 0.0
    ) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        """The occupancy step function of ``bs_id`` (without goal ``exclude``'s booking), every
        stay held ``held_s`` longer at each end: event times and the count from each on."""
        own_pairs = [
            (self._columns[b].entry[row], self._columns[b].exit[row])
            for b, row in self._rows.get(exclude, ())
            if b == bs_id
        ]
        if not own_pairs and (bs_id, held_s) in self._steps:
            return self._steps[bs_id, held_s]
        entries, exits = self._stay_arrays(bs_id)
        entries, exits = entries - held_s, exits + held_s
        own = np.array(own_pairs, np.float64).reshape(-1, 2) + [-held_s, held_s]
        times = np.concatenate([exits, own[:, 0], entries, own[:, 1]])
        down, up = len(exits) + len(own), len(entries) + len(own)
        delta = np.concatenate([-np.ones(down, np.int64), np.ones(up, np.int64)])
        order = np.lexsort((delta, times))  # at one instant, exits before entries: [entry, exit)
        steps = times[order], np.cumsum(delta[order])
        if not own_pairs:
            self._steps[bs_id, held_s] = steps
        return steps

    def peak(self, bs_id: int, from_s: float, to_s: float) -> int:
        """The highest occupancy of ``bs_id`` over [from_s, to_s): the stays meeting it only,
        clipped to it (no sort of the whole table)."""
        entries, exits = self._stay_arrays(bs_id)
        meeting = (entries < to_s) & (exits > from_s) & (exits > entries)
        if not meeting.any():
            return 0
        starts = np.maximum(entries[meeting], from_s)
        ends = exits[meeting]
        times = np.concatenate([ends, starts])
        delta = np.concatenate([-np.ones(len(ends), np.int64), np.ones(len(starts), np.int64)])
        order = np.lexsort((delta, times))
        return int(np.cumsum(delta[order]).max())

    def entries(self, bs_id: int, from_s: float, to_s: float) -> int:
        """Booked entries under ``bs_id`` in [from_s, to_s) (F_m's numerator)."""
        entries, _exits = self._stay_arrays(bs_id)
        return int(np.count_nonzero((entries >= from_s) & (entries < to_s)))

    def full(
        self, capacity: Mapping[int, int], exclude: Hashable | None = None, margin_s: float = 0.0
    ) -> dict[int, Intervals]:
        """Where each BS of ``capacity`` (BS -> AVs it may hold) is full: occupancy >= capacity
        with every booked stay held ``margin_s`` longer at each end (goal ``exclude``'s own
        booking not counted), each window widened by ``margin_s`` again at both ends, for the
        new stay's own margin (then they may overlap; starts and ends stay sorted). So a stay
        that meets no window keeps every BS within capacity while each AV, the new one
        included, runs up to ``margin_s`` off its booking: also where one AV leaves a BS as
        another enters it."""
        full: dict[int, Intervals] = {}
        for bs_id, limit in capacity.items():
            if limit <= 0:
                full[bs_id] = ALWAYS
                continue
            times, count = self.occupancy_steps(bs_id, exclude, margin_s)
            if not len(times) or count.max() < limit:
                continue
            # count[i] holds on [times[i], times[i + 1]); keep the last count of equal times
            last = np.append(times[1:] != times[:-1], True)
            times, count = times[last], count[last]
            at_full = count >= limit
            rising = np.flatnonzero(at_full & ~np.append(False, at_full[:-1]))
            falling = np.flatnonzero(~at_full & np.append(False, at_full[:-1]))
            full[bs_id] = (times[rising] - margin_s, times[falling] + margin_s)
        return full

    def keys(self) -> Iterable[Hashable]:
        return self._bookings.keys()
