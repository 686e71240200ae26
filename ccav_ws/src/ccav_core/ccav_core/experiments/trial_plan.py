"""The routing experiment's plan: its sizes (``ExperimentConfig``: FULL, QUICK), the algorithms
compared, the random trials and the BS deployments of the BS-count sweep.

Every trial draws a random ESM (each RS's speed uniform from the scenario's speed classes, the
paper's {10, 20, 30} m/s) and one random start/goal query (two distinct RIs). Trial t uses
``trial_seed(seed, t)`` for its ESM (``EsmSpec.speeds``), its query
(``default_rng((trial seed, 2))``) and the greedy baselines, so results do not depend on how
trials are spread over the workers. The BS-count sweep's deployments are lattices snapped to
RIs (``deployments``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ccav_core.model.bs_placement import lattice_positions
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.model.scenario import EsmSpec, Scenario
from ccav_core.routing.registry import PAPER_COMPARISON

ALGORITHMS = PAPER_COMPARISON  # the four methods of section III-B
DEFAULT_SEED = 2020


@dataclass(frozen=True)
class ExperimentConfig:
    """Sizes of the experiment (the seed and scenario are separate)."""

    trials: int
    sweep_trials: int  # the first trials, also evaluated at every sweep point
    gamma_mbps: float
    gamma_sweep_mbps: tuple[float, ...]
    bs_counts: tuple[int, ...]


FULL = ExperimentConfig(
    trials=10_000,
    sweep_trials=10_000,
    gamma_mbps=55.0,
    gamma_sweep_mbps=(30.0, 40.0, 50.0, 55.0, 60.0, 70.0, 80.0),
    bs_counts=tuple(range(9, 34, 4)),
)
QUICK = ExperimentConfig(
    trials=200,
    sweep_trials=100,
    gamma_mbps=55.0,
    gamma_sweep_mbps=(30.0, 40.0, 55.0, 70.0, 80.0),
    bs_counts=(9, 21, 33),
)


@dataclass(frozen=True)
class Trial:
    """One random ESM and query."""

    index: int
    seed: int
    esm_speeds_mps: NDArray[np.float64]
    start: int
    goal: int


def trial_seed(seed: int, trial: int) -> int:
    """The seed of trial ``trial``, from the master seed alone."""
    return int(np.random.SeedSequence((seed, trial)).generate_state(1)[0])


def random_trial(network: RoadNetwork, speeds_mps: Sequence[float], seed: int, trial: int) -> Trial:
    """Trial ``trial``: each RS's ESM speed uniform from ``speeds_mps``, two distinct random RIs
    of the network's largest strongly connected component (every RI on the grid), so that the
    road network always joins them."""
    own = trial_seed(seed, trial)
    esm = EsmSpec("random", tuple(speeds_mps)).speeds(network, seed=own)
    candidates = network.largest_component
    start, goal = candidates[
        np.random.default_rng((own, 2)).choice(len(candidates), 2, replace=False)
    ]
    return Trial(trial, own, esm, int(start), int(goal))


def deployments(
    scenario: Scenario, bs_counts: Sequence[int]
) -> tuple[list[NDArray[np.float64]], dict[int, int]]:
    """BS deployments: the scenario's first, then ``count`` BSs on a lattice snapped to RIs for
    each count (the scenario's own when equal); and the deployment index of each count."""
    network = scenario.network
    found, index = [scenario.bs_xy_m], {}
    for count in bs_counts:
        xy = network.intersection_xy_m[
            network.nearest_intersection(lattice_positions(count, network.bounding_box_m()))
        ]
        same = [i for i, other in enumerate(found) if np.array_equal(other, xy)]
        if not same:
            found.append(xy)
        index[count] = same[0] if same else len(found) - 1
    return found, index


def deployment_counts(bs_index: dict[int, int], n_deployments: int) -> tuple[int, ...]:
    """BS count of each deployment's lattice (0 for the scenario's own, deployment 0)."""
    counts = [0] * n_deployments
    for count, deployment in bs_index.items():
        if deployment:
            counts[deployment] = count
    return tuple(counts)
