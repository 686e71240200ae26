"""Wall time of `./ccav route START GOAL` (the default Manhattan scenario), warm and cold.

Cold: one run on an empty cell cache (a new ``CCAV_CACHE_DIR``: cells, snapshot and scenario
entries written). Warm: --runs runs on that cache, interleaved with the baselines measured in
the same loop, so that the machine's load weighs on all alike: ``python -c pass`` (the venv's
interpreter, its start-up alone, ROS wheels' bootstrap included) and, with --baseline-root DIR, another checkout's
`./ccav route` (e.g. the previous commit's tree; its own cache, warmed first). Each run prints
its wall time and the 1-minute load average before it; the summary gives min / median / max,
each median as a ratio to ``python -c pass`` and to the baseline, and checks that the two
checkouts print the same answer (the planning time line aside). Every command starts from a
fresh environment (a new terminal's: system PATH, no env.sh sourced). Run after
`export CCAV_ROOT=$PWD && . scripts/env.sh`:

    python scripts/bench_route_cli.py [--runs 12] [--query 155 502] [--baseline-root DIR]
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[1]


KEPT_VARIABLES = ("HOME", "USER", "LANG", "TERM", "ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")
SYSTEM_PATH = "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"


def fresh_environment(cache_dir: str) -> dict[str, str]:
    """A new terminal's environment (no env.sh sourced, no venv or overlay), the cache aside."""
    kept = {k: os.environ[k] for k in KEPT_VARIABLES if k in os.environ}
    return {**kept, "PATH": SYSTEM_PATH, "CCAV_CACHE_DIR": cache_dir}


def timed(command: list[str], cache_dir: str) -> tuple[float, float, str]:
    """(wall s, 1-minute load before the run, stdout without the planning time line), the
    command started from a fresh environment."""
    load = os.getloadavg()[0]
    began = time.perf_counter()
    result = subprocess.run(
        command, capture_output=True, text=True, env=fresh_environment(cache_dir), check=False
    )
    wall_s = time.perf_counter() - began
    if result.returncode not in (0, 1):
        sys.exit(f"{' '.join(command)}: exit {result.returncode}\n{result.stderr}")
    answer = "\n".join(line for line in result.stdout.splitlines() if "planning time" not in line)
    return wall_s, load, answer


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=12, help="warm runs of each command")
    parser.add_argument("--query", type=int, nargs=2, default=(155, 502), metavar=("START", "GOAL"))
    parser.add_argument("--baseline-root", type=pathlib.Path, help="another checkout to compare")
    arguments = parser.parse_args()
    query = [str(q) for q in arguments.query]
    python = str(REPO / ".venv" / "bin" / "python")
    commands = {"python -c pass": [python, "-c", "pass"], "ccav route": [str(REPO / "ccav")]}
    if arguments.baseline_root is not None:
        commands["baseline ccav route"] = [str(arguments.baseline_root.resolve() / "ccav")]
    with tempfile.TemporaryDirectory(prefix="ccav_bench_route_") as folder:
        caches = {name: f"{folder}/{i}" for i, name in enumerate(commands)}

        def run(name: str) -> tuple[float, float, str]:
            command = commands[name] + (["route", *query] if name != "python -c pass" else [])
            return timed(command, caches[name])

        walls: dict[str, list[float]] = {name: [] for name in commands}
        answers = {}
        for name in commands:
            if name == "python -c pass":
                continue
            wall_s, load, answers[name] = run(name)
            print(f"cold  {name:<20} {wall_s:6.2f} s  load {load:.2f}", flush=True)
        for i in range(arguments.runs):
            for name in commands:
                wall_s, load, answer = run(name)
                walls[name].append(wall_s)
                print(f"warm  {name:<20} {wall_s:6.2f} s  load {load:.2f}", flush=True)
                if name in answers and answer != answers[name]:
                    sys.exit(f"{name}: run {i} printed another answer:\n{answer}")
    medians = {name: statistics.median(w) for name, w in walls.items()}
    print(f"\nwarm, {arguments.runs} runs each (min / median / max):")
    for name, w in walls.items():
        ratio = medians[name] / medians["python -c pass"]
        print(
            f"  {name:<20} {min(w):.2f} / {medians[name]:.2f} / {max(w):.2f} s"
            f"  median {ratio:.1f}x python -c pass"
        )
    if "baseline ccav route" in walls:
        print(
            f"  ccav route / baseline: {medians['ccav route'] / medians['baseline ccav route']:.2f}"
        )
        same = answers["ccav route"] == answers["baseline ccav route"]
        print(f"  same answer as the baseline: {'yes' if same else 'NO'}")
        if not same:
            sys.exit(1)


if __name__ == "__main__":
    main()
