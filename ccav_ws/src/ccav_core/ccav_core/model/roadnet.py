"""Road network model G_road(V, E) (paper, section III) and the Manhattan grid generator.

Road intersections (RIs, the nodes V) have ids 0..n-1; directed road segments (RSs, the edges
E) have ids 0..m-1. A two-way road is two RSs, each the other's ``segment_reverse``. Everything
is stored as flat numpy arrays (read-only) so that networks of 10^6 RIs stay cheap:

- ``intersection_xy_m``  (n, 2) float64, map coordinates in metres;
- ``segment_from`` / ``segment_to`` (m,) int64 RI ids, ``segment_length_m`` (m,) float64,
  ``segment_lanes`` (m,) int32, ``segment_speed_limit_mps`` (m,) float64,
  ``segment_reverse`` (m,) int64 (-1 for a one-way segment);
- polylines, flat: ``shape_xy_m`` (k, 2) float64 and ``shape_offsets`` (m + 1,) int64; the
  points of segment i are ``shape_xy_m[shape_offsets[i]:shape_offsets[i + 1]]`` (at least 2);
- allowed moves (turns), optional: ``move_from_segment`` / ``move_to_segment`` (q,) int64, the
  pairs (s, t) a vehicle arriving on s may continue on (segment_to[s] == segment_from[t]; e.g.
  SUMO ``<connection>``s). **Rule when they are absent** (``None``, as for the Manhattan grid):
  every pair meeting at an RI is allowed, U-turns included.

Turn states (``turn_states``) are the exact, compact form of the turn-expanded graph: what a
vehicle may do next depends only on the set of segments allowed after the one it arrived on, so
the arrivals at an RI with equal sets share a state. State r (< n) is RI r's *free* state (every
outgoing segment allowed: a trip's start, and every arrival without restriction); restricted
arrivals get states >= n. Without restrictions there are exactly n states, state r = RI r, so
the graph every router searches is G_road itself.

An offset along a segment runs from 0 (its start RI) to ``segment_length_m``; it maps linearly
onto the polyline's arc length (SUMO lengths may differ slightly from the drawn shape).

Derived structures are built on first use only: polyline pieces (point_at, heading_at), the
map-matching k-d tree over polyline points densified every MATCH_SPACING_M (project,
segments_near; one of each coincident reverse pair) and the RI k-d tree (nearest_intersection).
The Manhattan generator makes a 1000 x 1000 grid (10^6 RIs, 3,996,000 RSs, 0.35 GB) in < 1 s.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.errors import CcavError
from ccav_core.model.arrays import frozen

if TYPE_CHECKING:
    import networkx as nx
    from scipy.spatial import cKDTree

# Map matching: densified polyline points at most MATCH_SPACING_M apart in a k-d tree; exact
# projection onto the polyline pieces of the MATCH_CANDIDATES nearest points (widened on demand).
MATCH_SPACING_M = 10.0
MATCH_CANDIDATES = 2
MAX_COORDINATE_M = 1e150  # positions farther out are never matched
NEAREST_SCAN_MAX_PAIRS = 1 << 20  # positions x RIs compared directly, without scipy's k-d tree
NEAREST_MARGIN = 1e-9  # relative: a direct comparison decides only beyond this margin


class RoadNetworkError(CcavError):
    """Invalid road network data or query; the message names the offending field."""


@dataclass(frozen=True, eq=False)
class RoadNetwork:
    """Immutable road network (see the module docstring for the array layout)."""

    intersection_xy_m: NDArray[np.float64]
    segment_from: NDArray[np.int64]
    segment_to: NDArray[np.int64]
    segment_length_m: NDArray[np.float64]
    segment_lanes: NDArray[np.int32]
    segment_speed_limit_mps: NDArray[np.float64]
    segment_reverse: NDArray[np.int64]
    shape_xy_m: NDArray[np.float64]
    shape_offsets: NDArray[np.int64]
    intersection_names: tuple[str, ...] = ()  # e.g. SUMO junction ids; empty when unnamed
    segment_names: tuple[str, ...] = ()  # e.g. SUMO edge ids; empty when unnamed
    move_from_segment: NDArray[np.int64] | None = None  # allowed moves; None: all allowed
    move_to_segment: NDArray[np.int64] | None = None

    def __post_init__(self) -> None:
        dtypes = {
            "intersection_xy_m": np.float64,
            "segment_from": np.int64,
            "segment_to": np.int64,
            "segment_length_m": np.float64,
            "segment_lanes": np.int32,
            "segment_speed_limit_mps": np.float64,
            "segment_reverse": np.int64,
            "shape_xy_m": np.float64,
            "shape_offsets": np.int64,
        }
        for name, dtype in dtypes.items():
            array = np.asarray(getattr(self, name), dtype=dtype)
            if array.flags.writeable:
                array = array.copy()
            array.flags.writeable = False
            object.__setattr__(self, name, array)
        object.__setattr__(self, "intersection_names", tuple(self.intersection_names))
        object.__setattr__(self, "segment_names", tuple(self.segment_names))
        if (self.move_from_segment is None) != (self.move_to_segment is None):
            raise RoadNetworkError("move_from_segment: give both move arrays or neither")
        if self.move_from_segment is not None:
            a = np.asarray(self.move_from_segment, dtype=np.int64).ravel()
            b = np.asarray(self.move_to_segment, dtype=np.int64).ravel()
            _require(
                a.shape == b.shape, "move_to_segment", "must have the length of move_from_segment"
            )
            pairs = np.unique(
                np.column_stack([a, b]), axis=0
            )  # sorted by (from, to), no duplicates
            for name, column in (
                ("move_from_segment", pairs[:, 0]),
                ("move_to_segment", pairs[:, 1]),
            ):
                column = column.copy()
                column.flags.writeable = False
                object.__setattr__(self, name, column)
        self._validate()

    def _validate(self) -> None:
        n, m = len(self.intersection_xy_m), len(self.segment_from)
        _require(
            self.intersection_xy_m.ndim == 2 and self.intersection_xy_m.shape[1] == 2,
            "intersection_xy_m",
            "must have shape (n, 2)",
        )
        _require(
            bool(np.isfinite(self.intersection_xy_m).all()), "intersection_xy_m", "must be finite"
        )
        for name in (
            "segment_to",
            "segment_length_m",
            "segment_lanes",
            "segment_speed_limit_mps",
            "segment_reverse",
        ):
            _require(getattr(self, name).shape == (m,), name, f"must have shape ({m},)")
        for name in ("segment_from", "segment_to"):
            ids = getattr(self, name)
            _require(bool(((ids >= 0) & (ids < n)).all()), name, f"must hold RI ids in [0, {n})")
        length = self.segment_length_m
        _require(
            bool((np.isfinite(length) & (length > 0)).all()), "segment_length_m", "must be > 0"
        )
        _require(bool((self.segment_lanes >= 1).all()), "segment_lanes", "must be >= 1")
        speed = self.segment_speed_limit_mps
        _require(
            bool((np.isfinite(speed) & (speed > 0)).all()), "segment_speed_limit_mps", "must be > 0"
        )
        reverse = self.segment_reverse
        _require(
            bool(((reverse >= -1) & (reverse < m)).all()),
            "segment_reverse",
            "must be -1 or a segment id",
        )
        two_way = np.flatnonzero(reverse >= 0)
        back = reverse[two_way]
        _require(bool((reverse[back] == two_way).all()), "segment_reverse", "must be symmetric")
        _require(
            bool(
                (self.segment_from[back] == self.segment_to[two_way]).all()
                and (self.segment_to[back] == self.segment_from[two_way]).all()
            ),
            "segment_reverse",
            "must join the same RIs in the opposite direction",
        )
        offsets, shape = self.shape_offsets, self.shape_xy_m
        _require(shape.ndim == 2 and shape.shape[1] == 2, "shape_xy_m", "must have shape (k, 2)")
        _require(bool(np.isfinite(shape).all()), "shape_xy_m", "must be finite")
        _require(
            offsets.shape == (m + 1,) and offsets[0] == 0 and offsets[-1] == len(shape),
            "shape_offsets",
            f"must have shape ({m + 1},), start at 0 and end at len(shape_xy_m)",
        )
        _require(
            bool((np.diff(offsets) >= 2).all()), "shape_offsets", "every polyline needs >= 2 points"
        )
        for name, size, label in (("intersection_names", n, "RIs"), ("segment_names", m, "RSs")):
            names = getattr(self, name)
            _require(len(names) in (0, size), name, f"must be empty or name all {size} {label}")
        if self.move_from_segment is not None:
            a, b = self.move_from_segment, self.move_to_segment
            _require(
                bool(((a >= 0) & (a < m) & (b >= 0) & (b < m)).all()),
                "move_from_segment",
                f"moves must join segment ids in [0, {m})",
            )
            _require(
                bool((self.segment_to[a] == self.segment_from[b]).all()),
                "move_to_segment",
                "a move must continue at the RI where its first segment ends",
            )

    # ------------------------------------------------------------------ sizes and views
    @property
    def n_intersections(self) -> int:
        return len(self.intersection_xy_m)

    @property
    def n_segments(self) -> int:
        return len(self.segment_from)

    def segment_shape(self, segment_id: int) -> NDArray[np.float64]:
        """The polyline of one segment, (p, 2) metres (a read-only view)."""
        i = self._check_segments(segment_id)
        return self.shape_xy_m[self.shape_offsets[i] : self.shape_offsets[i + 1]]

    def bounding_box_m(self) -> tuple[float, float, float, float]:
        """(x_min, y_min, x_max, y_max) over RIs and polyline points."""
        points = np.vstack([self.intersection_xy_m, self.shape_xy_m])
        (x0, y0), (x1, y1) = points.min(axis=0), points.max(axis=0)
        return float(x0), float(y0), float(x1), float(y1)

    # ------------------------------------------------------------------ polyline geometry
    @cached_property
    def _pieces(self) -> dict[str, NDArray]:
        """Polyline pieces (consecutive point pairs; piece index = point index - segment id) and
        the arc length at every shape point, from its segment's start (``arc``) and cumulated
        over all segments (``global_arc``, monotone, for vectorised look-up)."""
        offsets, shape = self.shape_offsets, self.shape_xy_m
        counts = np.diff(offsets)
        start = np.delete(np.arange(len(shape)), offsets[1:] - 1)  # a piece per non-last point
        delta = shape[start + 1] - shape[start]
        piece_length = np.hypot(delta[:, 0], delta[:, 1])
        global_arc = np.zeros(len(shape))
        global_arc[start + 1] = piece_length
        global_arc = np.cumsum(global_arc)
        arc = global_arc - np.repeat(global_arc[offsets[:-1]], counts)
        polyline_length = arc[offsets[1:] - 1]
        return {
            "start": start,
            "segment": np.repeat(np.arange(self.n_segments), counts - 1),
            "delta": delta,
            "length": piece_length,
            "arc": arc,
            "global_arc": global_arc,
            "scale": polyline_length / self.segment_length_m,
        }  # arc metres per offset metre

    def _locate(self, segment_id: ArrayLike, offset_m: ArrayLike):
        """(piece index, fraction along it) of positions given by segment and offset."""
        seg, offset = np.broadcast_arrays(
            self._check_segments(segment_id), np.asarray(offset_m, dtype=np.float64)
        )
        if not np.isfinite(offset).all():
            raise RoadNetworkError("offset_m: must be finite")
        pieces, offsets = self._pieces, self.shape_offsets
        arc = np.clip(offset, 0.0, self.segment_length_m[seg]) * pieces["scale"][seg]
        first = offsets[seg]
        point = (
            np.searchsorted(pieces["global_arc"], pieces["global_arc"][first] + arc, side="right")
            - 1
        )
        point = np.clip(point, first, offsets[seg + 1] - 2)
        piece = point - seg
        length = pieces["length"][piece]
        t = np.divide(arc - pieces["arc"][point], length, out=np.zeros_like(arc), where=length > 0)
        return piece, np.clip(t, 0.0, 1.0)

    def point_at(self, segment_id: ArrayLike, offset_m: ArrayLike) -> NDArray[np.float64]:
        """Map position (..., 2) of the points at ``offset_m`` along ``segment_id`` (broadcast;
        offsets are clipped to [0, length])."""
        piece, t = self._locate(segment_id, offset_m)
        pieces = self._pieces
        return self.shape_xy_m[pieces["start"][piece]] + t[..., None] * pieces["delta"][piece]

    def heading_at(self, segment_id: ArrayLike, offset_m: ArrayLike) -> NDArray[np.float64]:
        """Unit tangent (..., 2) in the segment's driving direction at ``offset_m``."""
        piece, _ = self._locate(segment_id, offset_m)
        delta, length = self._pieces["delta"][piece], self._pieces["length"][piece]
        return np.divide(
            delta, length[..., None], out=np.zeros_like(delta), where=length[..., None] > 0
        )

    # ------------------------------------------------------------------ map matching
    @cached_property
    def coincides_with_reverse(self) -> NDArray[np.bool_]:
        """(m,) True where the reverse segment has the same polyline, reversed (a shared
        centre line, as in the grid generator)."""
        offsets, shape, reverse = self.shape_offsets, self.shape_xy_m, self.segment_reverse
        counts = np.diff(offsets)
        candidate = np.flatnonzero((reverse >= 0) & (counts == counts[np.maximum(reverse, 0)]))
        same = np.zeros(self.n_segments, dtype=bool)
        if len(candidate):
            rev = reverse[candidate]
            c = counts[candidate]
            position = np.arange(c.sum()) - np.repeat(np.cumsum(c) - c, c)
            mine = np.repeat(offsets[candidate], c) + position
            theirs = np.repeat(offsets[rev + 1], c) - 1 - position
            close = np.all(np.abs(shape[mine] - shape[theirs]) <= 1e-6, axis=1)
            same[candidate] = np.logical_and.reduceat(close, np.cumsum(c) - c)
        same.flags.writeable = False
        return same

    @cached_property
    def _matcher(self) -> tuple[cKDTree, NDArray[np.int64]]:
        """k-d tree over densified polyline points (one of each coincident reverse pair)."""
        from scipy.spatial import cKDTree

        pieces = self._pieces
        keep = ~(self.coincides_with_reverse & (np.arange(self.n_segments) > self.segment_reverse))
        piece_ids = np.flatnonzero(keep[pieces["segment"]])
        steps = np.maximum(1, np.ceil(pieces["length"][piece_ids] / MATCH_SPACING_M)).astype(
            np.int64
        )
        piece_of_point = np.repeat(piece_ids, steps + 1)
        t = np.arange(len(piece_of_point)) - np.repeat(np.cumsum(steps + 1) - steps - 1, steps + 1)
        t = t / np.repeat(steps, steps + 1)
        start, delta = (
            self.shape_xy_m[pieces["start"][piece_of_point]],
            pieces["delta"][piece_of_point],
        )
        points = start + t[:, None] * delta
        return cKDTree(points), piece_of_point

    def _candidates(self, xy_m: ArrayLike):
        """Exact projections of points (n, 2) onto candidate pieces: (piece, t, distance_m), each
        (n, c), t the fraction along the piece. Candidates are the pieces of the c nearest
        densified points; where a nearer piece could hide beyond them (the c-th point is not
        farther than hypot(best distance, spacing / 2)) the search widens, so the best
        candidate is the exact nearest piece."""
        xy = np.asarray(xy_m, dtype=np.float64).reshape(-1, 2)
        tree, piece_of_point = self._matcher
        c = min(MATCH_CANDIDATES, tree.n)
        point_distance, nearest = tree.query(xy, k=c)
        point_distance, nearest = point_distance.reshape(len(xy), c), nearest.reshape(len(xy), c)
        piece = piece_of_point[nearest]
        t, distance = self._project_onto(xy, piece)
        rows, width = np.arange(len(xy)), c
        while True:
            unsure = point_distance[:, -1] <= np.hypot(
                distance[rows].min(axis=1), 0.5 * MATCH_SPACING_M
            )
            rows = rows[unsure]
            if not len(rows) or width >= tree.n:
                return piece, t, distance
            width = min(4 * width, tree.n)
            point_distance, nearest = tree.query(xy[rows], k=width)
            wide_piece = piece_of_point[nearest]
            wide_t, wide_distance = self._project_onto(xy[rows], wide_piece)
            best = np.argsort(wide_distance, axis=1, kind="stable")[:, :c]
            piece[rows] = np.take_along_axis(wide_piece, best, 1)
            t[rows] = np.take_along_axis(wide_t, best, 1)
            distance[rows] = np.take_along_axis(wide_distance, best, 1)

    def _project_onto(self, xy: NDArray[np.float64], piece: NDArray[np.int64]):
        """Fraction t along, and distance to, pieces (n, c) of points (n, 2)."""
        pieces = self._pieces
        rel = xy[:, None, :] - self.shape_xy_m[pieces["start"][piece]]
        delta, length2 = pieces["delta"][piece], pieces["length"][piece] ** 2
        t = rel[..., 0] * delta[..., 0] + rel[..., 1] * delta[..., 1]
        t = np.clip(np.divide(t, length2, out=np.zeros_like(t), where=length2 > 0), 0.0, 1.0)
        rel -= t[..., None] * delta
        return t, np.hypot(rel[..., 0], rel[..., 1])

    def _piece_offset(self, piece: NDArray[np.int64], t: NDArray[np.float64]):
        """(segment id, offset_m) of the point at fraction t along each piece."""
        pieces = self._pieces
        segment = pieces["segment"][piece]
        arc = pieces["arc"][pieces["start"][piece]] + t * pieces["length"][piece]
        scale = pieces["scale"][segment]
        offset = np.divide(arc, scale, out=np.zeros_like(arc), where=scale > 0)
        return segment, np.minimum(offset, self.segment_length_m[segment])

    def segments_near(self, xy_m: ArrayLike, within_m: float):
        """Every segment passing within ``within_m`` of one position (2,): (segment_id,
        offset_m, distance_m) of each segment's closest point, sorted by segment id (of two
        coincident reverse segments only the lower id)."""
        xy = np.asarray(xy_m, dtype=np.float64).reshape(1, 2)
        tree, piece_of_point = self._matcher
        points = tree.query_ball_point(xy[0], within_m + 0.5 * MATCH_SPACING_M)
        piece = np.unique(piece_of_point[np.asarray(points, dtype=np.int64)])[None, :]
        t, distance = self._project_onto(xy, piece)
        segment, offset = self._piece_offset(piece[0], t[0])
        order = np.lexsort((distance[0], segment))
        segment, offset, distance = segment[order], offset[order], distance[0][order]
        first = np.r_[True, segment[1:] != segment[:-1]] & (distance <= within_m)
        return segment[first], offset[first], distance[first]

    def project(self, xy_m: ArrayLike, max_distance_m: float = np.inf):
        """Map-match positions (..., 2) onto the nearest segment.

        Returns (segment_id int64, offset_m float64, distance_m float64), each of shape
        ``xy_m.shape[:-1]``; points farther than ``max_distance_m`` (or non-finite) get segment
        -1, offset NaN and distance inf. Of two coincident reverse segments the lower id wins.
        """
        xy = np.asarray(xy_m, dtype=np.float64)
        if xy.shape[-1:] != (2,):
            raise RoadNetworkError("xy_m: last axis must have length 2")
        flat = xy.reshape(-1, 2)
        segment = np.full(len(flat), -1, dtype=np.int64)
        offset = np.full(len(flat), np.nan)
        distance = np.full(len(flat), np.inf)
        x0, y0, x1, y1 = self.bounding_box_m()  # farther from the box is farther from every road;
        # beyond MAX_COORDINATE_M squared distances overflow (the KD tree then finds nothing)
        low = np.maximum(np.array([x0, y0]) - max_distance_m, -MAX_COORDINATE_M)
        high = np.minimum(np.array([x1, y1]) + max_distance_m, MAX_COORDINATE_M)
        valid = np.flatnonzero(
            np.isfinite(flat).all(axis=1) & (flat >= low).all(axis=1) & (flat <= high).all(axis=1)
        )
        if len(valid):
            piece, t, dist = self._candidates(flat[valid])
            best = np.argmin(dist, axis=1)
            rows = np.arange(len(valid))
            near = dist[rows, best] <= max_distance_m
            valid, rows, best = valid[near], rows[near], best[near]
            distance[valid] = dist[rows, best]
            segment[valid], offset[valid] = self._piece_offset(piece[rows, best], t[rows, best])
        shape = xy.shape[:-1]
        return segment.reshape(shape), offset.reshape(shape), distance.reshape(shape)

    @cached_property
    def _intersection_tree(self) -> cKDTree:
        from scipy.spatial import cKDTree

        return cKDTree(self.intersection_xy_m)

    def nearest_intersection(
        self, xy_m: ArrayLike, tolerance_m: float = np.inf
    ) -> NDArray[np.int64]:
        """Id of the nearest RI within ``tolerance_m`` of each position (..., 2), else -1."""
        xy = np.asarray(xy_m, dtype=np.float64)
        if xy.shape[-1:] != (2,):
            raise RoadNetworkError("xy_m: last axis must have length 2")
        flat = xy.reshape(-1, 2)
        ids = np.full(len(flat), -1, dtype=np.int64)
        finite = np.isfinite(flat).all(axis=1)
        found = self._nearest_by_scan(flat[finite], tolerance_m)
        if found is None:
            distance, index = self._intersection_tree.query(
                flat[finite], k=1, distance_upper_bound=tolerance_m
            )
            found = np.where(np.isfinite(distance), index, -1)
        ids[finite] = found
        return ids.reshape(xy.shape[:-1])

    def _nearest_by_scan(
        self, xy_m: NDArray[np.float64], tolerance_m: float
    ) -> NDArray[np.int64] | None:
        """``nearest_intersection`` of finite positions by comparing every RI (no scipy import,
        which costs a `ccav route` 0.2-0.5 s), where that decides as the k-d tree would: each
        nearest RI closer than the next by more than ``NEAREST_MARGIN`` (relative) and its
        distance that far from ``tolerance_m``; None (the k-d tree's turn) otherwise, or when
        more than ``NEAREST_SCAN_MAX_PAIRS`` distances would be compared."""
        n = self.n_intersections
        if not len(xy_m) or n < 2 or len(xy_m) * n > NEAREST_SCAN_MAX_PAIRS:
            return None
        offset = xy_m[:, None, :] - self.intersection_xy_m[None, :, :]
        squared_m2 = np.einsum("pij,pij->pi", offset, offset)
        two = np.partition(squared_m2, 1, axis=1)[:, :2]
        if not (two[:, 1] > two[:, 0] * (1 + NEAREST_MARGIN) ** 2).all():
            return None  # a tie, or one within rounding: the k-d tree decides
        nearest = np.argmin(squared_m2, axis=1)
        if tolerance_m == np.inf:
            return nearest
        distance_m = np.sqrt(two[:, 0])
        if (np.abs(distance_m - tolerance_m) <= NEAREST_MARGIN * tolerance_m).any():
            return None
        return np.where(distance_m < tolerance_m, nearest, -1)

    # ------------------------------------------------------------------ allowed moves
    @property
    def has_move_restrictions(self) -> bool:
        """True when the moves are given explicitly (else every pair is allowed, U-turns too)."""
        return self.move_from_segment is not None

    @cached_property
    def _out(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """RI u leaves by segments order[ptr[u]:ptr[u + 1]] (ascending ids)."""
        order = np.argsort(self.segment_from, kind="stable")
        return np.searchsorted(self.segment_from[order], np.arange(self.n_intersections + 1)), order

    def allowed_moves(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """Every allowed move as (from_segment, to_segment) arrays, sorted; without explicit
        moves every pair meeting at an RI (materialised here, 4 per segment on a grid)."""
        if self.move_from_segment is not None:
            return self.move_from_segment, self.move_to_segment
        ptr, order = self._out
        head = self.segment_to
        count = ptr[head + 1] - ptr[head]
        first = np.repeat(np.arange(self.n_segments), count)
        position = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
        return first, order[ptr[head[first]] + position]

    @cached_property
    def turn_states(self) -> TurnStates:
        """The turn states of the network (see the module docstring)."""
        n, m = self.n_intersections, self.n_segments
        ptr, order = self._out
        if self.move_from_segment is None:
            return TurnStates(  # the network's read-only arrays shared, not copied
                n,
                np.arange(n, dtype=np.int64),
                self.segment_to,
                ptr,
                order,
                np.arange(m + 1, dtype=np.int64),
                self.segment_from,
            )
        a, b = self.move_from_segment, self.move_to_segment
        move_ptr = np.searchsorted(a, np.arange(m + 1))
        arrival = self.segment_to.copy()
        state_of: dict[tuple[int, tuple[int, ...]], int] = {}
        extra_ri: list[int] = []
        extra_out: list[tuple[int, ...]] = []
        for s in range(m):
            r = int(self.segment_to[s])
            allowed = tuple(b[move_ptr[s] : move_ptr[s + 1]].tolist())
            if allowed == tuple(order[ptr[r] : ptr[r + 1]].tolist()):
                continue
            key = (r, allowed)
            if key not in state_of:
                state_of[key] = n + len(extra_ri)
                extra_ri.append(r)
                extra_out.append(allowed)
            arrival[s] = state_of[key]
        # Allowed segments per state: free states first (all outgoing), then the restricted ones.
        sizes = np.concatenate([np.diff(ptr), [len(o) for o in extra_out]]).astype(np.int64)
        out = np.concatenate([order, np.fromiter((t for o in extra_out for t in o), np.int64)])
        state_ri = np.concatenate([np.arange(n), np.asarray(extra_ri, dtype=np.int64)]).astype(
            np.int64
        )
        state_ptr = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
        owner = np.repeat(np.arange(len(state_ri)), sizes)
        by_segment = np.lexsort((owner, out))
        depart_ptr = np.searchsorted(out[by_segment], np.arange(m + 1))
        return TurnStates(  # read-only as the free branch's (one compiled kernel for both)
            n, state_ri, frozen(arrival), state_ptr, out, depart_ptr, frozen(owner[by_segment])
        )

    def moves_out_of(self, segment_id: int) -> NDArray[np.int64]:
        """Segments a vehicle arriving on ``segment_id`` may continue on."""
        return self.turn_states.segments_from(
            int(self.turn_states.segment_arrival_state[segment_id])
        )

    def forbidden_moves(self, segment_ids: ArrayLike) -> int:
        """Number of consecutive pairs of a segment sequence that are not allowed moves
        (including pairs that do not even meet at an RI)."""
        seg = np.asarray(segment_ids, dtype=np.int64)
        if len(seg) < 2:
            return 0
        a, b = seg[:-1], seg[1:]
        if self.move_from_segment is None:
            return int((self.segment_to[a] != self.segment_from[b]).sum())
        keys = self.move_from_segment * self.n_segments + self.move_to_segment
        query = a * self.n_segments + b
        position = np.minimum(np.searchsorted(keys, query), max(len(keys) - 1, 0))
        return int(len(query) - (keys[position] == query).sum()) if len(keys) else len(query)

    def strong_components(
        self, drivable: NDArray[np.bool_] | None = None
    ) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """Strongly connected components of the turn-aware graph (only ``drivable`` segments,
        default all): (label per RI, RIs per label), labels by decreasing size, -1 for an RI
        no cycle passes. Two RIs with the same label are reachable from each other both ways
        (as trips: start at one, arrive at the other, respecting every move). Computed on the
        turn states: an RI takes the largest component among its states; a trip from RI a
        enters the states of a's component through a's free state, which allows every move
        any state of a allows."""
        from scipy.sparse import csr_array
        from scipy.sparse.csgraph import connected_components

        states = self.turn_states
        tail, head, _ = states.edges(drivable)
        count = len(states.state_intersection)
        graph = csr_array((np.ones(len(tail)), (tail, head)), shape=(count, count))
        _, label = connected_components(graph, directed=True, connection="strong")
        on_cycle = np.zeros(count, dtype=bool)
        sizes = np.bincount(label, minlength=count)
        on_cycle[sizes[label] > 1] = True
        on_cycle[tail[tail == head]] = True
        ri = states.state_intersection
        # RIs per state component (an RI counts once per component), and each RI's largest.
        pairs = np.unique(np.column_stack([label[on_cycle], ri[on_cycle]]), axis=0)
        ri_count = np.bincount(pairs[:, 0], minlength=count)
        best = np.full(self.n_intersections, -1, dtype=np.int64)
        order = np.lexsort(
            (-pairs[:, 0], ri_count[pairs[:, 0]])
        )  # ascending size: largest written last
        best[pairs[order, 1]] = pairs[order, 0]
        kept = best[best >= 0]
        rank = np.full(count, -1, dtype=np.int64)
        unique, members = np.unique(kept, return_counts=True)
        ranked = unique[np.lexsort((unique, -members))]
        rank[ranked] = np.arange(len(ranked))
        ri_label = np.where(best >= 0, rank[np.maximum(best, 0)], -1)
        return ri_label, np.bincount(ri_label[ri_label >= 0], minlength=len(ranked)).astype(
            np.int64
        )

    @cached_property
    def components(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """``strong_components()`` over all segments, computed once."""
        return self.strong_components()

    @cached_property
    def largest_component(self) -> NDArray[np.int64]:
        """RI ids (ascending) of the largest strongly connected component over all segments
        (``strong_components``): any two are joined by trips both ways, so trip pairs drawn
        from them always have a route on the road network. Every RI on a strongly connected
        network (e.g. the two-way grid)."""
        label, _ = self.components
        ids = np.flatnonzero(label == 0).astype(np.int64)
        ids.flags.writeable = False
        return ids

    # ------------------------------------------------------------------ graph view
    def to_networkx(self) -> nx.DiGraph:
        """G_road as a DiGraph: nodes are RI ids (attribute ``xy_m``), edges carry
        ``segment_id`` and ``length_m``. Of parallel segments (same from/to) the shortest is kept.
        The view ignores move rules; the turn-aware graph is ``turn_states``."""
        import networkx as nx

        graph = nx.DiGraph()
        graph.add_nodes_from(
            (i, {"xy_m": (float(x), float(y))})
            for i, (x, y) in enumerate(self.intersection_xy_m.tolist())
        )
        order = np.argsort(-self.segment_length_m, kind="stable")  # shortest added last, wins
        graph.add_edges_from(
            (int(u), int(v), {"segment_id": int(s), "length_m": float(length)})
            for s, u, v, length in zip(
                order.tolist(),
                self.segment_from[order].tolist(),
                self.segment_to[order].tolist(),
                self.segment_length_m[order].tolist(),
            )
        )
        return graph

    def _check_segments(self, segment_id: ArrayLike) -> NDArray[np.int64]:
        seg = np.asarray(segment_id)
        if not np.issubdtype(seg.dtype, np.integer):
            raise RoadNetworkError("segment_id: must be integer")
        if ((seg < 0) | (seg >= self.n_segments)).any():
            raise RoadNetworkError(f"segment_id: must lie in [0, {self.n_segments})")
        return seg.astype(np.int64)


def _require(condition: bool, field: str, message: str) -> None:
    if not condition:
        raise RoadNetworkError(f"{field}: {message}")


@dataclass(frozen=True, eq=False)
class TurnStates:
    """Turn states (see the module docstring): state q lies at RI ``state_intersection[q]`` and
    may leave by ``segments_from(q)``; arriving on segment s puts a vehicle in state
    ``segment_arrival_state[s]``; segment t may be taken from the states
    ``departure_state[departure_ptr[t]:departure_ptr[t + 1]]`` (ascending)."""

    n_intersections: int
    state_intersection: NDArray[np.int64]
    segment_arrival_state: NDArray[np.int64]
    state_ptr: NDArray[np.int64]
    state_segment: NDArray[np.int64]
    departure_ptr: NDArray[np.int64]
    departure_state: NDArray[np.int64]

    @property
    def n_states(self) -> int:
        return len(self.state_intersection)

    def segments_from(self, state: int) -> NDArray[np.int64]:
        return self.state_segment[self.state_ptr[state] : self.state_ptr[state + 1]]

    @cached_property
    def by_intersection(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """RI r has the states ``states[ptr[r]:ptr[r + 1]]`` (its free state r first)."""
        order = np.argsort(self.state_intersection, kind="stable")
        return np.searchsorted(
            self.state_intersection[order], np.arange(self.n_intersections + 1)
        ), order

    def edges(
        self, drivable: NDArray[np.bool_] | None = None
    ) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
        """The state graph: (tail state, head state, segment) per allowed (state, segment)."""
        tail = np.repeat(np.arange(self.n_states), np.diff(self.state_ptr))
        segment = self.state_segment
        if drivable is not None:
            keep = np.asarray(drivable, dtype=bool)[segment]
            tail, segment = tail[keep], segment[keep]
        return tail, self.segment_arrival_state[segment], segment


def manhattan_grid(
    avenues: int = 11,
    streets: int = 51,
    block_length_m: float = 250.0,
    block_width_m: float = 100.0,
    lanes: int = 2,
    speed_limit_mps: float = 30.0,
    two_way: bool = True,
) -> RoadNetwork:
    """Manhattan-like grid (paper, section III-B): ``avenues`` north-south lines ``block_length_m``
    apart and ``streets`` east-west lines ``block_width_m`` apart; RI (street s, avenue a) has id
    s * avenues + a at (a * block_length_m, s * block_width_m). Two-way roads give RS pairs
    (2k, 2k + 1), each the other's reverse; with ``two_way=False`` avenues and streets are one-way
    with alternating directions. Default: the paper's 11 x 51 grid, 561 RIs, 2120 RSs."""
    for name, value in (("avenues", avenues), ("streets", streets)):
        if int(value) != value or value < 2:
            raise RoadNetworkError(f"{name}: must be an integer >= 2")
    for name, value in (
        ("block_length_m", block_length_m),
        ("block_width_m", block_width_m),
        ("speed_limit_mps", speed_limit_mps),
    ):
        if not (np.isfinite(value) and value > 0):
            raise RoadNetworkError(f"{name}: must be > 0")
    if int(lanes) != lanes or lanes < 1:
        raise RoadNetworkError("lanes: must be an integer >= 1")
    a_count, s_count = int(avenues), int(streets)
    grid_s, grid_a = np.divmod(np.arange(a_count * s_count, dtype=np.int64), a_count)
    xy = np.column_stack([grid_a * float(block_length_m), grid_s * float(block_width_m)])
    ids = np.arange(a_count * s_count, dtype=np.int64).reshape(s_count, a_count)
    # Undirected roads: avenue blocks (northward from, to), then street blocks (eastward).
    road_from = np.concatenate([ids[:-1, :].ravel(), ids[:, :-1].ravel()])
    road_to = np.concatenate([ids[1:, :].ravel(), ids[:, 1:].ravel()])
    if two_way:
        seg_from = np.column_stack([road_from, road_to]).ravel()
        seg_to = np.column_stack([road_to, road_from]).ravel()
        reverse = np.arange(len(seg_from), dtype=np.int64) ^ 1
    else:  # avenue a runs north when a is even; street s runs east when s is even
        flip = np.concatenate(
            [
                np.broadcast_to(np.arange(a_count) % 2 == 1, (s_count - 1, a_count)).ravel(),
                np.broadcast_to(
                    (np.arange(s_count) % 2 == 1)[:, None], (s_count, a_count - 1)
                ).ravel(),
            ]
        )
        seg_from = np.where(flip, road_to, road_from)
        seg_to = np.where(flip, road_from, road_to)
        reverse = np.full(len(seg_from), -1, dtype=np.int64)
    m = len(seg_from)
    length = np.hypot(*(xy[seg_to] - xy[seg_from]).T)
    return RoadNetwork(
        intersection_xy_m=xy,
        segment_from=seg_from,
        segment_to=seg_to,
        segment_length_m=length,
        segment_lanes=np.full(m, int(lanes), dtype=np.int32),
        segment_speed_limit_mps=np.full(m, float(speed_limit_mps)),
        segment_reverse=reverse,
        shape_xy_m=np.stack([xy[seg_from], xy[seg_to]], axis=1).reshape(-1, 2),
        shape_offsets=np.arange(0, 2 * m + 1, 2, dtype=np.int64),
    )
