"""Multi-host for real: the rate map and router on one "host", a client on another, over DDS.

Two network namespaces joined by a veth pair (10.203.x.0/24, both ends inside namespaces, no
route anywhere else: nothing leaves them). Host A runs the rate map and the router; host B a
probe (tests/helpers/multihost_probe.py) that publishes a survey's rate reports and calls
/ccav/get_route. Inside the namespaces only: ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET (multicast
discovery over the veth) and FASTDDS_BUILTIN_TRANSPORTS=UDPv4 (no shared memory, which would
bypass the network between processes of one machine, as two hosts cannot). Skipped, with the
reason, where namespaces cannot be created (not root, no iproute2, no CAP_NET_ADMIN).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import pytest
from conftest import HELPERS, SMALL_SCENARIO

from ccav_bringup.graph import ccav_graph, default_params_file
from ccav_bringup.launcher import plan_processes

pytestmark = pytest.mark.ros


def ip(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", *args], capture_output=True, text=True, timeout=30)


def veth_bytes(namespace: str, device: str) -> tuple[int, int]:
    """(received, transmitted) bytes of a device inside a namespace."""
    result = subprocess.run(
        [
            "ip",
            "netns",
            "exec",
            namespace,
            "cat",
            f"/sys/class/net/{device}/statistics/rx_bytes",
            f"/sys/class/net/{device}/statistics/tx_bytes",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    received, transmitted = map(int, result.stdout.split())
    return received, transmitted


@pytest.fixture
def two_hosts():
    """Namespaces A and B (names with this pid), veth 10.203.<pid % 250>.1/.2; removed always."""
    if os.geteuid() != 0:
        pytest.skip("network namespaces need root (CAP_NET_ADMIN)")
    if shutil.which("ip") is None:
        pytest.skip("iproute2 (`ip`) is not installed")
    pid = os.getpid()
    a, b, veth_a, veth_b = f"ccav_mh_{pid}_a", f"ccav_mh_{pid}_b", f"cva{pid}", f"cvb{pid}"
    subnet = f"10.203.{pid % 250}"
    created = []
    try:
        for namespace in (a, b):
            result = ip("netns", "add", namespace)
            if result.returncode != 0:
                pytest.skip(f"cannot create a network namespace: {result.stderr.strip()}")
            created.append(namespace)
        steps = [
            ("link", "add", veth_a, "type", "veth", "peer", "name", veth_b),
            ("link", "set", veth_a, "netns", a),
            ("link", "set", veth_b, "netns", b),
        ]
        for namespace, device, address in ((a, veth_a, f"{subnet}.1"), (b, veth_b, f"{subnet}.2")):
            steps += [
                ("-n", namespace, "addr", "add", f"{address}/24", "dev", device),
                ("-n", namespace, "link", "set", device, "up"),
                ("-n", namespace, "link", "set", "lo", "up"),
                ("-n", namespace, "route", "add", "224.0.0.0/4", "dev", device),
            ]  # DDS discovery multicast
        for step in steps:
            result = ip(*step)
            if result.returncode != 0:
                pytest.skip(
                    f"cannot set up the veth pair (`ip {' '.join(step)}`): {result.stderr.strip()}"
                )
        yield {"a": a, "b": b, "veth_a": veth_a, "veth_b": veth_b, "subnet": subnet}
    finally:
        for namespace in created:
            ip("netns", "delete", namespace)  # removes the veth pair with it


def in_namespace(namespace: str, command: list[str], **options) -> subprocess.Popen:
    environment = {
        **os.environ,
        "ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET",
        "FASTDDS_BUILTIN_TRANSPORTS": "UDPv4",
    }
    return subprocess.Popen(
        ["ip", "netns", "exec", namespace, *command], env=environment, **options
    )


def test_reports_and_routes_cross_between_two_hosts(two_hosts, ros_domain, tmp_path) -> None:
    specs = ccav_graph([], default_params_file(), scenario=str(SMALL_SCENARIO))
    services = plan_processes([s for s in specs if s.name in ("ratemap", "router")])
    assert {p.label for p in services} == {"/ccav/ratemap", "/ccav/router"}
    before_a = veth_bytes(two_hosts["a"], two_hosts["veth_a"])
    nodes = [
        in_namespace(
            two_hosts["a"],
            p.command,
            stdout=open(tmp_path / f"{p.label.split('/')[-1]}.log", "w"),
            stderr=subprocess.STDOUT,
        )
        for p in services
    ]
    try:
        probe = in_namespace(
            two_hosts["b"],
            [
                sys.executable,
                str(HELPERS / "multihost_probe.py"),
                str(SMALL_SCENARIO),
                "--timeout",
                "90",
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        out, err = probe.communicate(timeout=120)
        assert probe.returncode == 0, err[-3000:]
        assert all(node.poll() is None for node in nodes)  # the services kept serving
    finally:
        for node in nodes:
            node.terminate()
        for node in nodes:
            try:
                node.wait(timeout=20)
            except subprocess.TimeoutExpired:
                node.kill()
    result = json.loads(out.strip().splitlines()[-1])
    assert (
        result["reports_used"] == result["reports_sent"] > 10_000
    )  # every report crossed, none lost
    assert result["status"] == 0 and result["segments"] and result["covered_fraction"] == 1.0
    received, transmitted = (
        after - earlier
        for after, earlier in zip(veth_bytes(two_hosts["a"], two_hosts["veth_a"]), before_a)
    )
    # each report is > 40 bytes of CDR on the wire: the reports came over the veth, not shared memory
    assert received > 40 * result["reports_sent"] and transmitted > 0
    print(
        f"\nmultihost: {result['reports_sent']} reports B -> A, all used; route {result['start']} -> "
        f"{result['goal']} OK ({len(result['segments'])} segments); veth A received {received} B, sent {transmitted} B"
    )
