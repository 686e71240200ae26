"""`ccav bag info | recover`: MCAP recordings."""

from __future__ import annotations

import argparse
import json
import pathlib


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser("bag", help="MCAP recordings")
    bag_commands = parser.add_subparsers(dest="bag_command", required=True)
    info = bag_commands.add_parser(
        "info",
        help="what `ros2 bag info` shows: files, size, storage, duration, "
        "start/end, per-topic type, count, serialization (also of a torn file)",
    )
    info.add_argument("path")
    info.add_argument(
        "--verbose", "-v", action="store_true", help="also each topic's offered QoS profiles"
    )
    info.add_argument("--json", action="store_true", help="one JSON document instead of the text")
    info.set_defaults(handler=run_info)
    recover = bag_commands.add_parser(
        "recover", help="rewrite a torn recording (killed recorder) into a complete one"
    )
    recover.add_argument("path")
    recover.add_argument("output", nargs="?", help="default: <path>.recovered.mcap")
    recover.set_defaults(handler=run_recover)


def run_info(arguments: argparse.Namespace) -> int:
    from ccav_bringup import bag

    info = bag.bag_info(arguments.path)  # NotAnMcapFile, OSError: main
    print(
        json.dumps(bag.bag_info_document(info), indent=2)
        if arguments.json
        else bag.format_bag_info(info, arguments.verbose)
    )
    return 0


def run_recover(arguments: argparse.Namespace) -> int:
    from ccav_bringup import bag

    path = arguments.path
    target = (
        pathlib.Path(arguments.output)
        if arguments.output
        else pathlib.Path(path).with_suffix(".recovered.mcap")
    )
    count = bag.recover(path, target)
    print(f"recovered {count} messages into {target}")
    print(bag.format_bag_info(bag.bag_info(target)))
    return 0
