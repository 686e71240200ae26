"""A route as driven on G_road: RIs and RSs in order, trip duration and length (paper, section
III: trip duration = sum of RS length / ESM effective speed)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.model.roadnet import RoadNetwork


@dataclass(frozen=True)
class RoadPath:
    """RIs passed (start first, goal last), RSs traversed (once per traversal, also when a
    traversal is split between cells), trip duration and length, cells crossed (CC routes)."""

    intersection_ids: tuple[int, ...]
    segment_ids: tuple[int, ...]
    trip_duration_s: float
    length_m: float
    cell_sequence: tuple[int, ...] = ()


def road_path_from_segments(
    network: RoadNetwork, esm_speeds_mps: NDArray[np.float64], start: int, segment_ids: list[int]
) -> RoadPath:
    """The RoadPath driving the whole RSs ``segment_ids`` in order from RI ``start`` (a U-turn
    is just the reverse RS)."""
    seg = np.asarray(segment_ids, dtype=np.int64)
    length = network.segment_length_m[seg]
    return RoadPath(
        intersection_ids=(int(start), *network.segment_to[seg].tolist()),
        segment_ids=tuple(seg.tolist()),
        trip_duration_s=float(np.sum(length / esm_speeds_mps[seg])),
        length_m=float(np.sum(length)),
    )
