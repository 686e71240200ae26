"""Which BS serves each road point, for traffic control (paper, section IV) on overlapping cells.

The gamma-rate cells of different BSs overlap, and one BS may own several cells; traffic control
needs each covered road point under exactly one BS (its lanes L, road area C, v*, N and Lemma
2's road parts). **Association rule**: a road point is served by the BS nearest to it (Euclidean
distance from the point on the segment's centre line to the BS site) among the BSs whose cells
cover it; ties go to the lowest BS id; a point no cell covers is served by none. Cells are
grouped by ``cell.bs_id``, never by their index. The cell map carries whether P(rate > gamma) >=
1 - epsilon at a point, not the probability itself, so the nearest covering BS (the one with the
smallest path loss, under the radio model without shadowing) stands for the strongest one.

Resolution: the covered runs of all cells cut every segment into elementary intervals, each
further cut into pieces of at most ``resolution_m`` (default: the cells' 10 m bins); each piece
goes to the BS the rule picks at its midpoint, and adjacent pieces of one BS merge into a
``ServedRun``. Every consumer that attributes a road point or an AV to a BS (traffic geometry,
controllers, allocator, measured flows, SUMO admission) asks ``Association.bs_of``.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.cells.types import CellMap
from ccav_core.model.roadnet import RoadNetwork

DEFAULT_RESOLUTION_M = 10.0  # the cells' bin length (scenario bin_length_m default)


@dataclass(frozen=True)
class ServedRun:
    """The stretch [start_m, end_m] of segment ``segment_id`` that BS ``bs_id`` serves."""

    segment_id: int
    start_m: float
    end_m: float
    bs_id: int


@dataclass(frozen=True)
class Association:
    """Every served stretch of road, sorted by segment then start; no two overlap."""

    runs: tuple[ServedRun, ...]

    @cached_property
    def _by_segment(self) -> dict[int, tuple[list[float], list[int]]]:
        """Per segment: its runs' starts and their indices into ``runs``, in driving order."""
        grouped: dict[int, tuple[list[float], list[int]]] = {}
        for k, run in enumerate(self.runs):
            starts, indices = grouped.setdefault(run.segment_id, ([], []))
            starts.append(run.start_m)
            indices.append(k)
        return grouped

    @cached_property
    def run_bs_ids(self) -> NDArray[np.int64]:
        """The BS of each run, then -1 (index -1: no run)."""
        return np.array([r.bs_id for r in self.runs] + [-1], dtype=np.int64)

    @property
    def served_bs_ids(self) -> frozenset[int]:
        return frozenset(r.bs_id for r in self.runs)

    def segment_run_indices(self, segment_id: int) -> list[int]:
        """Indices into ``runs`` of the served stretches of one segment, in driving order."""
        return self._by_segment.get(int(segment_id), ([], []))[1]

    def bs_runs(self, bs_id: int) -> tuple[ServedRun, ...]:
        return tuple(r for r in self.runs if r.bs_id == bs_id)

    def run_index(self, segment_id: int, offset_m: float) -> int:
        """Index into ``runs`` of the stretch holding the point (-1: served by no BS; also for a
        segment id < 0 or a non-finite offset, e.g. inside a junction). A point where two runs
        meet belongs to the later one."""
        starts, indices = self._by_segment.get(int(segment_id), ([], []))
        k = bisect.bisect_right(starts, offset_m) - 1
        return indices[k] if k >= 0 and offset_m <= self.runs[indices[k]].end_m else -1

    def bs_of(self, segment_id: int, offset_m: float) -> int:
        """The BS serving the point under the association rule (-1: none)."""
        return int(self.run_bs_ids[self.run_index(segment_id, offset_m)])

    def run_indices(self, segment_ids: ArrayLike, offsets_m: ArrayLike) -> NDArray[np.int64]:
        """``run_index`` of many points."""
        return np.fromiter(
            map(self.run_index, np.asarray(segment_ids).tolist(), np.asarray(offsets_m).tolist()),
            dtype=np.int64,
            count=np.size(segment_ids),
        )


def serving_association(
    network: RoadNetwork, cell_map: CellMap, resolution_m: float = DEFAULT_RESOLUTION_M
) -> Association:
    """Each covered road point to one BS by the association rule (module docstring)."""
    if not (np.isfinite(resolution_m) and resolution_m > 0):
        raise ValueError("resolution_m: must be finite and > 0")
    bs_xy: dict[int, tuple[float, float]] = {}
    covers: dict[int, list[tuple[float, float, int]]] = {}
    for cell in cell_map.cells:
        bs_xy.setdefault(cell.bs_id, cell.bs_xy_m)
        for c in cell.segments:
            if c.end_m > c.start_m:
                covers.setdefault(c.segment_id, []).append((c.start_m, c.end_m, cell.bs_id))
    if not covers:
        return Association(())
    bs_ids = sorted(bs_xy)  # argmin below takes the first of equals: the lowest BS id
    column = {bs: k for k, bs in enumerate(bs_ids)}
    piece_segment, piece_start, piece_end, covering = [], [], [], []
    for segment in sorted(covers):
        runs = covers[segment]
        cuts = np.unique([x for start, end, _bs in runs for x in (start, end)])
        for a, b in zip(cuts[:-1], cuts[1:]):
            pieces = np.linspace(a, b, int(np.ceil((b - a) / resolution_m)) + 1)
            mask = np.zeros(len(bs_ids), dtype=bool)
            for start, end, bs in runs:
                if start <= a and b <= end:
                    mask[column[bs]] = True
            if mask.any():
                count = len(pieces) - 1
                piece_segment += [segment] * count
                piece_start += pieces[:-1].tolist()
                piece_end += pieces[1:].tolist()
                covering += [mask] * count
    segments = np.array(piece_segment, dtype=np.int64)
    starts, ends = np.array(piece_start), np.array(piece_end)
    midpoints = network.point_at(segments, (starts + ends) / 2)
    sites = np.array([bs_xy[bs] for bs in bs_ids], dtype=np.float64)
    distance_m = np.linalg.norm(midpoints[:, None, :] - sites[None, :, :], axis=2)
    nearest = np.argmin(np.where(np.array(covering), distance_m, np.inf), axis=1)
    served: list[ServedRun] = []
    for segment, start, end, k in zip(segments.tolist(), starts, ends, nearest.tolist()):
        bs = bs_ids[k]
        last = served[-1] if served else None
        if last and (last.segment_id, last.bs_id) == (segment, bs) and last.end_m == start:
            served[-1] = ServedRun(segment, last.start_m, float(end), bs)
        else:
            served.append(ServedRun(segment, float(start), float(end), bs))
    return Association(tuple(served))
