"""The fleet's trip plan: the same random start/goal pairs for every algorithm (a fair
comparison), drawn among the intersections inside the converged cells and inside the road
network's largest strongly connected component, within the scenario's demand regions."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ccav_core.cells.types import CellMap
from ccav_core.model.scenario import MIN_TRIP_RIS, Scenario
from ccav_core.model.scenario_errors import UnusableNetworkError

PlannedTrip = tuple[str, int, str, int, int]  # (av_id, trip_id, algorithm, start RI, goal RI)


def plan_trips(
    scenario: Scenario,
    cells: CellMap,
    trips_per_algorithm: int,
    algorithms: list[str],
    rng: np.random.Generator,
    log: Callable[[str], object],
) -> list[PlannedTrip]:
    """``trips_per_algorithm`` start/goal pairs, each driven by every algorithm: trips that start
    and end in coverage, and that the road network always joins (turn rules included).
    UnusableNetworkError when that component holds fewer than two RIs (no trip is possible), or
    when the demand regions leave no pair. ``log``: the line saying where the pairs are drawn."""
    network = scenario.network
    joined = set(network.largest_component.tolist())
    if len(joined) < MIN_TRIP_RIS:
        raise UnusableNetworkError(
            f"network: no trip is possible: its largest strongly connected component holds "
            f"{len(joined)} of {network.n_intersections} RIs"
        )
    log(
        f"trip pairs drawn inside the largest strongly connected component of the road "
        f"network: {len(joined)} of {network.n_intersections} RIs"
    )
    covered = sorted(joined & set().union(*(cell.intersections for cell in cells.cells)))
    if len(covered) < 2:
        covered = sorted(joined)
    starts, goals = covered, covered
    demand = scenario.demand
    for name, region in (
        ("origins", demand and demand.origins),
        ("goals", demand and demand.goals),
    ):
        if region is not None:
            inside = region.intersections(network, covered)
            if not inside:
                raise UnusableNetworkError(
                    f"demand.{name}: no covered RI of the largest strongly connected "
                    f"component within {region.radius_m:g} m of {list(region.center_m)}"
                )
            starts, goals = (inside, goals) if name == "origins" else (starts, inside)
    if len(set(starts) | set(goals)) < 2:
        raise UnusableNetworkError("demand: origins and goals hold a single RI")
    pairs = []
    while len(pairs) < trips_per_algorithm:
        if starts is goals:  # anywhere covered: one draw of both (the paper's trips)
            start, goal = (starts[int(i)] for i in rng.integers(0, len(starts), size=2))
        else:
            start = starts[int(rng.integers(0, len(starts)))]
            goal = goals[int(rng.integers(0, len(goals)))]
        if start != goal:
            pairs.append((start, goal))
    return [
        (f"{algorithm}_{i}", i, algorithm, start, goal)
        for i, (start, goal) in enumerate(pairs)
        for algorithm in algorithms
    ]
