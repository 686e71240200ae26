"""The `ccav` command line: demo, launch, bag tools, tests.

Heavy modules (numpy, rclpy, matplotlib, ccav_core, the launcher...) are imported inside the
command functions, so `ccav --help` answers at once. User errors (any CcavError, a missing or
unwritable file, a bad argument) print one line `ccav: <message>` and exit 2; `--debug` shows
the traceback instead.
"""

from __future__ import annotations

import argparse
import atexit
import json
import math
import os
import pathlib
import shutil
import sys
import tempfile
import time
from typing import TYPE_CHECKING

from ccav_bringup import view_command  # light: argparse; its heavy parts load when it runs
from ccav_bringup.launcher import COMPOSE_MODES  # light: standard library and yaml only

if TYPE_CHECKING:
    from ccav_bringup.bag import BagInfo

SCENARIO_HELP = (
    "scenario YAML file, or a packaged scenario's name: manhattan (default), city, "
    "manhattan_shrink (a cell shrinks during the trips)"
)


def repository_root() -> pathlib.Path:
    return pathlib.Path(os.environ.get("CCAV_ROOT", os.getcwd()))


def bags_dir() -> pathlib.Path:
    return repository_root() / "bags"


class CcavArgumentParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line `ccav: <message> (see `ccav X --help`)`, status 2."""

    def error(self, message: str):  # type: ignore[override]
        print(f"ccav: {message} (see `{self.prog} --help`)", file=sys.stderr)
        sys.exit(2)


def sim_rate_argument(text: str) -> float:
    """--sim-rate: simulated seconds per wall second, within the fleet's parameter range."""
    try:
        rate = float(text)
    except ValueError:
        rate = math.nan
    if not (math.isfinite(rate) and 1e-3 <= rate <= 1e6):
        raise argparse.ArgumentTypeError(f"sim rate must be a number in [0.001, 1e6], not {text!r}")
    return rate


def gamma_argument(text: str) -> float:
    """--gamma: a rate requirement in Mbit/s, finite and > 0."""
    try:
        gamma = float(text)
    except ValueError:
        gamma = math.nan
    if not (math.isfinite(gamma) and gamma > 0):
        raise argparse.ArgumentTypeError(
            f"gamma must be a finite number of Mbit/s > 0, not {text!r}"
        )
    return gamma


def package_version() -> str:
    """ccav_bringup's version (package.xml and setup.py carry the same one)."""
    from importlib import metadata

    try:
        return metadata.version("ccav_bringup")
    except metadata.PackageNotFoundError:
        return "unknown"


def print_bag_info(info: BagInfo, verbose: bool = False) -> None:
    from ccav_bringup import bag

    print(bag.format_bag_info(info, verbose))


def graph_security(
    arguments: argparse.Namespace, bag_path: pathlib.Path | None, bs_count: int
) -> dict:
    """The nodes' security parameters: off with --insecure; else the keys of --keys DIR, or keys
    provisioned for this run next to its recording (<bag>.keys/, 0600 files) or in a temporary
    directory removed at exit."""
    from ccav_core.trust import auth

    if arguments.insecure:
        print(
            "[ccav] --insecure: SECURITY OFF, messages are neither signed nor verified",
            file=sys.stderr,
        )
        return {"security": "off"}
    if arguments.keys:
        return {"security": "on", "keys_dir": str(pathlib.Path(arguments.keys).resolve())}
    if bag_path is not None:
        keys_dir = bag_path.with_suffix(".keys")
    else:
        keys_dir = pathlib.Path(tempfile.mkdtemp(prefix="ccav_keys_"))
        atexit.register(shutil.rmtree, keys_dir, ignore_errors=True)
    auth.provision(keys_dir, auth.av_ids(RUN_AVS), range(bs_count))
    print(f"[ccav] security on: keys for this run in {keys_dir}", file=sys.stderr)
    return {"security": "on", "keys_dir": str(keys_dir.resolve())}


RUN_AVS = 256  # AV keys provisioned for a run (the simulated fleet's survey passes and trips)


def run_graph(
    arguments: argparse.Namespace, fleet: dict | None = None
) -> tuple[int, list[pathlib.Path]]:
    """Start the graph, supervise it until Ctrl-C / --duration / the fleet's end / a failure;
    return the status and the recording's files (the bag, then the splits of a restarted recorder)."""
    from ccav_bringup import bag
    from ccav_bringup.graph import ccav_graph, default_params_file
    from ccav_bringup.launcher import Launcher, RestartPolicy, plan_processes
    from ccav_bringup.recorder_node import default_bag_path, run_files
    from ccav_core.model.scenario import load_scenario, require_usable, scenario_path

    scenario = load_scenario(arguments.scenario)
    require_usable(scenario)  # an unusable network is one line before any node starts
    bag_path = (
        None
        if arguments.no_record
        else pathlib.Path(arguments.bag or default_bag_path(str(bags_dir())))
    )
    if bag_path is not None and bag_path.exists():
        print(
            f"ccav: {bag_path} exists; a recording is never overwritten (choose another --bag)",
            file=sys.stderr,
        )
        return 2, []
    state_dir = (
        pathlib.Path(arguments.state_dir)
        if arguments.state_dir
        else ((bag_path or default_bag_path(str(bags_dir()))).with_suffix(".state"))
    )
    specs = ccav_graph(
        range(len(scenario.bs_xy_m)),
        arguments.params_file or default_params_file(),
        bag_path,
        scenario=str(scenario_path(arguments.scenario).resolve()) if arguments.scenario else "",
        fleet=fleet,
        state_dir=state_dir,
        sim=getattr(arguments, "sim", "kinematic"),
        security=graph_security(arguments, bag_path, len(scenario.bs_xy_m)),
        view_port=arguments.view,
    )
    launcher = Launcher(
        plan_processes(specs, arguments.compose),
        restart_policy=None if arguments.stop_on_failure else RestartPolicy(),
    )
    supervision = "stop on failure" if arguments.stop_on_failure else "restart on failure"
    print(
        f"[ccav] starting {len(specs)} nodes in {len(launcher.processes)} processes "
        f"(compose={arguments.compose}, {supervision}, state in {state_dir}); Ctrl-C stops",
        file=sys.stderr,
    )
    launcher.start()
    deadline = None if arguments.duration is None else time.monotonic() + arguments.duration
    status = launcher.wait(stop_when=(lambda: time.monotonic() >= deadline) if deadline else None)
    if status == 0 and not arguments.state_dir:  # a clean end: nothing to resume (the rate map's
        shutil.rmtree(state_dir, ignore_errors=True)  # checkpoint is 37 MB on Manhattan)
    files = run_files(bag_path) if bag_path is not None else []
    for path in files:
        print_bag_info(bag.bag_info(path))
    return status, files


def run_launch(arguments: argparse.Namespace) -> int:
    fleet = {} if arguments.simulate else None
    return run_graph(arguments, fleet)[0]


def run_demo(arguments: argparse.Namespace) -> int:
    """The whole graph with the simulated fleet, recorded; then the bag is replayed and evaluated."""
    from ccav_bringup.evaluate import NotAnEvaluableBag, evaluate, print_evaluation

    started = time.monotonic()
    fleet = {"trips_per_algorithm": arguments.trips} if arguments.trips else {}
    if arguments.sim_rate:
        fleet["sim_rate"] = arguments.sim_rate
    if arguments.gui:
        if arguments.sim != "sumo":
            print("ccav: --gui opens sumo-gui: it needs --sim sumo", file=sys.stderr)
            return 2
        if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            print("ccav: --gui needs a display (DISPLAY is not set)", file=sys.stderr)
            return 2
        fleet["sumo_gui"] = True
    status, files = run_graph(arguments, fleet)
    if status != 0 or not files:
        return status
    print(
        f"[ccav] graph stopped after {time.monotonic() - started:.0f} s; evaluating "
        f"{', '.join(map(str, files))} (replay of the recording alone)",
        file=sys.stderr,
    )
    try:
        print_evaluation(evaluate(files, pathlib.Path(arguments.output)))
    except NotAnEvaluableBag as error:  # e.g. stopped (Ctrl-C) before the first trip ended
        print(f"[ccav] nothing to evaluate: {error}; the recording is {files[0]}", file=sys.stderr)
    return 0


def run_eval(arguments: argparse.Namespace) -> int:
    from ccav_bringup.evaluate import evaluate, print_evaluation

    print_evaluation(
        evaluate(arguments.bag, pathlib.Path(arguments.output))
    )  # NotAnEvaluableBag: main
    return 0


def add_graph_arguments(parser: argparse.ArgumentParser) -> None:
    view_command.add_view_argument(parser)
    parser.add_argument("--params-file", help="ROS 2 parameter file (default: ccav_bringup's)")
    parser.add_argument(
        "--compose",
        choices=COMPOSE_MODES,
        default="controllers",
        help="none: one process per node; controllers (default): all cell controllers "
        "in one component container; all: every node but the recorder and the fleet in one",
    )
    parser.add_argument("--scenario", help=SCENARIO_HELP)
    parser.add_argument(
        "--duration", type=float, help="stop after this many seconds (default: Ctrl-C)"
    )
    parser.add_argument("--bag", help="MCAP output path (default: bags/ccav_<time>.mcap)")
    parser.add_argument("--no-record", action="store_true", help="do not start the recorder")
    parser.add_argument(
        "--keys", help="keys directory (ccav keys generate); default: fresh keys for the run"
    )
    parser.add_argument(
        "--insecure",
        action="store_true",
        help="security off: nothing signed or verified (quick local runs only)",
    )
    parser.add_argument(
        "--stop-on-failure",
        action="store_true",
        help="stop every node when one dies (default: restart it with backoff)",
    )
    parser.add_argument(
        "--state-dir",
        help="state kept across node restarts, e.g. the rate map's checkpoint "
        "(default: the bag path with .state, removed after a clean stop; "
        "a given one is kept, and reusing it resumes its estimator)",
    )


def run_tests(arguments: argparse.Namespace) -> int:
    import pytest

    root = repository_root()
    chosen = [
        a
        for a in arguments.pytest_args
        if not a.startswith("-") and pathlib.Path(a.split("::")[0]).exists()
    ]
    targets = (
        []
        if chosen
        else [str(root / "tests")]
        + sorted(str(p) for p in (root / "ccav_ws" / "src").glob("*/test"))
    )
    return pytest.main(
        ["-c", str(root / "pytest.ini"), "--rootdir", str(root), *targets, *arguments.pytest_args]
    )


def build_parser() -> argparse.ArgumentParser:
    parser = CcavArgumentParser(
        prog="ccav",
        description="CCAV: communication-constrained "
        "routing and traffic control for autonomous vehicles (ROS 2 Jazzy).",
    )
    parser.add_argument(
        "--version", action=VersionAction, help="print the package version and exit"
    )
    parser.add_argument(
        "--debug",
        action="store_true",
        help="show the full traceback of an error (also accepted after the command)",
    )
    commands = parser.add_subparsers(dest="command", required=True)

    demo = commands.add_parser(
        "demo",
        help="the main job: the whole graph with a simulated fleet on the "
        "default scenario, recorded to bags/, then replayed and evaluated",
    )
    add_graph_arguments(demo)
    demo.add_argument(
        "--trips", type=int, help="trips per algorithm (default: the parameter file's)"
    )
    demo.add_argument(
        "--sim-rate",
        type=sim_rate_argument,
        help="simulated seconds per wall second (default: the parameter file's, 100); lower "
        "lets the rate map and the router follow a scripted radio event more closely",
    )
    demo.add_argument(
        "--output", default="out/demo", help="directory for the figures and summary.csv"
    )
    demo.add_argument(
        "--sim",
        choices=("kinematic", "sumo"),
        default="kinematic",
        help="who drives the trips: CCAV's kinematic fleet (default) or SUMO, among SUMO "
        "background traffic (ccav_sumo)",
    )
    demo.add_argument(
        "--gui", action="store_true", help="--sim sumo: show sumo-gui (needs a display)"
    )
    demo.set_defaults(handler=run_demo)

    launch = commands.add_parser("launch", help="start the CCAV node graph (the launcher)")
    add_graph_arguments(launch)
    launch.add_argument("--simulate", action="store_true", help="also start the simulated AV fleet")
    launch.set_defaults(handler=run_launch)

    view_command.add_parser(commands)
    evaluation = commands.add_parser(
        "eval", help="replay a recording: trip metrics and figures from the bag alone"
    )
    evaluation.add_argument("bag")
    evaluation.add_argument(
        "--output", default="out/eval", help="directory for the figures and summary.csv"
    )
    evaluation.set_defaults(handler=run_eval)

    bag_parser = commands.add_parser("bag", help="MCAP recordings")
    bag_commands = bag_parser.add_subparsers(dest="bag_command", required=True)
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
    info.set_defaults(handler=_bag_info)
    recover = bag_commands.add_parser(
        "recover", help="rewrite a torn recording (killed recorder) into a complete one"
    )
    recover.add_argument("path")
    recover.add_argument("output", nargs="?", help="default: <path>.recovered.mcap")
    recover.set_defaults(handler=lambda a: _recover(a.path, a.output))

    cctc = commands.add_parser(
        "cctc", help="communication-constrained traffic control (Lemmas 1 and 2)"
    )
    cctc_commands = cctc.add_subparsers(dest="cctc_command", required=True)
    figures = cctc_commands.add_parser(
        "figures", help="the paper's traffic_020 / traffic_040 figures and CSVs"
    )
    figures.add_argument("--output", default="out/cctc", help="directory for the PNGs and CSVs")
    figures.set_defaults(handler=_cctc_figures)

    cells = commands.add_parser(
        "cells", help="a scenario's gamma-rate cells from the radio model, with coverage statistics"
    )
    cells.add_argument("--scenario", help=SCENARIO_HELP)
    cells.add_argument(
        "--gamma", type=gamma_argument, help="Mbit/s (default: the scenario's gamma)"
    )
    cells.set_defaults(handler=_cells)

    scenario_parser = commands.add_parser("scenario", help="scenario tools")
    scenario_commands = scenario_parser.add_subparsers(dest="scenario_command", required=True)
    export = scenario_commands.add_parser(
        "export", help="network, BSs, ESM and model cells as one JSON document"
    )
    export.add_argument("--scenario", help=SCENARIO_HELP)
    export.add_argument("--gamma", type=gamma_argument, required=True, help="Mbit/s")
    export.add_argument("--output", required=True, help="JSON file to write")
    export.set_defaults(handler=_scenario_export)
    check = scenario_commands.add_parser(
        "check",
        help="network size, allowed moves, strongly connected components, BS sites and warnings",
    )
    check.add_argument(
        "--scenario", help="scenario YAML (default: the packaged Manhattan scenario)"
    )
    check.set_defaults(handler=_scenario_check)

    route_parser = commands.add_parser(
        "route",
        help="one route query (in-process, or --live against the running graph), "
        "or --batch FILE of JSON lines",
    )
    route_parser.add_argument("start", type=int, nargs="?", help="start intersection id")
    route_parser.add_argument("goal", type=int, nargs="?", help="goal intersection id")
    route_parser.add_argument(
        "--gamma", type=gamma_argument, help="Mbit/s (default: the scenario's gamma)"
    )
    route_parser.add_argument(
        "--algorithm",
        default="",
        help="a routing algorithm's name (`ccav algorithms` lists them; default two_layer)",
    )
    route_parser.add_argument("--seed", type=int, default=0)
    route_parser.add_argument(
        "--relax",
        action="store_true",
        help="lower gamma when no route exists (Remark 1; "
        "two_layer* only): retries on the scenario's lower gamma levels",
    )
    route_parser.add_argument(
        "--best-effort",
        action="store_true",
        help="where no fully covered route exists (NO_ROUTE), the route with the least time "
        "outside the cells, the fastest of those (BEST_EFFORT), with its uncovered stretches",
    )
    route_parser.add_argument(
        "--pareto",
        type=int,
        default=0,
        metavar="K",
        help="also up to K (at most 16) routes on the Pareto front of duration vs uncovered time",
    )
    route_parser.add_argument("--json", action="store_true", help="the answer as one JSON document")
    route_parser.add_argument("--scenario", help=SCENARIO_HELP)
    route_parser.add_argument(
        "--live",
        action="store_true",
        help="call /ccav/get_route of the running graph (gamma default: --scenario's); "
        "with --batch, /ccav/get_routes (one batch per --batch-size lines)",
    )
    route_parser.add_argument("--timeout", type=float, default=10.0, help="--live: seconds to wait")
    route_parser.add_argument(
        "--batch", help="JSON lines {start, goal, gamma_mbps, algorithm[, seed]}; '-' = stdin"
    )
    route_parser.add_argument(
        "--batch-size",
        type=int,
        default=1000,
        help="--batch --live: requests per /ccav/get_routes call, each answered on one routing "
        "snapshot (at most the router's max_batch_routes)",
    )
    route_parser.set_defaults(handler=_route)

    algorithms = commands.add_parser(
        "algorithms", help="the routing algorithms of the registry (built-in and installed plugins)"
    )
    algorithms.add_argument("--json", action="store_true", help="as one JSON document")
    algorithms.set_defaults(handler=_algorithms)

    experiment = commands.add_parser(
        "experiment",
        help="the paper's routing experiment offline (section III-B): "
        "10,000 random ESMs, the four algorithms, gamma and BS-count sweeps",
    )
    experiment.add_argument(
        "--quick", action="store_true", help="a small run (200 ESMs, coarser sweeps)"
    )
    experiment.add_argument(
        "--output", default="out/experiment", help="directory for the figures and CSVs"
    )
    experiment.add_argument(
        "--seed",
        type=int,
        help="master seed (default: ccav_core.experiments.routing_experiment.DEFAULT_SEED)",
    )
    experiment.add_argument(
        "--trials", type=int, help="ESMs of the main run (default: 10,000; --quick: 200)"
    )
    experiment.add_argument(
        "--sweep-trials",
        type=int,
        help="the first ESMs also run at every sweep point (default: all of them)",
    )
    experiment.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the trials on this Dask distributed scheduler (e.g. tcp://host:8786) instead "
        "of the local process pool; results are identical",
    )
    experiment.set_defaults(handler=_experiment)

    keys = commands.add_parser(
        "keys", help="key material for authenticated reports and signed maps"
    )
    keys_commands = keys.add_subparsers(dest="keys_command", required=True)
    generate = keys_commands.add_parser(
        "generate",
        help="a keys directory: keyring.json (AV and BS relay "
        "HMAC keys), <role>.pem (Ed25519, per signing node), trust.json",
    )
    generate.add_argument(
        "--avs", type=int, required=True, help="AV ids av_0000 ... in the keyring"
    )
    generate.add_argument(
        "--out", required=True, help="directory to write (created 0700; files 0600)"
    )
    generate.add_argument(
        "--scenario", help="scenario YAML whose BSs get keys (default: Manhattan)"
    )
    generate.set_defaults(handler=_keys_generate)

    test = commands.add_parser("test", help="run the whole test suite (pytest)")
    test.epilog = "Any further arguments are passed to pytest (e.g. -k launcher -x)."
    test.set_defaults(handler=run_tests)
    return parser


def _algorithms(arguments: argparse.Namespace) -> int:
    from ccav_core.routing.registry import ALGORITHMS, DEFAULT_ALGORITHM, description

    rows = [
        {
            "name": a.name,
            "label": a.label,
            "is_cc": a.is_cc,
            "uses_cells": a.uses_cells,
            "in_paper_comparison": a.in_paper_comparison,
            "default": a.name == DEFAULT_ALGORITHM,
            "description": description(a),
        }
        for a in ALGORITHMS.values()
    ]
    if arguments.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{'name':<16} {'label':<24} {'CC':<4} {'cells':<6} paper")
    for row in rows:
        mark = " (default)" if row["default"] else ""
        print(
            f"{row['name']:<16} {row['label']:<24} {'yes' if row['is_cc'] else 'no':<4} "
            f"{'yes' if row['uses_cells'] else 'no':<6} {'yes' if row['in_paper_comparison'] else 'no'}{mark}"
        )
    print()
    for row in rows:
        print(f"{row['name']}: {row['description']}")
    return 0


def _cells(arguments: argparse.Namespace) -> int:
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import coverage_statistics, model_cell_maps

    scenario = load_scenario(arguments.scenario)
    (cell_map,) = model_cell_maps(
        scenario, [scenario.gamma_mbps if arguments.gamma is None else arguments.gamma]
    )
    print(
        f"scenario {scenario.name}: gamma {cell_map.gamma_mbps:g} Mbit/s, epsilon {cell_map.epsilon:g}, "
        f"cells from the radio model at the scenario's ESM"
    )
    print(
        f"{'bs':>3} {'RIs':>5} {'whole RSs':>9} {'covered km':>10} {'core nodes':>10}  neighbours"
    )
    for cell in cell_map.cells:
        neighbours = sorted({k.neighbour_cell_id for k in cell.core_nodes})
        print(
            f"{cell.bs_id:>3} {len(cell.intersections):>5} {len(cell.full_segments):>9} "
            f"{cell.covered_length_m / 1e3:>10.2f} {len(cell.core_nodes):>10}  {neighbours}"
        )
    stats = coverage_statistics(scenario, cell_map)
    print(
        f"covered: {stats['covered_length_m'] / 1e3:.1f} of {stats['road_length_m'] / 1e3:.1f} km of road "
        f"({100 * stats['covered_fraction']:.1f} %); {stats['empty_cells']} empty cells; G_BS has "
        f"{stats['g_bs_edges']} edges in {stats['g_bs_components']} component(s)"
    )
    return 0


def _scenario_export(arguments: argparse.Namespace) -> int:

    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import export_document, model_cell_maps

    scenario = load_scenario(arguments.scenario)
    (cell_map,) = model_cell_maps(scenario, [arguments.gamma])
    output = pathlib.Path(arguments.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    output.write_text(json.dumps(export_document(scenario, cell_map)))
    print(f"wrote {output}")
    return 0


def _scenario_check(arguments: argparse.Namespace) -> int:
    """The report on stdout; then, for a scenario no fleet can use, its one line (status 2)."""
    from ccav_core.model.scenario import load_scenario, require_usable
    from ccav_core.offline import scenario_check

    scenario = load_scenario(arguments.scenario)  # ScenarioError: main
    report = scenario_check(scenario)
    print(
        f"scenario {report['scenario']}: {report['intersections']} RIs, {report['segments']} RSs "
        f"({report['two_way_segments']} in two-way pairs), {report['road_length_m'] / 1e3:.1f} km of road"
    )
    print(
        f"moves: {report['allowed_moves']} allowed ({report['allowed_u_turns']} U-turns), {report['move_rules']}; "
        f"{report['turn_states']} turn states"
    )
    print(
        f"strongly connected components: {report['components']} (largest first: {report['component_sizes']}); "
        f"the largest holds {report['largest_component']} RIs ({100 * report['largest_component_share']:.1f} %), "
        "trips are drawn inside it"
    )
    print(f"base stations: {report['base_stations']} on {report['bs_sites']} distinct sites")
    if report["bs_closest_pair"] is not None:
        i, j = report["bs_closest_pair"]
        minimum = (
            f"snapped: the minimum is {report['bs_min_distance_m']:.0f} m, closer pairs are warned"
            if report["bs_snapped"]
            else "sites as given, not snapped"
        )
        print(
            f"closest BSs: {i} and {j}, {report['bs_closest_distance_m']:.0f} m apart ({minimum})"
        )
    for warning in report["warnings"]:
        print(f"warning: {warning}")
    sys.stdout.flush()
    require_usable(scenario)  # UnusableNetworkError: main, one line
    return 0


def _route(arguments: argparse.Namespace) -> int:

    from ccav_core import offline
    from ccav_core.model.scenario import load_scenario
    from ccav_core.routing.best_effort import ParetoRoutesError, check_pareto_routes
    from ccav_core.routing.facade import route

    try:
        check_pareto_routes(arguments.pareto)
    except ParetoRoutesError as error:
        print(f"ccav: route: --pareto: {error}", file=sys.stderr)
        return 2
    if arguments.batch and (arguments.best_effort or arguments.pareto):
        print(
            "ccav: route: --best-effort and --pareto answer one query, not --batch", file=sys.stderr
        )
        return 2
    if arguments.batch and arguments.live:
        return _route_batch_live(arguments)
    if arguments.batch:
        scenario = load_scenario(arguments.scenario)
        source = sys.stdin if arguments.batch == "-" else open(arguments.batch)
        with source:
            for answer in offline.answer_batch(scenario, source):
                print(json.dumps(answer), flush=True)
        return 0
    if arguments.start is None or arguments.goal is None:
        print(
            "ccav: route: give START and GOAL (or --batch FILE) (see `ccav route --help`)",
            file=sys.stderr,
        )
        return 2
    if arguments.live:
        return _route_live(arguments)
    scenario = load_scenario(arguments.scenario)
    gamma = scenario.gamma_mbps if arguments.gamma is None else arguments.gamma
    snapshot = offline.model_snapshot(scenario, [*scenario.gamma_levels_mbps, gamma])
    result = route(
        snapshot,
        arguments.start,
        arguments.goal,
        gamma,
        arguments.algorithm,
        arguments.relax,
        arguments.seed,
        best_effort=arguments.best_effort,
        pareto_routes=arguments.pareto,
    )
    return print_route(offline.result_document(result), arguments)


# Route statuses that answer a bad request (a user error: one line, status 2), not a routing outcome.
REQUEST_ERRORS = frozenset(
    {
        "UNKNOWN_START",
        "UNKNOWN_GOAL",
        "OFF_NETWORK",
        "INVALID_GAMMA",
        "GAMMA_UNAVAILABLE",
        "UNKNOWN_ALGORITHM",
        "INVALID_PARETO_ROUTES",
    }
)
ROUTED = ("OK", "BEST_EFFORT")  # statuses that carry a route


def print_route(document: dict, arguments: argparse.Namespace) -> int:
    """Print one route answer (text, or --json); 0 for a route (OK or BEST_EFFORT), 1 for none, 2
    for a bad request."""
    if document["status"] in REQUEST_ERRORS:
        print(f"ccav: {document['message']} ({document['status']})", file=sys.stderr)
        return 2
    print(
        json.dumps(document, indent=2)
        if arguments.json
        else format_route(document, arguments.relax)
    )
    return 0 if document["status"] in ROUTED else 1


def _abbreviated(ids: list[int], keep: int = 4) -> str:
    """'0 → 11 → 22 → … → 549 → 560': the first and last `keep` ids of a long sequence."""
    shown = (
        [str(i) for i in ids]
        if len(ids) <= 2 * keep + 1
        else [*map(str, ids[:keep]), "…", *map(str, ids[-keep:])]
    )
    return " → ".join(shown)


def format_route(document: dict, relax: bool = False) -> str:
    """A `ccav route` answer (result_document's keys) for a person to read."""
    lines = [f"{document['status']}: {document['message']}"]
    if document["status"] in ROUTED:
        ris, cells = document["intersections"], document["cells"]
        lines += [
            f"  duration        {document['trip_duration_s']:.1f} s",
            f"  length          {document['length_m']:.0f} m",
            f"  covered         {100 * document['covered_fraction']:.1f} % of the trip time inside "
            f"the gamma {document['gamma_used_mbps']:g} Mbit/s cells",
            *(  # a best-effort route is no walk through the cells
                [
                    f"  cells crossed   {len(cells)}"
                    + (f" (of BS {_abbreviated(document['bs'])})" if cells else "")
                ]
                if document["status"] == "OK"
                else []
            ),
            f"  RIs             {len(ris)}: {_abbreviated(ris)}",
            f"  RSs             {len(document['segments'])}",
        ]
        lines += _uncovered_lines(document)
    elif (
        document["status"] == "NO_ROUTE"
        and "in no γ-rate cell" in document["message"]
        and not relax
    ):
        lines.append(
            "  hint: --relax retries on the scenario's lower gamma levels; it helps only where that end "
            "lies in one of their cells"
        )
    lines += _pareto_lines(document.get("pareto_front", []))
    lines.append(
        f"  planning time   {1e3 * document['planning_time_s']:.2f} ms (--json for every field)"
    )
    return "\n".join(lines)


def _uncovered_lines(document: dict, shown: int = 10) -> list[str]:
    """The uncovered stretches of a route (the first ``shown``; --json lists every one)."""
    stretches = document.get("uncovered_stretches", [])
    if not stretches:
        return []
    lines = [
        f"  uncovered       {document['uncovered_s']:.1f} s outside the cells, "
        f"{len(stretches)} stretches:"
    ]
    lines += [
        f"    RS {s['segment_id']:<8} {s['start_m']:8.1f} – {s['end_m']:8.1f} m  "
        f"{s['duration_s']:6.1f} s"
        for s in stretches[:shown]
    ]
    if len(stretches) > shown:
        lines.append(f"    … {len(stretches) - shown} more")
    return lines


def _pareto_lines(front: list[dict]) -> list[str]:
    """The Pareto front of duration vs uncovered time, fastest first."""
    if not front:
        return []
    lines = [f"  Pareto front    {len(front)} routes (duration, uncovered, RSs):"]
    lines += [
        f"    {i + 1:2d}. {r['trip_duration_s']:8.1f} s  {r['uncovered_s']:7.1f} s uncovered  "
        f"{len(r['segments'])} RSs"
        for i, r in enumerate(front)
    ]
    return lines


def _route_live(arguments: argparse.Namespace) -> int:
    """What `ros2 service call /ccav/get_route ccav_msgs/srv/GetRoute ...` does on a full install."""
    import rclpy

    from ccav_core.model.scenario import load_scenario
    from ccav_msgs.srv import GetRoute
    from ccav_ros.qos import SERVICE_QOS
    from ccav_ros.runtime import DiscoveryRangeNotSet, require_discovery_range
    from ccav_ros.service_calls import CALL_ATTEMPTS, call_with_retries

    try:
        require_discovery_range()
    except DiscoveryRangeNotSet as error:
        print(f"ccav: {error}", file=sys.stderr)
        return 2
    gamma = (
        load_scenario(arguments.scenario).gamma_mbps if arguments.gamma is None else arguments.gamma
    )
    rclpy.init()
    node = rclpy.create_node("ccav_route_cli")
    try:
        client = node.create_client(GetRoute, "/ccav/get_route", qos_profile=SERVICE_QOS)
        if not client.wait_for_service(timeout_sec=arguments.timeout):
            print(
                "ccav: /ccav/get_route is not available (is the graph running? ./ccav launch)",
                file=sys.stderr,
            )
            return 2
        request = GetRoute.Request(
            start_intersection=arguments.start,
            goal_intersection=arguments.goal,
            gamma_mbps=gamma,
            algorithm=arguments.algorithm,
            allow_gamma_relaxation=arguments.relax,
            seed=arguments.seed,
            best_effort=arguments.best_effort,
            pareto_routes=arguments.pareto,
        )
        response = call_with_retries(
            node, client, request, attempt_timeout_s=arguments.timeout / CALL_ATTEMPTS
        )
        if response is None:
            print("ccav: /ccav/get_route gave no response", file=sys.stderr)
            return 2
        return print_route(_response_document(response), arguments)
    finally:
        node.destroy_node()
        rclpy.shutdown()


def _response_document(response) -> dict:
    """A GetRoute response as `ccav route`'s JSON document."""
    from ccav_core import offline
    from ccav_ros.conversions import route_status_name
    from ccav_ros.route_batch import columns_of_response

    front = (  # empty columns when no front was asked for (a router may send no offsets)
        columns_of_response(response.pareto_front).results()
        if len(response.pareto_front.status)
        else []
    )
    return {
        "status": route_status_name(response.status),
        "message": response.message,
        "algorithm": response.algorithm,
        "trip_duration_s": response.trip_duration_s,
        "length_m": response.length_m,
        "intersections": list(response.intersection_ids),
        "segments": list(response.segment_ids),
        "covered_fraction": response.covered_fraction,
        "cells": list(response.cell_sequence),
        "bs": list(response.bs_sequence),
        "gamma_used_mbps": response.gamma_used_mbps,
        "planning_time_s": response.planning_time_s,
        "uncovered_s": response.uncovered_s,
        "uncovered_stretches": [
            {f: getattr(s, f) for f in ("segment_id", "start_m", "end_m", "duration_s")}
            for s in response.uncovered_stretches
        ],
        "pareto_front": [offline.result_document(r) for r in front],
    }


def _route_batch_live(arguments: argparse.Namespace) -> int:
    """`ccav route --batch FILE --live`: the lines as /ccav/get_routes batches; one JSON answer
    per line, in order (INVALID_QUERY for a line that is no query, as offline)."""
    import rclpy

    from ccav_core import offline
    from ccav_core.routing.batch import InvalidBatch
    from ccav_msgs.srv import GetRoutes
    from ccav_ros.qos import SERVICE_QOS
    from ccav_ros.route_batch import columns_of_response, request_columns
    from ccav_ros.runtime import DiscoveryRangeNotSet, require_discovery_range
    from ccav_ros.service_calls import CALL_ATTEMPTS, call_with_retries

    if arguments.batch_size < 1:
        print("ccav: route: --batch-size must be at least 1", file=sys.stderr)
        return 2
    try:
        require_discovery_range()
    except DiscoveryRangeNotSet as error:
        print(f"ccav: {error}", file=sys.stderr)
        return 2
    source = sys.stdin if arguments.batch == "-" else open(arguments.batch)
    with source:
        queries = [_route_request(line) for line in source if line.strip()]
    valid = [q for q in queries if isinstance(q, dict)]
    answers: list[dict] = []
    rclpy.init()
    node = rclpy.create_node("ccav_route_cli")
    try:
        client = node.create_client(GetRoutes, "/ccav/get_routes", qos_profile=SERVICE_QOS)
        if valid and not client.wait_for_service(timeout_sec=arguments.timeout):
            print(
                "ccav: /ccav/get_routes is not available (is the graph running? ./ccav launch)",
                file=sys.stderr,
            )
            return 2
        for first in range(0, len(valid), arguments.batch_size):
            chunk = valid[first : first + arguments.batch_size]
            columns = request_columns(
                *([q[key] for q in chunk] for key in ("start", "goal", "gamma_mbps", "algorithm")),
                seeds=[q["seed"] for q in chunk],
            )
            response = call_with_retries(
                node,
                client,
                GetRoutes.Request(requests=columns, omit_paths=True),
                attempt_timeout_s=arguments.timeout / CALL_ATTEMPTS,
            )
            if response is None or response.status != GetRoutes.Response.STATUS_OK:
                reason = "no response" if response is None else response.message
                print(f"ccav: /ccav/get_routes: {reason}", file=sys.stderr)
                return 2
            try:
                results = columns_of_response(response.responses).results()
            except (InvalidBatch, ValueError) as error:
                print(f"ccav: /ccav/get_routes: malformed answer: {error}", file=sys.stderr)
                return 2
            if len(results) != len(chunk):
                print(
                    f"ccav: /ccav/get_routes: {len(results)} answers to {len(chunk)} requests",
                    file=sys.stderr,
                )
                return 2
            answers += [offline.result_document(r) for r in results]  # as offline
    finally:
        node.destroy_node()
        rclpy.shutdown()
    answered = iter(answers)
    for query in queries:
        document = (
            next(answered)
            if isinstance(query, dict)
            else {"status": "INVALID_QUERY", "message": str(query)}
        )
        print(json.dumps(document), flush=True)
    return 0


def _route_request(line: str):
    """A batch line as the request's fields (start, goal, gamma_mbps, algorithm, seed), or the
    InvalidRouteQuery saying why not (also
    for values the message cannot hold: RIs that are not 64-bit integers, a gamma that is not a
    number, a seed outside uint32; rosidl's C conversion would abort the process on them)."""
    from ccav_core import offline

    def integer(value: object, low: int, high: int) -> bool:
        return isinstance(value, int) and not isinstance(value, bool) and low <= value < high

    try:
        query = offline.parse_query(line)
    except offline.InvalidRouteQuery as error:
        return error
    seed, gamma = query.get("seed", 0), query["gamma_mbps"]
    if not all(integer(query[end], -(2**63), 2**63) for end in ("start", "goal")):
        return offline.InvalidRouteQuery("start and goal must be 64-bit integers (RI ids)")
    if not integer(seed, 0, 2**32):
        return offline.InvalidRouteQuery("seed must be an integer in [0, 2**32)")
    if not isinstance(gamma, (int, float)) or isinstance(gamma, bool):
        return offline.InvalidRouteQuery("gamma_mbps must be a number")
    return {
        "start": query["start"],
        "goal": query["goal"],
        "gamma_mbps": float(gamma),
        "algorithm": query.get("algorithm", ""),
        "seed": seed,
    }


def _cctc_figures(arguments: argparse.Namespace) -> int:
    from ccav_core.experiments.cctc_figures import write_figures

    for path in write_figures(pathlib.Path(arguments.output)):
        print(path)
    return 0


def _experiment(arguments: argparse.Namespace) -> int:
    import dataclasses

    from ccav_core.experiments.findings import format_findings
    from ccav_core.experiments.metrics import format_table
    from ccav_core.experiments.routing_experiment import (
        DEFAULT_SEED,
        FULL,
        QUICK,
        run_experiment,
    )

    seed = DEFAULT_SEED if arguments.seed is None else arguments.seed
    config = QUICK if arguments.quick else FULL
    if arguments.trials is not None or arguments.sweep_trials is not None:
        trials = config.trials if arguments.trials is None else arguments.trials
        sweep = trials if arguments.sweep_trials is None else arguments.sweep_trials
        if trials < 1 or sweep < 1:
            print("ccav: experiment: --trials and --sweep-trials must be >= 1", file=sys.stderr)
            return 2
        config = dataclasses.replace(config, trials=trials, sweep_trials=min(sweep, trials))
    result = run_experiment(
        pathlib.Path(arguments.output),
        quick=arguments.quick,
        seed=seed,
        config=config,
        scheduler=arguments.scheduler,
    )
    print(
        f"gamma = {result.parameters['gamma_mbps']:g} Mbit/s, {result.parameters['trials']} ESMs, seed {seed}"
    )
    print(format_table(result.summaries))
    print(format_findings(result.findings))
    for path in result.paths:
        print(path)
    return 0


def _keys_generate(arguments: argparse.Namespace) -> int:
    from ccav_core.model.scenario import load_scenario
    from ccav_core.trust import auth

    if arguments.avs < 0:
        print("ccav: keys generate: --avs must be >= 0", file=sys.stderr)
        return 2
    bs_count = len(load_scenario(arguments.scenario).bs_xy_m)
    directory = auth.provision(arguments.out, auth.av_ids(arguments.avs), range(bs_count))
    print(
        f"wrote {directory}: {arguments.avs} AV keys, {bs_count} BS relay keys, "
        f"{len(auth.signer_roles(range(bs_count)))} signing keys, {auth.TRUST_FILE}"
    )
    return 0


def _bag_info(arguments: argparse.Namespace) -> int:

    from ccav_bringup import bag

    info = bag.bag_info(arguments.path)  # NotAnMcapFile, OSError: main
    print(
        json.dumps(bag.bag_info_document(info), indent=2)
        if arguments.json
        else bag.format_bag_info(info, arguments.verbose)
    )
    return 0


def _recover(path: str, output: str | None) -> int:
    from ccav_bringup import bag

    target = pathlib.Path(output) if output else pathlib.Path(path).with_suffix(".recovered.mcap")
    count = bag.recover(path, target)
    print(f"recovered {count} messages into {target}")
    print_bag_info(bag.bag_info(target))
    return 0


class VersionAction(argparse.Action):
    """`ccav --version`: looked up only when asked (keeps --help fast)."""

    def __init__(self, option_strings, dest, **kwargs) -> None:
        super().__init__(option_strings, dest, nargs=0, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        print(f"ccav {package_version()}")
        parser.exit()


def user_error_message(error: BaseException) -> str | None:
    """The one line a user error gets (None: not a user error, i.e. a bug)."""
    from ccav_core.errors import CcavError
    from ccav_core.model.scenario import ScenarioError

    if isinstance(error, ScenarioError):  # its message names the key (or path) at fault
        text = f"scenario: {error}"
    elif isinstance(error, CcavError):
        text = str(error)
    elif isinstance(
        error, (FileExistsError, NotADirectoryError)
    ):  # output below a file (mkdir exist_ok)
        text = f"{error.filename}: not a directory, cannot write into it"
    elif (
        isinstance(error, OSError) and error.filename is not None
    ):  # missing, unreadable, unwritable
        text = f"{error.filename}: {error.strerror or error}"
    elif isinstance(error, OSError):
        text = str(error)
    else:
        return None
    return " ".join(text.split())  # one line (YAML parser messages span several)


def main(argv: list[str] | None = None) -> None:
    parser = build_parser()
    arguments, extra = parser.parse_known_args(argv)
    if arguments.command != "test" and "--debug" in extra:
        extra = [a for a in extra if a != "--debug"]
        arguments.debug = True
    if extra and arguments.command != "test":
        parser.error(f"unrecognized arguments: {' '.join(extra)}")
    arguments.pytest_args = extra
    try:
        sys.exit(arguments.handler(arguments))
    except BrokenPipeError:  # e.g. `ccav bag info X | head`
        sys.stderr.close()
        sys.exit(0)
    except Exception as error:
        if arguments.debug:
            raise
        message = user_error_message(error)
        if message is not None:
            print(f"ccav: {message}", file=sys.stderr)
            sys.exit(2)
        print(
            f"ccav: internal error: {type(error).__name__}: {' '.join(str(error).split())} "
            "(run again with --debug for the traceback)",
            file=sys.stderr,
        )
        sys.exit(1)


if __name__ == "__main__":
    main()
