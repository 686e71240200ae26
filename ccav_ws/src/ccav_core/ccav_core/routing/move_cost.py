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

``MovePairGraph`` holds these costs as a graph on the turn graph's moves (its line graph), in
which every route from an RI to an RI is one path whose length is the route's planned time.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.model.roadnet import RoadNetwork
from ccav_core.model.speed_profile import (
    REMARK3_ACCELERATION_MPS2,
    SpeedProfile,
    segment_time_s,
)

if TYPE_CHECKING:
    from scipy.sparse import csr_array


@dataclass(frozen=True, eq=False)
class MovePairGraph:
    """The pair costs as a graph. Nodes: ``k`` < n_moves, the AV on segment ``move_to[k]``,
    arrived by move k from ``move_from[k]``; n_moves + s, the AV on segment s, the route's
    first; n_moves + n_segments + r, the route has arrived at RI r. Edges: a node on segment b
    to each move b -> c it may take, costing b's pair cost, and to the RI b ends at, costing
    b's time as the route's last segment. Allowed moves between drivable segments only."""

    move_from: NDArray[np.int64]
    move_to: NDArray[np.int64]
    n_segments: int
    forward: csr_array
    reverse: csr_array  # forward transposed: Dijkstra from an RI's node gives the time to it

    def first_nodes(self, segment_ids: ArrayLike) -> NDArray[np.int64]:
        """The nodes of routes starting on ``segment_ids``."""
        return len(self.move_from) + np.asarray(segment_ids, dtype=np.int64)

    def arrival_node(self, intersection_id: int) -> int:
        """The node of routes arriving at RI ``intersection_id``."""
        return len(self.move_from) + self.n_segments + int(intersection_id)

    def segment_of(self, node: int) -> int:
        """The segment the AV is on at ``node`` (< ``arrival_node(0)``)."""
        n_moves = len(self.move_from)
        return int(self.move_to[node]) if node < n_moves else node - n_moves


def move_pair_graph(
    network: RoadNetwork,
    speed_mps: NDArray[np.float64],
    acceleration_mps2: float = REMARK3_ACCELERATION_MPS2,
) -> MovePairGraph:
    """The ``MovePairGraph`` of ``network`` at the segment caps ``speed_mps`` (the ESM speeds;
    a segment at 0 is not drivable)."""
    from scipy.sparse import csr_array

    length, speed = network.segment_length_m, np.asarray(speed_mps, dtype=np.float64)
    m, a = network.n_segments, float(acceleration_mps2)
    move_from, move_to = network.allowed_moves()
    keep = (speed[move_from] > 0) & (speed[move_to] > 0)
    move_from, move_to = move_from[keep], move_to[keep]
    n_moves = len(move_from)
    out_ptr = np.searchsorted(move_from, np.arange(m + 1))  # moves out of each segment
    # node -> its segment b, the entry bound on b and the moves b -> c it may take
    node_segment = np.concatenate([move_to, np.arange(m)])
    entry_mps = np.concatenate([np.minimum(speed[move_from], speed[move_to]), speed])
    drivable = np.flatnonzero(np.concatenate([np.ones(n_moves, bool), speed > 0]))
    count = out_ptr[node_segment[drivable] + 1] - out_ptr[node_segment[drivable]]
    tail = np.repeat(drivable, count)
    within = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    head = out_ptr[node_segment[tail]] + within
    b = node_segment[tail]
    pair_s = segment_time_s(
        length[b], speed[b], entry_mps[tail], np.minimum(speed[b], speed[move_to[head]]), a
    )
    last = node_segment[drivable]  # every drivable node may end the route where b ends
    last_s = segment_time_s(length[last], speed[last], entry_mps[drivable], speed[last], a)
    n = n_moves + m + network.n_intersections
    forward = csr_array(
        (
            np.concatenate([pair_s, last_s]),
            (
                np.concatenate([tail, drivable]),
                np.concatenate([head, n_moves + m + network.segment_to[last]]),
            ),
        ),
        shape=(n, n),
    )
    return MovePairGraph(move_from, move_to, m, forward, forward.T.tocsr())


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
