"""What an oversized GetRoutes request costs the router (docs/security.md).

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_oversized_request.py
       [--size-mb M] [--repeats N] [--domain ID]

Starts the router alone (security on, fresh keys, the Manhattan scenario) twice, in the
launcher's environment (ccav_bringup.graph.bounded_memory_environment): with the graph's Fast DDS
profile (config/nodes_fastdds.xml: the route services' request readers preallocated, so a
request above the bounded type's size is refused at its first fragment), then with the same
profile less those request readers (dynamic payloads, as every reader before). A rogue writer
(scripts/rogue_request.py) on /ccav/get_routes' request topic sends, --repeats (5) times each,
alternately: a GetRoutes request of --size-mb (50) MB followed by a small one (8 kB, within the
bounds, unsigned), and the small one alone (the same-run baseline). Each round's cost is the
router's CPU (every thread: /proc/PID/task/*/schedstat) from the first write until the router
has counted the small request (rejected_client_unsigned on its /diagnostics), whose wait for
the next diagnostics publication both rounds share. Prints, per profile, the median (max) of
each round and the oversized request's cost (median difference), and whether the router counted
the oversized request (taken) or not (refused below it).
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ElementTree

from rogue_request import RawRequestWriter, route_batch_cdr

SMALL_BYTES = 8_000
FASTDDS_NAMESPACE = "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"
REQUEST_TOPIC_PREFIX = "rq/"
COUNTER = "rejected_client_unsigned"


def cpu_ns(pid: int) -> int:
    """CPU [ns] of every thread of process ``pid`` so far."""
    total = 0
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            with open(f"/proc/{pid}/task/{tid}/schedstat") as stat:
                total += int(stat.read().split()[0])
        except OSError:  # the thread ended
            continue
    return total


def without_request_readers(profile: pathlib.Path, directory: pathlib.Path) -> pathlib.Path:
    """``profile`` less its service request readers' profiles, written into ``directory``."""
    ElementTree.register_namespace("", FASTDDS_NAMESPACE)
    tree = ElementTree.parse(profile)
    profiles = tree.getroot().find(f"{{{FASTDDS_NAMESPACE}}}profiles")
    for reader in profiles.findall(f"{{{FASTDDS_NAMESPACE}}}data_reader"):
        if reader.get("profile_name", "").startswith(REQUEST_TOPIC_PREFIX):
            profiles.remove(reader)
    path = directory / "nodes_fastdds_dynamic_requests.xml"
    tree.write(path)
    return path


def start_router(directory: pathlib.Path, keys: pathlib.Path, profile: pathlib.Path):
    from ccav_bringup.graph import bounded_memory_environment
    from ccav_bringup.launcher import NodeSpec, find_executable

    spec = NodeSpec(
        "ccav_router",
        "router_node",
        "",
        "router",
        parameters={"security": "on", "keys_dir": str(keys)},
    )
    environment = {
        **os.environ,
        **bounded_memory_environment(),
        "FASTRTPS_DEFAULT_PROFILES_FILE": str(profile),
    }
    log = open(directory / f"router_{profile.stem}.log", "w")
    return subprocess.Popen(
        [find_executable(spec.package, spec.executable), *spec.ros_args()],
        env=environment,
        stdout=log,
        stderr=subprocess.STDOUT,
    )


def measure(profile: pathlib.Path, directory, keys, size_bytes: int, repeats: int, domain: int):
    """(oversized-round costs [s], small-round costs [s], oversized requests counted)."""
    import rclpy
    import rclpy.executors
    from diagnostic_msgs.msg import DiagnosticArray

    from ccav_msgs.srv import GetRoutes

    router = start_router(directory, keys, profile)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node("bench_oversized_request", context=context)
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    counted = [0]

    def on_diagnostics(message) -> None:
        for status in message.status:
            if status.name == "/ccav/router":
                values = {kv.key: kv.value for kv in status.values}
                counted[0] = int(values.get(COUNTER, counted[0]))

    node.create_subscription(DiagnosticArray, "/diagnostics", on_diagnostics, 10)
    client = node.create_client(GetRoutes, "/ccav/get_routes")
    rogue = RawRequestWriter(node, GetRoutes, "/ccav/get_routes")
    big, small = route_batch_cdr(size_bytes), route_batch_cdr(SMALL_BYTES)
    try:
        while not (client.service_is_ready() and rogue.matched()):
            executor.spin_once(timeout_sec=0.1)

        def round_s(first: bytes | None) -> float:
            expected = counted[0] + 1
            before = cpu_ns(router.pid)
            if first is not None:
                rogue.write(first)
            rogue.write(small)
            while counted[0] < expected:
                executor.spin_once(timeout_sec=0.01)
            return (cpu_ns(router.pid) - before) / 1e9

        round_s(None)  # warm-up
        start_count = counted[0]
        oversized, alone = [], []
        for _ in range(repeats):
            oversized.append(round_s(big))
            alone.append(round_s(None))
        taken = counted[0] - start_count - 2 * repeats
        return oversized, alone, taken
    finally:
        rogue.close()
        node.destroy_node()
        rclpy.shutdown(context=context)
        router.terminate()
        router.wait(timeout=30)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size-mb", type=float, default=50.0, help="the oversized request [MB]")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 48)))
    arguments = parser.parse_args()
    os.environ["ROS_DOMAIN_ID"] = str(arguments.domain)

    from ccav_bringup.graph import NODES_FASTDDS_PROFILES, share_file
    from ccav_core.model.scenario import load_scenario
    from ccav_core.trust import identities, key_files

    scenario = load_scenario()
    directory = pathlib.Path(tempfile.mkdtemp(prefix="ccav_bench_oversized_request_"))
    keys = key_files.provision(
        directory / "keys", identities.av_ids(1), range(len(scenario.bs_xy_m))
    )
    graph = share_file("ccav_bringup", NODES_FASTDDS_PROFILES)
    size = int(arguments.size_mb * 1e6)
    print(f"router alone (Manhattan, security on); {arguments.repeats} rounds each; "
          f"oversized {size / 1e6:.1f} MB, small {SMALL_BYTES / 1e3:.0f} kB")  # fmt: skip
    for label, profile in (
        ("graph profile (request readers preallocated)", graph),
        ("request readers dynamic", without_request_readers(graph, directory)),
    ):
        load = os.getloadavg()[0]
        oversized, alone, taken = measure(
            profile, directory, keys, size, arguments.repeats, arguments.domain
        )
        cost = statistics.median(o - a for o, a in zip(oversized, alone, strict=True))
        print(f"{label}: oversized + small {statistics.median(oversized) * 1e3:.1f} "
              f"({max(oversized) * 1e3:.1f}) ms, small alone {statistics.median(alone) * 1e3:.1f} "
              f"({max(alone) * 1e3:.1f}) ms; the oversized request's cost {cost * 1e3:.1f} ms; "
              f"oversized requests counted by the router {taken} of {arguments.repeats}; "
              f"load {load:.1f} -> {os.getloadavg()[0]:.1f}")  # fmt: skip
    print(f"logs in {directory}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
