"""The fleet's trip journal: what a restarted fleet needs to go on rather than start over.

A JSON-lines file, each line handed to the OS as it is written (so it survives the fleet
process's death, not the machine's): the run's trip plan (every trip's AV id, trip id,
algorithm, start and goal RI), one line per trip whose result was published, and the simulated
clock now and then. A fleet restarted after a crash (the launcher supervises it) reads it back:
with a plan there, it skips the survey and the planning (the rate map already holds the
survey, in its cells and its checkpoint), and drives only the trips without a result; a trip
that was on the road at the crash is driven again from its start. A trip's line is written
just before its result is published, so a crash between the two loses that one result rather
than publishing it twice. The clock lets the restarted fleet's clock start after every stamp
its predecessor signed (receivers refuse a sender's stamps that go back: ccav_core.trust.replay).
A torn last line (a kill during the write) is ignored.
"""

from __future__ import annotations

import json
import math
import pathlib
from dataclasses import dataclass, field

Trip = tuple[str, int, str, int, int]  # AV id, trip id, algorithm, start RI, goal RI


@dataclass
class JournalState:
    """What a journal holds: the plan (None: not planned yet) and the trips recorded."""

    plan: list[Trip] | None = None
    recorded: set[tuple[str, int]] = field(default_factory=set)
    clock_s: float | None = None  # the latest simulated time written

    def remaining(self) -> list[Trip]:
        """The planned trips without a recorded result, in plan order."""
        return [t for t in self.plan or () if (t[0], t[1]) not in self.recorded]


def read_journal(path: pathlib.Path) -> JournalState:
    """The journal at `path` (empty when there is none); raises ValueError when a line other
    than the last is not a journal line."""
    state = JournalState()
    try:
        lines = path.read_text().splitlines()
    except FileNotFoundError:
        return state
    for number, line in enumerate(lines, 1):
        try:
            entry = json.loads(line)
            if "plan" in entry:
                state.plan = [
                    (str(a), int(i), str(g), int(s), int(e)) for a, i, g, s, e in entry["plan"]
                ]
            elif "clock" in entry:
                clock_s = float(entry["clock"])
                if not math.isfinite(clock_s):
                    raise ValueError(f"clock {clock_s}")
                state.clock_s = clock_s if state.clock_s is None else max(state.clock_s, clock_s)
            else:
                av_id, trip_id = entry["recorded"]
                state.recorded.add((str(av_id), int(trip_id)))
        except (ValueError, KeyError, TypeError) as error:
            if number == len(lines):
                break  # torn by a kill during its write
            raise ValueError(f"{path}: line {number} is not a trip journal line: {error}") from None
    return state


class TripJournal:
    """Appends to the journal at `path` (its folder created when missing; a torn last line
    cut off first, so that it stays the only line a reader may skip)."""

    def __init__(self, path: pathlib.Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        if path.exists():
            text = path.read_bytes()
            if text and not text.endswith(b"\n"):
                with open(path, "r+b") as file:
                    file.truncate(text.rfind(b"\n") + 1)

    def _append(self, entry: dict) -> None:
        with open(self.path, "a") as file:
            file.write(json.dumps(entry, separators=(",", ":")) + "\n")

    def write_plan(self, plan: list[Trip]) -> None:
        self._append({"plan": [[str(a), int(i), str(g), int(s), int(e)] for a, i, g, s, e in plan]})

    def write_recorded(self, av_id: str, trip_id: int) -> None:
        self._append({"recorded": [str(av_id), int(trip_id)]})

    def write_clock(self, t_s: float) -> None:
        self._append({"clock": float(t_s)})
