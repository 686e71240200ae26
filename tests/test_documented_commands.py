"""Every command the README and docs/*.md print is one the code accepts: each `ccav ...` line
parses with the CLI's own parser, each `python SCRIPT ...` names a script that exists and whose
argument parser takes the printed arguments, each `python -m MODULE` names a module that imports.

A sentence may mention a command or an option without its required values (`ccav eval`,
`ccav view --host`); a code block prints it whole. Templates are expanded first: `[--x]` is
tried with and without, `a|b` as each alternative, upper-case placeholders (N, DIR, BAG...) and
`<time>` get a sample value. `ccav route` lines with their printed answers are run for real by
tests/test_cli_route.py.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from ccav_bringup.cli import build_parser

REPO = Path(__file__).resolve().parents[1]
PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]
COMMAND = re.compile(r"(\./ccav|ccav|python3?) \S")
SAMPLES = {  # placeholder -> a value of the kind it stands for
    "N": "3",
    "K": "4",
    "G": "55",
    "P": "2",
    "PORT": "8766",
    "DIR": "out/dir",
    "F": "city",
    "FILE": "requests.txt",
    "BAG": "bags/x.mcap",
    "X": "bags/x.mcap",
    "NODE": "router",
    "ID": "av_0",
    "ADDRESS": "tcp://127.0.0.1:8786",
    "<time>": "20261221_120000",
}
GENERIC = ("<command>", "python -c", "python3 -c", "python -X")  # about Python or any command


def printed_commands() -> tuple[dict[str, str], set[str]]:
    """(command line -> the page that prints it first, the lines a code block prints whole
    rather than a sentence mentioning them): fenced blocks' lines and inline code."""
    found: dict[str, str] = {}
    complete_lines: set[str] = set()
    for page in PAGES:
        text = page.read_text()
        fenced = re.findall(r"```[^\n]*\n(.*?)```", text, re.S)
        lines = [line.strip().removeprefix("$ ") for block in fenced for line in block.splitlines()]
        inline = re.findall(r"`([^`\n]+)`", re.sub(r"```.*?```", "", text, flags=re.S))
        for line, complete in [*((x, True) for x in lines), *((x, False) for x in inline)]:
            line = line.strip()
            if COMMAND.match(line) and not any(generic in line for generic in GENERIC):
                found.setdefault(line, page.name)
                if complete:
                    complete_lines.add(line)
    return found, complete_lines


def expansions(line: str) -> list[list[str]]:
    """The argument vectors a printed template stands for (redirections and pipes cut)."""
    line = re.split(r"\s(?:2?>|\|)\s", line)[0]
    optional = re.search(r"\[([^\[\]]*)\]", line)
    if optional:
        before, after = line[: optional.start()], line[optional.end() :]
        return [
            *expansions(before + optional.group(1) + after),
            *expansions(before + after),
        ]
    vectors: list[list[str]] = [[]]
    for token in line.split():
        choices = token.split("|") if re.fullmatch(r"[\w-]+(\|[\w-]+)+", token) else [token]
        vectors = [[*vector, _sample(choice)] for vector in vectors for choice in choices]
    return vectors


def _sample(token: str) -> str:
    for placeholder, value in SAMPLES.items():
        if placeholder.startswith("<"):
            token = token.replace(placeholder, value)
    name, equals, value = token.partition("=")
    if equals:
        return f"{name}={SAMPLES.get(value, value)}"
    return SAMPLES.get(token, token)


COMMANDS, COMPLETE = printed_commands()
CCAV_VECTORS = sorted(
    {
        (line, tuple(vector[1:]))
        for line in COMMANDS
        for vector in expansions(line)
        if vector[0] in ("ccav", "./ccav")
    }
)
PYTHON_VECTORS = sorted(
    {
        (line, tuple(vector[1:]))
        for line in COMMANDS
        for vector in expansions(line)
        if vector[0].startswith("python")
    }
)


def test_the_pages_print_commands_of_every_kind() -> None:
    assert len(CCAV_VECTORS) >= 50 and len(PYTHON_VECTORS) >= 25
    assert {argv[0] for _, argv in CCAV_VECTORS} >= {"demo", "launch", "route", "eval", "test"}


@pytest.mark.parametrize(("line", "argv"), CCAV_VECTORS, ids=[" ".join(v) for _, v in CCAV_VECTORS])
def test_every_printed_ccav_command_parses(line: str, argv: tuple[str, ...], capsys) -> None:
    try:
        arguments, extra = build_parser().parse_known_args(list(argv))
    except SystemExit as stop:  # --help exits 0; a parse error exits 2 with its reason
        error = capsys.readouterr().err.strip()
        mention = line not in COMPLETE and re.search(
            r"arguments are required|expected one argument", error
        )
        assert (stop.code == 0 and "--help" in argv) or mention, (
            f"{COMMANDS[line]} prints `{line}`: {error}"
        )
        return
    extra = [a for a in extra if a != "--debug"]
    assert arguments.command == "test" or not extra, (
        f"{COMMANDS[line]} prints `{line}`: unrecognized arguments {extra}"
    )


# Runs each script as __main__ until its argument parser has parsed, then stops it there.
PARSE_ONLY = r"""
import argparse, json, runpy, sys
class Parsed(Exception):
    pass
parse = argparse.ArgumentParser.parse_args
def parse_then_stop(self, args=None, namespace=None):
    parse(self, args, namespace)  # exits 2 on an unknown or invalid argument
    raise Parsed
argparse.ArgumentParser.parse_args = parse_then_stop
verdicts = []
for script, *argv in json.loads(sys.stdin.read()):
    sys.argv = [script, *argv]
    sys.path[0] = script.rsplit("/", 1)[0]  # as `python SCRIPT` has it: its siblings import
    try:
        runpy.run_path(script, run_name="__main__")
        verdicts.append("ran to its end without parsing arguments")
    except Parsed:
        verdicts.append("")
    except SystemExit as stop:
        verdicts.append(f"exit {stop.code}")
    except Exception as error:
        verdicts.append(f"{type(error).__name__}: {error}")
print(json.dumps(verdicts))
"""


def test_every_printed_script_exists_and_parses_its_printed_arguments(tmp_path) -> None:
    checks, problems = [], []
    for line, argv in PYTHON_VECTORS:
        if argv[0] == "-m":
            if len(argv) == 1:  # a sentence mentioning `python -m`
                continue
            module = argv[1]
            found = subprocess.run([sys.executable, "-c", f"import {module}"], capture_output=True)
            if found.returncode:
                problems.append(f"{COMMANDS[line]} prints `{line}`: no module {module}")
            continue
        script = REPO / argv[0]
        if not script.is_file():
            problems.append(f"{COMMANDS[line]} prints `{line}`: no file {argv[0]}")
        elif "parse_args" in script.read_text():
            checks.append((line, [str(script), *argv[1:]]))
        elif argv[1:]:
            problems.append(f"{COMMANDS[line]} prints `{line}`: the script takes no arguments")
    run = subprocess.run(
        [sys.executable, "-c", PARSE_ONLY],
        input=json.dumps([argv for _, argv in checks]),
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    for (line, _), verdict in zip(checks, json.loads(run.stdout.splitlines()[-1]), strict=True):
        if verdict:
            problems.append(f"{COMMANDS[line]} prints `{line}`: {verdict}")
    assert not problems, "\n".join(problems)
