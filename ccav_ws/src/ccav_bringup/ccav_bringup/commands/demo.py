"""`ccav demo`: the whole graph with the simulated fleet, recorded; then the bag is replayed and
evaluated (marked PARTIAL when the run was stopped before the fleet's end)."""

from __future__ import annotations

import argparse
import os
import sys
import time

from ccav_bringup.commands.common import (
    InputError,
    add_output_argument,
    output_dir,
    positive_int_argument,
    require_writable_dir,
    sim_rate_argument,
)
from ccav_bringup.commands.launch import add_graph_arguments, check_graph_arguments, run_graph


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "demo",
        help="the main job: the whole graph with a simulated fleet on the "
        "default scenario, recorded to bags/, then replayed and evaluated",
    )
    add_graph_arguments(parser)
    parser.add_argument(
        "--trips",
        type=positive_int_argument,
        help="trips per algorithm, >= 1 (default: the parameter file's)",
    )
    parser.add_argument(
        "--sim-rate",
        type=sim_rate_argument,
        help="simulated seconds per wall second (default: the parameter file's, 100); lower "
        "lets the rate map and the router follow a scripted radio event more closely",
    )
    add_output_argument(parser, "demo", "the figures and summary.csv")
    parser.add_argument(
        "--sim",
        choices=("kinematic", "sumo"),
        default="kinematic",
        help="who drives the trips: CCAV's kinematic fleet (default) or SUMO, among SUMO "
        "background traffic (ccav_sumo)",
    )
    parser.add_argument(
        "--gui", action="store_true", help="--sim sumo: show sumo-gui (needs a display)"
    )
    parser.add_argument(
        "--capacity-blind",
        action="store_true",
        help="route every AV as if alone (the paper's routing) instead of never filling a BS "
        "beyond its N (docs/capacity.md); for the comparison",
    )
    parser.set_defaults(handler=run)


def check_arguments(arguments: argparse.Namespace) -> None:
    """The demo's inputs, all judged before the graph starts (InputError)."""
    if arguments.gui:
        if arguments.sim != "sumo":
            raise InputError("--gui opens sumo-gui: it needs --sim sumo")
        if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
            raise InputError("--gui needs a display (DISPLAY is not set)")
    check_graph_arguments(arguments)
    require_writable_dir(output_dir(arguments), "--output")


def run(arguments: argparse.Namespace) -> int:
    from ccav_bringup.evaluate import NotAnEvaluableBag, evaluate, print_evaluation
    from ccav_bringup.progress import ProgressDisplay

    check_arguments(arguments)
    started = time.monotonic()
    fleet: dict = {} if arguments.trips is None else {"trips_per_algorithm": arguments.trips}
    if arguments.sim_rate:
        fleet["sim_rate"] = arguments.sim_rate
    if arguments.gui:
        fleet["sumo_gui"] = True
    if arguments.capacity_blind:
        fleet["capacity_blind"] = True
    graph_run = run_graph(arguments, fleet)
    if graph_run.status != 0 or not graph_run.files:
        return graph_run.status
    print(
        f"[ccav] graph stopped after {time.monotonic() - started:.0f} s; evaluating "
        f"{', '.join(map(str, graph_run.files))} (replay of the recording alone)",
        file=sys.stderr,
    )
    if not graph_run.ended_by_itself:
        print(
            "[ccav] PARTIAL run: stopped (Ctrl-C or --duration) before the fleet's last trip; "
            "the evaluation covers only the trips recorded so far",
            file=sys.stderr,
        )
    display = ProgressDisplay()
    try:
        evaluation = evaluate(graph_run.files, output_dir(arguments), display.update)
    except NotAnEvaluableBag as error:  # e.g. stopped (Ctrl-C) before the first trip ended
        display.close()
        print(
            f"[ccav] nothing to evaluate: {error}; the recording is {graph_run.files[0]}",
            file=sys.stderr,
        )
        return 0
    display.close()
    print_evaluation(evaluation, complete=graph_run.ended_by_itself)
    return 0
