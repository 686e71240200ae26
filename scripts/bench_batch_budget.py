"""How long a client's costly GetRoutes batches hold the batch service (docs/security.md).

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_batch_budget.py [--attack N]
       [--seconds T] [--domain ID]

Starts the router alone (security off: each client names its budget by its key_id; the
Manhattan scenario) with every model cell map published to it, three times: without any bound
(max_batch_work_s and the client budget 86,400 s, the behaviour before both), with the batch
work bound only (max_batch_work_s 10 s) and with the defaults (also each client's budget:
client_work_rate 0.5 s/s, client_work_burst_s 10 s). Each time, client "attacker" sends batches
of --attack two_layer_paper requests (default 300; the issue's 2,000 took 170-315 s) back to
back for --seconds (default 60), while client "client_fleet" sends a batch of 25 two_layer
requests every 5 s. Prints, per run, the fleet batches' waits (median, max), the attacker's
routing time and its share of the run, and the deferred requests.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import tempfile
import time

import numpy as np

FLEET_PERIOD_S = 5.0
RUNS = (  # label, router parameters
    ("no bound", {"max_batch_work_s": 86400.0, "client_work_burst_s": 86400.0,
                  "client_work_rate": 1000.0}),
    ("batch bound 10 s", {"max_batch_work_s": 10.0, "client_work_burst_s": 86400.0,
                          "client_work_rate": 1000.0}),
    ("defaults", {}),
)  # fmt: skip


def run(parameters: dict, attack: int, seconds: float, domain: int) -> dict:
    """The fleet's waits, the attacker's routing seconds and deferred requests, for a router
    with ``parameters``."""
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
    spec = NodeSpec("ccav_router", "router_node", "", "router", parameters=parameters)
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

        def batch(count: int, algorithm: str, client: str) -> GetRoutes.Request:
            starts, goals = (rng.choice(covered, count).tolist() for _ in range(2))
            columns = request_columns(starts, goals, [55.0] * count, [algorithm] * count)
            return GetRoutes.Request(requests=columns, omit_paths=True, key_id=client)

        def answered(future) -> GetRoutes.Response:
            while not future.done():
                executor.spin_once(timeout_sec=0.05)
            return future.result()

        while columns_of_response(
            answered(fleet.call_async(batch(1, "", "warm-up"))).responses
        ).results()[0].status.name in ("NO_CELL_MAP", "GAMMA_UNAVAILABLE"):
            time.sleep(0.2)  # the maps reach the router
        started_s = time.monotonic()
        attack_future = costly.call_async(batch(attack, "two_layer_paper", "attacker"))
        fleet_future, fleet_sent_s, next_fleet_s = None, 0.0, started_s + 0.5
        waits, attacker_s, deferred = [], 0.0, 0
        while time.monotonic() < started_s + seconds or fleet_future is not None:
            executor.spin_once(timeout_sec=0.01)
            now_s = time.monotonic()
            if attack_future is not None and attack_future.done():
                response = attack_future.result()
                attacker_s += response.planning_time_s
                deferred += int(
                    np.count_nonzero(columns_of_response(response.responses).status == 22)
                )
                attack_future = (
                    costly.call_async(batch(attack, "two_layer_paper", "attacker"))
                    if now_s < started_s + seconds
                    else None
                )
            if fleet_future is not None and fleet_future.done():
                waits.append(now_s - fleet_sent_s)
                fleet_future = None
            if fleet_future is None and now_s >= next_fleet_s and now_s < started_s + seconds:
                fleet_future = fleet.call_async(batch(25, "", "client_fleet"))
                fleet_sent_s, next_fleet_s = now_s, next_fleet_s + FLEET_PERIOD_S
        if attack_future is not None:
            attacker_s += answered(attack_future).planning_time_s
        elapsed_s = time.monotonic() - started_s
        return {"waits": waits, "attacker_s": attacker_s, "share": attacker_s / elapsed_s,
                "deferred": deferred}  # fmt: skip
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
        router.terminate()
        router.wait(timeout=30)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--attack", type=int, default=300, help="two_layer_paper requests")
    parser.add_argument("--seconds", type=float, default=60.0, help="attack duration [s]")
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 47)))
    arguments = parser.parse_args()
    print(f"router alone, Manhattan; batches of {arguments.attack} two_layer_paper requests "
          f"back to back for {arguments.seconds:g} s, and one of 25 two_layer every "
          f"{FLEET_PERIOD_S:g} s from another client; load {os.getloadavg()[0]:.1f}")  # fmt: skip
    baseline = None
    for label, parameters in RUNS:
        result = run(parameters, arguments.attack, arguments.seconds, arguments.domain)
        waits = result["waits"] or [float("nan")]
        baseline = baseline or max(waits)
        print(f"  {label:<17} fleet batches: {len(result['waits'])}, waited median "
              f"{statistics.median(waits):6.2f} s, max {max(waits):6.2f} s "
              f"({max(waits) / baseline:.3f} of no bound's); attacker routed "
              f"{result['attacker_s']:6.1f} s ({result['share']:.0%} of the run), "
              f"{result['deferred']} requests deferred")  # fmt: skip
    print(f"load {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
