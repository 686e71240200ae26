"""A scenario's demand (``demand``, optional): the trips ``ccav demo`` drives on it.

``algorithms``, ``trips_per_algorithm`` and ``max_concurrent_trips`` are the fleet's parameters
of the same names (an explicit fleet parameter, e.g. ``--trips``, wins); ``origins`` and
``goals`` (each ``{center_m: [x, y], radius_m: r}``) restrict where trips start and end: the
fleet draws starts among the covered RIs within ``origins`` of its centre, goals within
``goals``. A demand concentrated this way loads the cells between the two regions (the
``rush`` scenario: capacity-aware vs capacity-blind routing near capacity).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ccav_core.model.roadnet import RoadNetwork


@dataclass(frozen=True)
class Region:
    """A disc of the map: its centre and radius (metres)."""

    center_m: tuple[float, float]
    radius_m: float

    def intersections(self, network: RoadNetwork, candidates: Sequence[int]) -> list[int]:
        """The candidate RIs inside the disc, in their order."""
        ids = np.asarray(candidates, dtype=np.int64)
        if not len(ids):
            return []
        distance_m = np.hypot(*(network.intersection_xy_m[ids] - np.asarray(self.center_m)).T)
        return ids[distance_m <= self.radius_m].tolist()


@dataclass(frozen=True)
class Demand:
    algorithms: tuple[str, ...] | None = None
    trips_per_algorithm: int | None = None
    max_concurrent_trips: int | None = None
    origins: Region | None = None
    goals: Region | None = None

    def fleet_parameters(self) -> dict:
        """The fleet parameters it sets."""
        values = {
            "algorithms": list(self.algorithms) if self.algorithms else None,
            "trips_per_algorithm": self.trips_per_algorithm,
            "max_concurrent_trips": self.max_concurrent_trips,
        }
        return {name: value for name, value in values.items() if value is not None}
