"""`ccav eval`: replay a recording; trip metrics and figures from the bag alone."""

from __future__ import annotations

import argparse
import pathlib

from ccav_bringup.commands.common import require_readable_file, require_writable_dir


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "eval", help="replay a recording: trip metrics and figures from the bag alone"
    )
    parser.add_argument("bag", help="an MCAP recording (e.g. bags/ccav_<time>.mcap)")
    parser.add_argument(
        "--output", default="out/eval", help="directory for the figures and summary.csv"
    )
    parser.set_defaults(handler=run)


def run(arguments: argparse.Namespace) -> int:
    require_readable_file(arguments.bag)  # before the evaluation's imports (seconds)
    require_writable_dir(arguments.output, "--output")
    from ccav_bringup.evaluate import evaluate, print_evaluation

    print_evaluation(
        evaluate(arguments.bag, pathlib.Path(arguments.output))
    )  # NotAnEvaluableBag: main
    return 0
