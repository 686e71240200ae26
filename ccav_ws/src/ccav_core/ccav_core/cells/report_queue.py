"""A bounded FIFO of validated report columns, drained in slices (no rclpy).

The rate map queues every accepted message here and ingests at most ``slice_reports`` rows per
step, so one huge batch never stalls the node for longer than one slice takes. The queue holds
at most ``max_reports`` rows: a message that does not fit is dropped whole and counted.
"""

from __future__ import annotations

from collections import deque

import numpy as np
from numpy.typing import NDArray

# equal-length columns of one message, e.g. RateMapEstimator.add_reports' arguments in order
Columns = tuple[NDArray, ...]


class ReportQueue:
    """FIFO of column chunks; ``dropped`` counts the rows refused for lack of room."""

    def __init__(self, max_reports: int) -> None:
        if max_reports < 1:
            raise ValueError("max_reports: must be >= 1")
        self.max_reports = int(max_reports)
        self._chunks: deque[Columns] = deque()
        self.queued = 0
        self.dropped = 0

    def __len__(self) -> int:
        return self.queued

    def push(self, columns: Columns) -> bool:
        """Queue one message's rows; False (and counted in ``dropped``) when they do not fit."""
        n = len(columns[0])
        if self.queued + n > self.max_reports:
            self.dropped += n
            return False
        if n:
            self._chunks.append(columns)
            self.queued += n
        return True

    def pop(self, max_rows: int) -> Columns | None:
        """Up to ``max_rows`` of the oldest rows as one set of columns, or None when empty."""
        if not self._chunks:
            return None
        parts: list[Columns] = []
        taken = 0
        while self._chunks and taken < max_rows:
            chunk = self._chunks[0]
            n = len(chunk[0])
            if taken + n <= max_rows:
                parts.append(self._chunks.popleft())
                taken += n
            else:
                cut = max_rows - taken
                parts.append(tuple(c[:cut] for c in chunk))  # type: ignore[arg-type]
                self._chunks[0] = tuple(c[cut:] for c in chunk)  # type: ignore[assignment]
                taken += cut
        self.queued -= taken
        if len(parts) == 1:
            return parts[0]
        return tuple(np.concatenate(column) for column in zip(*parts))  # type: ignore[return-value]
