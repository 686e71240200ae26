"""Router service latency: /ccav/get_route round trips from separate client processes.

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_router_service.py [--calls N]

Starts the router on the default Manhattan scenario, feeds it the radio model's cell maps,
then times N sequential calls from 1 client process and from 8 concurrent client processes
(p50 / p99 round trip, failures). Baseline measured in the same run: the same queries answered
in-process by ccav_core.routing.facade.route (no ROS), so the service overhead is also a ratio.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

ALGORITHM = "two_layer"


def client(calls: int, seed: int) -> None:
    import rclpy

    from ccav_msgs.srv import GetRoute
    from ccav_ros.qos import SERVICE_QOS

    rclpy.init()
    node = rclpy.create_node(f"bench_client_{seed}")
    service = node.create_client(GetRoute, "/ccav/get_route", qos_profile=SERVICE_QOS)
    service.wait_for_service(timeout_sec=60)
    rng = np.random.default_rng(seed)
    latencies, failures = [], 0
    for _ in range(calls):
        start, goal = (int(v) for v in rng.integers(0, 561, size=2))
        began = time.perf_counter()
        future = service.call_async(
            GetRoute.Request(
                start_intersection=start,
                goal_intersection=goal,
                gamma_mbps=55.0,
                algorithm=ALGORITHM,
            )
        )
        rclpy.spin_until_future_complete(node, future, timeout_sec=10)
        if future.result() is None or future.result().status not in (
            0,
            1,
        ):  # OK or NO_ROUTE are answers
            failures += 1
        else:
            latencies.append(time.perf_counter() - began)
    print(json.dumps({"latencies_s": latencies, "failures": failures}), flush=True)
    node.destroy_node()
    rclpy.shutdown()


def run_clients(count: int, calls: int) -> tuple[list[float], int]:
    processes = [
        subprocess.Popen(
            [sys.executable, __file__, "--client", str(calls), "--seed", str(100 + i)],
            stdout=subprocess.PIPE,
            text=True,
        )
        for i in range(count)
    ]
    latencies, failures = [], 0
    for process in processes:
        out, _ = process.communicate(timeout=600)
        result = json.loads(out.strip().splitlines()[-1])
        latencies += result["latencies_s"]
        failures += result["failures"]
    return latencies, failures


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--calls", type=int, default=200, help="calls per client")
    parser.add_argument("--client", type=int, help=argparse.SUPPRESS)
    parser.add_argument("--seed", type=int, default=0, help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    if arguments.client is not None:
        client(arguments.client, arguments.seed)
        return
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ.setdefault("ROS_DOMAIN_ID", "78")
    import rclpy

    from ccav_bringup.launcher import NodeSpec, find_executable
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps
    from ccav_core.routing.facade import build_snapshot, route
    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.conversions import cell_map_to_msg, gamma_topic
    from ccav_ros.qos import MAP_QOS

    scenario = load_scenario()
    maps = model_cell_maps(scenario, scenario.gamma_levels_mbps)
    snapshot = build_snapshot(scenario.network, scenario.esm_speeds_mps, maps)
    rng = np.random.default_rng(100)
    in_process = []
    for _ in range(arguments.calls):
        start, goal = (int(v) for v in rng.integers(0, 561, size=2))
        began = time.perf_counter()
        route(snapshot, start, goal, 55.0, ALGORITHM)
        in_process.append(time.perf_counter() - began)
    spec = NodeSpec("ccav_router", "router_node", "", "router")
    router = subprocess.Popen(
        [find_executable(spec.package, spec.executable), *spec.ros_args()],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    rclpy.init()
    node = rclpy.create_node("bench_maps")
    publishers = [
        node.create_publisher(GammaCellMap, f"/ccav/{gamma_topic(m.gamma_mbps)}", MAP_QOS)
        for m in maps
    ]
    for publisher, cell_map in zip(publishers, maps):
        publisher.publish(
            cell_map_to_msg(cell_map, node.get_clock().now().to_msg(), scenario.bin_length_m, 0)
        )
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:  # transient local: the router gets them once it is up
        rclpy.spin_once(node, timeout_sec=0.1)
    try:
        base_p50 = float(np.median(in_process))
        print(
            f"baseline: in-process route(), {arguments.calls} queries: p50 {base_p50 * 1e3:.3f} ms"
        )
        print(
            f"{'clients':>7} {'calls':>6} {'failed':>6} {'p50 ms':>8} {'p99 ms':>8} {'p50 / baseline':>15}"
        )
        for count in (1, 8):
            latencies, failures = run_clients(count, arguments.calls)
            p50, p99 = np.percentile(latencies, [50, 99])
            print(
                f"{count:>7} {count * arguments.calls:>6} {failures:>6} {p50 * 1e3:>8.2f} {p99 * 1e3:>8.2f} "
                f"{p50 / base_p50:>15.1f}"
            )
    finally:
        router.terminate()
        router.wait(timeout=30)
        node.destroy_node()
        rclpy.shutdown()


if __name__ == "__main__":
    main()
