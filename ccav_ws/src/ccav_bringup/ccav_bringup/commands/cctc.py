"""`ccav cctc figures`: communication-constrained traffic control (Lemmas 1 and 2)."""

from __future__ import annotations

import argparse

from ccav_bringup.commands.common import add_output_argument, output_dir


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "cctc", help="communication-constrained traffic control (Lemmas 1 and 2)"
    )
    cctc_commands = parser.add_subparsers(dest="cctc_command", required=True)
    figures = cctc_commands.add_parser(
        "figures", help="the paper's traffic_020 / traffic_040 figures and CSVs"
    )
    add_output_argument(figures, "cctc", "the PNGs and CSVs")
    figures.set_defaults(handler=run_figures)


def run_figures(arguments: argparse.Namespace) -> int:
    from ccav_core.experiments.cctc_figures import write_figures

    for path in write_figures(output_dir(arguments)):
        print(path)
    return 0
