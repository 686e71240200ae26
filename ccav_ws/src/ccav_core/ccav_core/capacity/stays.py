"""Where and when a route keeps an AV under each BS: its *stays*.

An AV is under BS b while it drives road that b serves by the association rule
(``ccav_core.cctc.association``: the rule the cell controllers count their AVs with). Driving a
route from ``depart_s`` at the ESM speeds, each maximal stretch of consecutive road under one BS
is one stay [entry_s, exit_s): one visit, counted once in N (AVs in the cell) and once in the
entries per minute (what F_m limits). Road that no BS serves ends a stay.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.cctc.association import Association
from ccav_core.errors import CcavError
from ccav_core.model.roadnet import RoadNetwork

CONTIGUOUS_S = 1e-6  # stays of one BS this close in time are one visit
TIME_DECIMALS = 6  # stay times are kept to the microsecond: sums of piece times in another
# order (the search's) then meet a stay's end exactly, not 1e-14 s inside it


class UndrivableRoute(CcavError):
    """A route over a segment the ESM gives no speed."""


@dataclass(frozen=True)
class Stay:
    """One visit of an AV to the road BS ``bs_id`` serves, over [entry_s, exit_s)."""

    bs_id: int
    entry_s: float
    exit_s: float


def route_stays(
    association: Association,
    network: RoadNetwork,
    speeds_mps: NDArray[np.float64],
    segment_ids: Sequence[int],
    depart_s: float,
    start_offset_m: float = 0.0,
) -> tuple[Stay, ...]:
    """The stays of a route driven from ``start_offset_m`` on its first segment at ``depart_s``
    at ``speeds_mps`` (ESM speeds: the route's planned time profile)."""
    stays: list[Stay] = []
    t_s = depart_s
    for k, segment in enumerate(segment_ids):
        speed_mps = float(speeds_mps[segment])
        if not speed_mps > 0:
            raise UndrivableRoute(f"segment {segment} has ESM speed {speed_mps:g} m/s")
        length_m = float(network.segment_length_m[segment])
        origin_m = start_offset_m if k == 0 else 0.0
        for run_index in association.segment_run_indices(segment):
            run = association.runs[run_index]
            start_m, end_m = max(run.start_m, origin_m), min(run.end_m, length_m)
            if end_m <= start_m:
                continue
            entry_s = round(t_s + (start_m - origin_m) / speed_mps, TIME_DECIMALS)
            exit_s = round(t_s + (end_m - origin_m) / speed_mps, TIME_DECIMALS)
            if (
                stays
                and stays[-1].bs_id == run.bs_id
                and entry_s - stays[-1].exit_s <= CONTIGUOUS_S
            ):
                stays[-1] = Stay(run.bs_id, stays[-1].entry_s, exit_s)
            else:
                stays.append(Stay(run.bs_id, entry_s, exit_s))
        t_s += max(length_m - origin_m, 0.0) / speed_mps
    return tuple(stays)
