"""SUMO co-simulation speed: real-time factor (simulated s per wall s) with AVs plus background.

On a scenario (default: Manhattan), starts ccav_core.sim.sumo_cosim.SumoFleet with SUMO
background traffic, sends --avs AVs at once on seeded random shortest-time routes (ESM speeds)
and steps it --duration simulated seconds, reports and P_c included (what the SUMO fleet node
does per tick, without ROS). The same-run baseline is the same SUMO run without AVs (background
only); prints both real-time factors, their ratio, and the vehicles on the road. Run after
`export CCAV_ROOT=$PWD && . scripts/env.sh`:

    python scripts/bench_sumo.py [--scenario manhattan] [--avs 100] [--duration 300]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra

from ccav_core.model.scenario import load_scenario
from ccav_core.sim.sumo_cosim import SumoFleet
from ccav_core.sim.sumo_settings import SumoSettings


def random_routes(scenario, count: int, seed: int) -> list[list[int]]:
    """Shortest-time routes (at the ESM) between random distinct RIs of the largest component."""
    network = scenario.network
    time_s = network.segment_length_m / scenario.esm_speeds_mps
    n = network.n_intersections
    graph = csr_array((time_s, (network.segment_from, network.segment_to)), shape=(n, n))
    segment_of = {
        (int(a), int(b)): i
        for i, (a, b) in enumerate(zip(network.segment_from, network.segment_to))
    }
    rng = np.random.default_rng(seed)
    joined = network.largest_component
    routes = []
    while len(routes) < count:
        start, goal = (int(v) for v in rng.choice(joined, size=2, replace=False))
        _distance, predecessors = dijkstra(graph, indices=start, return_predecessors=True)
        path, node = [], goal
        while node != start and node >= 0:
            path.append(segment_of[(int(predecessors[node]), node)])
            node = int(predecessors[node])
        if node == start and path:
            routes.append(path[::-1])
    return routes


def run(
    scenario, routes, settings: SumoSettings, duration_s: float, seed: int
) -> tuple[float, int, int]:
    """Wall seconds for `duration_s` simulated seconds (warm-up excluded), vehicles at the end,
    trips finished."""
    fleet = SumoFleet(
        scenario.network,
        scenario.network_file,
        scenario.radio_model(),
        scenario.gamma_mbps,
        scenario.epsilon,
        seed,
        settings,
    )
    t_s = 0.0
    try:
        fleet.step(t_s)  # starts SUMO and runs the warm-up
        for k, route in enumerate(routes):
            fleet.start_trip(
                f"av_{k}", k, "shortest_time", 0, 0, 0.0, route, scenario.esm_speeds_mps, t_s
            )
        finished, started = 0, time.perf_counter()
        while t_s < duration_s:
            t_s += settings.step_length_s
            finished += len(fleet.step(t_s).finished)
        wall_s = time.perf_counter() - started
        return wall_s, fleet.vehicle_count(), finished
    finally:
        fleet.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="manhattan")
    parser.add_argument("--avs", type=int, default=100)
    parser.add_argument("--duration", type=float, default=300.0, help="simulated s")
    parser.add_argument("--background-period", type=float, default=SumoSettings.background_period_s)
    parser.add_argument("--seed", type=int, default=7)
    arguments = parser.parse_args()
    scenario = load_scenario(arguments.scenario)
    settings = SumoSettings(
        background_period_s=arguments.background_period,
        work_dir=Path(tempfile.gettempdir(), "ccav_sumo"),
    )
    routes = random_routes(scenario, arguments.avs, arguments.seed)
    baseline_s, baseline_vehicles, _ = run(
        scenario, [], settings, arguments.duration, arguments.seed
    )
    wall_s, vehicles, finished = run(scenario, routes, settings, arguments.duration, arguments.seed)
    baseline_rtf, rtf = arguments.duration / baseline_s, arguments.duration / wall_s
    print(
        f"{scenario.name}: {arguments.duration:g} simulated s, background one trip per "
        f"{arguments.background_period:g} s, warm-up {settings.warmup_s:g} s"
    )
    print(
        f"background only: {baseline_rtf:.1f} x real time ({baseline_vehicles} vehicles at the end)"
    )
    print(
        f"{arguments.avs} AVs + background: {rtf:.1f} x real time ({vehicles} vehicles at the end, "
        f"{finished} AV trips finished); ratio to the baseline {rtf / baseline_rtf:.2f}"
    )


if __name__ == "__main__":
    main()
