"""Giving the C heap's free pages back to the kernel after a burst (glibc's ``malloc_trim``).

A burst of large messages (the survey's rate report batches: tens of thousands of reports each,
decoded, queued, ingested and freed) leaves glibc's heap holding the freed chunks between the
few that stay live: glibc returns only the free top of a heap by itself, so the process keeps
that memory resident after the burst. ``malloc_trim(0)`` releases every free page of every
heap (madvise), which the process touches again only when it allocates there.
"""

from __future__ import annotations

import ctypes
import functools
from collections.abc import Callable


@functools.cache
def _malloc_trim() -> Callable[[int], int] | None:
    """glibc's ``malloc_trim``, or None where the C library has none (musl, macOS)."""
    return getattr(ctypes.CDLL(None), "malloc_trim", None)


def release_free_heap() -> bool:
    """``malloc_trim(0)``: every free page of the C heap back to the kernel; whether any
    memory was released (False without glibc)."""
    trim = _malloc_trim()
    return trim is not None and bool(trim(0))
