"""The launcher starts a graph of real node processes and stops it with no orphans left."""
from __future__ import annotations

import os
import pathlib
import signal
import subprocess

import pytest

from ccav_bringup.bag import bag_info
from conftest import graph_node_names, pid_alive, start_graph, wait_for

pytestmark = pytest.mark.ros

GRAPH = {"/ccav/ratemap", "/ccav/router", "/ccav/allocator", "/ccav/bs_0/cell_controller",
         "/ccav/bs_1/cell_controller", "/ccav/recorder"}


def start_launcher(tmp_path: pathlib.Path, *options: str) -> subprocess.Popen:
    return start_graph(tmp_path, "--bag", str(tmp_path / "graph.mcap"), *options)


def children(pid: int) -> list[int]:
    path = pathlib.Path(f"/proc/{pid}/task/{pid}/children")
    return [int(p) for p in path.read_text().split()] if path.exists() else []


def environment_of(pid: int) -> dict[str, str]:
    raw = pathlib.Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
    return dict(item.decode().split("=", 1) for item in raw if b"=" in item)


def test_launcher_starts_every_node_as_a_process_and_sigint_stops_all(ros_probe, tmp_path) -> None:
    launcher = start_launcher(tmp_path)
    try:
        wait_for(lambda: GRAPH <= graph_node_names(ros_probe), what="the whole graph")
        pids = children(launcher.pid)
        assert len(pids) == len(GRAPH)  # one process per node, one controller per BS
        for pid in pids:
            assert environment_of(pid)["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
            assert environment_of(pid)["ROS_DOMAIN_ID"] == os.environ["ROS_DOMAIN_ID"]
        launcher.send_signal(signal.SIGINT)
        assert launcher.wait(timeout=60) == 0, (tmp_path / "launcher.log").read_text()
        assert not [pid for pid in pids if pid_alive(pid)]
    finally:
        launcher.kill()
    info = bag_info(tmp_path / "graph.mcap")
    assert info.complete  # the recorder finalised the file on the way down


def test_composed_graph_has_the_same_nodes_in_fewer_processes(ros_probe, tmp_path) -> None:
    launcher = start_launcher(tmp_path, "--compose", "all")
    try:
        wait_for(lambda: GRAPH <= graph_node_names(ros_probe), what="the composed graph")
        pids = children(launcher.pid)
        assert len(pids) == 2  # one component container + the recorder
        launcher.send_signal(signal.SIGTERM)
        assert launcher.wait(timeout=60) == 0, (tmp_path / "launcher.log").read_text()
        assert not [pid for pid in pids if pid_alive(pid)]
    finally:
        launcher.kill()
    assert bag_info(tmp_path / "graph.mcap").complete


def test_a_node_that_dies_is_reported_and_the_launcher_fails(ros_probe, tmp_path) -> None:
    launcher = start_launcher(tmp_path)
    try:
        wait_for(lambda: GRAPH <= graph_node_names(ros_probe), what="the whole graph")
        pids = children(launcher.pid)
        router = next(pid for pid in pids if "router_node" in pathlib.Path(f"/proc/{pid}/cmdline").read_text())
        os.kill(router, signal.SIGKILL)
        assert launcher.wait(timeout=60) == 1
        assert not [pid for pid in pids if pid_alive(pid)]
    finally:
        launcher.kill()
    log = (tmp_path / "launcher.log").read_text()
    assert "/ccav/router" in log and "killed by signal 9" in log
    assert bag_info(tmp_path / "graph.mcap").complete


def test_a_node_refuses_to_start_without_a_discovery_range(tmp_path) -> None:
    from ccav_bringup.launcher import find_executable
    from ccav_ros.runtime import EXIT_NO_DISCOVERY_RANGE

    environment = {k: v for k, v in os.environ.items() if k != "ROS_AUTOMATIC_DISCOVERY_RANGE"}
    result = subprocess.run([find_executable("ccav_router", "router_node")], env=environment,
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == EXIT_NO_DISCOVERY_RANGE
    assert "ROS_AUTOMATIC_DISCOVERY_RANGE is not set" in result.stderr
