"""The router alone, for the benchmarks that attack or load it (bench_route_flood.py,
bench_track_flood.py): started as its own process with given parameters, fed the scenario's
model cell maps, signed by the rate map's key as the graph's rate map signs them."""

from __future__ import annotations

import pathlib
import subprocess
import time


def start_router(directory: pathlib.Path, parameters: dict) -> subprocess.Popen:
    """The router node as a process with ``parameters``, logging to ``directory``/router.log."""
    from ccav_bringup.launcher import NodeSpec, find_executable

    spec = NodeSpec("ccav_router", "router_node", "", "router", parameters=parameters)
    log = open(directory / "router.log", "w")
    return subprocess.Popen(
        [find_executable(spec.package, spec.executable), *spec.ros_args()],
        stdout=log,
        stderr=subprocess.STDOUT,
    )


def publish_model_maps(node, scenario, maps, ratemap_key) -> None:
    """Publish ``maps`` (ccav_core.offline.model_cell_maps) on their transient-local topics from
    ``node``, each signed with ``ratemap_key``."""
    from builtin_interfaces.msg import Time

    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.conversions import cell_map_to_msg, gamma_topic
    from ccav_ros.message_signing import signed_map_bytes
    from ccav_ros.qos import MAP_QOS

    stamp = Time(sec=int(time.time()))
    for cell_map in maps:
        topic = f"/ccav/{gamma_topic(cell_map.gamma_mbps)}"
        message = cell_map_to_msg(cell_map, stamp, scenario.bin_length_m, 0)
        node.create_publisher(GammaCellMap, topic, MAP_QOS).publish(
            signed_map_bytes(message, topic, "ratemap", ratemap_key)
        )
