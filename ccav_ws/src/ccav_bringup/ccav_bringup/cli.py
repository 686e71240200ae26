"""The `ccav` command line: parsing, dispatch and the one-line error contract. The commands
live in `ccav_bringup.commands`, one module each.

Heavy modules (numpy, rclpy, matplotlib, ccav_core, the launcher...) are imported inside the
command functions, so `ccav --help` answers at once. User errors (an InputError judged before
anything starts, any CcavError, a missing or unwritable file, a bad argument) print one line
`ccav: <message>` and exit 2; `--debug` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import gc
import sys

from ccav_bringup.commands import COMMANDS
from ccav_bringup.commands.common import InputError


class CcavArgumentParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line `ccav: <message> (see `ccav X --help`)`, status 2."""

    def error(self, message: str):  # type: ignore[override]
        print(f"ccav: {message} (see `{self.prog} --help`)", file=sys.stderr)
        sys.exit(2)


def package_version() -> str:
    """ccav_bringup's version (package.xml and setup.py carry the same one)."""
    from importlib import metadata

    try:
        return metadata.version("ccav_bringup")
    except metadata.PackageNotFoundError:
        return "unknown"


class VersionAction(argparse.Action):
    """`ccav --version`: looked up only when asked (keeps --help fast)."""

    def __init__(self, option_strings, dest, **kwargs) -> None:
        super().__init__(option_strings, dest, nargs=0, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        print(f"ccav {package_version()}")
        parser.exit()


def build_parser() -> argparse.ArgumentParser:
    parser = CcavArgumentParser(
        prog="ccav",
        description="CCAV: communication-constrained "
        "routing and traffic control for autonomous vehicles (ROS 2 Jazzy).",
    )
    parser.add_argument(
        "--version", action=VersionAction, help="print the package version and exit"
    )
    parser.add_argument(
        "--debug",
        action="store_true",
        help="show the full traceback of an error (also accepted after the command)",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    for command in COMMANDS:
        command.add_parser(commands)
    return parser


def user_error_message(error: BaseException) -> str | None:
    """The one line a user error gets (None: not a user error, i.e. a bug)."""
    if isinstance(error, InputError):
        text = str(error)
    else:
        from ccav_core.errors import CcavError
        from ccav_core.model.scenario_errors import ScenarioError

        if isinstance(error, ScenarioError):  # its message names the key (or path) at fault
            text = f"scenario: {error}"
        elif isinstance(error, CcavError):
            text = str(error)
        elif isinstance(
            error, (FileExistsError, NotADirectoryError)
        ):  # output below a file (mkdir exist_ok)
            text = f"{error.filename}: not a directory, cannot write into it"
        elif (
            isinstance(error, OSError) and error.filename is not None
        ):  # missing, unreadable, unwritable
            text = f"{error.filename}: {error.strerror or error}"
        elif isinstance(error, OSError):
            text = str(error)
        else:
            return None
    return " ".join(text.split())  # one line (YAML parser messages span several)


def main(argv: list[str] | None = None) -> None:
    parser = build_parser()
    arguments, extra = parser.parse_known_args(argv)
    if arguments.command != "test" and "--debug" in extra:
        extra = [a for a in extra if a != "--debug"]
        arguments.debug = True
    if extra and arguments.command != "test":
        parser.error(f"unrecognized arguments: {' '.join(extra)}")
    arguments.pytest_args = extra
    try:
        sys.exit(arguments.handler(arguments))
    except BrokenPipeError:  # e.g. `ccav bag info X | head`
        sys.stderr.close()
        sys.exit(0)
    except Exception as error:
        if arguments.debug:
            raise
        message = user_error_message(error)
        if message is not None:
            print(f"ccav: {message}", file=sys.stderr)
            sys.exit(2)
        print(
            f"ccav: internal error: {type(error).__name__}: {' '.join(str(error).split())} "
            "(run again with --debug for the traceback)",
            file=sys.stderr,
        )
        sys.exit(1)


if __name__ == "__main__":  # `python -m ccav_bringup.cli`, as the `ccav` command runs it
    try:
        main()
    finally:
        # The process ends here: spare it the collector's last pass over every object it built
        # (a routing snapshot loaded by `ccav route`: 0.4 s of its wall time).
        gc.freeze()
