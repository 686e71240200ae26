"""Idle CPU of the whole CCAV graph: `ccav launch` (no fleet, recorder on), nothing sent to it.

For each --compose mode: start the graph on its own ROS domain, wait --warmup s (start-up
and discovery), then sum utime + stime of the launcher and every descendant process from
/proc/<pid>/stat over --window s. Prints CPU per process (in % of one core) and the total,
and the ratio between the modes. Run after `export CCAV_ROOT=$PWD && . scripts/env.sh`:

    python scripts/bench_idle_cpu.py [--compose none controllers] [--window 30] [--scenario F]
"""

from __future__ import annotations

import argparse
import collections
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

CLOCK_TICKS_PER_S = os.sysconf("SC_CLK_TCK")


def descendants(pid: int) -> list[int]:
    found, frontier = [], [pid]
    while frontier:
        parent = frontier.pop()
        path = pathlib.Path(f"/proc/{parent}/task/{parent}/children")
        try:
            children = [int(c) for c in path.read_text().split()]
        except (FileNotFoundError, ProcessLookupError):
            continue
        found += children
        frontier += children
    return found


def cpu_ticks(pid: int) -> int | None:
    """utime + stime of one process, in clock ticks (None once it is gone)."""
    try:
        fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (FileNotFoundError, ProcessLookupError):
        return None
    return int(fields[11]) + int(fields[12])  # fields 14 and 15 of proc(5), after "pid (comm)"


def label(pid: int) -> str:
    try:
        comm = pathlib.Path(f"/proc/{pid}/comm").read_text().strip()
        argv = pathlib.Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
    except FileNotFoundError:
        return str(pid)
    names = [pathlib.Path(a.decode()).name for a in argv[:3] if a]
    if b"--standby" in argv:  # the router's warm standby: waiting, or woken by a restart
        return "warm standby" if comm == "ccav-standby" else comm
    if "component_container" in names:
        return "component_container"
    return next((n for n in names if n.endswith("_node")), "launcher")


def measure(
    compose: str, window_s: float, warmup_s: float, scenario: str | None, domain_id: int
) -> dict[str, float]:
    """CPU share (of one core) per process label over `window_s` of an idle graph."""
    with tempfile.TemporaryDirectory(prefix="ccav_bench_idle_") as directory:
        command = [
            sys.executable,
            "-m",
            "ccav_bringup.cli",
            "launch",
            "--compose",
            compose,
            "--bag",
            str(pathlib.Path(directory, "idle.mcap")),
        ]
        if scenario:
            command += ["--scenario", scenario]
        environment = {**os.environ, "ROS_DOMAIN_ID": str(domain_id)}
        environment.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        launcher = subprocess.Popen(
            command, env=environment, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        try:
            time.sleep(warmup_s)
            pids = [launcher.pid, *descendants(launcher.pid)]
            before = {pid: cpu_ticks(pid) for pid in pids}
            started = time.monotonic()
            time.sleep(window_s)
            after = {pid: cpu_ticks(pid) for pid in pids}
            elapsed_s = time.monotonic() - started
            usage: dict[str, float] = collections.defaultdict(float)
            for pid in pids:
                if before[pid] is not None and after[pid] is not None:
                    usage[label(pid)] += (after[pid] - before[pid]) / CLOCK_TICKS_PER_S / elapsed_s
            usage["processes"] = len(pids)
            return dict(usage)
        finally:
            launcher.send_signal(signal.SIGINT)
            try:
                launcher.wait(timeout=60)
            except subprocess.TimeoutExpired:
                launcher.kill()


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--compose", nargs="+", default=["none", "controllers"])
    parser.add_argument("--window", type=float, default=30.0, help="seconds measured")
    parser.add_argument(
        "--warmup",
        type=float,
        default=30.0,
        help="seconds before measuring (start-up of 28 processes takes long on a loaded machine)",
    )
    parser.add_argument(
        "--scenario", help="scenario YAML (default: the packaged Manhattan, 21 BSs)"
    )
    parser.add_argument("--domain-id", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", "0")))
    arguments = parser.parse_args()
    totals = {}
    for compose in arguments.compose:
        usage = measure(
            compose, arguments.window, arguments.warmup, arguments.scenario, arguments.domain_id
        )
        processes = int(usage.pop("processes"))
        totals[compose] = sum(usage.values())
        print(
            f"compose={compose}: {processes} processes, idle CPU {100 * totals[compose]:.1f} % of one core "
            f"over {arguments.window:g} s"
        )
        for name, share in sorted(usage.items(), key=lambda item: -item[1]):
            print(f"  {name:<24} {100 * share:6.1f} %")
    if len(totals) > 1:
        first, *rest = arguments.compose
        for compose in rest:
            print(f"ratio {compose}/{first}: {totals[compose] / totals[first]:.2f}")


if __name__ == "__main__":
    main()
