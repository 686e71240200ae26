"""`ccav route` on the default Manhattan scenario, exactly as the README prints it: a route that
exists, and NO_ROUTE with its reason (start in no γ-rate cell), with and without --relax."""

from __future__ import annotations

import json
import pathlib
import shlex

import pytest
from conftest import ccav


def without_planning_time(text: str) -> list[str]:
    lines = text.splitlines()
    assert lines[-1].startswith("  planning time ") and lines[-1].endswith(
        " ms (--json for every field)"
    )
    return lines[:-1]


def test_the_readme_route_that_exists() -> None:
    """The printed example itself is compared in the last test; here the same answer in JSON."""
    document = json.loads(ccav("route", "155", "502", "--json").stdout)
    assert document["status"] == "OK" and document["trip_duration_s"] == pytest.approx(
        236.7, abs=0.05
    )
    assert len(document["intersections"]) == 40 and document["intersections"][::39] == [155, 502]
    assert document["covered_fraction"] == 1.0 and document["cells"]


def test_the_readme_no_route_says_the_start_is_in_no_cell() -> None:
    result = ccav("route", "10", "502", "--gamma", "70")
    assert result.returncode == 1, result.stderr
    assert without_planning_time(result.stdout) == [
        "NO_ROUTE: no CC-feasible route at gamma 70 Mbit/s; start is in no γ-rate cell",
        "  hint: --relax retries on the scenario's lower gamma levels; it helps only where that end lies in "
        "one of their cells",
    ]
    relaxed = ccav("route", "10", "502", "--gamma", "70", "--relax")
    assert relaxed.returncode == 0, relaxed.stderr
    assert without_planning_time(relaxed.stdout)[0] == (
        "OK: two_layer route at gamma 40 Mbit/s, relaxed from 70"
    )
    document = json.loads(ccav("route", "10", "502", "--gamma", "70", "--json").stdout)
    assert (
        document["status"] == "NO_ROUTE"
        and document["intersections"] == []
        and document["length_m"] is None
    )


def readme_examples() -> list[tuple[list[str], list[str]]]:
    """Every `$ ccav route ...` block of the README: (arguments, printed lines)."""
    lines = (pathlib.Path(__file__).resolve().parents[1] / "README.md").read_text().splitlines()
    examples = []
    for i, line in enumerate(lines):
        if line.startswith("    $ ccav route "):
            block = []
            for out in lines[i + 1 :]:
                if not out.startswith("    ") or out.startswith("    $ "):
                    break
                block.append(out[4:])
            examples.append((shlex.split(line[len("    $ ccav ") :]), block))
    return examples


def test_the_readme_route_examples_are_what_the_cli_prints() -> None:
    examples = readme_examples()
    assert len(examples) >= 2
    for arguments, printed in examples:
        result = ccav(*arguments)
        expected = [line for line in printed if not line.startswith("  planning time ")]
        assert without_planning_time(result.stdout) == expected, arguments
