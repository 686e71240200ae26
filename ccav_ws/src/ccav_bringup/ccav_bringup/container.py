"""A component container: several CCAV nodes in one process, as `rclcpp_components` would.

`component_container --nodes JSON` takes a list of launcher NodeSpecs; each node gets its own
name, namespace, parameter files and overrides through node-specific arguments. With
`--standby` it is a launcher's warm standby: it imports the nodes' modules, names itself
`ccav-standby` and waits for a line on stdin (then starts the nodes) or end of input (exits 0).
"""

from __future__ import annotations

import argparse
import ctypes
import importlib
import json
import sys

from ccav_bringup.launcher import STANDBY_NAME, NodeSpec
from ccav_ros.runtime import run_nodes

_PR_SET_NAME = 15


def node_factory(spec: NodeSpec):
    module_name, _, class_name = spec.plugin.partition(":")
    node_class = getattr(importlib.import_module(module_name), class_name)
    return lambda: node_class(cli_args=spec.ros_args(), use_global_arguments=False)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--nodes", required=True, help="JSON list of node specs")
    parser.add_argument(
        "--standby", action="store_true", help="wait for a line on stdin before starting"
    )
    parser.add_argument(
        "--threads",
        type=int,
        default=1,
        help="executor threads (1: single-threaded; rclpy's multi-threaded executor busy-waits "
        "while callbacks run)",
    )
    arguments, ros_arguments = parser.parse_known_args()
    specs = [
        NodeSpec(**{**d, "params_files": tuple(d["params_files"])})
        for d in json.loads(arguments.nodes)
    ]
    factories = [node_factory(s) for s in specs]  # imports every module now
    if arguments.standby:
        _set_process_name(STANDBY_NAME)
        if not sys.stdin.readline():
            sys.exit(0)
        _set_process_name(specs[0].name)
    sys.exit(run_nodes(factories, args=[sys.argv[0], *ros_arguments], threads=arguments.threads))


def _set_process_name(name: str) -> None:
    """/proc/<pid>/comm (what ps and top show), at most 15 bytes."""
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(_PR_SET_NAME, name.encode()[:15], 0, 0, 0)


if __name__ == "__main__":
    main()
