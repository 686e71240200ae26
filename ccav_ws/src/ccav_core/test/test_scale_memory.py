"""Memory proportional to the map: the routing snapshot of a 10^5-RI grid (bench_routing's
synthetic cells, 3,743 cells) builds within a bound that a table of one entry per cell x turn
state (3,743 x 10^5 entries, the layout that made 10^6 RIs run out of memory) would exceed."""

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench"
PEAK_BOUND_MIB = 1024  # measured 533 MiB (network and cells 469 MiB); dense tables: 3.6 GiB

BUILD = f"""
import resource, sys
sys.path.insert(0, {str(BENCH)!r})
import bench_routing
from ccav_core.routing.facade import build_snapshot
network, esm, maps = bench_routing.grid_case(*bench_routing.GRIDS["1e5"], 0)
snapshot = build_snapshot(network, esm, maps)
assert len(snapshot.maps[0].cell_map.cells) > 3000
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024)
"""


@pytest.mark.slow
def test_a_1e5_ri_snapshot_builds_within_its_memory_bound():
    done = subprocess.run([sys.executable, "-c", BUILD], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    peak_mib = int(done.stdout.split()[-1])
    assert peak_mib < PEAK_BOUND_MIB, f"peak RSS {peak_mib} MiB"
