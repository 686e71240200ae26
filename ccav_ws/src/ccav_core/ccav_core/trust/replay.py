"""Replay protection by sequence numbers (pure: no rclpy): the sender's ``SequenceCounter`` and
the receiver's ``ReplayGuard``.

A receiver accepts a sender's message only when its sequence number is above the last one
accepted from that sender but not ahead of the receiver's wall clock by more than a window (a
sequence is the sender's wall-clock nanoseconds), and its stamp is not older, by more than the
window, than the receiver's clock (so recorded traffic cannot be replayed to a restarted
receiver either; simulated time runs ahead of the clock, never behind). The sequence alone
orders a sender's messages: a stamp far in the future (simulated time has no bound ahead)
locks no later message out, and neither does a sequence far ahead, which is refused.
"""

from __future__ import annotations

import time


class ReplayGuard:
    """Per sender: the sequence number must rise and lie at most `window_ns` ahead of the
    receiver's wall clock; the stamp must not lie more than `window_ns` below the receiver's
    clock `now_ns` (when given). Holds one entry per sender that passed its MAC."""

    def __init__(self, window_ns: int) -> None:
        self.window_ns = int(window_ns)
        self._last: dict[str, int] = {}

    def admit(
        self,
        sender: str,
        sequence: int,
        stamp_ns: int,
        now_ns: int | None = None,
        wall_ns: int | None = None,
    ) -> str | None:
        """None (and remembered) when fresh; else the rejection reason. ``wall_ns``: the
        receiver's wall clock (default: now)."""
        if now_ns is not None and stamp_ns < now_ns - self.window_ns:
            return "stale"
        if sequence > (time.time_ns() if wall_ns is None else wall_ns) + self.window_ns:
            return "future"  # it would refuse every later message of the sender as replayed
        if sequence <= self._last.get(sender, -1):
            return "replayed"
        self._last[sender] = sequence
        return None


class SequenceCounter:
    """Strictly increasing sequence numbers, above every earlier run's (wall-clock nanoseconds),
    so a restarted sender is not taken for a replay."""

    def __init__(self) -> None:
        self._last = 0

    def next(self) -> int:
        self._last = max(self._last + 1, time.time_ns())
        return self._last
