"""CPU the composed cell controllers spend on a forged cell map (issue 27, item 1).

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_forged_map.py [--domain ID]

Runs, in this process, one CellControllerNode per BS of the Manhattan scenario (21) on one
single-threaded executor with security on (fresh keys), as the launcher's controllers container
does. A publisher process sends on /ccav/cell_maps/gamma_55, one after another: the genuine
model cell map signed by the rate map's key (the baseline: what a real map costs), a forged map
of 21 x 5,000 segments (2.6 MB, within Manhattan's size bound: refused by its signature) and one
of 21 x 50,000 segments (24 MB, above the bound: refused by its size). For each, the process's
CPU time (executor, DDS threads) from its publication until all 21 controllers have taken or
counted it. For reference, the cost of the previous path measured in this run on the 24 MB map:
decoding it, then the field-wise canonical encoding its signature check needed.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import pathlib
import tempfile
import time

SCENARIO = "manhattan"
TOPIC = "/ccav/cell_maps/gamma_55"


def forged_map(segments_per_cell: int):
    from ccav_msgs.msg import GammaCell, GammaCellMap, SegmentCoverage

    return GammaCellMap(
        gamma_mbps=55.0,
        cells=[
            GammaCell(
                cell_id=i,
                bs_id=i,
                segments=[SegmentCoverage(segment_id=0, end_m=1.0)] * segments_per_cell,
            )
            for i in range(21)
        ],
    )


def publish(domain_id: int, keys_dir: str, go, sent) -> None:
    """Publishes the three maps, each when ``go`` is set (its own process)."""
    import rclpy
    from builtin_interfaces.msg import Time
    from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
    from rclpy.node import Node

    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps
    from ccav_core.trust import auth
    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.auth import signed_map_bytes
    from ccav_ros.conversions import cell_map_to_msg
    from ccav_ros.qos import MAP_QOS

    scenario = load_scenario(SCENARIO)
    (cells,) = model_cell_maps(scenario, [55.0])
    genuine = signed_map_bytes(
        cell_map_to_msg(cells, Time(sec=1), scenario.bin_length_m, 0),
        TOPIC,
        "ratemap",
        auth.load_signing_key(auth.signing_key_path(keys_dir, "ratemap")),
    )
    rogue = Ed25519PrivateKey.generate()
    messages = [
        genuine,
        signed_map_bytes(forged_map(5_000), TOPIC, "ratemap", rogue),
        signed_map_bytes(forged_map(50_000), TOPIC, "ratemap", rogue),
    ]
    rclpy.init(domain_id=domain_id)
    node = Node("bench_forger")
    publisher = node.create_publisher(GammaCellMap, TOPIC, MAP_QOS)
    for raw in messages:
        go.wait()
        go.clear()
        publisher.publish(raw)
        sent.put(len(raw))
    time.sleep(2.0)
    node.destroy_node()
    rclpy.shutdown()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 47)))
    arguments = parser.parse_args()

    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from rclpy.serialization import deserialize_message, serialize_message

    import ccav_cell_controller.cell_controller_node as controller
    from ccav_core.model.scenario import load_scenario
    from ccav_core.trust import auth
    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.auth import canonical_bytes

    keys_dir = pathlib.Path(tempfile.mkdtemp(prefix="ccav_bench_keys_")) / "keys"
    n_bs = len(load_scenario(SCENARIO).bs_xy_m)
    auth.provision(keys_dir, auth.av_ids(1), range(n_bs))
    spawn = multiprocessing.get_context("spawn")
    go, sent = spawn.Event(), spawn.Queue()
    publisher = spawn.Process(target=publish, args=(arguments.domain, str(keys_dir), go, sent))
    publisher.start()
    context = Context()
    rclpy.init(context=context, domain_id=arguments.domain)
    executor = SingleThreadedExecutor(context=context)
    nodes = [
        controller.CellControllerNode(
            context=context,
            namespace="/ccav",
            parameter_overrides=[
                Parameter("scenario", value=SCENARIO),
                Parameter("bs_id", value=bs_id),
                Parameter("security", value="on"),
                Parameter("keys_dir", value=str(keys_dir)),
            ],
        )
        for bs_id in range(n_bs)
    ]
    for node in nodes:
        executor.add_node(node)

    def taken(counter: str | None) -> bool:
        if counter is None:  # the genuine map: every controller has its geometry
            return all(node._geometry is not None for node in nodes)
        return all(node._diagnostics.counts[counter] == 1 for node in nodes)

    print(f"21 composed controllers, security on; load {os.getloadavg()[0]:.1f}")
    results = []
    try:
        warm_until = time.monotonic() + 3.0  # discovery
        while time.monotonic() < warm_until:
            executor.spin_once(timeout_sec=0.05)
        for what, counter in (
            ("genuine map", None),
            ("forged 21 x 5,000 segments", "rejected_forged_GammaCellMap"),
            ("forged 21 x 50,000 segments", "rejected_oversized_GammaCellMap"),
        ):
            cpu_s, wall_s = time.process_time(), time.monotonic()
            go.set()
            while not taken(counter):
                executor.spin_once(timeout_sec=0.01)
            cpu_s, wall_s = time.process_time() - cpu_s, time.monotonic() - wall_s
            size = sent.get(timeout=60)
            results.append(cpu_s)
            print(f"  {what:<30} {size / 1e6:6.2f} MB  CPU {cpu_s * 1e3:8.1f} ms "
                  f"(wall {wall_s * 1e3:7.1f} ms)")  # fmt: skip
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
        rclpy.shutdown(context=context)
        publisher.join()
    raw = serialize_message(forged_map(50_000))
    started = time.process_time()
    canonical_bytes(deserialize_message(raw, GammaCellMap))
    before_s = time.process_time() - started
    print(f"  previous path on the 24 MB map (decode + canonical encoding, once): "
          f"{before_s * 1e3:.0f} ms")  # fmt: skip
    print(f"forged 24 MB / genuine map: {results[2] / results[0]:.2f}; "
          f"forged 2.6 MB / genuine map: {results[1] / results[0]:.2f}; "
          f"load {os.getloadavg()[0]:.1f}")  # fmt: skip


if __name__ == "__main__":
    main()
