"""Resident memory of the whole CCAV graph over a demo: the survey, the convergence and the trips.

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_graph_memory.py [--trips N]
       [--interval S] [--scenario F] [--domain ID]

Runs `ccav demo` (its default graph: security on, controllers composed, warm standbys, the
recorder) into a temporary folder and samples the resident set (VmRSS) of every process of the
graph every --interval s (default 2) until it stops. Prints, per node process (labelled as
scripts/bench_idle_cpu.py labels them), the peak and the figure at the last sample of the trips
phase (before the fleet's "all trips done"), the peak of the graph's sum and its sum at the end
of the trips, and, as the same-run
baseline, the resident set of a bare rclpy node process (one node, nothing else imported).
"""

from __future__ import annotations

import argparse
import collections
import os
import pathlib
import subprocess
import sys
import tempfile
import threading
import time

from bench_idle_cpu import descendants, label

BARE_NODE = (
    "import rclpy, sys; rclpy.init(); n = rclpy.create_node('bench_bare_node'); "
    "print('up', flush=True); sys.stdin.readline()"
)


def rss_kib(pid: int) -> int | None:
    try:
        status = pathlib.Path(f"/proc/{pid}/status").read_text()
    except (FileNotFoundError, ProcessLookupError):
        return None
    for line in status.splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    return None


def bare_node_kib() -> int:
    """The resident set of a process holding one bare rclpy node."""
    process = subprocess.Popen(
        [sys.executable, "-c", BARE_NODE], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    try:
        assert process.stdout.readline().strip() == "up"
        time.sleep(1.0)  # discovery's first allocations
        return rss_kib(process.pid) or 0
    finally:
        process.stdin.close()
        process.wait(timeout=30)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--trips", type=int, default=0, help="trips per algorithm (0: the demo's)")
    parser.add_argument("--interval", type=float, default=2.0, help="sampling period [s]")
    parser.add_argument("--scenario", default="", help="scenario (default: the demo's)")
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 48)))
    arguments = parser.parse_args()
    environment = dict(os.environ, ROS_DOMAIN_ID=str(arguments.domain))
    floor_kib = bare_node_kib()
    folder = pathlib.Path(tempfile.mkdtemp(prefix="ccav_bench_graph_memory_"))
    command = [sys.executable, "-m", "ccav_bringup.cli", "demo", "--output", str(folder / "out")]
    command += ["--bag", str(folder / "run.mcap")]
    if arguments.trips:
        command += ["--trips", str(arguments.trips)]
    if arguments.scenario:
        command += ["--scenario", arguments.scenario]
    demo = subprocess.Popen(
        command, env=environment, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    phase = ["survey"]

    def follow() -> None:  # the fleet's lines name the phases
        for line in demo.stdout:
            if "survey done" in line:
                phase[0] = "converging"
            elif "cells converged" in line:
                phase[0] = "trips"
            elif "trips done" in line and "all " in line:
                phase[0] = "done"  # the graph stops next
            elif "graph stopped" in line:
                phase[0] = "stopped"

    threading.Thread(target=follow, daemon=True).start()
    peak: dict[tuple[str, int], int] = collections.defaultdict(int)
    at_end: dict[tuple[str, int], int] = {}
    peak_sum = (0, "")
    while demo.poll() is None and phase[0] != "stopped":
        sample = {}
        for pid in descendants(demo.pid):
            kib, name = rss_kib(pid), label(pid)
            if kib is not None and name != "launcher":
                sample[(name, pid)] = kib
        for key, kib in sample.items():
            peak[key] = max(peak[key], kib)
        if sum(sample.values()) > peak_sum[0]:
            peak_sum = (sum(sample.values()), phase[0])
        if phase[0] == "trips":
            at_end = sample
        time.sleep(arguments.interval)
    demo.wait()
    by_label: dict[str, list[tuple[str, int]]] = collections.defaultdict(list)
    for key in peak:
        by_label[key[0]].append(key)
    print(f"`ccav demo` ({' '.join(command[4:])}), load {os.getloadavg()[0]:.1f}")
    print(f"{'process':<24}{'n':>3}{'peak MiB':>10}{'end of trips MiB':>18}")
    for name, keys in sorted(by_label.items()):
        peaks = sum(peak[k] for k in keys) / 1024
        ends = sum(at_end.get(k, 0) for k in keys) / 1024
        print(f"{name:<24}{len(keys):>3}{peaks:>10.0f}{ends:>18.0f}")
    print(
        f"graph: peak of the sum {peak_sum[0] / 1024:.0f} MiB (in the {peak_sum[1]} phase), "
        f"sum at the end of the trips {sum(at_end.values()) / 1024:.0f} MiB over "
        f"{len(at_end)} processes; a bare rclpy node process {floor_kib / 1024:.0f} MiB "
        f"(the graph's end-of-trips sum is {sum(at_end.values()) / max(floor_kib, 1):.1f} of it)"
    )
    return demo.returncode


if __name__ == "__main__":
    sys.exit(main())
