"""A component container: several CCAV nodes in one process, as `rclcpp_components` would.

`component_container --nodes JSON` takes a list of launcher NodeSpecs; each node gets its own
name, namespace, parameter files and overrides through node-specific arguments. With
`--standby` it is a launcher's warm standby: it imports the nodes' modules, names itself
`ccav-standby` and waits for a line on stdin (then starts the nodes) or end of input (exits 0).
A node class with a `STANDBY` node class is warm in state too: its standby node, given the
node's parameters under its own name, spins while the process waits and is handed to the node
at the wake (`node_class(warm=standby.handover(), ...)`: the router's built snapshots).
"""

from __future__ import annotations

import argparse
import ctypes
import importlib
import json
import pathlib
import sys
import threading

import yaml
from rclpy.node import Node
from rclpy.parameter import Parameter

from ccav_bringup.launcher import STANDBY_NAME, NodeSpec
from ccav_ros.runtime import WarmStandby, run_nodes

_PR_SET_NAME = 15


def node_class_of(spec: NodeSpec) -> type[Node]:
    module_name, _, class_name = spec.plugin.partition(":")
    return getattr(importlib.import_module(module_name), class_name)


def node_factory(spec: NodeSpec):
    node_class = node_class_of(spec)
    return lambda: node_class(cli_args=spec.ros_args(), use_global_arguments=False)


def spec_parameters(spec: NodeSpec) -> list[Parameter]:
    """The parameters the node of ``spec`` gets from its parameter files (its own entries and
    the wildcard ones, later files winning), for a node of another name."""
    args = spec.ros_args()
    files = [args[i + 1] for i, arg in enumerate(args) if arg == "--params-file"]
    values = {}
    for path in files:  # not rclpy's parameter_dict_from_yaml_file: it reads a quoted 'on' as True
        entries = yaml.safe_load(pathlib.Path(path).read_text()) or {}
        for node in ("/**", spec.fully_qualified_name):
            values |= (entries.get(node) or {}).get("ros__parameters") or {}
    return [Parameter(name, value=value) for name, value in values.items()]


def warm_standby(specs: list[NodeSpec]) -> WarmStandby:
    """The standby of these nodes: each one's STANDBY node (if its class has one) until a line
    on stdin (start) or end of input (exit)."""
    classes = [node_class_of(s) for s in specs]  # imports every module now
    line: list[str] = []
    read = threading.Event()

    def wait_for_line() -> None:
        line.append(sys.stdin.readline())
        read.set()

    threading.Thread(target=wait_for_line, name="standby_stdin", daemon=True).start()

    def prepare() -> list[Node]:
        return [
            c.STANDBY(s.namespace, spec_parameters(s))
            for s, c in zip(specs, classes, strict=True)
            if hasattr(c, "STANDBY")
        ]

    def wake(prepared: list[Node]) -> list[Node]:
        _set_process_name(specs[0].name)
        standbys = iter(prepared)
        return [
            c(
                cli_args=s.ros_args(),
                use_global_arguments=False,
                **({"warm": next(standbys).handover()} if hasattr(c, "STANDBY") else {}),
            )
            for s, c in zip(specs, classes, strict=True)
        ]

    return WarmStandby(prepare, wake, lambda: bool(line[0]) if read.is_set() else None)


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
    args = [sys.argv[0], *ros_arguments]
    if arguments.standby:
        standby = warm_standby(specs)
        _set_process_name(STANDBY_NAME)
        sys.exit(run_nodes(standby, args=args, threads=arguments.threads))
    factories = [node_factory(s) for s in specs]  # imports every module now
    sys.exit(run_nodes(factories, args=args, threads=arguments.threads))


def _set_process_name(name: str) -> None:
    """/proc/<pid>/comm (what ps and top show), at most 15 bytes."""
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(_PR_SET_NAME, name.encode()[:15], 0, 0, 0)


if __name__ == "__main__":
    main()
