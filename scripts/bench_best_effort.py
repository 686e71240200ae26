"""An answer when full coverage is impossible: per network (the Manhattan grid,
the packaged city, SUMO's DRT and bs3d with the recipe of docs/networks.md, ``bench_coverage.scenarios``)
at 55 and 70 Mbit/s on the radio model's cells, over start/goal pairs (RIs, seed 1, up to 20
starts x every goal):

- NO_ROUTE pairs of the two-layer router, and how many of them get a best-effort route
  (``best_effort=True``; UNREACHABLE pairs are not counted);
- those routes' median uncovered time and share of the trip outside the cells, and their median
  duration against Shortest Time's;
- the median number of Pareto routes returned (k = 16) and the median planning time of both;
- the whole front of each (``pareto_front``): its mean and largest size, and the share of its
  points off the convex hull (in a non-convex dent: no weighted sum finds them).

    . scripts/env.sh && .venv/bin/python scripts/bench_best_effort.py
"""

from __future__ import annotations

import statistics
import tempfile
from pathlib import Path

import numpy as np
from bench_coverage import scenarios

from ccav_core.offline import model_snapshot
from ccav_core.routing.best_effort import MAX_PARETO_ROUTES, pareto_front, supported_points
from ccav_core.routing.facade import RouteStatus, route


def measure(scenario, gamma: float) -> dict:
    snapshot = model_snapshot(scenario, [gamma])
    network = scenario.network
    rng = np.random.default_rng(1)
    starts = rng.choice(network.n_intersections, min(20, network.n_intersections), replace=False)
    counts = {"pairs": 0, "no_route": 0, "best_effort": 0}
    uncovered_s, share, slower, front, planning_ms, pareto_ms = [], [], [], [], [], []
    whole, dented = [], 0  # the whole fronts' sizes; their points off the convex hull
    road = snapshot.maps[0].layered.uncovered
    for start in starts.tolist():
        for goal in range(network.n_intersections):
            if goal == start:
                continue
            counts["pairs"] += 1
            if route(snapshot, start, goal, gamma).status is not RouteStatus.NO_ROUTE:
                continue
            counts["no_route"] += 1
            answer = route(snapshot, start, goal, gamma, best_effort=True)
            if answer.status is not RouteStatus.BEST_EFFORT:
                continue
            counts["best_effort"] += 1
            uncovered_s.append(answer.uncovered_s)
            share.append(answer.uncovered_s / answer.trip_duration_s)
            fastest = route(snapshot, start, goal, gamma, "shortest_time")
            slower.append(answer.trip_duration_s / fastest.trip_duration_s)
            planning_ms.append(1e3 * answer.planning_time_s)
            if len(front) < 200:  # the fronts of the first 200 pairs
                pareto = route(snapshot, start, goal, gamma, pareto_routes=MAX_PARETO_ROUTES)
                front.append(len(pareto.pareto_front))
                pareto_ms.append(1e3 * pareto.planning_time_s)
                points = pareto_front(road, start, goal).points
                whole.append(len(points))
                dented += len(points) - len(supported_points(points))

    def median(values: list[float]) -> float:
        return statistics.median(values) if values else float("nan")

    return counts | {
        "uncovered_s": median(uncovered_s),
        "uncovered_share": median(share),
        "duration_vs_fastest": median(slower),
        "front_routes": median(front),
        "best_effort_ms": median(planning_ms),
        "pareto_ms": median(pareto_ms),
        "front_mean": statistics.fmean(whole) if whole else float("nan"),
        "front_max": max(whole, default=0),
        "off_hull": dented / sum(whole) if whole else float("nan"),
    }


def main() -> None:
    print(
        "| network | gamma | pairs | NO_ROUTE | best-effort routes | median uncovered (s) "
        "| median share uncovered | median duration / fastest | median Pareto routes (k=16) "
        "| best effort p50 (ms) | Pareto p50 (ms) | whole front: mean, max points | off the hull |"
    )
    print(
        "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
    )
    with tempfile.TemporaryDirectory() as work:
        for name, scenario in scenarios(Path(work)).items():
            for gamma in (55.0, 70.0):
                m = measure(scenario, gamma)
                print(
                    f"| {name} | {gamma:g} | {m['pairs']} | {m['no_route']} | {m['best_effort']} "
                    f"| {m['uncovered_s']:.1f} | {m['uncovered_share']:.1%} "
                    f"| {m['duration_vs_fastest']:.2f} | {m['front_routes']:g} "
                    f"| {m['best_effort_ms']:.1f} | {m['pareto_ms']:.1f} "
                    f"| {m['front_mean']:.1f}, {m['front_max']} | {m['off_hull']:.0%} |",
                    flush=True,
                )


if __name__ == "__main__":
    main()
