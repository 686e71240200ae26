"""Revision counters that never go back when their publisher restarts.

A map's revision (the allocator's ESM and channel allocation, the rate map's cell maps) tells a
consumer which message is newer. A counter that starts at 0 in every process makes a restarted
publisher send revision 1 again, below what every consumer already holds. So a counter starts
from a *wall-clock floor*, the milliseconds since the Unix epoch at its start, and counts +1 per
revision from there (within one run, revision differences still count changes). The publisher
reads the wall clock once, at its start (`revision_floor(time.time())`).

Why not the alternatives: the last value on the publisher's own transient-local topic is not
there to read after a crash, because that history lives in the publisher's writer and dies with
its process (readers do not serve it to a new participant); a counter persisted in a state
directory needs one synchronous write per revision (else a kill -9 loses the last ones) and a
state directory for every publisher. The floor needs neither.

What it assumes: (a) a publisher issues at most one revision per millisecond on average over
its run, so that its last revision stays below the next run's floor; the publishers' periods
guarantee it (`solve_period_s`, `recompute_period_s`: at least 1 ms, one revision per timer
tick per topic); (b) the wall clock does not step back across a restart by more than the time
the publisher was down. A restored checkpoint's revision is continued when it is the higher one.
Floors fit uint64 (the messages' field) and a float64 exactly (< 2**53) until the year 287,396.
"""

from __future__ import annotations


def revision_floor(wall_time_s: float) -> int:
    """The lowest revision a publisher started at `wall_time_s` (Unix time) counts from."""
    if not wall_time_s >= 0:
        raise ValueError(f"wall time must be >= 0, not {wall_time_s!r}")
    return int(wall_time_s * 1000)
