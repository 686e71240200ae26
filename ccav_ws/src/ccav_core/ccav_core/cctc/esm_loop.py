"""One turn of the graph's ESM loop in process: cells at the ESM -> each BS's v* -> the ESM.

The graph runs this loop across nodes (rate map: cells judged at the ESM's speeds; cell
controllers: Lemma 1's v* on the road each BS serves, on one channel; allocator: the ESM from
the v*). ``esm_proposal`` is the same composition of the core's functions, for tests and
benchmarks of the loop's dynamics (ccav_core.cctc.esm_damping).
"""

from __future__ import annotations

import contextlib

import numpy as np
from numpy.typing import NDArray

from ccav_core.cctc.association import serving_association
from ccav_core.cctc.cell_kpi import CctcParameters, InvalidCctcParameters, maximise_cell_flow
from ccav_core.cctc.esm import effective_speed_map
from ccav_core.cctc.traffic_geometry import cell_geometry, roads_through_cells
from ccav_core.cells.estimator import RateMapEstimator


def esm_proposal(
    estimator: RateMapEstimator,
    parameters: CctcParameters,
    gamma_mbps: float,
    epsilon: float,
    esm_speeds_mps: NDArray[np.float64],
) -> NDArray[np.float64]:
    """The ESM the allocator proposes once the cells are judged at ``esm_speeds_mps``."""
    network = estimator.network
    cells = estimator.cells(gamma_mbps, epsilon, esm_speeds_mps)
    association = serving_association(network, cells)
    roads = roads_through_cells(network, cells, association)
    optimal_speed_mps = {}
    for bs in range(len(estimator.bs_xy_m)):
        geometry = cell_geometry(network, cells, bs, parameters.lane_width_m, roads, association)
        if geometry is not None:
            with contextlib.suppress(InvalidCctcParameters):  # no operating point: no v*
                optimal_speed_mps[bs] = maximise_cell_flow(parameters, geometry, 1.0).speed_mps
    return effective_speed_map(network, cells, optimal_speed_mps)
