"""Cells drawn by hand on a small Manhattan grid, for the traffic-control tests."""

from ccav_core.cells.types import GammaCell, SegmentCoverage
from ccav_core.model.roadnet import RoadNetwork, manhattan_grid


def small_grid() -> RoadNetwork:
    """Two avenues by four streets, 250 m blocks."""
    return manhattan_grid(avenues=2, streets=4, block_length_m=250.0, block_width_m=100.0)


def cell(bs_id: int, bs_xy_m, covers) -> GammaCell:
    """BS ``bs_id``'s 55 Mbit/s cell covering ``covers``: (segment, from m, to m) runs."""
    return GammaCell(
        bs_id=bs_id,
        bs_xy_m=tuple(bs_xy_m),
        gamma_mbps=55.0,
        epsilon=0.05,
        intersections=frozenset(),
        segments=tuple(SegmentCoverage(s, a, b) for s, a, b in sorted(covers)),
        full_segments=frozenset(),
        core_nodes=(),
    )
