"""`ccav test [--quick]`: the test suite (pytest); --quick is the developer's loop."""

from __future__ import annotations

import argparse
import configparser
import pathlib

from ccav_bringup.commands.common import repository_root

# The quick tier: unit and property tests, no node processes, nothing marked slow.
QUICK_MARKS = "not ros and not slow"


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser("test", help="run the whole test suite (pytest), as CI does")
    parser.add_argument(
        "--quick",
        action="store_true",
        help=f"only the quick tier (-m '{QUICK_MARKS}'): unit and property tests, no node "
        "processes, about two minutes on 2 idle cores",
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
        + ([] if chosen else suite_paths(root))
        + arguments.pytest_args
    )


def suite_paths(root: pathlib.Path) -> list[str]:
    """pytest.ini's testpaths (globs) under `root`: what a bare `pytest` there collects, named
    explicitly so that `ccav test` collects the same from any folder."""
    ini = configparser.ConfigParser()
    ini.read(root / "pytest.ini")
    patterns = ini.get("pytest", "testpaths", fallback="").split()
    return sorted(str(path) for pattern in patterns for path in root.glob(pattern) if path.is_dir())
