"""When the fleet asks again for a trip's route: transient answers and a bounded backoff.

An answer is *transient* when asking again later may succeed with nothing changed on the
fleet's side: the router has no cell map yet (NO_CELL_MAP) or none at the trip's γ
(GAMMA_UNAVAILABLE), as right after a router restart until the transient-local maps arrive;
or the router deferred it (DEFERRED: its batch reached the router's work bound first); or there
was no answer at all (``None``: the service left the graph or did not answer in time, e.g. the
router restarting). Every other status is final (NO_CAPACITY has a rule of its own:
the fleet's capacity retries, in simulated time). A deferred trip is asked again until it is
routed, never given up on: the router is up and answering, and what it waits for is this
client's budget, which refills as the router's earlier work for it is paid off (at load one
batch of capacity searches took 75 s of wall time, and its debt deferred the next batch for
longer than 8 bounded retries waited). Pure Python: the fleet node only applies it.
"""

from __future__ import annotations

from dataclasses import dataclass

from ccav_core.routing.result import RouteStatus

TRANSIENT_STATUSES = frozenset(
    {RouteStatus.NO_CELL_MAP, RouteStatus.GAMMA_UNAVAILABLE, RouteStatus.DEFERRED}
)


def is_transient(status: RouteStatus | None) -> bool:
    """Whether asking again later may give a route (``None``: no answer came)."""
    return status is None or status in TRANSIENT_STATUSES


@dataclass(frozen=True)
class RouteRetryPolicy:
    """At most `max_retries` retries per trip; retry n waits
    ``min(max_delay_s, initial_delay_s * 2 ** (n - 1))`` (wall time: the router's restart is)."""

    max_retries: int = 8
    initial_delay_s: float = 0.5
    max_delay_s: float = 8.0

    def __post_init__(self) -> None:
        if self.max_retries < 0 or not 0 <= self.initial_delay_s <= self.max_delay_s:
            raise ValueError(
                "RouteRetryPolicy: max_retries >= 0 and 0 <= initial_delay_s <= max_delay_s"
            )

    def delay_s(self, retry: int) -> float:
        """The wait before retry number `retry` (1, 2, ...)."""
        if retry < 1:
            raise ValueError(f"retry numbers start at 1, not {retry}")
        return min(self.max_delay_s, self.initial_delay_s * 2.0 ** min(retry - 1, 62))

    def next_delay_s(self, status: RouteStatus | None, retries_done: int) -> float | None:
        """The wait before asking again for a trip answered `status` after `retries_done`
        retries; None when that answer is final (a final status, or the bound reached, which
        a deferral never reaches)."""
        if not is_transient(status):
            return None
        if retries_done >= self.max_retries and status is not RouteStatus.DEFERRED:
            return None
        return self.delay_s(retries_done + 1)
