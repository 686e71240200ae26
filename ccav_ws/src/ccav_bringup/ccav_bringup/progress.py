"""Progress of a run: one status line redrawn in place on a terminal, plain lines in a log.

Functional core (no rclpy): `fleet_status` reads the phase of a run from the fleet's
/diagnostics values (survey, the rate map judging the survey, the cells settling, the trips),
`Eta` estimates the time left from the recent rate, and `ProgressDisplay` draws it; the CLI's
evaluation reports its own `Status` (bytes of the recording read). `ccav_bringup.progress_monitor`
is the ROS shell that feeds the display from /diagnostics.
"""

from __future__ import annotations

import math
import shutil
import sys
import threading
import time
from collections import deque
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TextIO

PREFIX = "[ccav]"
ETA_WINDOW_S = 30.0  # the rate behind an ETA: progress over the last this many seconds
PLAIN_PERIOD_S = 15.0  # not a terminal: at most one line per phase this often (and its end)
REDRAW_PERIOD_S = 0.2  # a terminal: the status line redrawn at most this often
DELAY_S = 1.0  # nothing is shown before this long after the first update: a quick job is quiet
BAR_WIDTH = 24


@dataclass(frozen=True)
class Status:
    """Where one phase of a run stands: `done` of `total` `unit`, and a short detail."""

    phase: str
    done: float
    total: float
    unit: str
    detail: str = ""

    @property
    def fraction(self) -> float:
        return min(1.0, max(0.0, self.done / self.total)) if self.total > 0 else 0.0

    @property
    def finished(self) -> bool:
        return self.total > 0 and self.done >= self.total


def _count(values: Mapping[str, str], key: str) -> int | None:
    try:
        return int(values[key])
    except (KeyError, ValueError):
        return None


def _seconds(values: Mapping[str, str], key: str) -> float | None:
    try:
        value = float(values[key])
    except (KeyError, ValueError):
        return None
    return value if math.isfinite(value) else None


def fleet_status(values: Mapping[str, str]) -> Status | None:
    """The run's phase from the fleet's /diagnostics values (`FleetNode`'s `phase`,
    `survey_passes_done/total`, `survey_reports`, `ratemap_reports_judged`, `quiet_s`,
    `settle_s`, `trips_done/total`, `active_avs`, `held_avs`); None when they say nothing
    usable (another node, an older fleet, a malformed value)."""
    phase = values.get("phase")
    if phase == "survey":
        done, total = _count(values, "survey_passes_done"), _count(values, "survey_passes_total")
        reports = _count(values, "survey_reports") or 0
        if done is None or not total:
            return None
        return Status("survey", done, total, "passes", f"{reports:,} reports sent")
    if phase == "converging":
        sent, judged = _count(values, "survey_reports"), _count(values, "ratemap_reports_judged")
        if sent and judged is not None and judged < sent:
            return Status("rate map", judged, sent, "reports judged", "building the cells")
        quiet_s, settle_s = _seconds(values, "quiet_s"), _seconds(values, "settle_s")
        if quiet_s is None or not settle_s:
            return None
        return Status(
            "settling", round(min(quiet_s, settle_s), 1), settle_s, "s", "cells and ESM unchanged"
        )
    if phase in ("trips", "done"):  # done: the trips' end (a run without trips says nothing)
        done, total = _count(values, "trips_done"), _count(values, "trips_total")
        if done is None or not total:
            return None
        active, held = _count(values, "active_avs") or 0, _count(values, "held_avs") or 0
        detail = f"{active} driving" + (f", {held} held at origin" if held else "")
        return Status("trips", done, total, "trips", detail)
    return None


class Eta:
    """Seconds left in a phase at the rate of its last `window_s` (None until it moves)."""

    def __init__(self, window_s: float = ETA_WINDOW_S) -> None:
        self.window_s = window_s
        self._phase: str | None = None
        self._samples: deque[tuple[float, float]] = deque()

    def update(self, status: Status, now_s: float) -> float | None:
        if status.phase != self._phase:
            self._phase = status.phase
            self._samples.clear()
        self._samples.append((now_s, status.done))
        while len(self._samples) > 2 and now_s - self._samples[1][0] >= self.window_s:
            self._samples.popleft()
        (t0, done0), (t1, done1) = self._samples[0], self._samples[-1]
        if status.finished:
            return 0.0
        if t1 <= t0 or done1 <= done0:
            return None
        return (status.total - status.done) * (t1 - t0) / (done1 - done0)


def format_duration(seconds: float) -> str:
    """m:ss, or h:mm:ss from an hour."""
    whole = int(round(seconds))
    hours, rest = divmod(whole, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"


def _amount(value: float) -> str:
    return f"{value:,.1f}" if value != int(value) else f"{int(value):,}"


def render(status: Status, eta_s: float | None, bar: bool) -> str:
    """One status line: `[ccav] survey [=====>    ]  45% 4/9 passes, 972,000 reports sent,
    ETA 0:05` (`bar` False: no bar, for a log)."""
    parts = [f"{PREFIX} {status.phase}"]
    if bar:
        filled = int(status.fraction * BAR_WIDTH)
        head = ">" if filled < BAR_WIDTH else ""
        parts.append("[" + ("=" * filled + head).ljust(BAR_WIDTH) + "]")
    parts.append(f"{status.fraction:4.0%}")
    text = " ".join(parts) + f" {_amount(status.done)}/{_amount(status.total)} {status.unit}"
    if status.detail:
        text += f", {status.detail}"
    if eta_s is not None and not status.finished:
        text += f", ETA {format_duration(eta_s)}"
    return text


class ProgressDisplay:
    """Draws `Status` updates on `stream`: in place on a terminal (other output goes above the
    status line through `write_line`), or as plain lines elsewhere (each phase's first update,
    then at most one per `plain_period_s`, and its end); nothing before `delay_s` after the
    first update (a job that quick needs no progress, and its errors stay one line).
    Thread-safe."""

    def __init__(
        self,
        stream: TextIO | None = None,
        tty: bool | None = None,
        plain_period_s: float = PLAIN_PERIOD_S,
        clock: Callable[[], float] = time.monotonic,
        delay_s: float = DELAY_S,
    ) -> None:
        self.stream = sys.stderr if stream is None else stream
        self.tty = self.stream.isatty() if tty is None else tty
        self.plain_period_s = plain_period_s
        self.delay_s = delay_s
        self._first_s: float | None = None
        self._clock = clock
        self._eta = Eta()
        self._lock = threading.Lock()
        self._shown = ""  # the status line on screen (a terminal)
        self._drawn_s = -math.inf
        self._phase: str | None = None
        self._plain_s = -math.inf
        self._plain_finished = False

    def update(self, status: Status) -> None:
        with self._lock:
            now_s = self._clock()
            eta_s = self._eta.update(status, now_s)
            if self._first_s is None:
                self._first_s = now_s
            if now_s - self._first_s < self.delay_s:
                return
            new_phase = status.phase != self._phase
            self._phase = status.phase
            if self.tty:
                if new_phase or status.finished or now_s - self._drawn_s >= REDRAW_PERIOD_S:
                    self._draw(render(status, eta_s, bar=True))
                    self._drawn_s = now_s
                return
            if new_phase:
                self._plain_finished = False
            if status.finished and self._plain_finished:
                return
            if new_phase or status.finished or now_s - self._plain_s >= self.plain_period_s:
                self.stream.write(render(status, eta_s, bar=False) + "\n")
                self.stream.flush()
                self._plain_s = now_s
                self._plain_finished = status.finished

    def write_line(self, text: str) -> None:
        """A line of other output (e.g. a node's log line), above the status line."""
        with self._lock:
            if self.tty and self._shown:
                self.stream.write("\r\033[K")
            self.stream.write(text if text.endswith("\n") else text + "\n")
            if self.tty and self._shown:
                self.stream.write(self._shown)
            self.stream.flush()

    def close(self) -> None:
        """Clear the status line (a terminal): the lines after it start on a clean line."""
        with self._lock:
            if self.tty and self._shown:
                self.stream.write("\r\033[K")
                self.stream.flush()
            self._shown = ""

    def _draw(self, line: str) -> None:
        width = shutil.get_terminal_size((100, 24)).columns
        self._shown = line[: max(10, width - 1)]
        self.stream.write("\r\033[K" + self._shown)
        self.stream.flush()
