"""How long one costly GetRoutes batch holds the batch service (issue 27, item 4 in part).

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_batch_budget.py [--attack N]
       [--bound S] [--domain ID]

Starts the router alone (security off, the Manhattan scenario) with every model cell map
published to it, twice: without a work bound (max_batch_work_s 86,400 s, the previous
behaviour) and with --bound (default 10 s, the default). Each time, a client sends one batch of
--attack two_layer_paper requests (default 300; the issue's 2,000 took 170-315 s) and 0.5 s
later a second client sends a fleet-like batch of 25 two_layer requests. Prints, for both
runs, how long the fleet-like batch waited for its answer, how long the costly batch held the
service and how many of its requests were deferred, and the ratio of the two waits.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import tempfile
import time

import numpy as np


def run(bound_s: float, attack: int, domain: int) -> tuple[float, float, int]:
    """(fleet batch wait s, costly batch s, deferred) with the router's work bound."""
    import rclpy
    import rclpy.executors
    from builtin_interfaces.msg import Time

    from ccav_bringup.launcher import NodeSpec, find_executable
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps
    from ccav_msgs.msg import GammaCellMap
    from ccav_msgs.srv import GetRoutes
    from ccav_ros.conversions import cell_map_to_msg, gamma_topic
    from ccav_ros.qos import MAP_QOS, SERVICE_QOS
    from ccav_ros.route_batch import columns_of_response, request_columns

    scenario = load_scenario()
    maps = model_cell_maps(scenario, scenario.gamma_levels_mbps)
    spec = NodeSpec(
        "ccav_router", "router_node", "", "router", parameters={"max_batch_work_s": bound_s}
    )
    log = tempfile.NamedTemporaryFile("w", suffix=".log", delete=False)
    env = {**os.environ, "ROS_DOMAIN_ID": str(domain)}
    router = subprocess.Popen(
        [find_executable(spec.package, spec.executable), *spec.ros_args()],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    node = rclpy.create_node("bench_batch_budget", context=context)
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        for cell_map in maps:
            node.create_publisher(
                GammaCellMap, f"/ccav/{gamma_topic(cell_map.gamma_mbps)}", MAP_QOS
            ).publish(cell_map_to_msg(cell_map, Time(sec=1), scenario.bin_length_m, 0))
        costly = node.create_client(GetRoutes, "/ccav/get_routes", qos_profile=SERVICE_QOS)
        fleet = node.create_client(GetRoutes, "/ccav/get_routes", qos_profile=SERVICE_QOS)
        while not costly.service_is_ready():
            executor.spin_once(timeout_sec=0.1)
        covered = sorted(set().union(*(c.intersections for c in maps[1].cells)))
        rng = np.random.default_rng(1)

        def batch(count: int, algorithm: str) -> GetRoutes.Request:
            starts, goals = (rng.choice(covered, count).tolist() for _ in range(2))
            columns = request_columns(starts, goals, [55.0] * count, [algorithm] * count)
            return GetRoutes.Request(requests=columns, omit_paths=True)

        def answered(future) -> GetRoutes.Response:
            while not future.done():
                executor.spin_once(timeout_sec=0.05)
            return future.result()

        while columns_of_response(answered(fleet.call_async(batch(1, ""))).responses).results()[
            0
        ].status.name in ("NO_CELL_MAP", "GAMMA_UNAVAILABLE"):
            time.sleep(0.2)  # the maps reach the router
        sent_s = time.monotonic()
        costly_future = costly.call_async(batch(attack, "two_layer_paper"))
        while time.monotonic() < sent_s + 0.5:
            executor.spin_once(timeout_sec=0.05)
        fleet_sent_s = time.monotonic()
        answered(fleet.call_async(batch(25, "")))
        fleet_wait_s = time.monotonic() - fleet_sent_s
        response = answered(costly_future)
        costly_s = response.planning_time_s
        statuses = columns_of_response(response.responses).status
        return fleet_wait_s, costly_s, int(np.count_nonzero(statuses == 22))
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
        router.terminate()
        router.wait(timeout=30)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--attack", type=int, default=300, help="two_layer_paper requests")
    parser.add_argument("--bound", type=float, default=10.0, help="max_batch_work_s [s]")
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 47)))
    arguments = parser.parse_args()
    print(f"router alone, Manhattan; a batch of {arguments.attack} two_layer_paper requests, "
          f"then one of 25 two_layer; load {os.getloadavg()[0]:.1f}")  # fmt: skip
    waits = {}
    for label, bound_s in (
        ("no bound", 86400.0),
        (f"bound {arguments.bound:g} s", arguments.bound),
    ):
        fleet_wait_s, costly_s, deferred = run(bound_s, arguments.attack, arguments.domain)
        waits[label] = fleet_wait_s
        print(f"  {label:<12} fleet batch waited {fleet_wait_s:7.2f} s; the costly batch held "
              f"the service {costly_s:7.2f} s, {deferred} of its requests deferred")  # fmt: skip
    first, second = waits.values()
    print(f"fleet wait, bound / no bound: {second / first:.3f}; load {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
