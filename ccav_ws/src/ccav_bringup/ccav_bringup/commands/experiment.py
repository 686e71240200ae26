"""`ccav experiment`: the paper's routing experiment offline (section III-B)."""

from __future__ import annotations

import argparse
import dataclasses

from ccav_bringup.commands.common import add_output_argument, output_dir, positive_int_argument

# ccav_core.experiments.trial_plan.DEFAULT_SEED, here so that --help shows it without
# importing the core (a test keeps the two equal)
DEFAULT_SEED = 2020


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "experiment",
        help="the paper's routing experiment offline (section III-B): "
        "10,000 random ESMs, the four algorithms, gamma and BS-count sweeps",
    )
    parser.add_argument(
        "--quick", action="store_true", help="a small run (200 ESMs, coarser sweeps)"
    )
    add_output_argument(parser, "experiment", "the figures and CSVs")
    parser.add_argument(
        "--seed", type=int, default=DEFAULT_SEED, help="master seed (default: %(default)s)"
    )
    parser.add_argument(
        "--trials",
        type=positive_int_argument,
        help="ESMs of the main run (default: 10,000; --quick: 200)",
    )
    parser.add_argument(
        "--sweep-trials",
        type=positive_int_argument,
        help="the first ESMs also run at every sweep point (default: all of them)",
    )
    parser.add_argument(
        "--jobs",
        type=positive_int_argument,
        help="worker processes (default: one per core this process may run on); the results "
        "are the same whatever the number",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the trials on this Dask distributed scheduler (e.g. tcp://host:8786) instead "
        "of the local process pool; results are identical",
    )
    parser.set_defaults(handler=run)


def run(arguments: argparse.Namespace) -> int:
    from ccav_bringup.commands.common import require_writable_dir
    from ccav_core.experiments.findings import format_findings
    from ccav_core.experiments.metrics import format_table
    from ccav_core.experiments.routing_experiment import run_experiment
    from ccav_core.experiments.trial_plan import FULL, QUICK

    output = require_writable_dir(output_dir(arguments), "--output")
    config = QUICK if arguments.quick else FULL
    if arguments.trials is not None or arguments.sweep_trials is not None:
        trials = config.trials if arguments.trials is None else arguments.trials
        sweep = trials if arguments.sweep_trials is None else arguments.sweep_trials
        config = dataclasses.replace(config, trials=trials, sweep_trials=min(sweep, trials))
    result = run_experiment(
        output,
        quick=arguments.quick,
        seed=arguments.seed,
        workers=arguments.jobs,
        config=config,
        scheduler=arguments.scheduler,
    )
    print(
        f"gamma = {result.parameters['gamma_mbps']:g} Mbit/s, {result.parameters['trials']} ESMs, "
        f"seed {arguments.seed}"
    )
    print(format_table(result.summaries))
    print(format_findings(result.findings))
    for path in result.paths:
        print(path)
    return 0
