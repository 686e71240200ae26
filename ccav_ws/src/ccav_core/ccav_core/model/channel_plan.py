"""Channel plans: which frequency channel each BS transmits on (co-channel interference).

Paper: CCTC gives cells frequency channels (Lemma 2, section IV-B: "adjacent cells often use
different frequencies to avoid inter-cell interference"; in Lemma 2's area no two cells share a
channel), and cells on different channels do not interfere. The radio model
(``model.radio.RadioModel``, ``channels``) therefore counts as interference only the BSs on the
serving BS's channel. A plan is one integer channel id per BS; ids need not be contiguous.

Reuse k on the BS lattice (``bs_placement.lattice_positions``: cols x rows, row-major, a partial last
row spread evenly): BS (c, r) takes channel (c + s r) mod k, the shift s in [0, k) being the one
whose co-channel BSs are farthest apart (largest minimum distance between two BSs on one channel
of the actual lattice positions; smallest s on ties). Reuse 1 puts every BS on channel 0, the
interference of every other BS (the model before channel plans). With fewer BSs than k, every BS
has its own channel.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.errors import CcavError


class ChannelPlanError(CcavError):
    """A channel plan that cannot be used (wrong length, non-integer or negative ids, bad reuse)."""


def validate_channels(channels: ArrayLike, n_bs: int) -> NDArray[np.int64]:
    """``channels`` as a read-only int64 array of ``n_bs`` ids >= 0, else ChannelPlanError."""
    raw = np.asarray(channels)
    if raw.dtype == np.bool_ or not (
        np.issubdtype(raw.dtype, np.integer)
        or (np.issubdtype(raw.dtype, np.floating) and np.isfinite(raw).all())
    ):
        raise ChannelPlanError("channels: must be integer channel ids, one per BS")
    plan = raw.astype(np.int64)
    if raw.shape != (n_bs,) or (plan != raw).any():
        raise ChannelPlanError(f"channels: must be {n_bs} integer channel ids (one per BS)")
    if (plan < 0).any():
        raise ChannelPlanError("channels: ids must be >= 0")
    plan.flags.writeable = False
    return plan


def lattice_reuse_pattern(
    col: ArrayLike, row: ArrayLike, xy_m: ArrayLike, reuse: int
) -> NDArray[np.int64]:
    """Channel ids (col + s row) mod ``reuse`` of lattice BSs at column ``col``, row ``row`` and
    position ``xy_m`` (n, 2), with the shift s in [0, reuse) that keeps co-channel BSs farthest
    apart (smallest s on ties)."""
    if isinstance(reuse, bool) or not isinstance(reuse, (int, np.integer)) or reuse < 1:
        raise ChannelPlanError(f"channel_reuse: must be an integer >= 1, got {reuse!r}")
    col_, row_ = np.asarray(col, dtype=np.int64), np.asarray(row, dtype=np.int64)
    points = np.asarray(xy_m, dtype=np.float64)
    distance = np.hypot(*(points[:, None, :] - points[None, :, :]).transpose(2, 0, 1))
    np.fill_diagonal(distance, np.inf)
    best, best_spacing = col_ % reuse, -1.0
    for shift in range(int(reuse)):
        plan = (col_ + shift * row_) % reuse
        spacing = float(np.where(plan[:, None] == plan[None, :], distance, np.inf).min())
        if spacing > best_spacing:
            best, best_spacing = plan, spacing
    best.flags.writeable = False
    return best
