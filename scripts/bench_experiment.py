"""The routing experiment's cost per ESM-point: this tree against a baseline revision.

usage: ./ccav  (once, to set up) then
       CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_experiment.py [--baseline REV]
              [--esms N] [--first T] [--rounds R] [--scenario F]

The full-size experiment's points (``FULL``: the main run and the 12 sweep points, every one
evaluated on each of the first 10,000 ESMs) are prepared once with this tree (coverage tables,
covered runs per class) and handed, pickled, to child processes that run ``run_trial`` on the
same ESMs (trials T..T+N-1, one process, one core) with this tree's ``ccav_core`` and with the
baseline revision's (``git archive REV``), alternately R times each (the machine's load drifts).
Printed: ms per ESM-point of both, their ratio, whether every trial outcome is identical (found,
duration, P_c, segments, segment bound), and the full size's projected wall time on 2 worker
processes (ESM-points x ms / 2, plus the preparation).
The baseline must have the same module layout (``experiments.trial_run``): the pickled
setup names its classes by module.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import pickle
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
PACKAGE = "ccav_ws/src/ccav_core"
CHILD = """
import pickle, sys, time
from ccav_core.experiments.trial_run import run_trial
setup = pickle.load(open(sys.argv[1], "rb"))
first, count = int(sys.argv[2]), int(sys.argv[3])
run_trial(setup, first + count)  # warm-up, outside the timed trials
start = time.process_time()
outcomes = [run_trial(setup, t) for t in range(first, first + count)]
seconds = time.process_time() - start
pickle.dump((seconds, outcomes), open(sys.argv[4], "wb"))
"""


def run_child(source: pathlib.Path, setup: pathlib.Path, first: int, count: int, out: pathlib.Path):
    env = dict(os.environ, PYTHONPATH=str(source), OPENBLAS_NUM_THREADS="1")
    subprocess.run(
        [sys.executable, "-c", CHILD, str(setup), str(first), str(count), str(out)],
        env=env,
        check=True,
    )
    with open(out, "rb") as file:
        return pickle.load(file)


def same_outcomes(a, b) -> bool:
    import numpy as np

    fields = ("found", "duration_s", "covered_fraction", "segments")
    return all(
        x.cc_segment_bound == y.cc_segment_bound
        and all(np.array_equal(getattr(x, f), getattr(y, f), equal_nan=True) for f in fields)
        for x, y in zip(a, b, strict=True)
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--baseline", default="main", help="git revision to compare with")
    parser.add_argument("--esms", type=int, default=20, help="ESMs per child run")
    parser.add_argument("--first", type=int, default=0, help="first trial")
    parser.add_argument("--rounds", type=int, default=2, help="runs of each tree, alternating")
    parser.add_argument("--scenario", default=None, help="scenario YAML (default: Manhattan)")
    args = parser.parse_args()

    from ccav_core.experiments.routing_experiment import prepare
    from ccav_core.experiments.trial_plan import DEFAULT_SEED, FULL

    start = time.perf_counter()
    _, setup, keys, _, _ = prepare(FULL, DEFAULT_SEED, 2, args.scenario)
    prepare_s = time.perf_counter() - start
    n_points = len(keys)
    with tempfile.TemporaryDirectory(prefix="bench_experiment_") as tmp:
        tmp_dir = pathlib.Path(tmp)
        setup_file = tmp_dir / "setup.pkl"
        setup_file.write_bytes(pickle.dumps(setup))
        baseline = tmp_dir / "baseline"
        baseline.mkdir()
        archive = subprocess.run(
            ["git", "-C", str(ROOT), "archive", args.baseline, f"{PACKAGE}/ccav_core"],
            check=True,
            capture_output=True,
        ).stdout
        subprocess.run(["tar", "-x", "-C", str(baseline)], input=archive, check=True)
        trees = {"baseline": baseline / PACKAGE, "this tree": ROOT / PACKAGE}
        seconds = {name: [] for name in trees}
        outcomes = {}
        for _ in range(args.rounds):
            for name, source in trees.items():
                took, found = run_child(
                    source, setup_file, args.first, args.esms, tmp_dir / "out.pkl"
                )
                seconds[name].append(took)
                outcomes[name] = found
    per_point_ms = {
        name: 1e3 * min(s) / (args.esms * n_points) for name, s in seconds.items()
    }  # the least loaded run of each
    load = os.getloadavg()
    print(
        f"{args.esms} ESMs x {n_points} points (trials {args.first}..{args.first + args.esms - 1}),"
        f" CPU time of one process, best of {args.rounds}; load average"
        f" {load[0]:.1f} / {load[1]:.1f} / {load[2]:.1f}"
    )
    for name, ms in per_point_ms.items():
        runs = ", ".join(f"{1e3 * s / (args.esms * n_points):.2f}" for s in seconds[name])
        print(f"  {name:10s} {ms:6.2f} ms per ESM-point  (runs: {runs})")
    ratio = per_point_ms["baseline"] / per_point_ms["this tree"]
    print(f"  speed-up   {ratio:.2f}x  (baseline {args.baseline})")
    print(f"  outcomes identical: {same_outcomes(outcomes['baseline'], outcomes['this tree'])}")
    esm_points = FULL.trials + (n_points - 1) * min(FULL.sweep_trials, FULL.trials)
    projected_s = prepare_s + esm_points * per_point_ms["this tree"] / 1e3 / 2
    print(
        f"  full size: {esm_points} ESM-points, preparation {prepare_s:.1f} s (2 processes);"
        f" projected wall time on 2 workers {projected_s / 60:.1f} min"
    )


if __name__ == "__main__":
    main()
