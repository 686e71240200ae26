"""`ccav test [--quick] [--jobs N]`: the test suite (pytest, on one process per core with
pytest-xdist); --quick is the developer's loop."""

from __future__ import annotations

import argparse
import configparser
import os
import pathlib

from ccav_bringup.commands.common import repository_root

# The quick tier: unit and property tests, no node processes, nothing marked slow.
QUICK_MARKS = "not ros and not slow"
MAX_DEFAULT_JOBS = 4  # test processes by default: the cores, at most this many
# pytest options that already choose the processes (the user's own win)
JOBS_OPTIONS = ("-n", "--numprocesses", "--dist")


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser("test", help="run the whole test suite (pytest), as CI does")
    parser.add_argument(
        "--quick",
        action="store_true",
        help=f"only the quick tier (-m '{QUICK_MARKS}'): unit and property tests, no node "
        "processes, under two minutes on 2 idle cores",
    )
    parser.add_argument(
        "--jobs",
        type=jobs_count,
        default=None,
        metavar="N",
        help="test processes (pytest-xdist; default: one per core, at most "
        f"{MAX_DEFAULT_JOBS}); 1 runs the tests in this process",
    )
    parser.epilog = "Any further arguments are passed to pytest (e.g. -k launcher -x)."
    parser.set_defaults(handler=run)


def run(arguments: argparse.Namespace) -> int:
    import pytest

    root = repository_root()
    chosen = [
        a
        for a in arguments.pytest_args
        if not a.startswith("-") and pathlib.Path(a.split("::")[0]).exists()
    ]
    marks = ["-m", QUICK_MARKS] if arguments.quick else []
    return pytest.main(
        ["-c", str(root / "pytest.ini"), "--rootdir", str(root), *marks]
        + process_options(arguments.jobs, arguments.pytest_args)
        + ([] if chosen else suite_paths(root))
        + arguments.pytest_args
    )


def jobs_count(text: str) -> int:
    """--jobs: an integer >= 1."""
    try:
        jobs = int(text)
    except ValueError:
        jobs = 0
    if jobs < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return jobs


def process_options(jobs: int | None, pytest_args: list[str]) -> list[str]:
    """pytest-xdist's options for ``jobs`` test processes (None: one per core, at most
    MAX_DEFAULT_JOBS): none for one, or when ``pytest_args`` choose the processes themselves.
    Worksteal scheduling: a worker that runs out takes queued tests from another, so that the
    few long end-to-end tests do not leave one core idle at the end."""
    if any(
        a.split("=")[0] in JOBS_OPTIONS or a[2:].isdigit() and a.startswith("-n") or "no:xdist" in a
        for a in pytest_args
    ):
        return []
    if jobs is None:
        jobs = min(MAX_DEFAULT_JOBS, len(os.sched_getaffinity(0)))
    return [] if jobs == 1 else ["-n", str(jobs), "--dist", "worksteal"]


def suite_paths(root: pathlib.Path) -> list[str]:
    """pytest.ini's testpaths (globs) under `root`: what a bare `pytest` there collects, named
    explicitly so that `ccav test` collects the same from any folder."""
    ini = configparser.ConfigParser()
    ini.read(root / "pytest.ini")
    patterns = ini.get("pytest", "testpaths", fallback="").split()
    return sorted(str(path) for pattern in patterns for path in root.glob(pattern) if path.is_dir())
