"""The `ccav` command line: demo, launch, bag tools, tests."""
from __future__ import annotations

import argparse
import os
import pathlib
import sys
import time

from ccav_bringup import bag
from ccav_bringup.graph import ccav_graph, default_params_file
from ccav_bringup.launcher import COMPOSE_MODES, Launcher, plan_processes
from ccav_bringup.recorder_node import default_bag_path

DEFAULT_BS_COUNT = 21  # the paper's Manhattan deployment


def repository_root() -> pathlib.Path:
    return pathlib.Path(os.environ.get("CCAV_ROOT", os.getcwd()))


def bags_dir() -> pathlib.Path:
    return repository_root() / "bags"


def print_bag_info(info: bag.BagInfo) -> None:
    state = "complete" if info.complete else "INCOMPLETE (no summary: `ccav bag recover` it)"
    print(f"file:      {info.path}\nstate:     {state}\nsize:      {info.size_bytes / 1e6:.2f} MB\n"
          f"duration:  {info.duration_s:.3f} s\nmessages:  {info.message_count}\ntopics:    {len(info.topics)}")
    width = max((len(t.topic) for t in info.topics), default=5)
    for topic in info.topics:
        print(f"  {topic.topic:<{width}}  {topic.message_count:>8}  {topic.type_name}")


def run_graph(arguments: argparse.Namespace) -> int:
    """Start the graph, supervise it until Ctrl-C / --duration / a failure, then stop it."""
    bag_path = None if arguments.no_record else pathlib.Path(arguments.bag or default_bag_path(str(bags_dir())))
    specs = ccav_graph(range(arguments.bs_count), arguments.params_file or default_params_file(), bag_path)
    launcher = Launcher(plan_processes(specs, arguments.compose))
    print(f"[ccav] starting {len(specs)} nodes in {len(launcher.processes)} processes "
          f"(compose={arguments.compose}); Ctrl-C stops", file=sys.stderr)
    launcher.start()
    deadline = None if arguments.duration is None else time.monotonic() + arguments.duration
    status = launcher.wait(stop_when=(lambda: time.monotonic() >= deadline) if deadline else None)
    if bag_path is not None and bag_path.exists():
        print_bag_info(bag.bag_info(bag_path))
    return status


def add_graph_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--params-file", help="ROS 2 parameter file (default: ccav_bringup's)")
    parser.add_argument("--compose", choices=COMPOSE_MODES, default="none",
                        help="none: one process per node (default); controllers: all cell "
                             "controllers in one component container; all: every node but the recorder in one")
    parser.add_argument("--bs-count", type=int, default=DEFAULT_BS_COUNT, help="base stations (controllers)")
    parser.add_argument("--duration", type=float, help="stop after this many seconds (default: Ctrl-C)")
    parser.add_argument("--bag", help="MCAP output path (default: bags/ccav_<time>.mcap)")
    parser.add_argument("--no-record", action="store_true", help="do not start the recorder")


def run_tests(arguments: argparse.Namespace) -> int:
    import pytest
    root = repository_root()
    targets = [str(root / "tests")] + sorted(str(p) for p in (root / "ccav_ws" / "src").glob("*/test"))
    return pytest.main(["-c", str(root / "pytest.ini"), "--rootdir", str(root), *targets, *arguments.pytest_args])


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="ccav", description="CCAV: communication-constrained "
                                     "routing and traffic control for autonomous vehicles (ROS 2 Jazzy).")
    commands = parser.add_subparsers(dest="command", required=True)

    demo = commands.add_parser("demo", help="the main job: run the node graph on the default scenario and record it")
    add_graph_arguments(demo)
    demo.set_defaults(handler=run_graph)

    launch = commands.add_parser("launch", help="start the CCAV node graph (the launcher)")
    add_graph_arguments(launch)
    launch.set_defaults(handler=run_graph)

    bag_parser = commands.add_parser("bag", help="MCAP recordings")
    bag_commands = bag_parser.add_subparsers(dest="bag_command", required=True)
    info = bag_commands.add_parser("info", help="topics, message counts and duration of a recording")
    info.add_argument("path")
    info.set_defaults(handler=lambda a: print_bag_info(bag.bag_info(a.path)) or 0)
    recover = bag_commands.add_parser("recover", help="rewrite a torn recording (killed recorder) into a complete one")
    recover.add_argument("path")
    recover.add_argument("output", nargs="?", help="default: <path>.recovered.mcap")
    recover.set_defaults(handler=lambda a: _recover(a.path, a.output))

    test = commands.add_parser("test", help="run the whole test suite (pytest)")
    test.epilog = "Any further arguments are passed to pytest (e.g. -k launcher -x)."
    test.set_defaults(handler=run_tests)
    return parser


def _recover(path: str, output: str | None) -> int:
    target = pathlib.Path(output) if output else pathlib.Path(path).with_suffix(".recovered.mcap")
    count = bag.recover(path, target)
    print(f"recovered {count} messages into {target}")
    print_bag_info(bag.bag_info(target))
    return 0


def main(argv: list[str] | None = None) -> None:
    parser = build_parser()
    arguments, extra = parser.parse_known_args(argv)
    if extra and arguments.command != "test":
        parser.error(f"unrecognized arguments: {' '.join(extra)}")
    arguments.pytest_args = extra
    sys.exit(arguments.handler(arguments))


if __name__ == "__main__":
    main()
