"""Replay protection by sequence numbers (pure: no rclpy): the sender's ``SequenceCounter`` and
the receiver's ``ReplayGuard``.

A receiver accepts a sender's message only when its sequence number is above the last one
accepted from that sender and its stamp is not older, by more than a window, than the last
accepted stamp nor than the receiver's clock (so recorded traffic cannot be replayed to a
restarted receiver either; simulated time runs ahead of the clock, never behind).
"""

from __future__ import annotations

import time


class ReplayGuard:
    """Per sender: the sequence number must rise, and the stamp must not lie more than
    `window_ns` below the last accepted one, nor below the receiver's clock `now_ns` (when
    given). Holds one entry per sender that passed its MAC."""

    def __init__(self, window_ns: int) -> None:
        self.window_ns = int(window_ns)
        self._last: dict[str, tuple[int, int]] = {}

    def admit(
        self, sender: str, sequence: int, stamp_ns: int, now_ns: int | None = None
    ) -> str | None:
        """None (and remembered) when fresh; else the rejection reason."""
        if now_ns is not None and stamp_ns < now_ns - self.window_ns:
            return "stale"
        last = self._last.get(sender)
        if last is not None:
            if sequence <= last[0]:
                return "replayed"
            if stamp_ns < last[1] - self.window_ns:
                return "stale"
        self._last[sender] = (sequence, max(stamp_ns, last[1]) if last else stamp_ns)
        return None


class SequenceCounter:
    """Strictly increasing sequence numbers, above every earlier run's (wall-clock nanoseconds),
    so a restarted sender is not taken for a replay."""

    def __init__(self) -> None:
        self._last = 0

    def next(self) -> int:
        self._last = max(self._last + 1, time.time_ns())
        return self._last
