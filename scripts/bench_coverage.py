"""Coverage on real roads (docs/networks.md): what the cells keep of the coverage, and what the
router routes of the fully covered trips, under the paper's cell rule and the default ``coverage``
rule.

Per network (the Manhattan grid, the packaged city, SUMO's OSM imports DRT and bs3d with the
docs/networks.md's recipe: the city's radio and speed limits, a 9-BS lattice), at the scenario's gamma on
the radio model's cells (``ccav_core.offline``):

- road covered by some BS (every 10 m bin, at its segment's ESM speed) vs held by the cells;
- start/goal pairs (RIs, seed 1, up to 20 starts x every goal) that have a fully covered route
  (the coverage oracle, ``ccav_core.routing.coverage_oracle``), and how many of them the
  two-layer router routes with the oracle's duration, routes slower, or refuses;
- cells, the wall time of the cell build and the median planning time of those routes (same
  run, both rules: compare the rules' figures as ratios).

    . scripts/env.sh && .venv/bin/python scripts/bench_coverage.py
"""

from __future__ import annotations

import dataclasses
import tempfile
import time
from pathlib import Path

import numpy as np

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.model_cells import model_covered_bins
from ccav_core.model.scenario import Scenario, load_scenario
from ccav_core.offline import coverage_statistics, model_cell_maps
from ccav_core.routing.coverage_oracle import coverage_graph, fully_covered_times
from ccav_core.routing.facade import RouteStatus, build_snapshot, route

SCENARIOS = Path(__file__).resolve().parents[1] / "ccav_ws/src/ccav_core/ccav_core/scenarios"
SUMO_NETS = {"DRT": "tools/game/DRT/osm.net.xml", "bs3d": "tools/game/bs3d/bs.net.xml"}
REL = 1e-9


def city_recipe(work: Path, name: str, net_file: Path) -> Scenario:
    """The recipe of docs/networks.md for a SUMO network: city.yaml with a 9-BS lattice."""
    text = (SCENARIOS / "city.yaml").read_text()
    text = text.replace("path: city.net.xml", f"path: '{net_file}'")
    text = text.replace("placement: explicit", "placement: lattice\n  count: 9")
    text = "\n".join(line for line in text.splitlines() if "sites_file" not in line)
    (work / f"{name}.yaml").write_text(text)
    return load_scenario(str(work / f"{name}.yaml"))


def scenarios(work: Path) -> dict[str, Scenario]:
    import sumo

    loaded = {name: load_scenario(name) for name in ("manhattan", "city")}
    for name, relative in SUMO_NETS.items():
        loaded[name] = city_recipe(work, name, Path(sumo.SUMO_HOME) / relative)
    return loaded


def measure(scenario: Scenario, rule: str) -> dict:
    scenario = dataclasses.replace(scenario, cell_rule=rule)
    gamma, network = scenario.gamma_mbps, scenario.network
    began = time.perf_counter()
    cell_map = model_cell_maps(scenario, [gamma])[0]
    build_s = time.perf_counter() - began
    snapshot = build_snapshot(network, scenario.esm_speeds_mps, [cell_map])
    layout = BinLayout(network, scenario.bin_length_m)
    covered = model_covered_bins(
        layout, scenario.radio_model(), scenario.esm_speeds_mps, gamma, scenario.epsilon
    )
    union = covered.any(axis=1)
    bin_m = layout.bin_end_m - layout.bin_start_m
    graph = coverage_graph(layout, scenario.esm_speeds_mps, covered)
    rng = np.random.default_rng(1)
    starts = rng.choice(network.n_intersections, min(20, network.n_intersections), replace=False)
    counts = {"pairs": 0, "equal": 0, "slower": 0, "refused": 0}
    planning_s = []
    for start in starts.tolist():
        for goal, best_s in fully_covered_times(graph, start).items():
            answer = route(snapshot, start, goal, gamma)
            planning_s.append(answer.planning_time_s)
            counts["pairs"] += 1
            if answer.status is not RouteStatus.OK:
                counts["refused"] += 1
            elif answer.trip_duration_s <= best_s * (1 + REL):
                counts["equal"] += 1
            else:
                counts["slower"] += 1
    stats = coverage_statistics(scenario, cell_map)
    return {
        "covered_pct": 100 * float(bin_m[union].sum() / bin_m.sum()),
        "held_pct": 100 * stats["covered_fraction"],
        "cells": stats["cells"],
        "build_s": build_s,
        "route_p50_ms": 1e3 * float(np.median(planning_s)) if planning_s else float("nan"),
        **counts,
    }


def main() -> None:
    rows = [
        "| network | rule | road covered by some BS | held by cells | cells | fully covered pairs | "
        "routed, equal duration | routed slower | refused | cell build (s) | route p50 (ms) |",
        "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
    ]
    with tempfile.TemporaryDirectory() as work:
        for name, scenario in scenarios(Path(work)).items():
            for rule in ("paper", "coverage"):
                m = measure(scenario, rule)
                rows.append(
                    f"| {name} | {rule} | {m['covered_pct']:.1f} % | {m['held_pct']:.1f} % | "
                    f"{m['cells']} | {m['pairs']} | {m['equal']} | {m['slower']} | "
                    f"{m['refused']} | {m['build_s']:.2f} | {m['route_p50_ms']:.2f} |"
                )
    print("\n".join(rows))


if __name__ == "__main__":
    main()
