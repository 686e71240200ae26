"""CPU of the composed cell controllers per AV state: shared subscriptions vs one per node.

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_composed_inputs.py [--seconds S]
       [--rate N] [--burst K] [--domain ID]

Runs, in this process, one CellControllerNode per BS of the Manhattan scenario (21) on one
single-threaded executor, as the launcher's controllers container does, while a publisher
process sends /ccav/av_states in bursts of --burst every --burst/--rate s (the fleet sends its
50 AVs' states per tick, about 500 messages/s while it drives trips). For each mode, the
process's CPU time over --seconds and the states the controllers handled: "shared" (the
nodes' code: ccav_ros.shared_subscription, one subscription per process and topic, every
waiting message taken per wake-up) and "per node" (each node its own subscription, as before).
Prints CPU per second, per state delivered to all 21 nodes, and the ratio of the two modes.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import time

SCENARIO = "manhattan"


def publish(domain_id: int, rate_hz: float, burst: int, stop) -> None:
    """AvState bursts on /ccav/av_states until ``stop`` is set (its own process)."""
    import rclpy
    from rclpy.node import Node

    from ccav_msgs.msg import AvState
    from ccav_ros.qos import STREAM_QOS

    rclpy.init(domain_id=domain_id)
    node = Node("bench_av_states")
    publisher = node.create_publisher(AvState, "/ccav/av_states", STREAM_QOS)
    states = [AvState(av_id=f"av_{k}", serving_bs_id=k % 21, segment_id=k) for k in range(burst)]
    period_s = burst / rate_hz
    next_s = time.monotonic()
    while not stop.is_set():
        for state in states:
            publisher.publish(state)
        next_s += period_s
        time.sleep(max(0.0, next_s - time.monotonic()))
    node.destroy_node()
    rclpy.shutdown()


def run(mode: str, domain_id: int, seconds: float) -> tuple[float, int]:
    """(CPU seconds of this process over ``seconds``, states handled by all controllers)."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter

    import ccav_cell_controller.cell_controller_node as controller
    from ccav_core.model.scenario import load_scenario

    if mode == "per node":
        controller.create_shared_subscription = (
            lambda node, message_type, topic, callback, qos, _security: node.create_subscription(
                message_type, topic, callback, qos
            )
        )
    context = Context()
    rclpy.init(context=context, domain_id=domain_id)
    handled = [0]
    original = controller.CellControllerNode._on_av_state

    def counted(self, state) -> None:
        handled[0] += 1
        original(self, state)

    controller.CellControllerNode._on_av_state = counted
    executor = SingleThreadedExecutor(context=context)
    nodes = [
        controller.CellControllerNode(
            context=context,
            namespace=f"/bench/bs_{bs_id}",
            parameter_overrides=[
                Parameter("scenario", value=SCENARIO),
                Parameter("bs_id", value=bs_id),
            ],
        )
        for bs_id in range(len(load_scenario(SCENARIO).bs_xy_m))
    ]
    for node in nodes:
        executor.add_node(node)
    try:
        warm_until = time.monotonic() + 3.0  # discovery
        while time.monotonic() < warm_until:
            executor.spin_once(timeout_sec=0.05)
        handled[0] = 0
        cpu_s, end_s = time.process_time(), time.monotonic() + seconds
        while time.monotonic() < end_s:
            executor.spin_once(timeout_sec=0.05)
        return time.process_time() - cpu_s, handled[0]
    finally:
        controller.CellControllerNode._on_av_state = original
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
        rclpy.shutdown(context=context)


def measure(mode: str, arguments) -> tuple[float, int]:
    """``run`` in a fresh process (so the modes share no module state), the publisher beside."""
    spawn = multiprocessing.get_context("spawn")
    stop = spawn.Event()
    publisher = spawn.Process(
        target=publish, args=(arguments.domain, arguments.rate, arguments.burst, stop)
    )
    publisher.start()
    with spawn.Pool(1) as pool:
        result = pool.apply(run, (mode, arguments.domain, arguments.seconds))
    stop.set()
    publisher.join()
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--rate", type=float, default=500.0, help="AV states per second")
    parser.add_argument("--burst", type=int, default=50, help="states per burst")
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 47)))
    arguments = parser.parse_args()
    print(f"21 controllers in one process; {arguments.rate:g} AV states/s in bursts of "
          f"{arguments.burst}; {arguments.seconds:g} s per mode; load {os.getloadavg()[0]:.1f}")  # fmt: skip
    results = {mode: measure(mode, arguments) for mode in ("per node", "shared")}
    for mode, (cpu_s, handled) in results.items():
        states = handled / 21
        print(f"{mode:9s} CPU {100 * cpu_s / arguments.seconds:5.1f} % of a core, "
              f"{states / arguments.seconds:7.0f} states/s handled, "
              f"{1e6 * cpu_s / max(states, 1):6.1f} us CPU per state (all 21 nodes)")  # fmt: skip
    (old_cpu, old_n), (new_cpu, new_n) = results["per node"], results["shared"]
    ratio = (new_cpu / max(new_n, 1)) / (old_cpu / max(old_n, 1))
    print(f"shared / per node, CPU per state: {ratio:.2f}; load {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
