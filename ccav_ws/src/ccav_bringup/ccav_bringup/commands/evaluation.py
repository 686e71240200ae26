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
    parser.add_argument(
        "--trust",
        metavar="FILE",
        help="the run's trust.json, to verify the recorded maps' signatures (default: "
        "<bag>.keys/trust.json, kept by a secure run)",
    )
    add_output_argument(parser, "eval", "the figures and summary.csv")
    parser.set_defaults(handler=run)


def run(arguments: argparse.Namespace) -> int:
    require_readable_file(arguments.bag)  # before the evaluation's imports (seconds)
    trust_file = None
    if arguments.trust:
        trust_file = require_readable_file(arguments.trust, "--trust")
    output = require_writable_dir(output_dir(arguments), "--output")
    from ccav_bringup.evaluate import evaluate, print_evaluation
    from ccav_bringup.progress import ProgressDisplay

    display = ProgressDisplay()
    try:
        evaluation = evaluate(
            arguments.bag, output, display.update, trust_file
        )  # NotAnEvaluableBag, KeyFileError: main
    finally:
        display.close()
    print_evaluation(evaluation)
    return 0
