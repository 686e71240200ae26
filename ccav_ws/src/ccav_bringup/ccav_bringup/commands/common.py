"""What several commands share: paths, argument types, up-front input checks.

Everything here imports only the standard library, so `ccav --help` stays fast; each check
raises InputError (one line, status 2) before any node or heavy computation starts.
"""

from __future__ import annotations

import argparse
import difflib
import importlib.util
import math
import os
import pathlib
import tempfile
from collections.abc import Callable, Iterable

# Fast DDS maps a domain id to UDP ports; ids above 232 overflow the port range (ROS 2's limit).
ROS_DOMAIN_ID_MAX = 232


class InputError(Exception):
    """A user input refused before anything starts: main prints `ccav: <message>`, status 2."""


def repository_root() -> pathlib.Path:
    return pathlib.Path(os.environ.get("CCAV_ROOT", os.getcwd()))


def bags_dir() -> pathlib.Path:
    return repository_root() / "bags"


def add_output_argument(parser: argparse.ArgumentParser, name: str, what: str) -> None:
    """--output DIR, by default out/<name> in the repository (beside bags/, whatever the
    current folder)."""
    parser.add_argument(
        "--output",
        help=f"directory for {what} (default: out/{name} in the repository, beside bags/)",
    )
    parser.set_defaults(output_name=name)


def output_dir(arguments: argparse.Namespace) -> pathlib.Path:
    """The --output of a command that has one (add_output_argument), or its default."""
    if arguments.output:
        return pathlib.Path(arguments.output)
    return repository_root() / "out" / arguments.output_name


def packaged_scenario_names() -> list[str]:
    """The packaged scenarios' names, found without importing ccav_core (keeps --help fast)."""
    spec = importlib.util.find_spec("ccav_core")
    if spec is None or not spec.submodule_search_locations:
        return []
    folders = [pathlib.Path(p) / "scenarios" for p in spec.submodule_search_locations]
    return sorted({f.stem for folder in folders for f in folder.glob("*.yaml")})


def scenario_help() -> str:
    """--scenario's help: a file, or one of the packaged scenarios (listed from the package)."""
    names = ", ".join(
        f"{name} (default)" if name == "manhattan" else name for name in packaged_scenario_names()
    )
    return f"scenario YAML file, or a packaged scenario's name: {names}"


def add_scenario_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenario", help=scenario_help())


def did_you_mean(name: str, choices: Iterable[str]) -> str:
    """' (did you mean X?)' for the closest of `choices`, or ''."""
    close = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {close[0]}?)" if close else ""


def _argument_type(
    convert: Callable[[str], float], valid: Callable[[float], bool], requirement: str
) -> Callable[[str], float]:
    """An argparse type: ``convert(text)`` when it parses and is ``valid``, else one line
    "<requirement>, not '<text>'"."""

    def parse(text: str):
        try:
            value = convert(text)
        except ValueError:
            value = None
        if value is None or not valid(value):
            raise argparse.ArgumentTypeError(f"{requirement}, not {text!r}")
        return value

    return parse


# --sim-rate: simulated seconds per wall second, within the fleet's parameter range.
sim_rate_argument = _argument_type(
    float,
    lambda v: math.isfinite(v) and 1e-3 <= v <= 1e6,
    "sim rate must be a number in [0.001, 1e6]",
)
# --gamma: a rate requirement in Mbit/s, finite and > 0.
gamma_argument = _argument_type(
    float, lambda v: math.isfinite(v) and v > 0, "gamma must be a finite number of Mbit/s > 0"
)
# A count such as --trips.
positive_int_argument = _argument_type(int, lambda v: v >= 1, "must be an integer >= 1")
non_negative_int_argument = _argument_type(int, lambda v: v >= 0, "must be an integer >= 0")
# Seconds, e.g. --duration, --timeout.
positive_float_argument = _argument_type(
    float, lambda v: math.isfinite(v) and v > 0, "must be a finite number > 0"
)


def require_ros_domain_id(environ: dict[str, str] | None = None) -> None:
    """ROS_DOMAIN_ID, when set, is an integer in [0, ROS_DOMAIN_ID_MAX]."""
    text = (os.environ if environ is None else environ).get("ROS_DOMAIN_ID", "").strip()
    if not text:
        return
    if not (text.isdigit() and int(text) <= ROS_DOMAIN_ID_MAX):
        raise InputError(
            f"ROS_DOMAIN_ID={text!r}: must be an integer in [0, {ROS_DOMAIN_ID_MAX}] "
            "(unset it for the default, 0)"
        )


def require_readable_file(path: str | pathlib.Path, what: str = "") -> pathlib.Path:
    """An existing, readable regular file; `what` (e.g. '--params-file') leads the message."""
    file = pathlib.Path(path)
    lead = f"{what} " if what else ""
    if not file.exists():
        raise InputError(f"{lead}{file}: No such file or directory")
    if not file.is_file():
        raise InputError(f"{lead}{file}: not a file")
    if not os.access(file, os.R_OK):
        raise InputError(f"{lead}{file}: not readable")
    return file


def require_writable_dir(path: str | pathlib.Path, what: str) -> pathlib.Path:
    """A directory that exists or can be created, and where a file can be written: probed by
    creating it (with its parents) and a temporary file in it; what the probe created is
    removed again, so a run refused later leaves nothing behind."""
    folder = pathlib.Path(path).absolute()
    created = [p for p in (folder, *folder.parents) if not p.exists()]
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as error:
        raise InputError(f"{what} {path}: cannot write there ({error.strerror or error})") from None
    finally:
        for made in created:  # deepest first
            if made.is_dir():
                made.rmdir()
    return pathlib.Path(path)
