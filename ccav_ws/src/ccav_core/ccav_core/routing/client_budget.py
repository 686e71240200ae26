"""Per-client routing work budgets: token buckets of routing seconds (the router's fairness).

The router serves one request or batch at a time. Each client (a keyring route client, or every
anonymous caller together as ANONYMOUS) has a bucket of routing seconds that refills at
``rate`` seconds per second up to ``burst_s``. A request is served only while its client's
bucket holds work; a batch gets at most what the bucket holds (and the router's own
``max_batch_work_s``), its other requests are deferred (STATUS_DEFERRED, sent again later), and
the work it took is then taken from the bucket. So one client's costly batches delay another
client's by at most ``burst_s`` each, and take at most ``rate`` of the router over time,
whatever their size or number.

Memory: one bucket per client seen, at most ``max_clients`` (the fullest are forgotten first:
a full bucket is what a new client gets anyway).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ccav_core.errors import CcavError

ANONYMOUS = ""  # the bucket every unauthenticated caller shares


class ClientBudgetError(CcavError):
    """Budget settings that cannot be used."""


@dataclass(frozen=True)
class WorkBudget:
    """Routing seconds per client: refilled at ``rate`` s/s up to ``burst_s``."""

    rate: float = 0.5
    burst_s: float = 10.0
    max_clients: int = 1024

    def __post_init__(self) -> None:
        if not (math.isfinite(self.rate) and self.rate > 0):
            raise ClientBudgetError(f"rate: must be finite and > 0, got {self.rate}")
        if not (math.isfinite(self.burst_s) and self.burst_s > 0):
            raise ClientBudgetError(f"burst_s: must be finite and > 0, got {self.burst_s}")
        if int(self.max_clients) != self.max_clients or self.max_clients < 1:
            raise ClientBudgetError(f"max_clients: must be an integer >= 1, got {self.max_clients}")


class ClientBudgets:
    """Each client's bucket of routing seconds (module docstring)."""

    def __init__(self, budget: WorkBudget = WorkBudget()) -> None:
        self.budget = budget
        self._buckets: dict[str, tuple[float, float]] = {}  # client -> (seconds, at steady s)

    def available_s(self, client: str, now_s: float) -> float:
        """Routing seconds ``client`` may use now (> 0: serve it; <= 0: defer it)."""
        seconds, at_s = self._buckets.get(client, (self.budget.burst_s, now_s))
        return min(self.budget.burst_s, seconds + self.budget.rate * max(0.0, now_s - at_s))

    def spend(self, client: str, work_s: float, now_s: float) -> None:
        """Take ``work_s`` routing seconds from ``client``'s bucket (it may go below zero: the
        client then waits until it has refilled)."""
        self._buckets[client] = (self.available_s(client, now_s) - max(0.0, work_s), now_s)
        if len(self._buckets) > self.budget.max_clients:
            fullest = max(self._buckets, key=lambda c: self.available_s(c, now_s))
            del self._buckets[fullest]

    def wait_s(self, client: str, now_s: float) -> float:
        """Seconds until ``client``'s bucket holds work again (0 when it does)."""
        return max(0.0, -self.available_s(client, now_s)) / self.budget.rate

    @property
    def clients(self) -> int:
        return len(self._buckets)
