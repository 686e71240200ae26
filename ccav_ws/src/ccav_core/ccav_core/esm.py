"""The effective speed map (ESM, paper section II-A) from the cells' optimal speeds v*.

Rule, segment by segment: the speed AVs are told to drive is the smallest v* (Lemma 1) of the
cells covering any part of the segment (every cell the AV crosses on it must be able to control
it, and the slowest one bounds it), capped by the segment's speed limit; a segment no cell
covers keeps its speed limit (no BS controls AVs there).
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from .gamma_cells import CellMap
from .roadnet import RoadNetwork


def effective_speed_map(network: RoadNetwork, cell_map: CellMap,
                        optimal_speed_by_bs_mps: Mapping[int, float]) -> NDArray[np.float64]:
    """Speeds per segment id (m/s)."""
    speeds = np.full(network.n_segments, np.inf)
    for cell in cell_map.cells:
        v_star = optimal_speed_by_bs_mps.get(cell.bs_id)
        if v_star is None or not v_star > 0:
            continue
        for cover in cell.segments:
            speeds[cover.segment_id] = min(speeds[cover.segment_id], v_star)
    return np.minimum(speeds, network.segment_speed_limit_mps)
