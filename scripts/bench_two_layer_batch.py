"""Two-Layer's batch throughput as driven against its tables' (cruise time), same run.

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_two_layer_batch.py
       [--queries N] [--networks manhattan,drt]

Per network (Manhattan, and SUMO's DRT when the SUMO package holds it; the scenario's ESM and
its model cells at its gamma under the ``coverage`` cell rule), on N random start/goal RIs
inside the cells: ``facade.route_many`` over the whole batch and ``facade.route`` one query at
a time, on a snapshot planning Two-Layer as driven (``two_layer_as_driven``) and on one
planning it on its tables' cruise times (the router before Two-Layer planned as driven: the
baseline), each snapshot built and its kernels warmed beforehand. Prints routes/s of CPU time
(process time, as a loaded machine preempts) and of wall time, the batch's single-route p50,
the ratios driven / tables, and whether the batch's answers equal the single routes'.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import time

import numpy as np

from ccav_core.model.scenario import load_scenario, load_scenario_text
from ccav_core.offline import model_cell_maps
from ccav_core.routing.facade import RoutingSnapshot, build_snapshot, route, route_many

ALGORITHM = "two_layer"


def scenarios(names: list[str]) -> list[tuple[str, object]]:
    loaded = []
    if "manhattan" in names:
        loaded.append(("manhattan", load_scenario("manhattan")))
    if "drt" in names:
        try:
            import sumo
        except ImportError:
            return loaded
        path = pathlib.Path(sumo.SUMO_HOME) / "tools/game/DRT/osm.net.xml"
        text = f"network: {{kind: sumo, path: '{path}'}}\nbase_stations: {{count: 9}}\nesm: {{kind: random}}\n"
        loaded.append(("drt", load_scenario_text(text)))
    return loaded


def queries_in_cells(snapshot: RoutingSnapshot, gamma: float, count: int) -> list[tuple]:
    """``count`` random (start, goal) pairs of distinct RIs both in some cell."""
    layered = snapshot.maps[0].layered
    inside = [r for r in range(snapshot.network.n_intersections) if len(layered.cells_at(r)[0])]
    rng = np.random.default_rng(7)
    pairs = []
    while len(pairs) < count:
        start, goal = (int(inside[i]) for i in rng.integers(0, len(inside), 2))
        if start != goal:
            pairs.append((start, goal, gamma, ALGORITHM))
    return pairs


def timed(function) -> tuple[float, float, object]:
    wall, cpu = time.perf_counter(), time.process_time()
    value = function()
    return time.process_time() - cpu, time.perf_counter() - wall, value


def measure(snapshot: RoutingSnapshot, queries: list[tuple]) -> dict:
    route_many(snapshot, queries[:20])  # kernels compiled and pools filled before timing
    for query in queries[:5]:
        route(snapshot, *query)
    batch_cpu, batch_wall, columns = timed(lambda: route_many(snapshot, queries))
    single_cpu = []
    singles = []
    for query in queries:
        cpu, _, answer = timed(lambda query=query: route(snapshot, *query))
        single_cpu.append(cpu)
        singles.append(answer)
    same = all(
        (b.status, tuple(b.segment_ids), tuple(b.cell_sequence))
        == (s.status, tuple(s.segment_ids), tuple(s.cell_sequence))
        for b, s in zip(columns.results(), singles)
    )
    return {
        "batch_cpu": len(queries) / batch_cpu,
        "batch_wall": len(queries) / batch_wall,
        "single_p50_ms": 1e3 * float(np.median(single_cpu)),
        "single_cpu": len(queries) / sum(single_cpu),
        "same": same,
        "routed": int((columns.status == 0).sum()),
    }


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--queries", type=int, default=1000)
    parser.add_argument("--networks", default="manhattan,drt")
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.1f} at the start")
    for name, scenario in scenarios(args.networks.split(",")):
        gamma = scenario.gamma_mbps
        maps = model_cell_maps(scenario, [gamma])
        figures = {}
        for label, driven in (("tables", False), ("driven", True)):
            snapshot = build_snapshot(
                scenario.network, scenario.esm_speeds_mps, maps, two_layer_as_driven=driven
            )
            figures[label] = measure(snapshot, queries_in_cells(snapshot, gamma, args.queries))
        tables, driven = figures["tables"], figures["driven"]
        for label, f in figures.items():
            print(
                f"{name:9s} {label:6s} {args.queries} queries ({f['routed']} routed): route_many "
                f"{f['batch_cpu']:,.0f} routes/s CPU ({f['batch_wall']:,.0f} wall), route() "
                f"{f['single_cpu']:,.0f}/s CPU, p50 {f['single_p50_ms']:.3f} ms; batch == "
                f"single: {f['same']}"
            )
        print(
            f"{name:9s} driven / tables: route_many CPU throughput "
            f"{driven['batch_cpu'] / tables['batch_cpu']:.3f}x, route() p50 "
            f"{driven['single_p50_ms'] / tables['single_p50_ms']:.2f}x"
        )
    print(f"load average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
