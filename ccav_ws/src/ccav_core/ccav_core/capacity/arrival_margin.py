"""The margin a booking keeps for AVs that run early or late: it grows with the lead.

A booking plans an AV's stays at the ESM speeds from now (``stays.route_stays``); in traffic
(lights, queues, the car ahead) the AV reaches each point later or earlier than planned, by more
the further ahead the point is. So a stay planned to begin ``entry_s - now_s`` ahead is booked
from ``early_per_s`` x that lead earlier, and one planned to end ``exit_s - now_s`` ahead until
``late_per_s`` x that lead later: the booked stay holds every arrival within those rates. The
rates are the router's, from the measured arrival error of its tracked AVs (docs/capacity.md);
every re-booking from an AV's progress times its stays from where it is, so their leads, and
margins, shrink as it drives, and a booking grows only when the AV ran beyond them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ccav_core.capacity.stays import TIME_DECIMALS, Stay


@dataclass(frozen=True)
class ArrivalMargin:
    early_per_s: float = 0.0  # s earlier per s of lead an AV may reach a point
    late_per_s: float = 0.0  # s later per s of lead

    def interval(self, from_s: float, to_s: float, now_s: float) -> tuple[float, float]:
        """[from_s, to_s) planned at ``now_s``, widened for the arrival error."""
        if not (self.early_per_s or self.late_per_s):
            return from_s, to_s
        return (
            round(from_s - self.early_per_s * max(from_s - now_s, 0.0), TIME_DECIMALS),
            round(to_s + self.late_per_s * max(to_s - now_s, 0.0), TIME_DECIMALS),
        )

    def widened(self, stays: Sequence[Stay], now_s: float) -> tuple[Stay, ...]:
        """The stays to book for a route planned at ``now_s``, in order of entry; two visits
        to one BS whose widened stays overlap are one (the AV counts once in N)."""
        if not (self.early_per_s or self.late_per_s):
            return tuple(stays)
        merged: dict[int, list[Stay]] = {}
        for stay in stays:
            entry_s, exit_s = self.interval(stay.entry_s, stay.exit_s, now_s)
            visits = merged.setdefault(stay.bs_id, [])
            if visits and entry_s <= visits[-1].exit_s:
                visits[-1] = Stay(stay.bs_id, visits[-1].entry_s, max(exit_s, visits[-1].exit_s))
            else:
                visits.append(Stay(stay.bs_id, entry_s, exit_s))
        return tuple(sorted((s for v in merged.values() for s in v), key=lambda s: s.entry_s))
