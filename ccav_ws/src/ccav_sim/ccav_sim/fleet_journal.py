"""The fleet's trip journal on disk (ccav_core.sim.trip_journal): what a restarted fleet resumes.

Read once at start: an unreadable journal is counted (rejected_trip_journal), logged and
replaced, so the trips start over. Then the plan, every recorded trip and, at most
JOURNAL_CLOCK_SLACK_S apart, the simulated clock are written; a failed open or write is counted
(error_trip_journal), logged and ends the journal (the fleet goes on, a restart starts over)."""

from __future__ import annotations

import contextlib
import math
import pathlib
from collections.abc import Callable

from rclpy.impl.rcutils_logger import RcutilsLogger

from ccav_core.sim.trip_journal import JournalState, TripJournal, read_journal
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_sim.trip_plan import PlannedTrip

JOURNAL_CLOCK_SLACK_S = 10.0  # sim s: the journaled clock is never further behind than this


class FleetJournal:
    """``resumed``: what the journal held at start (empty without a journal)."""

    def __init__(self, path: str, diagnostics: DiagnosticCounters, logger: RcutilsLogger) -> None:
        self._diagnostics, self._logger = diagnostics, logger
        self._journal: TripJournal | None = None
        self._journaled_s = -math.inf  # the simulated time last journaled
        self.resumed = JournalState()
        if path:
            self.resumed = self._read(pathlib.Path(path))
            try:
                self._journal = TripJournal(pathlib.Path(path))
            except OSError as error:
                diagnostics.increment("error_trip_journal")
                logger.error(f"trip journal: {error}; a restart will start over")

    def _read(self, path: pathlib.Path) -> JournalState:
        try:
            return read_journal(path)
        except (OSError, ValueError) as error:
            self._diagnostics.increment("rejected_trip_journal")
            self._logger.error(f"ignoring the trip journal: {error}; starting over")
            with contextlib.suppress(OSError):
                path.unlink(missing_ok=True)
            return JournalState()

    @property
    def writing(self) -> bool:
        return self._journal is not None

    def clock(self, t_s: float) -> None:
        """The simulated time, once it is JOURNAL_CLOCK_SLACK_S past the last journaled (before
        anything is stamped with it)."""
        if self._journal is not None and t_s > self._journaled_s + JOURNAL_CLOCK_SLACK_S:
            self._journaled_s = t_s
            self._write(TripJournal.write_clock, t_s)

    def plan(self, trips: list[PlannedTrip]) -> None:
        self._write(TripJournal.write_plan, trips)

    def recorded(self, av_id: str, trip_id: int) -> None:
        self._write(TripJournal.write_recorded, av_id, trip_id)

    def _write(self, write: Callable[..., None], *arguments: object) -> None:
        """One journal line; a failed write is logged and ends the journal (the fleet goes on)."""
        if self._journal is None:
            return
        try:
            write(self._journal, *arguments)
        except OSError as error:
            self._diagnostics.increment("error_trip_journal")
            self._logger.error(f"trip journal: {error}; not journaling any more")
            self._journal = None
