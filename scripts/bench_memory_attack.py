"""A node's resident memory before and after rounds of malformed input (docs/robustness.md).

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_memory_attack.py [--rounds N]
       [--node router|ratemap|cell_controller|recorder|fleet] [--domain ID]

Starts one node alone (security on, fresh keys, the Manhattan scenario) twice: with the
defaults of rmw_fastrtps and glibc, and with the environment `ccav launch` gives its nodes
(ccav_bringup.graph.bounded_memory_environment: Fast DDS readers that free each payload once
taken, a fixed glibc mmap threshold, huge pages for its mmapped buffers). Each time,
after the node is up and has taken a genuine signed map (the baseline; the rate map's is the
ESM, the others' a cell map), a publisher sends --rounds rounds (default 20) of: an oversized
map (24 MB of bytes, refused by size before decoding), a forged one (2.5 MB, refused by its
signature; by its size on the ESM), malformed CellControl
and AvState bytes (refused as malformed), and to the router a GetRoute with a 1 MB algorithm
name. The recorder takes every one of them (it records what is published, oversized and
forged messages included, up to its max_message_bytes). Prints the node's VmRSS (from /proc)
at the baseline, at its peak during the rounds and 5 s after the last, and after / baseline.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import subprocess
import tempfile
import time

NODES = {  # --node: (package, executable, name)
    "router": ("ccav_router", "router_node", "router"),
    "ratemap": ("ccav_ratemap", "ratemap_node", "ratemap"),
    "cell_controller": ("ccav_cell_controller", "cell_controller_node", "cell_controller"),
    "recorder": ("ccav_bringup", "recorder_node", "recorder"),
    "fleet": ("ccav_sim", "fleet_node", "fleet"),  # alone, it waits for a rate map: no survey
}
SCENARIO = "manhattan"


def rss_mib(pid: int) -> float:
    for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError(f"no VmRSS for process {pid}")


INPUTS = ("oversized", "forged", "malformed", "requests")


def run(
    node: str, rounds: int, domain: int, allocator_env: dict[str, str], inputs=INPUTS
) -> tuple[float, ...]:
    """(baseline, peak, after) VmRSS in MiB of ``node`` under the malformed rounds of
    ``inputs`` (INPUTS)."""
    import rclpy
    import rclpy.executors

    from ccav_bringup.launcher import NodeSpec, find_executable
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps
    from ccav_core.trust import identities, key_files
    from ccav_msgs.msg import AvState, CellControl, EffectiveSpeedMap, GammaCellMap
    from ccav_msgs.srv import GetRoute
    from ccav_ros.conversions import cell_map_to_msg, esm_to_msg, gamma_topic
    from ccav_ros.message_signing import signed_map_bytes
    from ccav_ros.qos import MAP_QOS, SERVICE_QOS, STREAM_QOS

    scenario = load_scenario(SCENARIO)
    keys = key_files.provision(
        tempfile.mkdtemp(prefix="ccav_bench_keys_"),
        identities.av_ids(4),
        range(len(scenario.bs_xy_m)),
    )
    package, executable, name = NODES[node]
    parameters = {"scenario": SCENARIO, "security": "on", "keys_dir": str(keys)}
    if node == "cell_controller":
        parameters["bs_id"] = 0
    if node == "recorder":  # records every /ccav topic, the rounds' messages too (as they come)
        parameters = {"output_dir": tempfile.mkdtemp(prefix="ccav_bench_bag_")}
    spec = NodeSpec(package, executable, "", name, parameters=parameters)
    log = tempfile.NamedTemporaryFile("w", suffix=".log", delete=False)
    env = {**os.environ, "ROS_DOMAIN_ID": str(domain), **allocator_env}
    process = subprocess.Popen(
        [find_executable(package, executable), *spec.ros_args()],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain)
    probe = rclpy.create_node("bench_memory_attack", context=context)
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(probe)

    def spin(seconds: float) -> None:
        until = time.monotonic() + seconds
        while time.monotonic() < until:
            executor.spin_once(timeout_sec=0.05)

    try:
        if node == "ratemap":  # its map-like input: the ESM, signed by the allocator
            topic, kind, role = "/ccav/esm", EffectiveSpeedMap, identities.ALLOCATOR_ROLE
            message = esm_to_msg(scenario.esm_speeds_mps, 1, probe.get_clock().now().to_msg())
        else:
            topic = f"/ccav/{gamma_topic(scenario.gamma_mbps)}"
            kind, role = GammaCellMap, identities.RATEMAP_ROLE
            cell_map = next(iter(model_cell_maps(scenario, [scenario.gamma_mbps])))
            message = cell_map_to_msg(cell_map, probe.get_clock().now().to_msg(), 10.0, 0)
        maps = probe.create_publisher(kind, topic, MAP_QOS)
        controls = probe.create_publisher(CellControl, "/ccav/bs_0/cell_control", MAP_QOS)
        states = probe.create_publisher(AvState, "/ccav/av_states", STREAM_QOS)
        routes = probe.create_client(GetRoute, "/ccav/get_route", qos_profile=SERVICE_QOS)
        key = key_files.load_signing_key(key_files.signing_key_path(keys, role))
        while maps.get_subscription_count() == 0:
            spin(0.2)
        spin(3.0)  # start-up done
        maps.publish(signed_map_bytes(message, topic, role, key))
        spin(10.0)  # the node takes the genuine message
        baseline = peak = rss_mib(process.pid)
        oversized = b"\x00\x01\x00\x00" + os.urandom(24 * 2**20)
        forged = b"\x00\x01\x00\x00" + os.urandom(int(2.5 * 2**20)) + (64).to_bytes(4, "little")
        forged += bytes(64)
        for _ in range(rounds):
            if "oversized" in inputs:
                maps.publish(oversized)
            if "forged" in inputs:
                maps.publish(forged)
            if "malformed" in inputs:
                controls.publish(b"\x00\x01\x00\x00" + os.urandom(3000))
                states.publish(b"\x00\x01\x00\x00" + os.urandom(3000))
            if "requests" in inputs and node == "router" and routes.service_is_ready():
                routes.call_async(GetRoute.Request(algorithm="x" * 2**20))
            spin(0.5)
            peak = max(peak, rss_mib(process.pid))
        spin(5.0)
        return baseline, peak, rss_mib(process.pid)
    finally:
        executor.shutdown()
        probe.destroy_node()
        rclpy.shutdown(context=context)
        process.terminate()
        process.wait(timeout=30)


def main() -> None:
    from ccav_bringup.graph import bounded_memory_environment

    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rounds", type=int, default=20)
    parser.add_argument("--node", choices=sorted(NODES), default="router")
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 48)))
    parser.add_argument(
        "--inputs", default=",".join(INPUTS), help=f"comma-separated, of {', '.join(INPUTS)}"
    )
    arguments = parser.parse_args()
    inputs = tuple(arguments.inputs.split(","))
    print(f"{arguments.node} alone, {SCENARIO}, security on; {arguments.rounds} rounds of "
          f"{', '.join(inputs)}; "
          f"load {os.getloadavg()[0]:.1f}")  # fmt: skip
    for label, env in (("defaults", {}), ("ccav launch's", bounded_memory_environment())):
        baseline, peak, after = run(arguments.node, arguments.rounds, arguments.domain, env, inputs)
        print(f"  {label:<21} VmRSS baseline {baseline:7.1f} MiB, peak {peak:7.1f}, 5 s after "
              f"{after:7.1f} ({after / baseline:.3f} of the baseline)")  # fmt: skip
    print(f"load {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
