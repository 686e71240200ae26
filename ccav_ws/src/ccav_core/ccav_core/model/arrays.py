"""Read-only numpy arrays and the checks the layers share."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.errors import CcavError


def frozen(array: NDArray) -> NDArray:
    """`array`, made read-only (in place)."""
    array.flags.writeable = False
    return array


def check_speeds(
    esm_speeds_mps: ArrayLike, n_segments: int, error: type[CcavError]
) -> NDArray[np.float64]:
    """ESM speeds as a read-only (n_segments,) copy; raises `error` unless finite and >= 0."""
    speed = np.array(esm_speeds_mps, dtype=np.float64)
    if speed.shape != (n_segments,) or not (np.isfinite(speed) & (speed >= 0)).all():
        raise error(f"esm_speeds_mps: must be {n_segments} finite speeds >= 0 (one per segment)")
    return frozen(speed)
