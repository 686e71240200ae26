"""A* with landmarks (ALT; Goldberg & Harrison 2005), compiled with numba, on the two-layer
router's overlay (``overlay.Overlay``).

The graph is given per row as a range ``row_start[v]:row_end[v]`` of shared edge arrays
(``head``, ``time_s``), so an updated overlay can point its changed rows at newly appended
edges and share every other array with its predecessor. The heuristic of a row v is
``max(0, max_k potential[v, k] + const[k])`` over the active feasible potentials k, where
``const[k] = min_j (dst_s[j] - potential[dst[j], k])``: a consistent lower bound on the time
from v to the best destination (its cost included), so the search is exact and stops as
soon as no open row can beat the best destination reached. A row reached by a zero-time edge
(a transition between cells) is expanded with the row it is reached from instead of going
through the heap: it has the same key or a larger one, and a row whose distance improves
later is expanded again, so the result is the same. Per-row scratch arrays are valid where
``stamp == epoch`` (no per-query O(rows) initialisation).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ccav_core.kernels import kernel


class ScratchArrays(NamedTuple):
    """Per-row scratch of ``alt_search``, in its argument order (valid where stamp == epoch)."""

    dist: NDArray[np.float64]
    pred: NDArray[np.int64]
    heuristic: NDArray[np.float64]
    stamp: NDArray[np.int32]
    goal_s: NDArray[np.float64]
    goal_j: NDArray[np.int64]
    goal_stamp: NDArray[np.int32]


def scratch_arrays(n_rows: int) -> ScratchArrays:
    """Scratch for ``alt_search`` over ``n_rows`` rows (stamps 0: no row valid at any epoch
    >= 1)."""
    return ScratchArrays(
        np.empty(n_rows),
        np.empty(n_rows, np.int64),
        np.empty(n_rows),
        np.zeros(n_rows, np.int32),
        np.empty(n_rows),
        np.empty(n_rows, np.int64),
        np.zeros(n_rows, np.int32),
    )


@kernel
def alt_search(
    row_start,
    row_end,
    head,
    time_s,
    potential,
    active,
    const,
    src,
    src_s,
    dst,
    dst_s,
    bound_s,
    dist,
    pred,
    heuristic,
    stamp,
    goal_s,
    goal_j,
    goal_stamp,
    epoch,
):
    """Fastest path from some src[i] (start cost src_s[i]) to some dst[j] (+ dst_s[j]) faster
    than ``bound_s``: (time, j, its rows from source to dst[j]); j = -1 when there is none."""
    for j in range(len(dst)):
        v = dst[j]
        if goal_stamp[v] != epoch or dst_s[j] < goal_s[v]:
            goal_stamp[v] = epoch
            goal_s[v] = dst_s[j]
            goal_j[v] = j
    heap_key, heap_row, size = np.empty(64), np.empty(64, np.int64), 0
    best, best_row = bound_s, -1
    for i in range(len(src)):
        v = src[i]
        if stamp[v] != epoch:
            stamp[v] = epoch
            dist[v] = np.inf
            heuristic[v] = _heuristic(potential, active, const, v)
        if src_s[i] < dist[v]:
            dist[v] = src_s[i]
            pred[v] = -1
            if size == len(heap_key):
                heap_key, heap_row = _doubled(heap_key), _doubled(heap_row)
            _push(heap_key, heap_row, size, src_s[i] + heuristic[v], v)
            size += 1
    stack, depth = np.empty(64, np.int64), 0
    while size:
        f, v = _pop(heap_key, heap_row, size)
        size -= 1
        if f >= best:
            break
        if f != dist[v] + heuristic[v]:
            continue  # stale entry
        stack[0], depth = v, 1
        while depth:  # v, then the rows a zero-time edge reaches from it, expanded at once
            depth -= 1
            x = stack[depth]
            d = dist[x]
            if goal_stamp[x] == epoch and d + goal_s[x] < best:
                best, best_row = d + goal_s[x], x
            for e in range(row_start[x], row_end[x]):
                u = head[e]
                nd = d + time_s[e]
                if stamp[u] != epoch:
                    stamp[u] = epoch
                    dist[u] = np.inf
                    heuristic[u] = _heuristic(potential, active, const, u)
                if nd < dist[u]:
                    dist[u] = nd
                    pred[u] = x
                    if time_s[e] == 0.0:
                        if depth == len(stack):
                            stack = _doubled(stack)
                        stack[depth] = u
                        depth += 1
                    else:
                        if size == len(heap_key):
                            heap_key, heap_row = _doubled(heap_key), _doubled(heap_row)
                        _push(heap_key, heap_row, size, nd + heuristic[u], u)
                        size += 1
    if best_row < 0:
        return best, -1, np.zeros(0, np.int64)
    count, v = 1, best_row
    while pred[v] >= 0:
        v = pred[v]
        count += 1
    rows = np.empty(count, np.int64)
    v = best_row
    for i in range(count - 1, -1, -1):
        rows[i] = v
        v = pred[v]
    return best, goal_j[best_row], rows


@kernel
def _doubled(array):
    return np.concatenate((array, array))


@kernel
def _push(keys, rows, size, key, row):
    """Adds (key, row) to the binary min-heap ``keys[:size]``, ``rows[:size]`` (ordered by key,
    then row, as heapq orders such tuples; the arrays have room for one more)."""
    i = size
    while i > 0:
        parent = (i - 1) >> 1
        if keys[parent] < key or (keys[parent] == key and rows[parent] <= row):
            break
        keys[i], rows[i] = keys[parent], rows[parent]
        i = parent
    keys[i], rows[i] = key, row


@kernel
def _pop(keys, rows, size):
    """Removes and returns the smallest (key, row) of the heap of ``size`` entries."""
    top_key, top_row = keys[0], rows[0]
    size -= 1
    key, row = keys[size], rows[size]
    i = 0
    while True:
        child = 2 * i + 1
        if child >= size:
            break
        right = child + 1
        if right < size and (
            keys[right] < keys[child] or (keys[right] == keys[child] and rows[right] < rows[child])
        ):
            child = right
        if key < keys[child] or (key == keys[child] and row <= rows[child]):
            break
        keys[i], rows[i] = keys[child], rows[child]
        i = child
    keys[i], rows[i] = key, row
    return top_key, top_row


@kernel
def _heuristic(potential, active, const, v):
    h = 0.0
    for k in range(len(active)):
        if active[k]:
            value = potential[v, k] + const[k]
            if value > h:
                h = value
    return h


def warm_up() -> None:
    """Compile (or load from numba's cache) the search for the overlay's array types, so the
    first route does not pay for it: a query on a one-row graph."""
    one, none = np.zeros(1, np.int64), np.zeros(0, np.int64)
    alt_search(
        one, one, none, np.zeros(0), np.zeros((1, 1)), np.ones(1, np.bool_), np.zeros(1),
        one, np.zeros(1), one, np.zeros(1), np.inf,
        np.empty(1), np.empty(1, np.int64), np.empty(1), np.zeros(1, np.int32),
        np.empty(1), np.empty(1, np.int64), np.zeros(1, np.int32), 1,
    )  # fmt: skip
