"""Where the routing experiment's trial time goes: CPU time per ESM-point of each stage.

usage: ./ccav  (once, to set up) then
       CCAV_ROOT=$PWD . scripts/env.sh && python scripts/experiment_stages.py [--esms N]
              [--first T] [--scenario F]

The full size's 13 points are prepared once (``prepare``, as ``ccav experiment``); then, for
trials T..T+N-1 at every point, in one process: the whole trial (``run_trial``, once per trial,
divided over its points) and, separately, each stage of a point's cells and Two-Layer search
(the covered runs at the ESM, the cell membership, the rest of the cell table, the cell-layered
expansion, its transitions, the CC-drivable segments, the one-query search and scipy's Dijkstra
in it, Greedy s.t. CC's route on the trial's shared RoadGraph). A first pass
outside the clock loads the compiled kernels. Printed: ms per ESM-point of each stage and of
the whole trial (what is left: the cell-independent baselines' routes once per trial, the
snapshot, the traces and P_c), and the load average (CPU time is load-free only to first order).
"""

from __future__ import annotations

import argparse
import os
import time
from functools import partial

from ccav_core.experiments.routing_experiment import prepare
from ccav_core.experiments.trial_plan import DEFAULT_SEED, FULL, random_trial
from ccav_core.experiments.trial_run import run_trial
from ccav_core.routing.baselines import GREEDY_CC, RoadGraph
from ccav_core.routing.layered import csr_terminal_walk
from ccav_core.routing.run_cells import RunLayered


def point_stages(point, network, trial, road, clock) -> None:
    """One point's cells, Two-Layer search and Greedy s.t. CC route, stage by stage, each
    timed by ``clock``."""
    esm, n = trial.esm_speeds_mps, network.n_intersections
    runs = clock("covered runs at the ESM", lambda: point.runs(esm))
    clock("cell membership", lambda: point.builder.membership(runs))
    table = clock("cell table (with membership)", lambda: point.builder.cell_table(runs))
    layered = clock("cell-layered expansion", lambda: RunLayered.of(network, esm, table))
    clock("transitions", lambda: layered.transitions)
    clock("CC-drivable segments", lambda: layered.segment_cc_drivable)
    clock("Two-Layer search", lambda: layered.fastest_route(trial.start, trial.goal))
    csr, total = layered.search_csr, layered.n_nodes
    clock(
        "  of it scipy's Dijkstra",
        lambda: csr_terminal_walk(*csr, total, n, trial.start, trial.goal),
    )
    snapshot = point.snapshot(trial, road)
    clock("Greedy s.t. CC's route", lambda: point.route(snapshot, trial, GREEDY_CC.name))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--esms", type=int, default=8, help="trials measured")
    parser.add_argument("--first", type=int, default=0, help="first trial")
    parser.add_argument("--scenario", default=None, help="scenario YAML (default: Manhattan)")
    args = parser.parse_args()
    _, setup, _, _, _ = prepare(FULL, DEFAULT_SEED, 1, args.scenario)
    network, points = setup.network, setup.points
    trials = [
        random_trial(network, setup.speeds_mps, setup.seed, t)
        for t in range(args.first, args.first + args.esms)
    ]
    seconds: dict[str, float] = {}

    def clock(label, stage):
        start = time.process_time()
        result = stage()
        seconds[label] = seconds.get(label, 0.0) + time.process_time() - start
        return result

    for _ in range(2):  # the first pass loads the compiled kernels, outside the figures
        seconds.clear()
        for trial in trials:
            clock("whole trial (every stage and algorithm)", partial(run_trial, setup, trial.index))
            road = RoadGraph(network, trial.esm_speeds_mps)  # shared by the points, as a trial's
            for point in points:
                point_stages(point, network, trial, road, clock)
    load = os.getloadavg()
    print(
        f"{len(trials)} ESMs x {len(points)} points (trials {args.first}.."
        f"{args.first + len(trials) - 1}), CPU time of one process; load average"
        f" {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f}"
    )
    for label, total in seconds.items():
        print(f"  {label:42s} {1e3 * total / (len(trials) * len(points)):6.2f} ms per ESM-point")


if __name__ == "__main__":
    main()
