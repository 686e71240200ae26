"""The gamma-rate cell types (paper, section II-B): a cell's segment runs, RIs and core nodes; a
cell map for one gamma.

Outputs: a segment is an edge of G_cell^m (``full_segments``) when all its bins are in the cell;
``segments`` lists every covered run of bins of the cell (a segment can hold two runs, one from
each end). Two cells are connected when they share an RI or a bin, or (``coverage`` rule) when
one's run ends on a segment where the other's begins; their core nodes are the shared RIs, the
midpoints of shared bin runs that touch no RI (runs strictly inside a segment, where the segment
is split between the two cells) and the boundaries of touching runs.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence, Set
from dataclasses import dataclass
from typing import overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.errors import CcavError
from ccav_core.model.arrays import frozen
from ccav_core.model.roadnet import RoadNetwork

END_TOLERANCE_M = 1e-6  # a run ending within this of a segment end reaches the RI there


class RateMapError(CcavError):
    """Invalid gamma-cell or estimator input; the message names the field."""


@dataclass(frozen=True, slots=True)  # slots: 10^5-10^6 of them per map
class SegmentCoverage:
    """The part [start_m, end_m] of segment ``segment_id`` inside a cell."""

    segment_id: int
    start_m: float
    end_m: float


@dataclass(frozen=True, eq=False, slots=True)
class SegmentRuns(Sequence[SegmentCoverage]):
    """A cell's covered runs as read-only columns (a city's map holds 10^6-10^7 runs: 24 B
    each here, about 140 B as a SegmentCoverage object each); items are SegmentCoverage."""

    segment_id: NDArray[np.int64]
    start_m: NDArray[np.float64]
    end_m: NDArray[np.float64]

    @classmethod
    def from_columns(
        cls, segment_id: ArrayLike, start_m: ArrayLike, end_m: ArrayLike
    ) -> SegmentRuns:
        """The runs of equal-length columns (copied)."""
        columns = (
            np.array(segment_id, dtype=np.int64).reshape(-1),
            np.array(start_m, dtype=np.float64).reshape(-1),
            np.array(end_m, dtype=np.float64).reshape(-1),
        )
        if not len(columns[0]) == len(columns[1]) == len(columns[2]):
            raise RateMapError("segments: segment_id, start_m and end_m differ in length")
        return cls(*map(frozen, columns))

    @classmethod
    def of(cls, runs: Iterable[SegmentCoverage]) -> SegmentRuns:
        rows = [(r.segment_id, r.start_m, r.end_m) for r in runs]
        return cls.from_columns(*(np.array(rows, dtype=np.float64).reshape(-1, 3).T))

    def __len__(self) -> int:
        return len(self.segment_id)

    @overload
    def __getitem__(self, index: int) -> SegmentCoverage: ...
    @overload
    def __getitem__(self, index: slice) -> SegmentRuns: ...
    def __getitem__(self, index: int | slice) -> SegmentCoverage | SegmentRuns:
        if isinstance(index, slice):
            return SegmentRuns(self.segment_id[index], self.start_m[index], self.end_m[index])
        return SegmentCoverage(
            int(self.segment_id[index]), float(self.start_m[index]), float(self.end_m[index])
        )

    def __iter__(self) -> Iterator[SegmentCoverage]:
        columns = (self.segment_id.tolist(), self.start_m.tolist(), self.end_m.tolist())
        return (SegmentCoverage(*row) for row in zip(*columns))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SegmentRuns):
            return NotImplemented
        return all(
            np.array_equal(a, b)
            for a, b in (
                (self.segment_id, other.segment_id),
                (self.start_m, other.start_m),
                (self.end_m, other.end_m),
            )
        )

    def __hash__(self) -> int:
        return hash((self.segment_id.tobytes(), self.start_m.tobytes(), self.end_m.tobytes()))


@dataclass(frozen=True, eq=False, slots=True)
class IdSet(Set[int]):
    """A frozen set of RI or segment ids as one sorted, read-only int64 array (a city's map
    holds 10^6-10^7 of them: 8 B each here, about 65 B each in a frozenset)."""

    ids: NDArray[np.int64]

    @classmethod
    def of(cls, ids: Iterable[int] | ArrayLike) -> IdSet:
        """The set of ``ids`` (an IdSet, an array or any iterable of ints)."""
        if isinstance(ids, IdSet):
            return ids
        if not isinstance(ids, np.ndarray):
            ids = np.fromiter(ids, np.int64)
        return cls(frozen(np.unique(np.asarray(ids, dtype=np.int64).reshape(-1))))

    _from_iterable = of  # the set operations of Set build their results with it

    def __len__(self) -> int:
        return len(self.ids)

    def __contains__(self, item: object) -> bool:
        if not isinstance(item, int | np.integer):
            return False
        at = int(np.searchsorted(self.ids, item))
        return at < len(self.ids) and int(self.ids[at]) == item

    def __iter__(self) -> Iterator[int]:
        return iter(self.ids.tolist())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, IdSet):
            return np.array_equal(self.ids, other.ids)
        return Set.__eq__(self, other)

    def __hash__(self) -> int:
        return self._hash()  # equal to a frozenset's of the same ids, as equality is

    def __repr__(self) -> str:
        return f"IdSet({self.ids.tolist()})"


@dataclass(frozen=True, slots=True)  # slots: 10^5-10^6 of them per map
class CoreNode:
    """A node shared with a connected neighbour cell (``neighbour_cell_id``, its index in the
    CellMap): a common RI (``intersection_id``), or a point inside a segment (``segment_id``,
    ``offset_m``): the midpoint of a common overlap containing no RI, or where one cell's run
    ends and the other's begins (``coverage`` rule)."""

    neighbour_cell_id: int
    intersection_id: int | None
    segment_id: int | None
    offset_m: float | None
    xy_m: tuple[float, float]


@dataclass(frozen=True, slots=True)  # slots: 10^5-10^6 of them per map
class GammaCell:
    """A gamma-rate cell of BS ``bs_id`` (``cell_id``: its index in the CellMap; under the
    ``paper`` cell rule, one per BS and ``cell_id == bs_id``, the default): RIs inside, covered
    runs of segments (``SegmentRuns``, sorted by segment, then start), the edges of G_cell^m
    (``full_segments``; both ``IdSet``s, given as any ids) and the core nodes shared with
    connected cells. Empty (no segments) only under the ``paper`` rule, when the road at the
    BS itself is not covered."""

    bs_id: int
    bs_xy_m: tuple[float, float]
    gamma_mbps: float
    epsilon: float
    intersections: IdSet
    segments: SegmentRuns
    full_segments: IdSet
    core_nodes: tuple[CoreNode, ...]
    cell_id: int = -1

    def __post_init__(self) -> None:
        if not isinstance(self.segments, SegmentRuns):  # a sequence of SegmentCoverage
            object.__setattr__(self, "segments", SegmentRuns.of(self.segments))
        for name in ("intersections", "full_segments"):  # any ids: an IdSet of them
            object.__setattr__(self, name, IdSet.of(getattr(self, name)))
        if self.cell_id == -1:  # one cell per BS (the paper's rule)
            object.__setattr__(self, "cell_id", self.bs_id)

    @property
    def covered_length_m(self) -> float:
        return float((self.segments.end_m - self.segments.start_m).sum())

    @property
    def is_empty(self) -> bool:
        return not self.segments


@dataclass(frozen=True)
class CellMap:
    """All gamma-rate cells for one gamma (cells[i].cell_id == i; a BS may hold several cells or
    none, ``CellRule``)."""

    gamma_mbps: float
    epsilon: float
    cells: tuple[GammaCell, ...]
    revision: int
    esm_revision: int


def covered_length_agreement(network: RoadNetwork, a: CellMap, b: CellMap) -> float:
    """Jaccard index of the road length covered by any cell of `a` and of `b` (1 m resolution)."""

    def covered(cell_map: CellMap) -> NDArray[np.bool_]:
        marks = np.zeros(
            (network.n_segments, int(np.ceil(network.segment_length_m.max()))), dtype=bool
        )
        for cell in cell_map.cells:
            runs = cell.segments
            for s, a, b in zip(
                runs.segment_id.tolist(), runs.start_m.tolist(), runs.end_m.tolist()
            ):
                marks[s, int(a) : int(np.ceil(b))] = True
        return marks

    first, second = covered(a), covered(b)
    union = np.logical_or(first, second).sum()
    return float(np.logical_and(first, second).sum() / union) if union else 1.0


def check_gamma_epsilon(gamma_mbps: float, epsilon: float) -> None:
    if not (np.isfinite(gamma_mbps) and gamma_mbps > 0):
        raise RateMapError("gamma_mbps: must be finite and > 0")
    if not 0 < epsilon < 1:
        raise RateMapError("epsilon: must lie in (0, 1)")
