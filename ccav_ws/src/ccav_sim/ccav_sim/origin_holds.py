"""Capacity-aware admission in the fleet (docs/capacity.md): trips held at their origin. A trip
answered with a departure delay waits that long, then departs on its answer; a trip answered
NO_CAPACITY waits `capacity_retry_s`, at most `max_capacity_retries` times, then is routed
again. Each trip's total wait is its TripResult.origin_wait_s. Counted on /diagnostics:
trips_held_at_origin, trips_no_capacity_retried."""

from __future__ import annotations

from ccav_core.routing.facade import RouteResult
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_sim.trip_plan import PlannedTrip


class OriginHolds:
    """The held trips, with the simulated time [s] each is due at."""

    def __init__(
        self, diagnostics: DiagnosticCounters, max_capacity_retries: int, capacity_retry_s: float
    ) -> None:
        self._diagnostics = diagnostics
        self._max_capacity_retries, self._capacity_retry_s = max_capacity_retries, capacity_retry_s
        self._held: list[
            tuple[float, PlannedTrip, RouteResult | None]
        ] = []  # (due s, trip, answer)
        self._waited_s: dict[tuple[str, int], float] = {}  # trip -> held at origin [s]
        self._capacity_retries: dict[tuple[str, int], int] = {}

    def __len__(self) -> int:
        return len(self._held)

    def delay(self, trip: PlannedTrip, response: RouteResult, t_s: float) -> None:
        """A route answered with a departure delay: driven once it has passed."""
        self._hold(trip, response, t_s, response.departure_delay_s)
        self._diagnostics.increment("trips_held_at_origin")

    def retry_no_capacity(self, trip: PlannedTrip, t_s: float) -> bool:
        """Every BS on the way full within the delay bound: the trip is asked again
        `capacity_retry_s` later, within its retry bound; whether it will be."""
        retries = self._capacity_retries.get(trip[:2], 0)
        if retries >= self._max_capacity_retries:
            return False
        self._capacity_retries[trip[:2]] = retries + 1
        self._hold(trip, None, t_s, self._capacity_retry_s)
        self._diagnostics.increment("trips_no_capacity_retried")
        return True

    def _hold(
        self, trip: PlannedTrip, response: RouteResult | None, t_s: float, wait_s: float
    ) -> None:
        self._waited_s[trip[:2]] = self._waited_s.get(trip[:2], 0.0) + wait_s
        self._held.append((t_s + wait_s, trip, response))

    def due(self, t_s: float) -> list[tuple[PlannedTrip, RouteResult | None]]:
        """The held trips whose time has come (taken), each with its answer (None: to be routed
        again)."""
        due = [(trip, response) for due_s, trip, response in self._held if due_s <= t_s]
        if due:
            self._held = [held for held in self._held if held[0] > t_s]
        return due

    def waited_s(self, av_id: str, trip_id: int) -> float:
        """How long a trip waited at its origin in all [s]; forgotten."""
        return self._waited_s.pop((av_id, trip_id), 0.0)
