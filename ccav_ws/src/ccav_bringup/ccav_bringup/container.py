"""A component container: several CCAV nodes in one process, as `rclcpp_components` would.

`component_container --nodes JSON` takes a list of launcher NodeSpecs; each node gets its own
name, namespace, parameter files and overrides through node-specific arguments.
"""
from __future__ import annotations

import argparse
import importlib
import json
import sys

from ccav_bringup.launcher import NodeSpec
from ccav_ros.runtime import run_nodes


def node_factory(spec: NodeSpec):
    module_name, _, class_name = spec.plugin.partition(":")
    node_class = getattr(importlib.import_module(module_name), class_name)
    return lambda: node_class(cli_args=spec.ros_args(), use_global_arguments=False)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--nodes", required=True, help="JSON list of node specs")
    parser.add_argument("--threads", type=int, default=1,
                        help="executor threads (1: single-threaded; rclpy's multi-threaded executor busy-waits "
                             "while callbacks run)")
    arguments, ros_arguments = parser.parse_known_args()
    specs = [NodeSpec(**{**d, "params_files": tuple(d["params_files"])})
             for d in json.loads(arguments.nodes)]
    sys.exit(run_nodes([node_factory(s) for s in specs], args=[sys.argv[0], *ros_arguments],
                       threads=arguments.threads))


if __name__ == "__main__":
    main()
