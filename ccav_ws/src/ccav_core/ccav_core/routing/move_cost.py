"""Lower bounds of a route's time driven with Remark 3's speed profile, per pair of moves.

Trips are driven with Remark 3's profile (``model.speed_profile.SpeedProfile``): along the
route v(x)^2 = min_j (v_j^2 + 2a dist(x, segment j)), the AV braking before a slower segment
and accelerating after a faster one. The j = s, t terms alone bound the speed at the boundary
of consecutive segments s -> t by min(v_s, v_t), so on a route ... a -> b -> c ... segment b is
driven no faster than between an entry at min(v_a, v_b) and an exit at min(v_b, v_c) (the
route's first segment enters at its cap, its last leaves at it): its time there is at least
the *pair cost* ``speed_profile.segment_time_s`` of those two bounds, a cost of the move pair
(a -> b, b -> c). It is b's exact time unless a farther segment's ramp reaches across a whole
segment to b's boundary (a segment shorter than that ramp). A route's planned time, the sum
of its pair costs (``planned_duration_s``), is therefore a lower bound of its driven time
(``driven_duration_s``), exact where no ramp crosses a segment.

``MovePairGraph`` holds these costs as a graph in which every route from an RI to an RI is one
path whose length is the route's planned time. Segment b's pair cost depends on the move before
only through its entry bound min(v_a, v_b), so a node is a segment with an entry bound (at most
one per distinct cap at or below b's: a few per segment on the speed classes), not a move.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.model.roadnet import RoadNetwork
from ccav_core.model.speed_profile import (
    REMARK3_ACCELERATION_MPS2,
    SpeedProfile,
    segment_time_s,
)

if TYPE_CHECKING:
    from scipy.sparse import csr_matrix


@dataclass(frozen=True, eq=False)
class MovePairGraph:
    """The pair costs as a graph. Node q < len(``node_segment``): the AV on segment
    ``node_segment[q]``, entered at most at ``node_entry_mps[q]``; node len(node_segment) + r:
    the route has arrived at RI r. Edges: a node on segment b to the node of each allowed move
    b -> c (entry bound min(v_b, v_c)), costing b's pair cost, and to the RI b ends at, costing
    b's time as the route's last segment. Drivable segments only (ESM speed > 0)."""

    node_segment: NDArray[np.int64]
    node_entry_mps: NDArray[np.float64]
    first_node: NDArray[np.int64]  # per segment: its node as a route's first (-1: undrivable)
    move_from: NDArray[np.int64]  # the drivable moves, by segment: move_ptr[b]:move_ptr[b + 1]
    move_to: NDArray[np.int64]
    move_node: NDArray[np.int64]  # the node each move enters
    move_ptr: NDArray[np.int64]
    reverse: csr_matrix  # the edges reversed: Dijkstra from an RI's node gives the time to it
    length_m: NDArray[np.float64]  # per segment
    speed_mps: NDArray[np.float64]  # per segment, its cap (0: undrivable)
    segment_to: NDArray[np.int64]
    acceleration_mps2: float

    @cached_property
    def lists(self) -> SegmentLists:
        """The per-segment inputs of ``driven_search`` as Python lists (built once)."""
        return SegmentLists(
            self.length_m.tolist(),
            (self.speed_mps**2).tolist(),
            self.segment_to.tolist(),
            self.move_ptr.tolist(),
            self.move_to.tolist(),
            self.move_node.tolist(),
        )

    def first_nodes(self, segment_ids: ArrayLike) -> NDArray[np.int64]:
        """The nodes of routes starting on (drivable) ``segment_ids``."""
        return self.first_node[np.asarray(segment_ids, dtype=np.int64)]

    def arrival_node(self, intersection_id: int) -> int:
        """The node of routes arriving at RI ``intersection_id``."""
        return len(self.node_segment) + int(intersection_id)


class SegmentLists(NamedTuple):
    """Per segment: length, cap^2, end RI; the drivable moves b -> move_to[move_ptr[b]:...]
    and the node each enters."""

    length_m: list[float]
    cap_sq: list[float]
    segment_to: list[int]
    move_ptr: list[int]
    move_to: list[int]
    move_node: list[int]


def move_pair_graph(
    network: RoadNetwork,
    speed_mps: NDArray[np.float64],
    acceleration_mps2: float = REMARK3_ACCELERATION_MPS2,
) -> MovePairGraph:
    """The ``MovePairGraph`` of ``network`` at the segment caps ``speed_mps`` (the ESM speeds;
    a segment at 0 is not drivable)."""
    from scipy.sparse import csr_matrix

    length, speed = network.segment_length_m, np.asarray(speed_mps, dtype=np.float64)
    m, a = network.n_segments, float(acceleration_mps2)
    move_from, move_to = network.allowed_moves()
    keep = (speed[move_from] > 0) & (speed[move_to] > 0)
    move_from, move_to = move_from[keep], move_to[keep]
    drivable = np.flatnonzero(speed > 0)
    # a node per distinct (segment, entry bound): after each move, and first (entered at its cap)
    pair_segment = np.concatenate([move_to, drivable])
    pair_entry = np.concatenate([np.minimum(speed[move_from], speed[move_to]), speed[drivable]])
    # the distinct pairs in (segment, entry) order, as np.unique(axis=0) without its row sort
    order = np.lexsort((pair_entry, pair_segment))
    new = np.ones(len(order), dtype=bool)
    new[1:] = (np.diff(pair_segment[order]) != 0) | (np.diff(pair_entry[order]) != 0)
    node_of = np.empty(len(order), dtype=np.int64)
    node_of[order] = np.cumsum(new) - 1
    node_segment, node_entry = pair_segment[order[new]], pair_entry[order[new]]
    first_node = np.full(m, -1, dtype=np.int64)
    first_node[drivable] = node_of[len(move_from) :]
    move_node = node_of[: len(move_from)]
    out_ptr = np.searchsorted(move_from, np.arange(m + 1))  # the moves out of each segment
    count = out_ptr[node_segment + 1] - out_ptr[node_segment]
    tail = np.repeat(np.arange(len(node_segment)), count)
    move = (
        out_ptr[node_segment[tail]]
        + np.arange(count.sum())
        - np.repeat(np.cumsum(count) - count, count)
    )
    b = node_segment[tail]
    pair_s = segment_time_s(
        length[b], speed[b], node_entry[tail], np.minimum(speed[b], speed[move_to[move]]), a
    )
    last_s = segment_time_s(
        length[node_segment], speed[node_segment], node_entry, speed[node_segment], a
    )
    n_nodes = len(node_segment)
    n = n_nodes + network.n_intersections
    rows = np.concatenate([tail, np.arange(n_nodes)])
    cols = np.concatenate([move_node[move], n_nodes + network.segment_to[node_segment]])
    reverse = csr_matrix(  # edge u -> v stored as v -> u
        (np.concatenate([pair_s, last_s]), (cols.astype(np.int32), rows.astype(np.int32))),
        shape=(n, n),
    )
    reverse.indices, reverse.indptr = (  # int32: scipy's Dijkstra would copy other indices
        reverse.indices.astype(np.int32),
        reverse.indptr.astype(np.int32),
    )
    return MovePairGraph(
        node_segment,
        node_entry,
        first_node,
        move_from,
        move_to,
        move_node,
        out_ptr,
        reverse,
        length,
        speed,
        network.segment_to,
        a,
    )


def planned_duration_s(
    network: RoadNetwork,
    segment_ids: ArrayLike,
    speed_mps: ArrayLike,
    acceleration_mps2: float = REMARK3_ACCELERATION_MPS2,
) -> float:
    """A route's planned time: the sum of its segments' pair costs (module docstring), a
    lower bound of its time driven with Remark 3's profile; 0 for a route of no segment."""
    segments = np.asarray(segment_ids, dtype=np.int64)
    if not len(segments):
        return 0.0
    cap = np.asarray(speed_mps, dtype=np.float64)[segments]
    boundary = np.minimum(cap[:-1], cap[1:])
    entry = np.concatenate([cap[:1], boundary])
    exit_ = np.concatenate([boundary, cap[-1:]])
    length = network.segment_length_m[segments]
    return float(segment_time_s(length, cap, entry, exit_, acceleration_mps2).sum())


def driven_duration_s(
    network: RoadNetwork,
    segment_ids: ArrayLike,
    speed_mps: ArrayLike,
    acceleration_mps2: float = REMARK3_ACCELERATION_MPS2,
) -> float:
    """A route's trip duration driven with Remark 3's speed profile (``speed_profile.SpeedProfile``, as
    the fleet drives it): the ESM speed caps each segment, and the AV brakes before a slower
    segment and accelerates after it at ``acceleration_mps2``; 0 for a route of no segment."""
    segments = np.asarray(segment_ids, dtype=np.int64)
    if not len(segments):
        return 0.0
    return SpeedProfile.of(
        network.segment_length_m[segments],
        np.asarray(speed_mps, dtype=np.float64)[segments],
        acceleration_mps2,
    ).duration_s
