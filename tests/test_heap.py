"""ccav_ros.heap: a burst's freed heap chunks leave the resident set once released."""

from __future__ import annotations

import pathlib

from ccav_ros.heap import release_free_heap

CHUNK_BYTES = 64 << 10  # below glibc's mmap threshold (128 KiB): the chunks live in the heap
BURST_BYTES = 256 << 20


def resident_kib() -> int:
    status = pathlib.Path("/proc/self/status").read_text()
    return next(int(line.split()[1]) for line in status.splitlines() if line.startswith("VmRSS:"))


def test_a_fragmented_heap_gives_its_free_pages_back() -> None:
    # a burst of heap chunks, of which every 64th stays live (as a burst leaves its survivors
    # between freed chunks): glibc can release none of it by trimming the heap's top alone
    burst = [bytearray(CHUNK_BYTES) for _ in range(BURST_BYTES // CHUNK_BYTES)]
    survivors = burst[::64]
    for chunk in burst:
        chunk[::4096] = b"\1" * len(chunk[::4096])  # every page resident
    del burst, chunk
    before_kib = resident_kib()
    assert release_free_heap()
    released_kib = before_kib - resident_kib()
    assert released_kib > 0.8 * BURST_BYTES / 1024 * (1 - 1 / 64)  # the freed chunks' pages
    assert all(len(s) == CHUNK_BYTES and s[0] == 1 for s in survivors)  # the live ones stay
