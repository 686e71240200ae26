"""Idle CPU of the whole CCAV graph: `ccav launch` (no fleet, recorder on), nothing sent to it.

For each --compose mode: start the graph on its own ROS domain and wait for it to be ready by
its own signals: a /diagnostics status from every node of the graph
(``ccav_bringup.graph.ccav_graph``'s nodes: each publishes its first once it is constructed and
its executor spins, then at least every 4 s) and every warm standby of the launcher prepared
and waiting (its process named ``ccav-standby``). (An idle graph publishes no cell map, the
rate map waiting for its first report, and so no ESM.) The probe's participant then leaves the
domain, and utime + stime of the launcher and every descendant process (/proc/<pid>/stat) are
summed over --window s. Prints the start-up time to ready, CPU per process (in % of one core)
and the total, the load average at the window's start and end, the ratio between the modes,
and the same run's baseline: one idle rclpy process (a node, no entities, spinning) over the
same window, and that times the graph's process count. Run after `export CCAV_ROOT=$PWD && . scripts/env.sh`:

    python scripts/bench_idle_cpu.py [--compose none controllers] [--window 30] [--scenario F]
"""

from __future__ import annotations

import argparse
import collections
import math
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


def graph_plan(scenario: str | None, compose: str) -> tuple[set[str], int]:
    """Fully qualified names of the nodes `ccav launch --bag B --compose C` runs (no fleet), and
    how many warm standbys its launcher keeps."""
    from ccav_bringup.graph import ccav_graph, default_params_file
    from ccav_bringup.launcher import plan_processes
    from ccav_core.model.scenario import load_scenario

    n_bs = len(load_scenario(scenario).bs_xy_m)
    specs = ccav_graph(range(n_bs), default_params_file(), "idle.mcap", scenario or "")
    names = {f"{spec.namespace.rstrip('/')}/{spec.name}" for spec in specs}
    return names, sum(p.standby_command is not None for p in plan_processes(specs, compose))


def waiting_standbys(launcher_pid: int) -> int:
    """The launcher's warm standbys that are prepared and waiting (named STANDBY_NAME)."""
    from ccav_bringup.launcher import STANDBY_NAME

    count = 0
    for pid in descendants(launcher_pid):
        try:
            count += pathlib.Path(f"/proc/{pid}/comm").read_text().strip() == STANDBY_NAME
        except FileNotFoundError:
            continue
    return count


def wait_until_ready(
    domain_id: int,
    scenario: str | None,
    compose: str,
    launcher: subprocess.Popen,
    timeout_s: float,
) -> float:
    """Seconds until the graph on ``domain_id`` is ready (see the module docstring); raises
    SystemExit with what is missing after ``timeout_s`` or when the launcher exits."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.signals import SignalHandlerOptions

    began = time.monotonic()
    missing_nodes, standbys = graph_plan(scenario, compose)
    context = rclpy.Context()
    # no rclpy signal handler: Ctrl-C raises here and ``measure`` stops the graph
    rclpy.init(context=context, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
    try:
        node = rclpy.create_node("bench_idle_cpu_probe", context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        node.create_subscription(
            DiagnosticArray,
            "/diagnostics",
            lambda m: missing_nodes.difference_update(s.name for s in m.status),
            100,
        )
        while missing_nodes or waiting_standbys(launcher.pid) < standbys:
            waited_s = time.monotonic() - began
            if waited_s > timeout_s or launcher.poll() is not None:
                raise SystemExit(
                    f"graph not ready after {waited_s:.0f} s (launcher "
                    f"{'exited' if launcher.poll() is not None else 'running'}): no /diagnostics "
                    f"from {sorted(missing_nodes)}; {waiting_standbys(launcher.pid)} of "
                    f"{standbys} warm standbys waiting"
                )
            executor.spin_once(timeout_sec=0.1)
        executor.shutdown()
        node.destroy_node()
    finally:
        context.try_shutdown()  # the probe's participant leaves before the window
    return time.monotonic() - began


def window_cpu(pids: list[int], window_s: float) -> dict[int, float]:
    """CPU share (of one core) of each of ``pids`` over ``window_s`` (those that lived
    through it)."""
    before = {pid: cpu_ticks(pid) for pid in pids}
    started = time.monotonic()
    time.sleep(window_s)
    after = {pid: cpu_ticks(pid) for pid in pids}
    elapsed_s = time.monotonic() - started
    return {
        pid: (after[pid] - before[pid]) / CLOCK_TICKS_PER_S / elapsed_s
        for pid in pids
        if before[pid] is not None and after[pid] is not None
    }


def idle_rclpy_process(window_s: float, domain_id: int) -> float:
    """The baseline: CPU share of one idle rclpy process (an empty node, spinning)."""
    code = (
        "import rclpy\nfrom rclpy.executors import ExternalShutdownException\n"
        "rclpy.init()\nnode = rclpy.create_node('idle_baseline')\nprint('up', flush=True)\n"
        "try:\n    rclpy.spin(node)\nexcept (KeyboardInterrupt, ExternalShutdownException):\n"
        "    pass\n"
    )
    environment = {**os.environ, "ROS_DOMAIN_ID": str(domain_id)}
    process = subprocess.Popen(
        [sys.executable, "-c", code], env=environment, stdout=subprocess.PIPE, text=True
    )
    try:
        process.stdout.readline()  # its node is up
        return window_cpu([process.pid], window_s).get(process.pid, math.nan)
    finally:
        process.send_signal(signal.SIGINT)
        process.wait(timeout=30)


def load_average() -> str:
    return "load average " + ", ".join(f"{x:.1f}" for x in os.getloadavg())


def measure(
    compose: str, window_s: float, ready_timeout_s: float, scenario: str | None, domain_id: int
) -> dict[str, float]:
    """CPU share (of one core) per process label over `window_s` of an idle, ready graph."""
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
            ready_s = wait_until_ready(domain_id, scenario, compose, launcher, ready_timeout_s)
            pids = [launcher.pid, *descendants(launcher.pid)]
            print(f"compose={compose}: ready after {ready_s:.0f} s; window from {load_average()}")
            usage: dict[str, float] = collections.defaultdict(float)
            for pid, share in window_cpu(pids, window_s).items():
                usage[label(pid)] += share
            print(f"compose={compose}: window to {load_average()}")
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
        "--ready-timeout",
        type=float,
        default=900.0,
        help="seconds the graph may take to be ready (start-up is slow on a loaded machine)",
    )
    parser.add_argument(
        "--scenario", help="scenario YAML (default: the packaged Manhattan, 21 BSs)"
    )
    parser.add_argument("--domain-id", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", "0")))
    arguments = parser.parse_args()
    totals, processes_of = {}, {}
    for compose in arguments.compose:
        usage = measure(
            compose,
            arguments.window,
            arguments.ready_timeout,
            arguments.scenario,
            arguments.domain_id,
        )
        processes = int(usage.pop("processes"))
        totals[compose] = sum(usage.values())
        print(
            f"compose={compose}: {processes} processes, idle CPU {100 * totals[compose]:.1f} % of one core "
            f"over {arguments.window:g} s"
        )
        for name, share in sorted(usage.items(), key=lambda item: -item[1]):
            print(f"  {name:<24} {100 * share:6.1f} %")
        processes_of[compose] = processes
    if len(totals) > 1:
        first, *rest = arguments.compose
        for compose in rest:
            print(f"ratio {compose}/{first}: {totals[compose] / totals[first]:.2f}")
    baseline = idle_rclpy_process(arguments.window, arguments.domain_id)
    print(
        f"baseline, same run: one idle rclpy process {100 * baseline:.2f} % of one core over "
        f"{arguments.window:g} s ({load_average()}); "
        + "; ".join(
            f"compose={c}: {processes_of[c]} of them {100 * baseline * processes_of[c]:.1f} % "
            f"(graph / that {totals[c] / (baseline * processes_of[c]):.1f}x)"
            if baseline > 0
            else f"compose={c}: below the clock-tick resolution"
            for c in arguments.compose
        )
    )


if __name__ == "__main__":
    main()
