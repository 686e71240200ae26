"""The shape of a ROS 2 parameter file (`--params-file`), judged before any node starts: what a
node would otherwise refuse at start-up, once per node, with a traceback."""

from __future__ import annotations

import pathlib

import yaml

from ccav_bringup.commands.common import InputError

PARAMETERS_KEY = "ros__parameters"


def check_params_file(path: pathlib.Path) -> None:
    """Valid YAML; a mapping of node names (or wildcards such as /**) to {ros__parameters: a
    mapping of parameter names to values}; InputError naming the first fault."""
    try:
        document = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        where, problem = getattr(error, "problem_mark", None), getattr(error, "problem", None)
        detail = f": {problem}" if problem else ""
        line = f" (line {where.line + 1})" if where is not None else ""
        raise InputError(f"--params-file {path}: not valid YAML{detail}{line}") from None
    if not isinstance(document, dict) or not document:
        raise InputError(f"--params-file {path}: must map node names to {{{PARAMETERS_KEY}: ...}}")
    for node, section in document.items():
        if not isinstance(node, str):
            raise InputError(f"--params-file {path}: {node!r} is not a node name")
        if not isinstance(section, dict) or set(section) != {PARAMETERS_KEY}:
            raise InputError(
                f"--params-file {path}: {node}: needs exactly the key {PARAMETERS_KEY}"
            )
        parameters = section[PARAMETERS_KEY]
        if not isinstance(parameters, dict):
            raise InputError(f"--params-file {path}: {node}.{PARAMETERS_KEY}: must be a mapping")
        for name, value in parameters.items():
            if isinstance(value, dict) or value is None:
                raise InputError(
                    f"--params-file {path}: {node}: {name}: needs a value (a number, string, "
                    "boolean or list)"
                )
