"""Memory proportional to the map, at 10^5 RIs (bench_routing's synthetic grid, 3,743 disc
cells): the snapshot build's peak growth of the resident set and the snapshot's routing arrays,
per covered run and per move (a piece of a cell graph), stay under bounds that a table of one
entry per cell x turn state (3,743 x 10^5 entries, about 3.4 GiB: the layout that made 10^6 RIs
run out of memory) exceeds fifteenfold; the cell map holds its runs as columns (a Python
object per run exceeds the bound per run); the whole run peaks under 480 MiB; and a route on it
is the oracle's fastest."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench"
# Measured (2026-12-21, bench_routing.py --sizes 1e5): build peak growth 109 B (62 MiB), arrays
# 135 B (76.9 MiB) per run or move, of 373,724 runs and 224,526 moves; the cell map kept 199 B
# per run (71 MiB with its core nodes and id arrays; 236 B with frozensets of ids, 353 B with a
# SegmentCoverage object per run); the whole run peaked at 403 MiB (482 MiB with the frozensets,
# a cached scipy adjacency per cell and the overlay's potentials copied thrice).
# The bounds leave room for what the figures vary by when the full suite runs beside them (one
# full-suite run broke the tighter 160 B / 230 B / 448 MiB that this measurement alone meets).
BUILD_GROWTH_BOUND_B = 240  # per covered run or move
ARRAY_BOUND_B = 160  # per covered run or move (the arrays' own size: exact)
CELL_MAP_BOUND_B = 260  # per covered run
PEAK_BOUND_B = 480 * 2**20  # the whole run: kernels, network, cell map, build, oracle

# In a fresh process: a small build first loads every kernel on the path (not counted), then
# the 10^5 build's exact peak (the kernel's high-water mark, reset before it: peak_rss).
BUILD = f"""
import json, sys
sys.path.insert(0, {str(BENCH)!r})
import numpy as np
from scipy.sparse.csgraph import dijkstra
import bench_routing
from peak_rss import PeakRss
from ccav_core.routing.facade import build_snapshot, route
probe = PeakRss()
with probe.step("whole run"):
    build_snapshot(*bench_routing.grid_case(12, 12, 0))
    network, esm, maps = bench_routing.grid_case(*bench_routing.GRIDS["1e5"], 0, probe)
    snapshot = bench_routing.measured_build(probe, network, esm, maps)
    prepared = snapshot.maps[0]
    csr, terminals = bench_routing.oracle_csr(snapshot, 0)
    start, goal = sorted(prepared.cell_map.cells[0].intersections)[0], sorted(
        prepared.cell_map.cells[-1].intersections)[-1]
    answer = route(snapshot, start, goal, 55.0)
    best = dijkstra(csr, indices=terminals + start)[terminals + network.n_intersections + goal]
step = dict((s.name, s) for s in probe.steps)
build, cell_map = step["build_snapshot"], step[bench_routing.CELL_MAP_STEP]
print(json.dumps(dict(
    cells=len(prepared.cell_map.cells),
    runs=sum(len(c.segments) for c in prepared.cell_map.cells),
    moves=sum(len(g.piece_tail) for g in prepared.layered.graphs),
    growth=build.peak_bytes - build.start_bytes,
    cell_map=cell_map.end_bytes - cell_map.start_bytes,
    peak=step["whole run"].peak_bytes,
    arrays=sum(bench_routing.table_bytes(prepared).values()),
    status=answer.status.name, duration=answer.trip_duration_s, best=float(best),
)))
"""


@pytest.mark.slow
def test_a_1e5_ri_snapshot_grows_with_its_runs_and_moves_and_routes():
    done = subprocess.run([sys.executable, "-c", BUILD], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    got = json.loads(done.stdout.splitlines()[-1])
    units = got["runs"] + got["moves"]
    assert got["cells"] > 3000
    assert got["growth"] / units < BUILD_GROWTH_BOUND_B, got
    assert got["arrays"] / units < ARRAY_BOUND_B, got
    assert got["cell_map"] / got["runs"] < CELL_MAP_BOUND_B, got
    assert got["peak"] < PEAK_BOUND_B, got
    assert got["status"] == "OK", got
    assert got["duration"] == pytest.approx(got["best"], rel=1e-9), got
