"""`ccav params [NODE] [--yaml]`: the nodes' parameters from the one table
(``ccav_ros.parameter_table``), one per line, its name first; --yaml prints ccav.params.yaml."""

from __future__ import annotations

import argparse

from ccav_bringup.commands.common import InputError, did_you_mean


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "params",
        help="every node parameter: name, type, default, unit, range, read-only or run-time, "
        "description (what `ros2 param describe` shows)",
    )
    parser.add_argument("node", nargs="?", help="only this node's (e.g. router, ratemap, fleet)")
    parser.add_argument(
        "--yaml", action="store_true", help="the parameter file generated from the table"
    )
    parser.set_defaults(handler=run)


def run(arguments: argparse.Namespace) -> int:
    from ccav_ros.parameter_table import NODES, listing, params_yaml

    if arguments.node is not None and arguments.node not in NODES:
        raise InputError(
            f"params: unknown node {arguments.node!r}; one of {list(NODES)}"
            f"{did_you_mean(arguments.node, NODES)}"
        )
    if arguments.yaml:
        if arguments.node is not None:
            raise InputError("params: --yaml writes the whole file, not one node's part")
        print(params_yaml(), end="")
        return 0
    print("\n".join(listing(arguments.node)))
    return 0
