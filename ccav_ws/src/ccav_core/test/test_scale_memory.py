"""Memory proportional to the map: building the routing snapshot of a 10^5-RI grid
(bench_routing's synthetic cells, 3,743 cells) grows the resident set by less than a bound that a
table of one entry per cell x turn state (3,743 x 10^5 entries, the layout that made 10^6 RIs run
out of memory) would exceed many times over."""

import subprocess
import sys
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[1] / "bench"
GROWTH_BOUND_MIB = 512  # measured about 70 MiB; the dense tables needed about 3,400 MiB

# The build's own high-water mark: RSS sampled every 5 ms while it runs, after a small build has
# compiled (or loaded) every kernel on its path, so compilation is not counted.
BUILD = f"""
import os, sys, threading, time
sys.path.insert(0, {str(BENCH)!r})
import bench_routing
from ccav_core.routing.facade import build_snapshot
PAGE = os.sysconf("SC_PAGE_SIZE")
def rss_mib():
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * PAGE / 2**20
build_snapshot(*bench_routing.grid_case(12, 12, 0)[:2], bench_routing.grid_case(12, 12, 0)[2])
network, esm, maps = bench_routing.grid_case(*bench_routing.GRIDS["1e5"], 0)
base, peak, done = rss_mib(), [0.0], threading.Event()
def sample():
    while not done.is_set():
        peak[0] = max(peak[0], rss_mib())
        time.sleep(0.005)
sampler = threading.Thread(target=sample)
sampler.start()
snapshot = build_snapshot(network, esm, maps)
done.set()
sampler.join()
assert len(snapshot.maps[0].cell_map.cells) > 3000
print(round(base), round(max(peak[0], rss_mib()) - base))
"""


@pytest.mark.slow
def test_a_1e5_ri_snapshot_build_grows_memory_within_its_bound():
    done = subprocess.run([sys.executable, "-c", BUILD], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    base_mib, growth_mib = map(int, done.stdout.split()[-2:])
    assert growth_mib < GROWTH_BOUND_MIB, f"the build grew RSS by {growth_mib} MiB over {base_mib}"
