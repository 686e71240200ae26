"""Earliest arrival that never enters a full BS: a time-dependent search (no ROS imports).

The graph's edges take fixed times (the ESM's); each edge keeps the AV under some BSs over
parts of it (``EdgeOccupancy``: BS and the fractions of the edge's time it starts and ends at).
An edge driven from t over d seconds is *allowed* when none of its parts [t + a d, t + b d)
meets a window where its BS is full (``bookings.Bookings.full``). The AV may wait at the source
in steps of ``wait_step_s`` (a held departure), never on the road. The answer is the walk (loops
allowed: circling a block is driving) of earliest arrival among those arriving by
``latest_arrival_s`` (the router's: the capacity-blind arrival plus its delay bound): an A* over
(node, time) labels,
ordered by time + the capacity-blind time to the target (a lower bound, so the first label at
the target is optimal), labels at the same node and time merged. Exact: it is the search of the
time-expanded graph, built lazily.

Before it, a relaxation proves some refusals at once and prunes the search (``latest_departures``):
with waiting allowed at every node (a superset of the walks) the latest time each node may be
left and still reach the target by ``latest_arrival_s`` is one backward Dijkstra; a label later
than its node's is dropped (no walk from it arrives in time), and a source whose latest time is
before the departure is a refusal without a label.
"""

from __future__ import annotations

import bisect
import heapq
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.capacity.arrival_margin import ArrivalMargin
from ccav_core.capacity.bookings import Intervals
from ccav_core.errors import CcavError

EdgeOccupancy = tuple[tuple[int, float, float], ...]  # (BS, start fraction, end fraction)
TIME_KEY_DECIMALS = 6  # labels at one node whose times agree to the microsecond are one label
NO_MARGIN = ArrivalMargin()
TOUCH_S = 1e-6  # an interval and a window overlapping by less only touch (stays.TIME_DECIMALS)
EPS_S = 1e-9  # float tolerance of time comparisons
RELAXED_SLACK_S = 1e-3  # a label is pruned only this far past its node's latest time: each
# window a relaxed latest time is moved before may cost it a few TOUCH_S (rounding)


class SearchBudgetExceeded(CcavError):
    """The search expanded ``max_labels`` labels without an answer."""


@dataclass(frozen=True)
class TimedWalk:
    """A walk of the search: its nodes and edge ids, departure and arrival times."""

    depart_s: float
    arrive_s: float
    nodes: tuple[int, ...]
    edges: tuple[int, ...]
    labels_expanded: int


def allowed(full: Intervals | None, from_s: float, to_s: float) -> bool:
    """Whether [from_s, to_s) meets no window of ``full`` ([start, end), starts and ends sorted)
    by more than ``TOUCH_S``."""
    if full is None or to_s <= from_s:
        return True
    starts, ends = full
    i = bisect.bisect_left(starts, to_s - TOUCH_S) - 1  # the last window starting before to_s
    return i < 0 or ends[i] <= from_s + TOUCH_S


def earliest_feasible_walk(
    indptr: NDArray[np.int64],
    heads: NDArray[np.int64],
    time_s: NDArray[np.float64],
    occupancy: Callable[[int], EdgeOccupancy],
    source: int,
    target: int,
    depart_s: float,
    full: Mapping[int, Intervals],
    time_to_target_s: NDArray[np.float64],
    latest_arrival_s: float,
    wait_step_s: float,
    max_labels: int,
    margin: ArrivalMargin = NO_MARGIN,
) -> TimedWalk | None:
    """The earliest-arrival allowed walk source -> target over the CSR graph (indptr, heads,
    time_s), departing at ``depart_s`` or a multiple of ``wait_step_s`` later; None when none
    arrives by ``latest_arrival_s``. ``time_to_target_s`` is a lower bound on every node's
    time to the target (inf: none); ``margin`` widens each part for the arrival error. Raises
    SearchBudgetExceeded after ``max_labels`` labels."""
    free_arrival_s = depart_s + float(time_to_target_s[source])
    if not (free_arrival_s <= latest_arrival_s and free_arrival_s < float("inf")):
        return None  # unreachable, or not even capacity-blind in time
    earliest_at = depart_s + free_times_from(indptr, heads, time_s, source)
    latest_at = latest_departures(
        indptr, heads, time_s, occupancy, target, earliest_at, full, latest_arrival_s
    )
    if latest_at.get(source, -math.inf) < depart_s - RELAXED_SLACK_S:
        return None  # even waiting anywhere, no walk arrives in time
    bound_s = latest_arrival_s
    label_node: list[int] = [source]
    label_time: list[float] = [depart_s]
    label_parent: list[int] = [-1]
    label_edge: list[int] = [-1]  # -1: waited at the source
    label_depart: list[float] = [depart_s]  # when the walk leaves the source: leads count from it
    heap = [(free_arrival_s, depart_s, 0)]
    seen: set[tuple[int, float]] = set()
    expanded = 0
    while heap:
        _f, t_s, label = heapq.heappop(heap)
        node = label_node[label]
        key = (node, round(t_s, TIME_KEY_DECIMALS))
        if key in seen:
            continue
        seen.add(key)
        if node == target:
            return _walk(label, label_node, label_edge, label_parent, label_time, expanded)
        expanded += 1
        if expanded > max_labels:
            raise SearchBudgetExceeded(
                f"capacity-aware search stopped after {max_labels} labels without an answer"
            )

        def push(head: int, at_s: float, edge: int, parent: int = label) -> None:
            f_s = at_s + float(time_to_target_s[head])
            if (
                f_s <= bound_s + EPS_S
                and at_s <= latest_at.get(head, -math.inf) + RELAXED_SLACK_S
                and (head, round(at_s, TIME_KEY_DECIMALS)) not in seen
            ):
                label_node.append(head)
                label_time.append(at_s)
                label_parent.append(parent)
                label_edge.append(edge)
                label_depart.append(at_s if edge == -1 else label_depart[parent])
                heapq.heappush(heap, (f_s, at_s, len(label_node) - 1))

        if label_edge[label] == -1:  # at the source, not driven yet: wait one more step
            push(source, t_s + wait_step_s, -1)
        for edge in range(int(indptr[node]), int(indptr[node + 1])):
            d_s = float(time_s[edge])
            if all(
                allowed(
                    full.get(bs_id),
                    *margin.interval(t_s + a * d_s, t_s + b * d_s, label_depart[label]),
                )
                for bs_id, a, b in occupancy(edge)
            ):
                push(int(heads[edge]), t_s + d_s, edge)
    return None


def latest_departures(
    indptr: NDArray[np.int64],
    heads: NDArray[np.int64],
    time_s: NDArray[np.float64],
    occupancy: Callable[[int], EdgeOccupancy],
    target: int,
    earliest_at: NDArray[np.float64],
    full: Mapping[int, Intervals],
    latest_arrival_s: float,
) -> dict[int, float]:
    """Node -> the latest time it may be left to reach ``target`` by ``latest_arrival_s`` when
    the AV may wait at every node (a relaxation of the search: its walks are a subset), each
    part checked unwidened (every arrival margin widens it) and ``TOUCH_S`` narrower (rounding).
    ``earliest_at``: a lower bound on every label's time at each node; a node whose latest time
    is before it holds no useful label, and is neither expanded nor listed."""
    reverse = _reverse_csr(indptr, heads)
    latest: dict[int, float] = {target: latest_arrival_s}
    heap = [(-latest_arrival_s, target)]
    done: set[int] = set()
    first_s = float(np.min(earliest_at))
    while heap:
        neg_s, node = heapq.heappop(heap)
        if node in done:
            continue
        if -neg_s < first_s - RELAXED_SLACK_S:
            break
        done.add(node)
        if -neg_s < float(earliest_at[node]) - RELAXED_SLACK_S:
            continue
        rev_start, rev_end = int(reverse.indptr[node]), int(reverse.indptr[node + 1])
        for edge in reverse.edges[rev_start:rev_end].tolist():
            tail = int(reverse.tails[edge])
            if tail in done:
                continue
            d_s = float(time_s[edge])
            leave_s = _latest_allowed_start(full, occupancy(edge), -neg_s - d_s, d_s)
            if leave_s > latest.get(tail, -math.inf):
                latest[tail] = leave_s
                heapq.heappush(heap, (-leave_s, tail))
    return {
        node: at_s
        for node, at_s in latest.items()
        if at_s >= float(earliest_at[node]) - RELAXED_SLACK_S
    }


def free_times_from(
    indptr: NDArray[np.int64], heads: NDArray[np.int64], time_s: NDArray[np.float64], source: int
) -> NDArray[np.float64]:
    """Every node's fastest time from ``source`` ignoring capacity (inf: unreachable)."""
    from scipy.sparse import csr_array  # here: the nodes start without scipy
    from scipy.sparse.csgraph import dijkstra

    size = len(indptr) - 1
    tails = np.repeat(np.arange(size, dtype=np.int64), np.diff(indptr))
    order = np.lexsort((time_s, heads, tails))  # parallel edges: keep the fastest
    tails, ends, times = tails[order], heads[order], time_s[order]
    first = np.append(True, (tails[1:] != tails[:-1]) | (ends[1:] != ends[:-1]))
    graph = csr_array((times[first], (tails[first], ends[first])), shape=(size, size))
    return dijkstra(graph, indices=source)


def _latest_allowed_start(
    full: Mapping[int, Intervals], parts: EdgeOccupancy, by_s: float, d_s: float
) -> float:
    """The latest t <= ``by_s`` from which an edge of ``d_s`` seconds meets no full window of
    its parts' BSs ([t + a d, t + b d) narrowed by ``TOUCH_S``); -inf: none."""
    t_s = by_s
    moved = True
    while moved and t_s > -math.inf:
        moved = False
        for bs_id, a, b in parts:
            windows = full.get(bs_id)
            if windows is None:
                continue
            starts, ends = windows
            from_s, to_s = t_s + a * d_s + TOUCH_S, t_s + b * d_s - TOUCH_S
            if to_s <= from_s:
                continue
            i = bisect.bisect_left(starts, to_s - TOUCH_S) - 1
            if i >= 0 and ends[i] > from_s + TOUCH_S:  # meets window i: end the part at its start
                t_s = float(starts[i]) - b * d_s
                moved = True
    return t_s


@dataclass(frozen=True)
class _ReverseCsr:
    indptr: NDArray[np.int64]  # by head
    edges: NDArray[np.int64]  # the forward edge ids into each head
    tails: NDArray[np.int64]  # forward edge id -> its tail


def _reverse_csr(indptr: NDArray[np.int64], heads: NDArray[np.int64]) -> _ReverseCsr:
    tails = np.repeat(np.arange(len(indptr) - 1, dtype=np.int64), np.diff(indptr))
    edges = np.argsort(heads, kind="stable").astype(np.int64)
    rev_indptr = np.searchsorted(heads[edges], np.arange(len(indptr)))
    return _ReverseCsr(rev_indptr, edges, tails)


def _walk(label, label_node, label_edge, label_parent, label_time, expanded) -> TimedWalk:
    nodes, edges = [], []
    arrive_s = label_time[label]
    while label >= 0 and label_edge[label] != -1:
        nodes.append(label_node[label])
        edges.append(label_edge[label])
        label = label_parent[label]
    nodes.append(label_node[label])
    return TimedWalk(label_time[label], arrive_s, tuple(nodes[::-1]), tuple(edges[::-1]), expanded)
