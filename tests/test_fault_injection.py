"""Fault injection: kill -9 the router, the rate map, the controllers, the recorder and the fleet
itself while the fleet drives; each is restarted, nothing else dies, service and state come back
(the restarted fleet resumes its trips from its journal, without a second survey).

One graph (`ccav launch --simulate`, small scenario) serves every kill in turn. Measured and
printed (run with -s): kill-to-service and restart-to-service times per node.
"""

from __future__ import annotations

import json
import math
import os
import pathlib
import signal
import subprocess
import time

import pytest
import yaml
from conftest import (
    SMALL_SCENARIO,
    pid_alive,
    spin_until,
    start_graph,
    stop_graph,
    tree_cpu_s,
    wait_for,
)
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.executors import SingleThreadedExecutor

from ccav_bringup.bag import bag_info, recover
from ccav_bringup.graph import RATEMAP_CHECKPOINT, default_params_file
from ccav_bringup.launcher import NodeSpec, find_executable
from ccav_core import checkpoint
from ccav_core.model.scenario import load_scenario
from ccav_core.trust import identities, key_files
from ccav_msgs.msg import AvState, CellControl, GammaCellMap, RateReportArray
from ccav_msgs.srv import GetRoute
from ccav_ros.message_signing import sign_client_request
from ccav_ros.qos import MAP_QOS, SERVICE_QOS, STREAM_QOS

pytestmark = pytest.mark.ros

# router process up (warm standby woken) -> first OK route: the goal is 2 s of wall time, a
# figure of the machine's load (docs/robustness.md: bench_router_restart.py measures it); the
# test bounds the router's own work for it instead, its CPU time from the restart to the first
# OK route, which load does not inflate: its warm standby built the snapshot from the
# transient-local maps before the wake (0.02-0.12 s measured; a rebuild after the wake took
# seconds); without any snapshot it never answers (the wait for the route fails).
ROUTER_RESTART_CPU_S = 1.0
CHECKPOINT_PERIOD_S = 1.0
EXECUTABLES = (
    "ratemap_node",
    "router_node",
    "allocator_node",
    "component_container",
    "recorder_node",
    "fleet_node",
)


def executable_of(pid: int) -> str | None:
    """Which of EXECUTABLES a process runs (a woken warm standby: its node's), None for a
    standby not woken (still importing, or waiting) or a process that is gone."""
    try:
        comm = pathlib.Path(f"/proc/{pid}/comm").read_text().strip()
        argv = pathlib.Path(f"/proc/{pid}/cmdline").read_bytes().decode().split("\0")
    except (FileNotFoundError, ProcessLookupError):  # gone before or while it is read
        return None
    if "--standby" in argv:  # woken, it takes its node's name
        spec = json.loads(argv[argv.index("--nodes") + 1])[0]
        return spec["executable"] if comm == spec["name"][:15] else None
    return next((name for name in EXECUTABLES if any(a.endswith(name) for a in argv[:2])), None)


def node_pids(launcher_pid: int) -> dict[str, int]:
    """The launcher's running children by executable (one each; waiting standbys left out)."""
    path = pathlib.Path(f"/proc/{launcher_pid}/task/{launcher_pid}/children")
    pids = {}
    for pid in map(int, path.read_text().split()):
        name = executable_of(pid)
        if name is not None and pid_alive(pid):
            pids[name] = pid
    return pids


class Probe:
    """The test's window on the graph: cell maps, cell control, AV states, the route service."""

    def __init__(self, node, keys_dir: pathlib.Path) -> None:
        self.node, self.keys_dir = node, keys_dir  # the run's keys (route requests are signed)
        self.cell_maps: list[tuple[float, object]] = []  # (monotonic receive time, message)
        self.controls: list[float] = []
        self.av_states = 0
        self.fleet_status: dict[str, str] = {}  # the fleet's last /diagnostics values
        node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, 10)
        node.create_subscription(
            GammaCellMap,
            "/ccav/cell_maps/gamma_55",
            lambda m: self.cell_maps.append((time.monotonic(), m)),
            MAP_QOS,
        )
        node.create_subscription(
            CellControl,
            "/ccav/bs_0/cell_control",
            lambda _m: self.controls.append(time.monotonic()),
            MAP_QOS,
        )
        node.create_subscription(AvState, "/ccav/av_states", self._on_state, STREAM_QOS)
        self.client = node.create_client(GetRoute, "/ccav/get_route", qos_profile=SERVICE_QOS)
        self.executor = SingleThreadedExecutor(context=node.context)
        self.executor.add_node(node)

    def _on_state(self, _message) -> None:
        self.av_states += 1

    def _on_diagnostics(self, message: DiagnosticArray) -> None:
        for status in message.status:
            if status.name == "/ccav/fleet":
                self.fleet_status = {kv.key: kv.value for kv in status.values}

    def spin_until(self, predicate, timeout_s: float, what: str):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.02)
            value = predicate()
            if value:
                return value
        raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")

    def route_ok(self, start: int, goal: int, timeout_s: float = 0.2) -> bool:
        """One GetRoute call, signed as the run's route client client_cli; True when it
        answered STATUS_OK within timeout_s."""
        if not self.client.service_is_ready():
            self.executor.spin_once(timeout_sec=0.02)
            return False
        key = key_files.load_keyring(self.keys_dir / key_files.KEYRING_FILE).clients[
            identities.CLI_CLIENT
        ]
        request = sign_client_request(
            GetRoute.Request(start_intersection=start, goal_intersection=goal, gamma_mbps=55.0),
            identities.CLI_CLIENT,
            "/ccav/get_route",
            time.time_ns(),
            key,
        )
        future = self.client.call_async(request)
        deadline = time.monotonic() + timeout_s
        while not future.done() and time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.01)
        if not future.done():
            self.client.remove_pending_request(future)
            return False
        return future.result().status == GetRoute.Response.STATUS_OK


def fault_params(tmp_path: pathlib.Path) -> pathlib.Path:
    """The default parameters, with a fleet that drives longer than the test and 1 s checkpoints."""
    params = yaml.safe_load(default_params_file().read_text())
    params["/ccav/fleet"]["ros__parameters"]["trips_per_algorithm"] = 1000
    params["/ccav/ratemap"]["ros__parameters"]["checkpoint_period_s"] = CHECKPOINT_PERIOD_S
    path = tmp_path / "fault.params.yaml"
    path.write_text(yaml.safe_dump(params))
    return path


def kill_and_wait_for_restart(
    launcher_pid: int, pids: dict[str, int], name: str
) -> tuple[float, float]:
    """kill -9 one node; return (kill time, time its new process was seen), both monotonic."""
    os.kill(pids[name], signal.SIGKILL)
    killed_s = time.monotonic()
    new = wait_for(
        lambda: (p := node_pids(launcher_pid).get(name)) and p != pids[name] and p,
        timeout_s=20.0,
        period_s=0.01,
        what=f"a new {name} process",
    )
    restarted_s = time.monotonic()
    others = {n: p for n, p in pids.items() if n != name}
    assert all(pid_alive(p) for p in others.values()), f"killing {name} took others down"
    assert {n: p for n, p in node_pids(launcher_pid).items() if n != name} == others
    pids[name] = new
    return killed_s, restarted_s


def test_killed_nodes_are_restarted_and_state_and_service_come_back(ros_probe, tmp_path) -> None:
    bag = tmp_path / "graph.mcap"
    state = tmp_path / "graph.state" / RATEMAP_CHECKPOINT
    launcher = start_graph(
        tmp_path, "--simulate", "--params-file", str(fault_params(tmp_path)), "--bag", str(bag)
    )
    timings: dict[str, str] = {}
    try:
        probe = Probe(ros_probe, bag.with_suffix(".keys"))
        probe.spin_until(lambda: probe.av_states > 0, 180.0, "the fleet's trips")
        pids = node_pids(launcher.pid)
        assert set(pids) == set(EXECUTABLES)
        cells = max(probe.cell_maps[-1][1].cells, key=lambda c: len(c.intersection_ids))
        start, goal = cells.intersection_ids[0], cells.intersection_ids[-1]
        probe.spin_until(
            lambda: probe.route_ok(start, goal), 10.0, "a route inside the largest cell"
        )

        # router: rebuilds from the transient-local cell maps and ESM
        killed_s, restarted_s = kill_and_wait_for_restart(launcher.pid, pids, "router_node")
        restarted_cpu_s = tree_cpu_s(pids["router_node"], resolution_s=0.01)
        probe.spin_until(lambda: probe.route_ok(start, goal), 30.0, "the restarted router's route")
        served_s = time.monotonic()
        work_s = tree_cpu_s(pids["router_node"], resolution_s=0.01) - restarted_cpu_s
        assert "warm standby" in (tmp_path / "launcher.log").read_text()
        timings["router"] = (
            f"kill -> OK route {served_s - killed_s:.2f} s, "
            f"restart -> OK route {served_s - restarted_s:.2f} s ({work_s:.2f} s of its CPU)"
        )
        assert work_s < ROUTER_RESTART_CPU_S, timings["router"]

        # rate map: restores its estimator from the checkpoint (every survey report at least)
        converged_reports = probe.cell_maps[-1][1].reports_used
        checkpointed = wait_for(
            lambda: (
                (n := int(checkpoint.load(state, "ratemap_estimator")[0]["reports_accepted"]))
                >= converged_reports
                and n
            ),
            timeout_s=5 * CHECKPOINT_PERIOD_S,
            what="a checkpoint",
        )
        killed_s, restarted_s = kill_and_wait_for_restart(launcher.pid, pids, "ratemap_node")
        restored = probe.spin_until(
            lambda: next((m for t, m in probe.cell_maps if t > killed_s), None),
            30.0,
            "a cell map of the restarted rate map",
        )
        served_s = time.monotonic()
        assert restored.reports_used >= checkpointed >= converged_reports > 0
        assert probe.route_ok(start, goal, timeout_s=5.0)
        timings["ratemap"] = (
            f"kill -> cell map {served_s - killed_s:.2f} s, restart -> cell map "
            f"{served_s - restarted_s:.2f} s, restored {restored.reports_used} reports "
            f"(checkpoint held {checkpointed})"
        )

        # the 21 (here 2) controllers, composed in one container
        killed_s, restarted_s = kill_and_wait_for_restart(launcher.pid, pids, "component_container")
        probe.spin_until(
            lambda: probe.controls and probe.controls[-1] > restarted_s,
            30.0,
            "cell control of the restarted controllers",
        )
        served_s = time.monotonic()
        timings["controllers"] = (
            f"kill -> cell control {served_s - killed_s:.2f} s, "
            f"restart -> cell control {served_s - restarted_s:.2f} s"
        )

        # recorder: a new split file, the killed one kept
        killed_s, restarted_s = kill_and_wait_for_restart(launcher.pid, pids, "recorder_node")
        split = tmp_path / "graph_1.mcap"
        wait_for(
            lambda: split.exists() and split.stat().st_size > 0,
            timeout_s=20.0,
            what="the recorder's split",
        )
        timings["recorder"] = f"kill -> new file {time.monotonic() - killed_s:.2f} s"
        recorded = {
            "/ccav/av_states",
            "/ccav/cell_maps/gamma_55",
        }  # the latter re-sent: transient local
        wait_for(  # a liveness bound: the killed recorder's reliable readers are unmatched only
            # after the DDS lease (~20 s), while the fleet's publishes to them can block
            lambda: recorded <= {t.topic for t in bag_info(split).topics},
            timeout_s=90.0,
            what="the new recorder recording the graph",
        )
        states_before = probe.av_states
        probe.spin_until(
            lambda: probe.av_states > states_before + 10, 20.0, "the fleet still driving"
        )

        # the fleet: restarted, it resumes its planned trips (no survey: it would take minutes)
        killed_s, restarted_s = kill_and_wait_for_restart(launcher.pid, pids, "fleet_node")
        probe.spin_until(  # the restarted fleet's own status (the old one's counted no resume)
            lambda: (
                probe.fleet_status.get("fleet_resumed") == "1"
                and probe.fleet_status.get("phase") == "trips"
            ),
            120.0,
            "the restarted fleet back at its trips",
        )
        resumed_s = time.monotonic()
        done_before = int(probe.fleet_status["trips_done"])
        assert done_before > 0  # the trips recorded before the kill count, none again
        states_before = probe.av_states
        probe.spin_until(
            lambda: probe.av_states > states_before, 60.0, "the restarted fleet driving"
        )
        timings["fleet"] = (
            f"kill -> trips resumed {resumed_s - killed_s:.2f} s ({done_before} trips done "
            f"before), restart -> trips resumed {resumed_s - restarted_s:.2f} s"
        )
        assert set(node_pids(launcher.pid).items()) == set(pids.items())
    finally:
        status = stop_graph(launcher)
        log = (tmp_path / "launcher.log").read_text()
        print("\n" + "\n".join(f"{node}: {text}" for node, text in timings.items()))
    assert status == 0, log[-3000:]
    assert not [p for p in pids.values() if pid_alive(p)]
    assert log.count("restarted ") == 5 and log.count("warm standby") == 2, log[
        -3000:
    ]  # router, rate map
    torn, second = bag_info(bag), bag_info(split)
    assert not torn.complete and torn.message_count > 0  # killed: readable up to its last flush
    assert recover(bag, tmp_path / "recovered.mcap") == torn.message_count
    assert bag_info(tmp_path / "recovered.mcap").complete
    assert second.complete and {t.topic for t in second.topics} >= recorded


def test_rate_map_ignores_a_corrupt_checkpoint_and_restores_a_good_one(ros_probe, tmp_path) -> None:
    """A damaged file is reported (log + /diagnostics) and ignored; a clean stop checkpoints, and
    the next start publishes the restored reports before any new one arrives."""
    path = tmp_path / "state" / RATEMAP_CHECKPOINT
    path.parent.mkdir()
    path.write_bytes(
        b'{"format": "ccav-checkpoint", "version": 1, "kind": "ratemap_estimator", '
        b'"payload_bytes": 4, "sha256": "0"}\nABCD'
    )
    spec = NodeSpec(
        "ccav_ratemap",
        "ratemap_node",
        "",
        "ratemap",
        parameters={
            "scenario": str(SMALL_SCENARIO),
            "recompute_period_s": 0.2,
            "checkpoint_path": str(path),
            "checkpoint_period_s": 0.5,
        },
    )
    maps, diagnostics = [], []
    ros_probe.create_subscription(GammaCellMap, "/ccav/cell_maps/gamma_55", maps.append, MAP_QOS)
    ros_probe.create_subscription(
        DiagnosticArray,
        "/diagnostics",
        lambda m: diagnostics.extend(s for s in m.status if s.name == "/ccav/ratemap"),
        10,
    )
    batches = ros_probe.create_publisher(RateReportArray, "/ccav/rate_report_batches", STREAM_QOS)

    def start(log: str) -> subprocess.Popen:
        return subprocess.Popen(
            [find_executable(spec.package, spec.executable), *spec.ros_args()],
            env=dict(os.environ),
            stdout=open(tmp_path / log, "w"),
            stderr=subprocess.STDOUT,
        )

    def counter(key: str) -> int | None:
        return (
            next((int(kv.value) for kv in diagnostics[-1].values if kv.key == key), None)
            if diagnostics
            else None
        )

    x, y = load_scenario(str(SMALL_SCENARIO)).network.intersection_xy_m[5] + [40.0, 0.0]
    good = 30
    first = start("first.log")
    try:
        spin_until(
            ros_probe,
            lambda: counter("rejected_checkpoint_checksum") == 1,
            what="the corrupt file reported",
        )
        spin_until(
            ros_probe, lambda: batches.get_subscription_count(), what="the rate map's subscription"
        )
        batches.publish(
            RateReportArray(
                bs_ids=[0] * good,
                x_m=[x] * good,
                y_m=[y] * good,
                speeds_mps=[10.0] * good,
                rates_mbps=[80.0] * good,
                segment_ids=[-1] * good,
                offsets_m=[math.nan] * good,
                stamps_ns=[0] * good,
                av_ids=["a"] * good,
            )
        )
        spin_until(
            ros_probe, lambda: maps and maps[-1].reports_used == good, what="the reports accepted"
        )
    finally:
        first.send_signal(signal.SIGINT)
        assert first.wait(timeout=30) == 0, (tmp_path / "first.log").read_text()
    assert "ignoring checkpoint (checksum)" in (tmp_path / "first.log").read_text()
    assert (
        int(checkpoint.load(path, "ratemap_estimator")[0]["reports_accepted"]) == good
    )  # written on stop
    maps.clear()
    second = start("second.log")
    try:
        restored = spin_until(ros_probe, lambda: maps and maps[-1], what="the restored cell map")
        assert restored.reports_used == good
    finally:
        second.send_signal(signal.SIGINT)
        assert second.wait(timeout=30) == 0
