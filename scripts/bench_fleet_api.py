"""Batch routing throughput: /ccav/get_routes vs single /ccav/get_route calls, graph running.

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_fleet_api.py [--seconds S]
       [--batch N] [--scenario F] [--domain ID]

Starts `ccav launch --simulate --insecure` (the whole graph with the fleet driving; default the
Manhattan scenario) on its own ROS domain and an empty-handler server process (GetRoutes and
GetRoute servers that answer every request with a default response, no routing), waits until
the router answers on a gamma-55 cell map, then for --seconds each, from this process (one
client): GetRoutes batches of --batch requests (without and with paths) to the router and to the
empty handler, and sequential single GetRoute calls to both. Starts and goals are random RIs
inside the gamma-55 cells (from the cell map topic). Prints routes/s per case and the ratios
batch / single and live / empty handler of the same type, all from this one run.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

GAMMA_MBPS = 55.0


def empty_server() -> None:
    """GetRoutes and GetRoute servers under /bench that route nothing."""
    import rclpy

    from ccav_msgs.msg import RouteResponse
    from ccav_msgs.srv import GetRoute, GetRoutes
    from ccav_ros.qos import SERVICE_QOS

    def batch(request, response):
        response.responses = [RouteResponse() for _ in request.requests]
        return response

    rclpy.init()
    node = rclpy.create_node("bench_empty_handler", namespace="/bench")
    node.create_service(GetRoutes, "get_routes", batch, qos_profile=SERVICE_QOS)
    node.create_service(
        GetRoute, "get_route", lambda _req, response: response, qos_profile=SERVICE_QOS
    )
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def covered_intersections(node, timeout_s: float) -> np.ndarray:
    """RIs inside the gamma-55 cells, from the (transient-local) cell map topic."""
    import rclpy

    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.conversions import gamma_topic
    from ccav_ros.qos import MAP_QOS

    got: list[GammaCellMap] = []
    node.create_subscription(GammaCellMap, f"/ccav/{gamma_topic(GAMMA_MBPS)}", got.append, MAP_QOS)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.2)
        if got and any(len(c.intersection_ids) for c in got[-1].cells):
            return np.unique(np.concatenate([c.intersection_ids for c in got[-1].cells]))
    raise SystemExit(f"no gamma-{GAMMA_MBPS:g} cell map within {timeout_s:g} s")


def requests(rng, ris: np.ndarray, count: int):
    from ccav_msgs.msg import RouteRequest

    pairs = rng.choice(ris, size=(count, 2))
    return [
        RouteRequest(start_intersection=int(s), goal_intersection=int(g), gamma_mbps=GAMMA_MBPS)
        for s, g in pairs
    ]


def call(node, client, request, timeout_s: float = 30.0):
    import rclpy

    future = client.call_async(request)
    rclpy.spin_until_future_complete(node, future, timeout_sec=timeout_s)
    if not future.done():
        client.remove_pending_request(future)
        return None
    return future.result()


def batches_per_s(node, client, rng, ris, size: int, seconds: float, paths: bool):
    """(routes/s, share answered OK) of back-to-back batches for `seconds`."""
    from ccav_msgs.srv import GetRoutes

    routes, ok, failed, began = 0, 0, 0, time.perf_counter()
    while time.perf_counter() - began < seconds:
        answer = call(
            node, client, GetRoutes.Request(requests=requests(rng, ris, size), omit_paths=not paths)
        )
        if answer is None or answer.status != GetRoutes.Response.STATUS_OK:
            failed += 1
            continue
        routes += len(answer.responses)
        ok += sum(r.status == 0 for r in answer.responses)
    return routes / (time.perf_counter() - began), ok / max(routes, 1), failed


def singles_per_s(node, client, rng, ris, seconds: float):
    """(calls/s, share answered OK) of sequential single calls for `seconds`."""
    from ccav_msgs.srv import GetRoute

    calls, ok, failed, began = 0, 0, 0, time.perf_counter()
    while time.perf_counter() - began < seconds:
        s, g = (int(v) for v in rng.choice(ris, size=2))
        answer = call(
            node,
            client,
            GetRoute.Request(start_intersection=s, goal_intersection=g, gamma_mbps=GAMMA_MBPS),
        )
        if answer is None:
            failed += 1
            continue
        calls += 1
        ok += answer.status == 0
    return calls / (time.perf_counter() - began), ok / max(calls, 1), failed


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seconds", type=float, default=5.0, help="per case")
    parser.add_argument("--batch", type=int, default=1000, help="requests per GetRoutes call")
    parser.add_argument("--scenario", help="scenario YAML (default: Manhattan)")
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 44)))
    parser.add_argument("--startup-timeout", type=float, default=600.0, help="s, for cells")
    parser.add_argument("--empty-server", action="store_true", help=argparse.SUPPRESS)
    arguments = parser.parse_args()
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ["ROS_DOMAIN_ID"] = str(arguments.domain)
    if arguments.empty_server:
        empty_server()
        return
    import rclpy

    from ccav_msgs.srv import GetRoute, GetRoutes
    from ccav_ros.qos import SERVICE_QOS

    with tempfile.TemporaryDirectory(prefix="ccav_bench_fleet_api_") as directory:
        graph_command = [sys.executable, "-m", "ccav_bringup.cli", "launch", "--simulate"]
        graph_command += ["--insecure", "--bag", str(pathlib.Path(directory, "bench.mcap"))]
        if arguments.scenario:
            graph_command += ["--scenario", arguments.scenario]
        log = open(pathlib.Path(directory, "launch.log"), "w")
        graph = subprocess.Popen(graph_command, stdout=log, stderr=subprocess.STDOUT)
        empty = subprocess.Popen([sys.executable, __file__, "--empty-server"])
        rclpy.init()
        node = rclpy.create_node("bench_fleet_api")
        try:
            ris = covered_intersections(node, arguments.startup_timeout)
            live_batch = node.create_client(GetRoutes, "/ccav/get_routes", qos_profile=SERVICE_QOS)
            live_single = node.create_client(GetRoute, "/ccav/get_route", qos_profile=SERVICE_QOS)
            empty_batch = node.create_client(
                GetRoutes, "/bench/get_routes", qos_profile=SERVICE_QOS
            )
            empty_single = node.create_client(GetRoute, "/bench/get_route", qos_profile=SERVICE_QOS)
            for client in (live_batch, live_single, empty_batch, empty_single):
                if not client.wait_for_service(timeout_sec=60):
                    raise SystemExit(f"{client.srv_name} not available")
            rng = np.random.default_rng(7)
            for client in (live_batch, empty_batch):  # warm-up: the reply paths are matched
                batches_per_s(node, client, rng, ris, 10, 1.0, False)
            for client in (live_single, empty_single):
                singles_per_s(node, client, rng, ris, 1.0)
            print(
                f"{len(ris)} RIs inside the gamma-{GAMMA_MBPS:g} cells; {arguments.seconds:g} s "
                f"per case; batches of {arguments.batch}; graph running (fleet driving)"
            )
            print(f"{'case':<44} {'routes/s':>10} {'OK':>6} {'failed':>6}")
            rows = {}
            for name, run in (
                (
                    "GetRoutes batch, live, no paths",
                    lambda: batches_per_s(
                        node, live_batch, rng, ris, arguments.batch, arguments.seconds, False
                    ),
                ),
                (
                    "GetRoutes batch, live, with paths",
                    lambda: batches_per_s(
                        node, live_batch, rng, ris, arguments.batch, arguments.seconds, True
                    ),
                ),
                (
                    "GetRoutes batch, empty handler",
                    lambda: batches_per_s(
                        node, empty_batch, rng, ris, arguments.batch, arguments.seconds, False
                    ),
                ),
                (
                    "GetRoute single calls, live",
                    lambda: singles_per_s(node, live_single, rng, ris, arguments.seconds),
                ),
                (
                    "GetRoute single calls, empty handler",
                    lambda: singles_per_s(node, empty_single, rng, ris, arguments.seconds),
                ),
            ):
                rate, ok, failed = rows[name] = run()
                print(f"{name:<44} {rate:>10,.0f} {ok:>6.1%} {failed:>6}")
            batch_rate = rows["GetRoutes batch, live, no paths"][0]
            print(
                f"ratios: live batch / live single {batch_rate / rows['GetRoute single calls, live'][0]:.1f}x; "
                f"live batch / empty batch handler {batch_rate / rows['GetRoutes batch, empty handler'][0]:.2f}; "
                f"live single / empty single handler "
                f"{rows['GetRoute single calls, live'][0] / rows['GetRoute single calls, empty handler'][0]:.2f}; "
                f"with paths / without {rows['GetRoutes batch, live, with paths'][0] / batch_rate:.2f}"
            )
        finally:
            node.destroy_node()
            rclpy.shutdown()
            empty.send_signal(signal.SIGINT)
            graph.send_signal(signal.SIGINT)
            for process in (empty, graph):
                try:
                    process.wait(timeout=60)
                except subprocess.TimeoutExpired:
                    process.kill()


if __name__ == "__main__":
    main()
