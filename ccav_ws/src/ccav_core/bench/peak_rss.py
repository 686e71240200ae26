"""Peak resident set size and time per step of a benchmark, steps nested (Linux only).

Each step resets the kernel's high-water mark of the process (writing 5 to
``/proc/self/clear_refs`` resets ``VmHWM``) and reads it back when it ends, so a step's peak is
exact, also for memory allocated and freed inside one compiled call, where no sampling thread
would run. Before every reset the current mark is credited to every open step, so an outer
step's peak covers its inner steps. ``watch`` times functions the benchmark calls indirectly
(those a ``build_snapshot`` calls) as steps, by wrapping the module attribute for a block.
"""

from __future__ import annotations

import contextlib
import functools
import time
from collections.abc import Iterator
from dataclasses import dataclass, field

STATUS = "/proc/self/status"
CLEAR_REFS = "/proc/self/clear_refs"
MIB = 2**20


def _status_bytes(key: str) -> int:
    with open(STATUS) as status:
        for line in status:
            if line.startswith(key + ":"):
                return int(line.split()[1]) * 1024
    raise RuntimeError(f"{STATUS} has no {key}")


def rss_bytes() -> int:
    """The process's resident set now."""
    return _status_bytes("VmRSS")


@dataclass
class Step:
    name: str
    depth: int
    start_bytes: int
    peak_bytes: int = 0
    end_bytes: int = 0
    calls: int = 0
    seconds: float = 0.0  # all calls
    last_s: float = 0.0  # the last call


@dataclass
class PeakRss:
    """Steps in the order they began (one row per name and depth; repeated calls merge)."""

    steps: list[Step] = field(default_factory=list)
    _open: list[Step] = field(default_factory=list)

    def _credit(self) -> None:
        mark = _status_bytes("VmHWM")
        for step in self._open:
            step.peak_bytes = max(step.peak_bytes, mark)

    @contextlib.contextmanager
    def step(self, name: str) -> Iterator[None]:
        self._credit()
        with open(CLEAR_REFS, "w") as clear:
            clear.write("5")
        depth = len(self._open)
        row = next((s for s in self.steps if s.name == name and s.depth == depth), None)
        if row is None:
            row = Step(name, depth, rss_bytes())
            self.steps.append(row)
        row.calls += 1
        self._open.append(row)
        began = time.perf_counter()
        try:
            yield
        finally:
            row.last_s = time.perf_counter() - began
            row.seconds += row.last_s
            self._credit()
            self._open.pop()
            row.end_bytes = rss_bytes()

    def last_s(self, name: str) -> float:
        """Duration of the last call of step ``name`` [s]."""
        return next(s.last_s for s in reversed(self.steps) if s.name == name)

    @contextlib.contextmanager
    def watch(self, module: object, attribute: str, name: str | None = None) -> Iterator[None]:
        """Within the block, every call of ``module.attribute`` is the step ``name``."""
        original = getattr(module, attribute)

        @functools.wraps(original)
        def stepped(*args, **kwargs):
            with self.step(name or attribute):
                return original(*args, **kwargs)

        setattr(module, attribute, stepped)
        try:
            yield
        finally:
            setattr(module, attribute, original)

    def report(self, prefix: str) -> str:
        """One line per step: resident set at its start, its peak and its end [MiB], time."""
        lines = [
            f"{prefix} peak RSS by step (MiB: at start -> peak -> at end (peak - start), time):"
        ]
        for s in self.steps:
            calls = f" x{s.calls}" if s.calls > 1 else ""
            lines.append(
                f"{prefix}   {'  ' * s.depth}{s.name}{calls}: {s.start_bytes / MIB:.0f} -> "
                f"{s.peak_bytes / MIB:.0f} -> {s.end_bytes / MIB:.0f} "
                f"(+{(s.peak_bytes - s.start_bytes) / MIB:.0f}), {s.seconds:.2f} s"
            )
        return "\n".join(lines)
