"""`ccav eval`: replay a recording; trip metrics and figures from the bag alone."""

from __future__ import annotations

import argparse

from ccav_bringup.commands.common import (
    add_output_argument,
    output_dir,
    require_readable_file,
    require_writable_dir,
)


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "eval", help="replay a recording: trip metrics and figures from the bag alone"
    )
    parser.add_argument("bag", help="an MCAP recording (e.g. bags/ccav_<time>.mcap)")
    add_output_argument(parser, "eval", "the figures and summary.csv")
    parser.set_defaults(handler=run)


def run(arguments: argparse.Namespace) -> int:
    require_readable_file(arguments.bag)  # before the evaluation's imports (seconds)
    output = require_writable_dir(output_dir(arguments), "--output")
    from ccav_bringup.evaluate import evaluate, print_evaluation
    from ccav_bringup.progress import ProgressDisplay

    display = ProgressDisplay()
    try:
        evaluation = evaluate(arguments.bag, output, display.update)  # NotAnEvaluableBag: main
    finally:
        display.close()
    print_evaluation(evaluation)
    return 0
