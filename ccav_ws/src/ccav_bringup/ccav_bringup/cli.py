"""The `ccav` command line: demo, launch, bag tools, tests."""
from __future__ import annotations

import argparse
import os
import pathlib
import sys
import time

from ccav_bringup import bag
from ccav_bringup.evaluate import NotAnEvaluableBag, evaluate, print_evaluation
from ccav_bringup.graph import ccav_graph, default_params_file
from ccav_bringup.launcher import COMPOSE_MODES, Launcher, plan_processes
from ccav_bringup.recorder_node import default_bag_path
from ccav_core.scenario import load_scenario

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


def run_graph(arguments: argparse.Namespace, fleet: dict | None = None) -> tuple[int, pathlib.Path | None]:
    """Start the graph, supervise it until Ctrl-C / --duration / the fleet's end / a failure."""
    bag_path = None if arguments.no_record else pathlib.Path(arguments.bag or default_bag_path(str(bags_dir())))
    scenario = load_scenario(arguments.scenario)
    specs = ccav_graph(range(len(scenario.bs_xy_m)), arguments.params_file or default_params_file(), bag_path,
                       scenario=str(pathlib.Path(arguments.scenario).resolve()) if arguments.scenario else "",
                       fleet=fleet)
    launcher = Launcher(plan_processes(specs, arguments.compose))
    print(f"[ccav] starting {len(specs)} nodes in {len(launcher.processes)} processes "
          f"(compose={arguments.compose}); Ctrl-C stops", file=sys.stderr)
    launcher.start()
    deadline = None if arguments.duration is None else time.monotonic() + arguments.duration
    status = launcher.wait(stop_when=(lambda: time.monotonic() >= deadline) if deadline else None)
    if bag_path is not None and bag_path.exists():
        print_bag_info(bag.bag_info(bag_path))
    return status, bag_path


def run_launch(arguments: argparse.Namespace) -> int:
    fleet = {} if arguments.simulate else None
    return run_graph(arguments, fleet)[0]


def run_demo(arguments: argparse.Namespace) -> int:
    """The whole graph with the simulated fleet, recorded; then the bag is replayed and evaluated."""
    started = time.monotonic()
    fleet = {"trips_per_algorithm": arguments.trips} if arguments.trips else {}
    status, bag_path = run_graph(arguments, fleet)
    if status != 0 or bag_path is None:
        return status
    print(f"[ccav] graph stopped after {time.monotonic() - started:.0f} s; evaluating {bag_path} "
          "(replay of the recording alone)", file=sys.stderr)
    print_evaluation(evaluate(bag_path, pathlib.Path(arguments.output)))
    return 0


def run_eval(arguments: argparse.Namespace) -> int:
    try:
        print_evaluation(evaluate(arguments.bag, pathlib.Path(arguments.output)))
    except NotAnEvaluableBag as error:
        print(f"ccav eval: {error}", file=sys.stderr)
        return 2
    return 0


def add_graph_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--params-file", help="ROS 2 parameter file (default: ccav_bringup's)")
    parser.add_argument("--compose", choices=COMPOSE_MODES, default="none",
                        help="none: one process per node (default); controllers: all cell "
                             "controllers in one component container; all: every node but the recorder in one")
    parser.add_argument("--scenario", help="scenario YAML (default: the packaged Manhattan scenario)")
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

    demo = commands.add_parser("demo", help="the main job: the whole graph with a simulated fleet on the "
                               "default scenario, recorded to bags/, then replayed and evaluated")
    add_graph_arguments(demo)
    demo.add_argument("--trips", type=int, help="trips per algorithm (default: the parameter file's)")
    demo.add_argument("--output", default="out/demo", help="directory for the figures and summary.csv")
    demo.set_defaults(handler=run_demo)

    launch = commands.add_parser("launch", help="start the CCAV node graph (the launcher)")
    add_graph_arguments(launch)
    launch.add_argument("--simulate", action="store_true", help="also start the simulated AV fleet")
    launch.set_defaults(handler=run_launch)

    evaluation = commands.add_parser("eval", help="replay a recording: trip metrics and figures from the bag alone")
    evaluation.add_argument("bag")
    evaluation.add_argument("--output", default="out/eval", help="directory for the figures and summary.csv")
    evaluation.set_defaults(handler=run_eval)

    bag_parser = commands.add_parser("bag", help="MCAP recordings")
    bag_commands = bag_parser.add_subparsers(dest="bag_command", required=True)
    info = bag_commands.add_parser("info", help="topics, message counts and duration of a recording")
    info.add_argument("path")
    info.set_defaults(handler=lambda a: print_bag_info(bag.bag_info(a.path)) or 0)
    recover = bag_commands.add_parser("recover", help="rewrite a torn recording (killed recorder) into a complete one")
    recover.add_argument("path")
    recover.add_argument("output", nargs="?", help="default: <path>.recovered.mcap")
    recover.set_defaults(handler=lambda a: _recover(a.path, a.output))

    cctc = commands.add_parser("cctc", help="communication-constrained traffic control (Lemmas 1 and 2)")
    cctc_commands = cctc.add_subparsers(dest="cctc_command", required=True)
    figures = cctc_commands.add_parser("figures", help="the paper's traffic_020 / traffic_040 figures and CSVs")
    figures.add_argument("--output", default="out/cctc", help="directory for the PNGs and CSVs")
    figures.set_defaults(handler=_cctc_figures)

    test = commands.add_parser("test", help="run the whole test suite (pytest)")
    test.epilog = "Any further arguments are passed to pytest (e.g. -k launcher -x)."
    test.set_defaults(handler=run_tests)
    return parser


def _cctc_figures(arguments: argparse.Namespace) -> int:
    from ccav_core.cctc_figures import write_figures
    for path in write_figures(pathlib.Path(arguments.output)):
        print(path)
    return 0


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
