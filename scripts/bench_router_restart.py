"""Router restart: kill -9 the router and time its warm standby's way to the first OK route.

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_router_restart.py
       [--scenario F] [--restarts N] [--algorithm NAME] [--wake-when warm|waiting]

The router as `ccav launch` runs it (security on, the launcher's environment, a warm standby:
a component container that imported the node's modules and waits for a line on stdin, its
RouterStandby building the routing snapshots meanwhile: ccav_router.standby), fed what the rate
map and the allocator keep on their transient-local topics: the radio model's signed cell map
of every gamma and a signed ESM. Each round prepares a standby while the previous router serves,
waits until it waits on stdin and (``--wake-when warm``, the default) until its /diagnostics say
``warm`` (its snapshot holds every gamma the scenario lists), kill -9s the serving router, waits
until its service has left the graph, wakes the standby and asks GetRoute at the scenario's gamma
(signed as `client_cli`, a new request every 0.2 s, each given 0.5 s) until one answers
STATUS_OK. ``--wake-when waiting`` wakes it as soon as it waits on stdin (what a standby that
held no routing state gave; it also runs against an install without ccav_router.standby).
Printed per round: the standby's RSS just before its wake, wake -> the service seen, -> the
first answer (any status), -> the first OK route, the woken process's CPU time from the wake to
that OK route (what load does not inflate), and its log lines timed from the wake. Baselines in
the same run: a cold start (the router process started from nothing, as without a standby) ->
first OK, and the round trip of a route to the running router. The load average is printed at
the start and the end.
"""

from __future__ import annotations

import argparse
import atexit
import json
import os
import pathlib
import re
import shutil
import signal
import statistics
import subprocess
import tempfile
import threading
import time

STANDBY_NAME = "ccav-standby"
ASK_PERIOD_S = 0.2
ASK_TIMEOUT_S = 0.5
LOG_STAMP = re.compile(r"\[(\d+\.\d+)\]")  # rcutils' default format: [SEVERITY] [stamp] [node]


def comm(pid: int) -> str:
    try:
        return pathlib.Path(f"/proc/{pid}/comm").read_text().strip()
    except OSError:
        return ""


def cpu_s(pid: int) -> float:
    """User + system CPU seconds of process ``pid`` (all its threads) so far."""
    fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def rss_mib(pid: int) -> float:
    status = pathlib.Path(f"/proc/{pid}/status").read_text()
    return int(re.search(r"VmRSS:\s+(\d+) kB", status)[1]) / 1024


class RouterLog:
    """The router process's output lines, each with the wall time it was read (a thread)."""

    def __init__(self, process: subprocess.Popen) -> None:
        self.lines: list[tuple[float, str]] = []
        threading.Thread(target=self._read, args=(process,), daemon=True).start()

    def _read(self, process: subprocess.Popen) -> None:
        for line in process.stdout:
            self.lines.append((time.time(), line.rstrip()))


class Prober:
    """The bench's node: the transient-local maps the router rebuilds from, and its client."""

    def __init__(self, scenario, keys: pathlib.Path, algorithm: str) -> None:
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray

        from ccav_core.offline import model_cell_maps
        from ccav_core.trust import identities, key_files
        from ccav_msgs.msg import EffectiveSpeedMap, GammaCellMap
        from ccav_msgs.srv import GetRoute
        from ccav_ros.conversions import cell_map_to_msg, esm_to_msg, gamma_topic
        from ccav_ros.message_signing import signed_map_bytes
        from ccav_ros.qos import MAP_QOS, SERVICE_QOS

        rclpy.init()
        self.node = rclpy.create_node("bench_router_restart")
        self.statuses: dict[str, dict[str, str]] = {}  # the last /diagnostics values by node
        self.node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, 10)
        self.executor = rclpy.executors.SingleThreadedExecutor()
        self.executor.add_node(self.node)
        stamp = self.node.get_clock().now().to_msg()
        ratemap = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap"))
        allocator = key_files.load_signing_key(key_files.signing_key_path(keys, "allocator"))
        self.publishers = []
        cell_maps = model_cell_maps(scenario, scenario.gamma_levels_mbps)
        for cell_map in cell_maps:
            topic = f"/ccav/{gamma_topic(cell_map.gamma_mbps)}"
            message = cell_map_to_msg(cell_map, stamp, scenario.bin_length_m, 0)
            publisher = self.node.create_publisher(GammaCellMap, topic, MAP_QOS)
            publisher.publish(signed_map_bytes(message, topic, "ratemap", ratemap))
            self.publishers.append(publisher)
        esm = self.node.create_publisher(EffectiveSpeedMap, "/ccav/esm", MAP_QOS)
        esm.publish(
            signed_map_bytes(
                esm_to_msg(scenario.esm_speeds_mps, 1, stamp), "/ccav/esm", "allocator", allocator
            )
        )
        self.publishers.append(esm)
        self.client = self.node.create_client(GetRoute, "/ccav/get_route", qos_profile=SERVICE_QOS)
        self.client_key = key_files.load_keyring(keys / key_files.KEYRING_FILE).clients[
            identities.CLI_CLIENT
        ]
        self.gamma_mbps = scenario.gamma_mbps
        # a pair inside the largest cell of the scenario's gamma: an OK route on its map
        gamma_map = next(m for m in cell_maps if m.gamma_mbps == scenario.gamma_mbps)
        largest = max(gamma_map.cells, key=lambda c: len(c.intersections))
        self.start, self.goal = min(largest.intersections), max(largest.intersections)
        self.algorithm = algorithm

    def _on_diagnostics(self, message) -> None:
        for status in message.status:
            self.statuses[status.name] = {v.key: v.value for v in status.values}

    def until_warm(self, standby_name: str, limit_s: float) -> None:
        """Spin until the standby's /diagnostics say it is warm (ccav_router.standby)."""
        self.statuses.pop(standby_name, None)  # the previous standby's
        deadline = time.monotonic() + limit_s
        while self.statuses.get(standby_name, {}).get("warm") != "true":
            if time.monotonic() > deadline:
                raise SystemExit(f"the standby not warm within {limit_s} s")
            self.executor.spin_once(timeout_sec=0.05)

    def until_service_gone(self, limit_s: float) -> None:
        """Spin until the killed router's service has left the graph."""
        deadline = time.monotonic() + limit_s
        while self.client.service_is_ready():
            if time.monotonic() > deadline:
                raise SystemExit(f"the killed router's service still there after {limit_s} s")
            self.executor.spin_once(timeout_sec=0.05)

    def call(self, timeout_s: float):
        """One signed GetRoute; its response or None (no service yet, or no answer in time)."""
        from ccav_core.trust import identities
        from ccav_msgs.srv import GetRoute
        from ccav_ros.message_signing import sign_client_request

        if not self.client.service_is_ready():
            self.executor.spin_once(timeout_sec=ASK_PERIOD_S)
            return None
        request = sign_client_request(
            GetRoute.Request(
                start_intersection=self.start,
                goal_intersection=self.goal,
                gamma_mbps=self.gamma_mbps,
                algorithm=self.algorithm,
            ),
            identities.CLI_CLIENT,
            "/ccav/get_route",
            time.time_ns(),
            self.client_key,
        )
        future = self.client.call_async(request)
        deadline = time.monotonic() + timeout_s
        while not future.done() and time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.01)
        if not future.done():
            self.client.remove_pending_request(future)
            return None
        return future.result()

    def until_ok(self, started: float, limit_s: float) -> dict[str, float]:
        """Seconds from ``started`` (wall) to the service seen, the first answer, the first OK."""
        from ccav_msgs.srv import GetRoute

        marks: dict[str, float] = {}
        while time.time() - started < limit_s:
            asked = time.monotonic()
            response = self.call(ASK_TIMEOUT_S)
            if self.client.service_is_ready():
                marks.setdefault("service", time.time() - started)
            if response is not None:
                marks.setdefault("answer", time.time() - started)
                if response.status == GetRoute.Response.STATUS_OK:
                    marks["ok"] = time.time() - started
                    return marks
            time.sleep(max(0.0, ASK_PERIOD_S - (time.monotonic() - asked)))
        raise SystemExit(f"no OK route within {limit_s} s ({marks})")


def router_command(spec, standby: bool) -> list[str]:
    """The launcher's command for the router: its warm standby container, or its executable."""
    from dataclasses import asdict

    from ccav_bringup.launcher import find_executable

    if not standby:
        return [find_executable(spec.package, spec.executable), *spec.ros_args()]
    return [
        find_executable("ccav_bringup", "component_container"),
        "--standby",
        "--threads",
        str(spec.threads),
        "--nodes",
        json.dumps([asdict(spec)]),
    ]


def start(command: list[str], environment: dict[str, str], standby: bool):
    process = subprocess.Popen(
        command,
        env=environment,
        stdin=subprocess.PIPE if standby else subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    return process, RouterLog(process)


def kill(process: subprocess.Popen) -> None:
    os.kill(process.pid, signal.SIGKILL)
    process.wait()


def print_log(log: RouterLog, started: float, ok_s: float) -> None:
    """The router's log lines up to its first OK route, timed from ``started``."""
    for read, line in log.lines:
        match = LOG_STAMP.search(line)
        at = float(match[1]) if match else read
        if at - started <= ok_s + 0.5:
            print(f"    {at - started:+7.3f} s  {line[:150]}")


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--scenario", default="", help="scenario YAML (default: Manhattan)")
    parser.add_argument("--restarts", type=int, default=5, help="standby wakes timed")
    parser.add_argument("--algorithm", default="two_layer")
    parser.add_argument("--limit-s", type=float, default=120.0, help="give up a round after")
    parser.add_argument(
        "--wake-when",
        choices=("warm", "waiting"),
        default="warm",
        help="wake the standby once its /diagnostics say warm, or as soon as it waits on stdin",
    )
    arguments = parser.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    print(f"load average at start: {' '.join(f'{v:.1f}' for v in os.getloadavg())}")

    from ccav_bringup.graph import bounded_memory_environment, default_params_file
    from ccav_bringup.launcher import NodeSpec
    from ccav_core.model.scenario import load_scenario
    from ccav_core.trust import identities, key_files

    scenario = load_scenario(arguments.scenario or None)
    keys_parent = pathlib.Path(tempfile.mkdtemp(prefix="bench_router_restart_"))
    atexit.register(shutil.rmtree, keys_parent, ignore_errors=True)
    keys = key_files.provision(
        keys_parent / "keys",
        identities.av_ids(4),
        range(len(scenario.bs_xy_m)),
    )
    spec = NodeSpec(
        "ccav_router",
        "router_node",
        "ccav_router.router_node:RouterNode",
        "router",
        "/ccav",
        (str(default_params_file()),),
        {"scenario": arguments.scenario, "security": "on", "keys_dir": str(keys)},
        threads=1,
    )
    environment = {**os.environ, **bounded_memory_environment()}
    prober = Prober(scenario, keys, arguments.algorithm)

    # baseline: a cold start, the process from nothing
    began = time.time()
    process, log = start(router_command(spec, standby=False), environment, standby=False)
    cold = prober.until_ok(began, arguments.limit_s)
    round_trips = []
    for _ in range(20):
        asked = time.perf_counter()
        assert prober.call(5.0) is not None, "the running router did not answer"
        round_trips.append(time.perf_counter() - asked)
    print(f"cold start -> first OK {cold['ok']:.2f} s (service {cold['service']:.2f} s)")
    print(f"route round trip, running router: median {statistics.median(round_trips) * 1e3:.1f} ms")

    standby_name = ""
    if arguments.wake_when == "warm":
        from ccav_router.standby import STANDBY_NODE_NAME

        standby_name = f"{spec.namespace}/{STANDBY_NODE_NAME}"
    figures, cpu_figures = [], []
    for round_number in range(1, arguments.restarts + 1):
        prepared = time.time()
        standby, log = start(router_command(spec, standby=True), environment, standby=True)
        while comm(standby.pid) != STANDBY_NAME:  # imports done, waiting on stdin
            if standby.poll() is not None:
                raise SystemExit("\n".join(line for _, line in log.lines))
            time.sleep(0.05)
        if standby_name:  # warm in state: its snapshot holds every gamma (its own signal)
            prober.until_warm(standby_name, arguments.limit_s)
        ready_s, ready_rss_mib = time.time() - prepared, rss_mib(standby.pid)
        kill(process)
        prober.until_service_gone(arguments.limit_s)
        woken, woken_cpu_s = time.time(), cpu_s(standby.pid)
        standby.stdin.write("start\n")
        standby.stdin.close()
        marks = prober.until_ok(woken, arguments.limit_s)
        answer_cpu_s = cpu_s(standby.pid) - woken_cpu_s
        figures.append(marks["ok"])
        cpu_figures.append(answer_cpu_s)
        print(
            f"round {round_number}: standby {arguments.wake_when} {ready_s:.2f} s after its "
            f"start, RSS {ready_rss_mib:.1f} MiB; wake -> service {marks['service']:.2f} s, "
            f"first answer {marks['answer']:.2f} s, first OK {marks['ok']:.2f} s, "
            f"{answer_cpu_s:.2f} s of its CPU (load {os.getloadavg()[0]:.1f})"
        )
        print_log(log, woken, marks["ok"])
        process = standby
    print(f"woken router's RSS after its first OK route: {rss_mib(process.pid):.1f} MiB")
    kill(process)
    print(
        f"wake -> first OK: median {statistics.median(figures):.2f} s, max {max(figures):.2f} s "
        f"of {len(figures)}; {statistics.median(figures) / cold['ok']:.2f} of the cold start; "
        f"its CPU median {statistics.median(cpu_figures):.2f} s, max {max(cpu_figures):.2f} s"
    )
    print(f"load average at end: {' '.join(f'{v:.1f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
