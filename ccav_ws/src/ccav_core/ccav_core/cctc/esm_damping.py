"""Hysteresis on the ESM loop: slower at once, faster only after a hold that doubles on reversal.

The ESM closes a loop: cells are judged at the ESM's speeds, the controllers' v* follow from the
cells, and the ESM from the v*. That loop need not have a fixed point. Two stolen AV keys
reporting zero rates at the speed class the ESM drives empty the cells there; with no v* the
ESM returns to the speed limit, where the cells are whole again, so v* and the ESM fall back.
Undamped, the ESM alternates between the two for as long as the attack lasts (measured:
11.2 <-> 30 m/s every ~10 s, docs/security.md).

``EsmDamper`` filters each segment's proposed speed:

- a **fall** takes effect at once (driving slower than the cells allow is safe);
- a **rise** takes effect only once proposals above the current speed have lasted the
  segment's hold, and then only to the lowest of them;
- a fall within the hold after a rise is a **reversal**: the segment's hold doubles, up to
  ``max_rise_hold_s``; a rise that lasts its hold halves it again, down to ``rise_hold_s``.

Bound, per segment: rises are at least one hold apart and every reversal doubles the hold, so
over any time T a segment reverses at most log2(max_rise_hold_s / rise_hold_s) + 1 +
T / max_rise_hold_s times (the loop above: 10 reversals in a day with the defaults, against
8,640 undamped).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.errors import CcavError


class EsmDampingError(CcavError):
    """Damping settings or proposals that cannot be used."""


@dataclass(frozen=True)
class EsmDamping:
    """Holds (steady seconds) before a segment's ESM speed may rise."""

    rise_hold_s: float = 10.0
    max_rise_hold_s: float = 3600.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.rise_hold_s) and self.rise_hold_s >= 0):
            raise EsmDampingError(f"rise_hold_s: must be finite and >= 0, got {self.rise_hold_s}")
        if not (np.isfinite(self.max_rise_hold_s) and self.max_rise_hold_s >= self.rise_hold_s):
            raise EsmDampingError(
                f"max_rise_hold_s: must be finite and >= rise_hold_s, got {self.max_rise_hold_s}"
            )


class EsmDamper:
    """The damped ESM of a stream of proposed ESMs (module docstring)."""

    def __init__(self, n_segments: int, damping: EsmDamping = EsmDamping()) -> None:
        self.damping = damping
        self.speed_mps: NDArray[np.float64] | None = None
        self.hold_s = np.full(n_segments, damping.rise_hold_s)
        self._rise_since_s = np.full(n_segments, np.nan)  # proposals above the speed since
        self._rise_floor_mps = np.full(n_segments, np.inf)  # the lowest of those proposals
        self._rose_at_s = np.full(n_segments, np.nan)  # last rise, until it has lasted its hold
        self.reversals = 0

    def update(self, proposed_mps: ArrayLike, now_s: float) -> NDArray[np.float64]:
        """The damped ESM at steady time ``now_s`` (non-decreasing over calls) given this
        proposal; the first proposal is taken as it is."""
        proposed = np.asarray(proposed_mps, dtype=np.float64)
        if (
            proposed.shape != self.hold_s.shape
            or not (np.isfinite(proposed) & (proposed > 0)).all()
        ):
            raise EsmDampingError(
                f"proposed ESM: need {len(self.hold_s)} finite speeds > 0, got shape "
                f"{proposed.shape}"
            )
        if self.speed_mps is None:
            self.speed_mps = proposed.copy()
            return self.speed_mps.copy()
        damping, speed = self.damping, self.speed_mps
        # a rise that has lasted its hold: the hold relaxes
        settled = now_s - self._rose_at_s >= self.hold_s
        self.hold_s[settled] = np.maximum(damping.rise_hold_s, self.hold_s[settled] / 2)
        self._rose_at_s[settled] = np.nan
        falls = proposed < speed
        reversed_ = falls & ~np.isnan(self._rose_at_s)
        self.reversals += int(reversed_.sum())
        self.hold_s[reversed_] = np.minimum(damping.max_rise_hold_s, 2 * self.hold_s[reversed_])
        self._rose_at_s[falls] = np.nan
        speed[falls] = proposed[falls]
        rising = proposed > speed
        self._rise_since_s[~rising] = np.nan
        self._rise_floor_mps[~rising] = np.inf
        starts = rising & np.isnan(self._rise_since_s)
        self._rise_since_s[starts] = now_s
        self._rise_floor_mps[rising] = np.minimum(self._rise_floor_mps[rising], proposed[rising])
        rises = rising & (now_s - self._rise_since_s >= self.hold_s)
        speed[rises] = self._rise_floor_mps[rises]
        self._rose_at_s[rises] = now_s
        self._rise_since_s[rises] = np.nan
        self._rise_floor_mps[rises] = np.inf
        return speed.copy()

    @property
    def pending_rises(self) -> int:
        """Segments whose proposals are above their speed, waiting for their hold."""
        return int((~np.isnan(self._rise_since_s)).sum())

    def next_rise_s(self) -> float:
        """Steady time of the earliest pending rise (inf when none is pending)."""
        pending = self._rise_since_s + self.hold_s
        return float(np.nanmin(pending)) if (~np.isnan(pending)).any() else np.inf
