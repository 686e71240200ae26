"""Ground-truth cells from the radio model (the evaluation's reference)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.builder import CellBuilder
from ccav_core.cells.types import (
    CellMap,
    RateMapError,
    check_gamma_epsilon,
)
from ccav_core.model.arrays import check_speeds
from ccav_core.model.cell_rule import DEFAULT_CELL_RULE, CellRule
from ccav_core.model.radio import RadioModel
from ccav_core.model.roadnet import RoadNetwork


def model_covered_bins(
    layout: BinLayout,
    radio: RadioModel,
    esm_speeds_mps: ArrayLike,
    gamma_mbps: float,
    epsilon: float,
) -> NDArray[np.bool_]:
    """(n_bins, K): P(rate > gamma) >= 1 - epsilon at bin centres, at each segment's ESM speed."""
    check_gamma_epsilon(gamma_mbps, epsilon)
    speed = check_speeds(esm_speeds_mps, layout.network.n_segments, RateMapError)
    probability = radio.coverage_probability(
        np.arange(radio.n_bs)[None, :],
        layout.bin_center_xy_m[:, None, :],
        speed[layout.bin_segment][:, None],
        gamma_mbps,
    )
    return probability >= 1.0 - epsilon


def cells_from_model(
    network: RoadNetwork,
    radio: RadioModel,
    bs_xy_m: ArrayLike,
    esm_speeds_mps: ArrayLike,
    gamma_mbps: float,
    epsilon: float,
    bin_length_m: float = 10.0,
    revision: int = 0,
    esm_revision: int = 0,
    cell_rule: str | CellRule = DEFAULT_CELL_RULE,
    handover_tolerance_m: float = 0.0,
) -> CellMap:
    """Ground-truth cells from the radio model's coverage probability at bin centres, under
    ``cell_rule`` and ``handover_tolerance_m``."""
    same_bs = np.array_equal(np.asarray(bs_xy_m, dtype=np.float64), radio.bs_xy_m)
    if radio.network is not network or not same_bs:
        raise RateMapError("radio: must model the same network and BSs (bs_xy_m)")
    layout = BinLayout(network, bin_length_m)
    covered = model_covered_bins(layout, radio, esm_speeds_mps, gamma_mbps, epsilon)
    builder = CellBuilder(layout, bs_xy_m, cell_rule, handover_tolerance_m)
    return builder.build(covered, gamma_mbps, epsilon, revision, esm_revision)
