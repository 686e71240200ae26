"""The effective speed map (ESM, paper section II-A) from the cells' optimal speeds v*.

Rule, segment by segment: the speed AVs are told to drive is the smallest v* (Lemma 1) of the
cells covering any part of the segment (every cell the AV crosses on it must be able to control
it, and the slowest one bounds it); a segment no cell covers takes the v* of the BS nearest to
its midpoint (the BS that would control AVs there); always capped by the segment's speed limit.
Without any v*, a segment keeps its speed limit.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from ccav_core.cells.types import CellMap
from ccav_core.model.roadnet import RoadNetwork


def effective_speed_map(
    network: RoadNetwork, cell_map: CellMap, optimal_speed_by_bs_mps: Mapping[int, float]
) -> NDArray[np.float64]:
    """Speeds per segment id (m/s)."""
    speeds = np.full(network.n_segments, np.inf)
    known = {bs: v for bs, v in optimal_speed_by_bs_mps.items() if v > 0}
    for cell in cell_map.cells:
        if cell.bs_id in known:
            for cover in cell.segments:
                speeds[cover.segment_id] = min(speeds[cover.segment_id], known[cell.bs_id])
    uncovered = np.flatnonzero(np.isinf(speeds))
    if any(cell.bs_id in known for cell in cell_map.cells) and len(uncovered):
        positions = {cell.bs_id: cell.bs_xy_m for cell in cell_map.cells}
        bs_ids = np.array(sorted(b for b in known if b in positions))
        bs_xy = np.array([positions[int(b)] for b in bs_ids]).reshape(-1, 2)
        midpoints = network.point_at(uncovered, network.segment_length_m[uncovered] / 2)
        nearest = np.argmin(
            np.linalg.norm(midpoints[:, None, :] - bs_xy[None, :, :], axis=2), axis=1
        )
        speeds[uncovered] = [known[int(bs)] for bs in bs_ids[nearest]]
    return np.minimum(speeds, network.segment_speed_limit_mps)
