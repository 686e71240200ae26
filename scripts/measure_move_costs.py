"""How tight Shortest Time's lower bound (``routing.move_cost``) is and what its exact search
(``routing.driven_search``) costs.

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/measure_move_costs.py [--trials N]
       [--experiment] [--pairs N]

Per network (Manhattan, the city, and SUMO's DRT and bs3d when the SUMO package holds them), on
the experiment's random ESMs (``trial_plan.random_trial``, the scenario's speed classes):

- on N trials (random start/goal): how often the least planned time (the lower bound) is the
  driven time of its route, the complete routes the search timed (p50 / max), the searches cut short,
  the search's CPU time per query (p50, the move-pair graph built beforehand; CPU time, as a
  query preempted on a loaded machine takes several times its CPU time in wall time) as a
  ratio to the cruise-time Dijkstra's (``baselines.cruise_route``) in the same run, and how often
  Shortest Time's route is faster as driven than the route least in cruise time (the paper's
  Shortest Time), with the mean gain;
- with --experiment, on the quick experiment's 200 trials (main point): the trials where some
  algorithm's route is faster as driven than Shortest Time's, with the cruise-time route
  (before) and Shortest Time's route (after);
- with --pairs N, through the router's facade on each scenario's ESM and model cells: the
  pairs where some algorithm's route is faster as driven than Shortest Time's.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import pathlib
import time

import numpy as np

from ccav_core.experiments.routing_experiment import DEFAULT_SEED, prepare
from ccav_core.experiments.trial_plan import ALGORITHMS, QUICK, random_trial
from ccav_core.experiments.trial_run import run_trial
from ccav_core.model.scenario import load_scenario, load_scenario_text
from ccav_core.offline import model_snapshot
from ccav_core.routing.baselines import RoadGraph, cruise_route, shortest_time_route
from ccav_core.routing.driven_search import fastest_driven_route
from ccav_core.routing.facade import RouteStatus, route
from ccav_core.routing.move_cost import driven_duration_s, move_pair_graph, planned_duration_s
from ccav_core.routing.registry import ALGORITHMS as REGISTRY


def networks() -> list[tuple[str, object]]:
    loaded = [("manhattan", load_scenario("manhattan")), ("city", load_scenario("city"))]
    try:
        import sumo
    except ImportError:
        return loaded
    for name, relative in (
        ("DRT", "tools/game/DRT/osm.net.xml"),
        ("bs3d", "tools/game/bs3d/bs.net.xml"),
    ):
        path = pathlib.Path(sumo.SUMO_HOME) / relative
        if path.is_file():
            text = f"network: {{kind: sumo, path: '{path}'}}\nbase_stations: {{count: 9}}\nesm: {{kind: random}}\n"
            loaded.append((name, load_scenario_text(text)))
    return loaded


def road_nets(trials: int) -> None:
    for name, scenario in networks():
        network, classes = scenario.network, scenario.speed_classes_mps
        exact = faster = cut = 0
        timed, search_s, cruise_search_s, gain_s = [], [], [], []
        for t in range(trials):
            trial = random_trial(network, classes, 0, t)
            esm = trial.esm_speeds_mps
            road = RoadGraph(network, esm)
            assert road.move_pairs.lists  # built once per ESM by the router: not in the query time
            began = time.process_time()
            answer = shortest_time_route(road, trial.start, trial.goal)
            search_s.append(time.process_time() - began)
            if answer.path is None:
                continue
            assert road.fastest  # the cruise-time graph, likewise built beforehand
            began = time.process_time()
            cruise = cruise_route(road, trial.start, trial.goal)
            cruise_search_s.append(time.process_time() - began)
            timed.append(answer.top_layer_paths)
            cut += answer.truncated
            driven_s = driven_duration_s(network, answer.path.segment_ids, esm)
            exact += answer.top_layer_paths == 1 and math.isclose(
                planned_duration_s(network, answer.path.segment_ids, esm), driven_s, rel_tol=1e-12
            )
            before_s = driven_duration_s(network, cruise, esm)
            faster += driven_s < before_s - 1e-6
            gain_s.append(before_s - driven_s)
        print(
            f"{name:9s} {network.n_segments:5d} segments: bound exact on the first route "
            f"{exact}/{len(timed)} | routes timed p50 {np.median(timed):.0f}, max "
            f"{max(timed)}, cut short {cut} | search CPU p50 {1e3 * np.median(search_s):.2f} ms, "
            f"{np.median(search_s) / np.median(cruise_search_s):.1f}x the cruise-time "
            f"Dijkstra's | "
            f"faster as driven than the cruise-time route on {faster}/{len(timed)}, mean "
            f"{np.mean(gain_s):.2f} s"
        )


def experiment_trials() -> None:
    """The quick experiment's main point: trials where some algorithm's route is faster as
    driven than Shortest Time's, with Shortest Time's cruise-time route (before) and its route
    now (after)."""
    config = dataclasses.replace(QUICK, sweep_trials=0, gamma_sweep_mbps=(), bs_counts=(9,))
    _, setup, *_ = prepare(config, DEFAULT_SEED, 1, None)
    st = ALGORITHMS.index("shortest_time")
    before = after = 0
    for index in range(config.trials):
        outcome = run_trial(setup, index)
        trial = random_trial(setup.network, setup.speeds_mps, setup.seed, index)
        road = RoadGraph(setup.network, trial.esm_speeds_mps)
        cruise = cruise_route(road, trial.start, trial.goal)
        cruise_s = driven_duration_s(setup.network, cruise, trial.esm_speeds_mps)
        others = np.delete(np.where(outcome.found[0], outcome.duration_s[0], np.inf), st)
        before += bool((others < cruise_s - 1e-9).any())
        after += bool((others < outcome.duration_s[0, st] - 1e-9).any())
    print(
        f"quick experiment ({config.trials} trials, main point): some algorithm faster as driven "
        f"than Shortest Time on {before} trials before, {after} after"
    )


def routed_pairs(pairs: int) -> None:
    """Through the router's facade, on each network's scenario ESM and model cells: the pairs
    (random start/goal) where some algorithm's route is faster as driven than Shortest Time's;
    and where Two-Layer's route (the fastest fully covered route in cruise time) is slower as
    driven than the fastest fully covered route as driven (``driven_search`` on the segments
    Two-Layer can drive whole, ``LayeredCells.segment_cc_drivable``: under the coverage cell
    rule exactly the fully covered ones)."""
    for name, scenario in networks():
        snapshot = model_snapshot(scenario, [scenario.gamma_mbps])
        network, esm = scenario.network, snapshot.esm_speeds_mps
        covered = snapshot.maps[0].layered.segment_cc_drivable
        covered_graph = move_pair_graph(network, np.where(covered, esm, 0.0))
        rng = np.random.default_rng(5)
        routed = beaten = covered_routes = cc_slower = 0
        lead_s = cc_lead_s = 0.0
        for start, goal in rng.integers(0, network.n_intersections, (pairs, 2)).tolist():
            answers = [
                route(snapshot, start, goal, scenario.gamma_mbps, a, seed=1) for a in REGISTRY
            ]
            driven_s = {
                a.algorithm: driven_duration_s(network, a.segment_ids, esm)
                for a in answers
                if a.status is RouteStatus.OK
            }
            if start != goal and "two_layer" in driven_s:
                first = [s for s in snapshot.road.options(start).tolist() if covered[s]]
                fastest = fastest_driven_route(covered_graph, first, goal).segment_ids
                cc_lead = driven_s["two_layer"] - driven_duration_s(network, fastest, esm)
                covered_routes += 1
                cc_slower += cc_lead > 1e-9
                cc_lead_s = max(cc_lead_s, cc_lead)
            if start == goal or "shortest_time" not in driven_s:
                continue
            routed += 1
            lead = driven_s["shortest_time"] - min(driven_s.values())
            beaten += lead > 1e-9
            lead_s = max(lead_s, lead)
        print(
            f"{name:9s} {routed} routed pairs: some algorithm faster as driven than Shortest "
            f"Time on {beaten} (by at most {lead_s:.2f} s); Two-Layer's route slower as "
            f"driven than the fastest fully covered route as driven on {cc_slower} of "
            f"{covered_routes} (by at most {cc_lead_s:.2f} s)"
        )


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--trials", type=int, default=200)
    parser.add_argument("--experiment", action="store_true", help="also the quick experiment")
    parser.add_argument("--pairs", type=int, default=0, help="also N routed pairs per network")
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f}; {args.trials} random ESMs per network")
    road_nets(args.trials)
    if args.experiment:
        experiment_trials()
    if args.pairs:
        routed_pairs(args.pairs)
    print(f"load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
