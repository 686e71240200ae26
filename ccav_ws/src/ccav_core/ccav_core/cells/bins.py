"""Bins of the road segments, the unit of coverage and of the estimator's counters.

Road segments are cut into bins of at most ``bin_length_m`` (equal bins per segment; the two
directions of a two-way road are separate segments with their own bins).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.cells.types import (
    RateMapError,
)
from ccav_core.model.arrays import frozen
from ccav_core.model.roadnet import RoadNetwork


@dataclass(frozen=True, eq=False)
class BinLayout:
    """Bins of every segment: segment i holds bins ``segment_bin_offsets[i]`` to
    ``segment_bin_offsets[i + 1] - 1``, ceil(length / bin_length_m) equal bins (read-only
    arrays, computed on first use)."""

    network: RoadNetwork
    bin_length_m: float

    def __post_init__(self) -> None:
        if not (np.isfinite(self.bin_length_m) and self.bin_length_m > 0):
            raise RateMapError("bin_length_m: must be > 0")

    @cached_property
    def segment_bin_offsets(self) -> NDArray[np.int64]:
        counts = np.maximum(1, np.ceil(self.network.segment_length_m / self.bin_length_m - 1e-9))
        return frozen(np.concatenate([[0], np.cumsum(counts)]).astype(np.int64))

    @property
    def n_bins(self) -> int:
        return int(self.segment_bin_offsets[-1])

    @cached_property
    def bin_segment(self) -> NDArray[np.int64]:
        return frozen(
            np.repeat(np.arange(self.network.n_segments), np.diff(self.segment_bin_offsets))
        )

    @cached_property
    def _bin_size_m(self) -> NDArray[np.float64]:
        return self.network.segment_length_m / np.diff(self.segment_bin_offsets)

    @cached_property
    def _local_index(self) -> NDArray[np.int64]:
        return np.arange(self.n_bins) - self.segment_bin_offsets[self.bin_segment]

    @cached_property
    def bin_start_m(self) -> NDArray[np.float64]:
        return frozen(self._local_index * self._bin_size_m[self.bin_segment])

    @cached_property
    def bin_end_m(self) -> NDArray[np.float64]:
        """Exactly the next bin's start within a segment, and exactly the segment's length at its
        last bin (so a whole segment's run ends at its length, whatever the rounding)."""
        end = (self._local_index + 1) * self._bin_size_m[self.bin_segment]
        last = self.segment_bin_offsets[1:] - 1
        end[last] = self.network.segment_length_m
        return frozen(end)

    @cached_property
    def bin_center_xy_m(self) -> NDArray[np.float64]:
        return frozen(
            self.network.point_at(self.bin_segment, 0.5 * (self.bin_start_m + self.bin_end_m))
        )

    def bin_index(self, segment_id: ArrayLike, offset_m: ArrayLike) -> NDArray[np.int64]:
        """Bin holding each (segment, offset) (offsets clipped to the segment): the bin whose
        [bin_start_m, bin_end_m) holds the offset, exactly by those arrays, so a bin's own start
        maps to it (offset / size alone can round 13 * size / size to 12.999..., the bin before)."""
        segment = np.asarray(segment_id, dtype=np.int64)
        offset = np.asarray(offset_m, dtype=np.float64)
        first = self.segment_bin_offsets[segment]
        count = self.segment_bin_offsets[segment + 1] - first
        size = self._bin_size_m[segment]
        local = np.clip(np.floor(offset / size), 0, count - 1).astype(np.int64)
        # The division errs by at most one bin near a boundary: compare with the bins' starts.
        local -= (local > 0) & (offset < local * size)
        local += (local < count - 1) & (offset >= (local + 1) * size)
        return first + local

    @cached_property
    def adjacency(self) -> dict[str, NDArray[np.int64]]:
        """Candidate edges of the bin graph (RI r is node n_bins + r): ``bin_pairs`` (E, 2) of
        consecutive bins, ``bin_ri`` (2m, 2) of segment end bins and their RIs."""
        offsets, net = self.segment_bin_offsets, self.network
        last = offsets[1:] - 1
        left = np.delete(np.arange(self.n_bins), last)
        bin_ri = np.concatenate(
            [
                np.column_stack([offsets[:-1], self.n_bins + net.segment_from]),
                np.column_stack([last, self.n_bins + net.segment_to]),
            ]
        )
        return {"bin_pairs": frozen(np.column_stack([left, left + 1])), "bin_ri": frozen(bin_ri)}
