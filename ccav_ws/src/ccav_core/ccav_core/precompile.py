"""Compile the numba kernels the nodes use into numba's cache, ahead of the nodes.

``python -m ccav_core.precompile`` (``./ccav``'s setup runs it whenever a Python source changed,
after dropping the old cache): cells from rate counts (the rate map's ``CellBuilder``), a routing
snapshot, its update, batch routes and single routes of every algorithm, on the packaged city
(a real street network with move restrictions), and the walk over a received cell map's CDR
(``cell_index_from_cdr``), so each kernel is compiled for the argument types the nodes pass.
Without it a node compiles a kernel the first time it needs one and answers nothing meanwhile:
the batch-route kernel alone takes 15-45 s to compile on these 2 cores.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from ccav_core.cells.cdr_index import cell_index_from_cdr
from ccav_core.model.scenario import load_scenario
from ccav_core.offline import model_cell_maps
from ccav_core.routing.facade import build_snapshot, route, route_many, update_snapshot
from ccav_core.routing.registry import ALGORITHMS

# a GammaCellMap of no cells as CDR: encapsulation, stamp, frame_id "", 8-aligned revision and
# the five fields after it, no cells (the fields after the cells are not read)
EMPTY_CELL_MAP_CDR = b"\x00\x01\x00\x00" + bytes(8) + b"\x01\x00\x00\x00" + bytes(1 + 3 + 48 + 4)


def main() -> None:
    began = time.perf_counter()
    scenario = load_scenario("city")
    maps = model_cell_maps(scenario, scenario.gamma_levels_mbps)
    snapshot = build_snapshot(scenario.network, scenario.esm_speeds_mps, maps)
    first = maps[0]
    shrunk = dataclasses.replace(
        first, cells=(dataclasses.replace(first.cells[0], core_nodes=()), *first.cells[1:])
    )
    snapshot = update_snapshot(snapshot, cell_maps=[shrunk, *maps[1:]])
    gamma = first.gamma_mbps
    pairs = np.random.default_rng(0).integers(0, scenario.network.n_intersections, (512, 2))
    queries = [(int(s), int(g), gamma, "") for s, g in pairs]
    route_many(snapshot, queries)
    for name in ALGORITHMS:  # each algorithm's kernels (Greedy s.t. CC's drivable segments, ...)
        for start, goal, *_ in queries[:8]:
            route(snapshot, start, goal, gamma, name)
    cell_index_from_cdr(EMPTY_CELL_MAP_CDR, 0)  # the router's walk over a received map
    print(f"numba kernels compiled or loaded in {time.perf_counter() - began:.0f} s")


if __name__ == "__main__":
    main()
