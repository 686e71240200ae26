"""Routing benchmark: two_layer (default mode) beside Dijkstra on the oracle graph (networkx,
scipy.sparse.csgraph), measured in one run on the same queries.

Sizes: ``manhattan`` (the default scenario, 11 x 51 RIs, model gamma-rate cells from the radio
model at 55 and 40 Mbit/s) and synthetic Manhattan-like grids of about 10^4, 10^5 and 10^6 RIs
(blocks 250 m x 100 m, square areas) with synthetic cells: ``disc_cells.uniform_disc_cells``,
21 BSs per 561 RIs as in the paper (so cells keep their size), its default layout: NLOS discs of
0.45 x the BS spacing and line-of-sight arms along each BS's own streets to 0.7 x the spacing
(neighbouring cells meet on those streets, as the model cells do). ESM speeds are drawn from {10, 20, 30} m/s.
``drt``: the OSM-imported SUMO network ``tools/game/DRT/osm.net.xml`` of the eclipse-sumo
package (its connections as the turn rules), 9 BSs on the default lattice, model cells at 55
and 40 Mbit/s, random ESM. Queries are random pairs of RIs inside cells; the fast mode is timed through the façade
(``routing.route``), the baselines on the oracle graph (layered expansion with terminals):
networkx ``dijkstra_path_length`` (stops at the target) and scipy ``dijkstra`` (one source).
Every query's duration is checked against scipy's (exact to 1e-9 relative). On Manhattan and
DRT, Shortest Time (the fastest route as driven) is timed beside the cruise-time Dijkstra on the
same queries.

Also timed: an incremental update after one cell loses coverage of one road (both RSs), for
each of the ``UPDATE_CELLS`` largest cells that have such a road, and after the ESM of the
largest one's segments changes ("cell tables" is the Step 2 Dijkstras of the
rebuilt cells alone; "update" the whole ``update_snapshot``), and the memory of the
precomputed tables. On Manhattan, two_layer_paper runs too and its differences are counted.
Memory: the peak resident set of each step (the synthetic network and cells, and the steps of
``build_snapshot``: ``peak_rss``) and the bytes of the snapshot's arrays by table, per covered
run (a cell's run of one segment) and per move (a piece of a cell graph).

    python bench/bench_routing.py [--sizes manhattan,drt,1e4,1e5,1e6] [--queries N] [--seed S]
                                  [--no-networkx]
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import os
import sys
import time
from pathlib import Path

import networkx as nx
import numpy as np
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from peak_rss import MIB, PeakRss

from ccav_core.cells.disc_cells import uniform_disc_cells
from ccav_core.cells.types import CellMap, SegmentRuns
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing import facade, layered, two_layer
from ccav_core.routing.baselines import cruise_route
from ccav_core.routing.facade import RoutingSnapshot, build_snapshot, route, update_snapshot
from ccav_core.routing.oracle import oracle_graph
from ccav_core.routing.two_layer import build_intra_cell_tables

GRIDS = {"1e4": (63, 158), "1e5": (200, 500), "1e6": (632, 1581)}  # avenues x streets
QUERIES = {"manhattan": 1000, "drt": 1000, "1e4": 200, "1e5": 50, "1e6": 20}
BS_PER_RI = 21 / 561
UPDATE_CELLS = 10  # one-cell coverage changes timed per size
REL = 1e-9
CELL_MAP_STEP = "cell map (runs as columns)"


def manhattan_case():
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps

    scenario = load_scenario()
    maps = model_cell_maps(scenario, scenario.gamma_levels_mbps)
    return scenario.network, scenario.esm_speeds_mps, maps


def drt_case(seed: int):
    import tempfile

    import sumo

    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps

    net = Path(sumo.SUMO_HOME) / "tools" / "game" / "DRT" / "osm.net.xml"
    with tempfile.TemporaryDirectory() as folder:
        file = Path(folder) / "drt.yaml"
        file.write_text(
            f"name: drt\nseed: {seed + 1}\nnetwork: {{kind: sumo, path: '{net}'}}\n"
            "base_stations: {count: 9}\nesm: {kind: random}\n"
        )
        scenario = load_scenario(str(file))
    maps = model_cell_maps(scenario, (40.0, 55.0))
    return scenario.network, scenario.esm_speeds_mps, maps


def grid_case(avenues: int, streets: int, seed: int, probe: PeakRss | None = None):
    probe = probe or PeakRss()
    with probe.step("road network"):
        network = manhattan_grid(avenues=avenues, streets=streets)
    esm = np.random.default_rng((seed, 1)).choice([10.0, 20.0, 30.0], network.n_segments)
    n_bs = max(1, round(network.n_intersections * BS_PER_RI))
    with probe.step(CELL_MAP_STEP):
        cells = uniform_disc_cells(network, n_bs, gamma_mbps=55.0)
    return network, esm, [cells]


def measured_build(probe: PeakRss, network, esm, maps) -> RoutingSnapshot:
    """``build_snapshot`` with the peak resident set of each of its steps in ``probe``."""
    steps = [
        (facade, "build_layered_cells"),
        (layered, "build_cell_graphs"),
        (layered, "_indexed"),
        (facade, "build_two_layer"),
        (two_layer, "build_overlay"),
        (facade, "RoadGraph"),
    ]
    with contextlib.ExitStack() as stack:
        for module, name in steps:
            stack.enter_context(probe.watch(module, name))
        with probe.step("build_snapshot"):
            return build_snapshot(network, esm, maps)


def _array_bytes(items) -> int:
    """Bytes of the numpy arrays held (directly, by attribute) by each of ``items``."""
    return sum(a.nbytes for item in items for a in vars(item).values() if isinstance(a, np.ndarray))


def table_bytes(prepared) -> dict[str, int]:
    """Bytes of one map's routing arrays by table."""
    lay, index = prepared.layered, prepared.index
    return {
        "cell graphs": _array_bytes(lay.graphs),
        "transitions": sum(t.nbytes for t in lay.transitions),
        "query index": _array_bytes([lay.query_index])
        + _array_bytes([lay.query_index.base_pieces, lay.query_index.patch_pieces]),
        "segment cells": _array_bytes([lay.segment_cells]),
        "intra-cell tables": sum(t.nbytes for t in index.tables),
        "overlay": index.overlay.nbytes,
    }


def print_table_bytes(name: str, prepared) -> None:
    graphs = prepared.layered.graphs
    runs = sum(len(c.segments) for c in prepared.cell_map.cells)
    moves = sum(len(g.piece_tail) for g in graphs)
    tables = table_bytes(prepared)
    total = sum(tables.values())
    print(
        f"[{name}] arrays by table (MiB): "
        + ", ".join(f"{k} {v / MIB:.1f}" for k, v in sorted(tables.items(), key=lambda kv: -kv[1]))
        + f"; total {total / MIB:.1f} MiB for {runs} covered runs and {moves} moves "
        f"({total / (runs + moves):.0f} B per run or move)"
    )


def load_average() -> str:
    """The machine's load averages (1, 5, 15 min): how shared the cores were."""
    return "load average " + ", ".join(f"{x:.1f}" for x in os.getloadavg())


def percentile_ms(values, q: float) -> float:
    return float(np.percentile(values, q) * 1e3) if len(values) else float("nan")


def oracle_csr(snapshot: RoutingSnapshot, index: int) -> tuple[csr_array, int]:
    """The oracle graph as CSR, and the id of RI 0's start terminal (goal terminals follow)."""
    tail, head, weight = snapshot.maps[index].layered.expanded_edges()
    total = int(snapshot.maps[index].layered.node_offset[-1])
    n = total + 2 * snapshot.network.n_intersections
    order = np.lexsort((head, tail))
    indptr = np.searchsorted(tail[order], np.arange(n + 1))
    del tail  # one column sorted at a time: the baseline's transient stays a few columns
    head = head[order].astype(np.int32 if n < 2**31 else np.int64)
    weight = weight[order]
    del order
    return csr_array((weight, head, indptr), shape=(n, n)), total


def drop_one_road(cell_map: CellMap, cell_id: int, network) -> CellMap | None:
    """The map with one road (both RSs) of ``cell_id`` no longer covered: a whole RS of the cell
    whose RIs are not core nodes (None when the cell has none)."""
    cell = cell_map.cells[cell_id]
    core_ris = {q.intersection_id for q in cell.core_nodes}
    seg = next(
        (
            s
            for s in sorted(cell.full_segments)
            if network.segment_from[s] not in core_ris and network.segment_to[s] not in core_ris
        ),
        None,
    )
    if seg is None:
        return None
    gone = {seg, int(network.segment_reverse[seg])}  # -1 (no reverse RS) removes nothing
    runs = cell.segments
    kept = ~np.isin(runs.segment_id, list(gone))
    changed = dataclasses.replace(
        cell,
        full_segments=cell.full_segments - gone,
        segments=SegmentRuns.from_columns(
            *(column[kept] for column in (runs.segment_id, runs.start_m, runs.end_m))
        ),
    )
    cells = tuple(changed if c.cell_id == cell_id else c for c in cell_map.cells)
    return dataclasses.replace(cell_map, cells=cells, revision=cell_map.revision + 1)


def run(
    name: str,
    network,
    esm,
    maps,
    gamma: float,
    n_queries: int,
    seed: int,
    paper: bool,
    with_networkx: bool = True,
    probe: PeakRss | None = None,
) -> None:
    probe = probe or PeakRss()
    began = time.perf_counter()
    snapshot = measured_build(probe, network, esm, maps)
    build_s = time.perf_counter() - began
    index = snapshot.gammas_mbps.index(gamma)
    prepared = snapshot.maps[index]
    overlay = prepared.index.overlay
    cores = sum(len(t.cores) for t in prepared.index.tables) / len(prepared.index.tables)
    print(
        f"[{name}] {network.n_intersections} RIs, {network.n_segments} RSs, {len(prepared.cell_map.cells)} cells "
        f"at {gamma:g} Mbit/s ({cores:.1f} core nodes/cell); overlay {overlay.n} core rows, {overlay.n_edges} edges"
        f"; snapshot build {build_s:.2f} s "
        f"({len(maps)} map(s)); tables {snapshot.tables_nbytes / 2**20:.1f} MiB"
    )
    print_table_bytes(name, prepared)
    began = time.perf_counter()
    with probe.step("oracle graph (the baselines' CSR)"):
        csr, terminals = oracle_csr(snapshot, index)
        graph = oracle_graph(prepared.layered) if with_networkx else None
    print(
        f"[{name}] oracle graph: {csr.shape[0]} nodes, {csr.nnz} edges (CSR + networkx built in "
        f"{time.perf_counter() - began:.2f} s)"
    )
    covered = np.unique(np.concatenate([c.intersections.ids for c in prepared.cell_map.cells]))
    queries = np.random.default_rng((seed, 2)).choice(covered, size=(n_queries, 2)).tolist()
    n = network.n_intersections
    fast_s, results = [], []
    with probe.step("two_layer queries"):
        for start, goal in queries:  # each method in its own loop over the same queries
            t0 = time.perf_counter()
            results.append(route(snapshot, start, goal, gamma))
            fast_s.append(time.perf_counter() - t0)
    scipy_s, best = [], []
    with probe.step("scipy dijkstra queries"):
        for start, goal in queries:
            t0 = time.perf_counter()
            best.append(
                dijkstra(csr, indices=terminals + start)[terminals + n + goal]
                if start != goal
                else 0.0
            )
            scipy_s.append(time.perf_counter() - t0)
    del csr  # the baseline's graph is not the snapshot's: the updates below are measured without
    nx_s = []
    for start, goal in queries if with_networkx else ():
        t0 = time.perf_counter()
        with contextlib.suppress(nx.NetworkXNoPath, nx.NodeNotFound):
            nx.dijkstra_path_length(graph, ("start", start), ("goal", goal), weight="time_s")
        nx_s.append(time.perf_counter() - t0)
    ok_s = [t for t, r in zip(fast_s, results) if r.status.name == "OK"]
    found = len(ok_s)
    mismatches = sum(
        (r.status.name == "OK") != bool(np.isfinite(b))
        or (np.isfinite(b) and abs(r.trip_duration_s - b) > REL * max(1.0, b))
        for r, b in zip(results, best)
    )
    print(
        f"[{name}] {n_queries} queries, {found} with a route, {mismatches} not exact | per query p50 / p90 ms: "
        f"two_layer {percentile_ms(fast_s, 50):.3f} / {percentile_ms(fast_s, 90):.3f} "
        f"(routes found: {percentile_ms(ok_s, 50):.3f} / {percentile_ms(ok_s, 90):.3f}) | "
        f"scipy dijkstra {percentile_ms(scipy_s, 50):.3f} / {percentile_ms(scipy_s, 90):.3f} | "
        f"networkx dijkstra {percentile_ms(nx_s, 50):.3f} / {percentile_ms(nx_s, 90):.3f} | "
        f"p50 ratio two_layer / scipy {np.median(fast_s) / np.median(scipy_s):.3f}"
    )
    if paper:
        compare_paper(name, snapshot, queries[:500], gamma)
        compare_shortest_time(name, snapshot, queries[:500], gamma)
    with probe.step("updates (one cell's coverage, one cell's ESM)"):
        update_timings(name, snapshot, network, esm, maps, index, build_s, queries[:5], gamma)


def compare_paper(name: str, snapshot: RoutingSnapshot, queries, gamma: float) -> None:
    times, slower, reentry, no_route, truncated = [], 0, 0, 0, 0
    for start, goal in queries:
        fast = route(snapshot, start, goal, gamma)
        paper = route(snapshot, start, goal, gamma, "two_layer_paper")
        times.append(paper.planning_time_s)
        truncated += paper.enumeration_truncated
        if fast.status.name != "OK":
            continue
        if paper.status.name != "OK" or paper.trip_duration_s > fast.trip_duration_s * (1 + REL):
            slower += paper.status.name == "OK"
            no_route += paper.status.name != "OK"
            reentry += len(set(fast.cell_sequence)) < len(fast.cell_sequence)
    print(
        f"[{name}] two_layer_paper on {len(queries)} queries: p50 {percentile_ms(times, 50):.2f} ms, "
        f"p90 {percentile_ms(times, 90):.2f} ms; enumeration truncated {truncated}; worse than two_layer "
        f"{slower + no_route} (slower {slower}, no route {no_route}), of which the optimum enters a cell "
        f"twice: {reentry}"
    )


def compare_shortest_time(name: str, snapshot: RoutingSnapshot, queries, gamma: float) -> None:
    """Shortest Time (the fastest route as driven, through the facade) beside the cruise-time
    Dijkstra on the same turn states (``baselines.cruise_route``), on the same queries: CPU
    time per query (a query preempted on a loaded machine takes several times it in wall
    time)."""
    began = time.perf_counter()
    assert snapshot.road.move_pairs and snapshot.road.move_pairs.lists  # built once per ESM
    build_ms = (time.perf_counter() - began) * 1e3
    driven_s, cruise_s, truncated = [], [], 0
    for start, goal in queries:
        if start == goal or not snapshot.road.reachable(start, goal):
            continue
        t0 = time.process_time()
        answer = route(snapshot, start, goal, gamma, "shortest_time")
        driven_s.append(time.process_time() - t0)
        truncated += answer.enumeration_truncated
        t0 = time.process_time()
        cruise_route(snapshot.road, start, goal)
        cruise_s.append(time.process_time() - t0)
    print(
        f"[{name}] shortest_time on {len(driven_s)} queries (move-pair graph built in "
        f"{build_ms:.1f} ms): CPU p50 / p90 {percentile_ms(driven_s, 50):.3f} / "
        f"{percentile_ms(driven_s, 90):.3f} ms, cut short {truncated} | cruise-time Dijkstra "
        f"{percentile_ms(cruise_s, 50):.3f} / {percentile_ms(cruise_s, 90):.3f} ms | p50 ratio "
        f"{np.median(driven_s) / np.median(cruise_s):.1f}"
    )


def first_route_ms(snapshot: RoutingSnapshot, queries, gamma: float) -> float:
    """Time of the first queries answered on a fresh snapshot (the first pays what an update
    left to first use), the slowest of them [ms]."""
    times = []
    for start, goal in queries:
        began = time.perf_counter()
        route(snapshot, start, goal, gamma)
        times.append(time.perf_counter() - began)
    return max(times) * 1e3


def update_timings(
    name: str,
    snapshot: RoutingSnapshot,
    network,
    esm,
    maps,
    index: int,
    build_s: float,
    queries,
    gamma: float,
) -> None:
    cell_map = maps[index]
    by_size = sorted(
        range(len(cell_map.cells)), key=lambda c: -len(cell_map.cells[c].full_segments)
    )
    update_s, first_ms, timed = [], [], []
    for cell_id in by_size:  # one change at a time, each from the same snapshot
        changed = drop_one_road(cell_map, cell_id, network)
        if changed is None:
            continue
        if len(timed) == UPDATE_CELLS:
            break
        timed.append(cell_id)
        new_maps = [changed if i == index else m for i, m in enumerate(maps)]
        began = time.perf_counter()
        updated = update_snapshot(snapshot, cell_maps=new_maps)
        update_s.append(time.perf_counter() - began)
        first_ms.append(first_route_ms(updated, queries, gamma))
    old_tables, new_tables = snapshot.maps[index].index.tables, updated.maps[index].index.tables
    rebuilt = [c for c in range(len(new_tables)) if new_tables[c] is not old_tables[c]]
    began = time.perf_counter()
    for c in rebuilt:
        build_intra_cell_tables(new_tables[c].graph)
    tables_s = time.perf_counter() - began
    print(
        f"[{name}] coverage change (one of the {len(update_s)} largest cells loses one road; last: cell "
        f"{timed[-1]}, cells rebuilt {rebuilt}, cell tables {tables_s * 1e3:.2f} ms): update p50 "
        f"{np.median(update_s) * 1e3:.1f} ms, max {max(update_s) * 1e3:.1f} ms (full build {build_s:.2f} s, ratio "
        f"{np.median(update_s) / build_s:.5f}); slowest of the first {len(queries)} routes on it: p50 "
        f"{np.median(first_ms):.1f} ms, max {max(first_ms):.1f} ms"
    )
    cell_id = timed[0]
    slower = esm.copy()
    segments = sorted(cell_map.cells[cell_id].full_segments)
    slower[segments] *= 0.5
    began = time.perf_counter()
    updated = update_snapshot(snapshot, esm_speeds_mps=slower, esm_revision=1)
    update_s = time.perf_counter() - began
    new_tables = updated.maps[index].index.tables
    rebuilt = [c for c in range(len(new_tables)) if new_tables[c] is not old_tables[c]]
    began = time.perf_counter()
    for c in rebuilt:
        build_intra_cell_tables(new_tables[c].graph)
    tables_s = time.perf_counter() - began
    first_ms = first_route_ms(updated, queries, gamma)
    print(
        f"[{name}] ESM change ({len(segments)} RSs of cell {cell_id} at half speed): {len(rebuilt)} cells "
        f"rebuilt (all maps), cell tables {tables_s * 1e3:.2f} ms, update {update_s * 1e3:.1f} ms (ratio to "
        f"full build {update_s / build_s:.4f}); slowest of the first {len(queries)} routes on it {first_ms:.1f} ms"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--sizes",
        default="manhattan,1e4,1e5,1e6",
        help="comma-separated subset of manhattan,drt,1e4,1e5,1e6",
    )
    parser.add_argument(
        "--queries", type=int, default=None, help="queries per size (default: per size)"
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--no-networkx", action="store_true", help="skip the networkx baseline (slow at 10^6)"
    )
    args = parser.parse_args()
    print(load_average())
    began = time.perf_counter()
    for size in args.sizes.split(","):
        n_queries = args.queries or QUERIES[size]
        if size in ("manhattan", "drt"):
            network, esm, maps = manhattan_case() if size == "manhattan" else drt_case(args.seed)
            for gamma in (55.0, 40.0):
                run(
                    f"{size} {gamma:g}",
                    network,
                    esm,
                    maps,
                    gamma,
                    n_queries,
                    args.seed,
                    paper=True,
                    with_networkx=not args.no_networkx,
                )
        else:
            probe = PeakRss()
            with probe.step("whole run"):
                with probe.step("kernels loaded (a 12 x 12 grid's snapshot)"):
                    build_snapshot(*grid_case(12, 12, args.seed))
                network, esm, maps = grid_case(*GRIDS[size], args.seed, probe)
                run(
                    size,
                    network,
                    esm,
                    maps,
                    55.0,
                    n_queries,
                    args.seed,
                    paper=False,
                    with_networkx=not args.no_networkx,
                    probe=probe,
                )
            print(probe.report(f"[{size}]"))
        sys.stdout.flush()
    print(f"total {time.perf_counter() - began:.0f} s; {load_average()}")


if __name__ == "__main__":
    main()
