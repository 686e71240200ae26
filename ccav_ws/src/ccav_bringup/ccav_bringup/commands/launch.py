"""`ccav launch`: the node graph; also what `ccav demo` starts (its arguments, checks and run)."""

from __future__ import annotations

import argparse
import atexit
import os
import pathlib
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass

from ccav_bringup.commands import view
from ccav_bringup.commands.common import (
    InputError,
    add_scenario_argument,
    bags_dir,
    positive_float_argument,
    require_readable_file,
    require_ros_domain_id,
    require_writable_dir,
)
from ccav_bringup.launcher import COMPOSE_MODES  # light: standard library and yaml only

RUN_AVS = 256  # AV keys provisioned for a run (the simulated fleet's survey passes and trips)


@dataclass(frozen=True)
class GraphRun:
    """How a graph run ended: its status, its recording's files (the bag, then the splits of a
    restarted recorder) and whether it ended by itself (the fleet's end), not by Ctrl-C,
    --duration or a failure."""

    status: int
    files: list[pathlib.Path]
    ended_by_itself: bool


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser("launch", help="start the CCAV node graph (the launcher)")
    add_graph_arguments(parser)
    parser.add_argument("--simulate", action="store_true", help="also start the simulated AV fleet")
    parser.set_defaults(handler=run)


def run(arguments: argparse.Namespace) -> int:
    check_graph_arguments(arguments)
    return run_graph(arguments, {} if arguments.simulate else None).status


FOXGLOVE_PORT = 8766  # the Foxglove bridge's default (foxglove_bridge's own is 8765, the view's)


def add_graph_arguments(parser: argparse.ArgumentParser) -> None:
    view.add_view_argument(parser)
    parser.add_argument(
        "--foxglove",
        nargs="?",
        type=view.port_argument,
        const=FOXGLOVE_PORT,
        metavar="PORT",
        help=f"serve the graph's topics to Foxglove on ws://{view.LOOPBACK}:PORT "
        f"(default {FOXGLOVE_PORT}; docs/view.md#foxglove)",
    )
    parser.add_argument("--params-file", help="ROS 2 parameter file (default: ccav_bringup's)")
    parser.add_argument(
        "--compose",
        choices=COMPOSE_MODES,
        default="controllers",
        help="none: one process per node; controllers (default): all cell controllers "
        "in one component container; all: every node but the recorder and the fleet in one",
    )
    add_scenario_argument(parser)
    parser.add_argument(
        "--duration",
        type=positive_float_argument,
        help="stop after this many seconds (default: Ctrl-C)",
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
    parser.add_argument(
        "--verbose",
        action="store_true",
        help="every node's info lines (start-up, maps, allocations); default: warnings and "
        "errors, the fleet's milestones and a progress line",
    )


def check_graph_arguments(arguments: argparse.Namespace) -> None:
    """Every input of a graph run that can be judged without starting a node (InputError)."""
    from ccav_bringup.commands.params_file import check_params_file

    require_ros_domain_id()
    if arguments.params_file:
        check_params_file(require_readable_file(arguments.params_file, "--params-file"))
    if arguments.bag and not arguments.no_record:
        bag = pathlib.Path(arguments.bag)
        if bag.exists():
            raise InputError(
                f"{bag} exists; a recording is never overwritten (choose another --bag)"
            )
        require_writable_dir(bag.parent, "--bag")
    if arguments.keys:
        from ccav_core.trust import identities, key_files

        keyring_file = pathlib.Path(arguments.keys) / key_files.KEYRING_FILE
        if not keyring_file.is_file():
            raise InputError(
                f"--keys {arguments.keys}: no {key_files.KEYRING_FILE} in it "
                "(`ccav keys generate --out DIR` makes a keys directory)"
            )
        try:
            clients = key_files.load_keyring(keyring_file).clients
        except key_files.KeyFileError as error:
            raise InputError(f"--keys: {error}") from None
        if identities.FLEET_CLIENT not in clients:
            raise InputError(
                f"--keys {arguments.keys}: its keyring has no route client "
                f"{identities.FLEET_CLIENT} (made before route clients, or revoked), so the router "
                "would refuse the fleet's requests; `ccav keys generate --out DIR` makes new keys"
            )
    if arguments.state_dir:
        require_writable_dir(arguments.state_dir, "--state-dir")


def graph_security(
    arguments: argparse.Namespace, bag_path: pathlib.Path | None, bs_count: int
) -> dict:
    """The nodes' security parameters: off with --insecure; else the keys of --keys DIR, or keys
    provisioned for this run next to its recording (<bag>.keys/, 0600 files) or in a temporary
    directory removed at exit."""
    from ccav_core.trust import identities, key_files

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
    key_files.provision(keys_dir, identities.av_ids(RUN_AVS), range(bs_count))
    print(f"[ccav] security on: keys for this run in {keys_dir}", file=sys.stderr)
    return {"security": "on", "keys_dir": str(keys_dir.resolve())}


def run_graph(arguments: argparse.Namespace, fleet: dict | None = None) -> GraphRun:
    """Start the graph, supervise it until Ctrl-C / --duration / the fleet's end / a failure."""
    from ccav_bringup import bag
    from ccav_bringup.graph import bounded_memory_environment, ccav_graph, default_params_file
    from ccav_bringup.launcher import Launcher, RestartPolicy, plan_processes
    from ccav_bringup.progress import ProgressDisplay
    from ccav_bringup.progress_monitor import ProgressMonitor
    from ccav_bringup.recorder_node import default_bag_path, run_files
    from ccav_core.model.scenario import load_scenario, require_usable, scenario_path
    from ccav_ros.security import OFF_ANNOUNCED_VARIABLE

    scenario = load_scenario(arguments.scenario)
    require_usable(scenario)  # an unusable network is one line before any node starts
    if scenario.demand is not None:  # the scenario's trips, unless given here (e.g. --trips)
        fleet = scenario.demand.fleet_parameters() | (fleet or {})
    bag_path = (
        None
        if arguments.no_record
        else pathlib.Path(arguments.bag or default_bag_path(str(bags_dir())))
    )
    if bag_path is not None and bag_path.exists():
        raise InputError(
            f"{bag_path} exists; a recording is never overwritten (choose another --bag)"
        )
    state_dir = (
        pathlib.Path(arguments.state_dir)
        if arguments.state_dir
        else ((bag_path or default_bag_path(str(bags_dir()))).with_suffix(".state"))
    )
    security = graph_security(arguments, bag_path, len(scenario.bs_xy_m))
    specs = ccav_graph(
        range(len(scenario.bs_xy_m)),
        arguments.params_file or default_params_file(),
        bag_path,
        scenario=str(scenario_path(arguments.scenario).resolve()) if arguments.scenario else "",
        fleet=fleet,
        state_dir=state_dir,
        sim=getattr(arguments, "sim", "kinematic"),
        security=security,
        view_port=arguments.view,
        foxglove_port=arguments.foxglove,
        quiet=not arguments.verbose,
    )
    display = ProgressDisplay()
    environment = {**bounded_memory_environment(), **os.environ}  # the user's settings win
    if security["security"] == "off":  # graph_security has warned once for every node
        environment[OFF_ANNOUNCED_VARIABLE] = "1"
    launcher = Launcher(
        plan_processes(specs, arguments.compose),
        restart_policy=None if arguments.stop_on_failure else RestartPolicy(),
        environment=environment,
        # on a terminal the nodes' lines go above the progress line, not through it
        output=display.write_line if display.tty else None,
    )
    supervision = "stop on failure" if arguments.stop_on_failure else "restart on failure"
    print(
        f"[ccav] starting {len(specs)} nodes in {len(launcher.processes)} processes "
        f"(compose={arguments.compose}, {supervision}, state in {state_dir}); Ctrl-C stops",
        file=sys.stderr,
    )
    monitor = ProgressMonitor(display) if fleet is not None else None
    launcher.start()
    if monitor is not None:
        monitor.start()
    deadline = None if arguments.duration is None else time.monotonic() + arguments.duration
    try:
        status = launcher.wait(
            stop_when=(lambda: time.monotonic() >= deadline) if deadline else None
        )
    finally:
        if monitor is not None:
            monitor.stop()
    if status == 0 and not arguments.state_dir:  # a clean end: nothing to resume (the rate map's
        shutil.rmtree(state_dir, ignore_errors=True)  # checkpoint is 37 MB on Manhattan)
    files = run_files(bag_path) if bag_path is not None else []
    for path in files:
        print(bag.format_bag_info(bag.bag_info(path)))
    return GraphRun(status, files, launcher.stop_reason == "job done")
