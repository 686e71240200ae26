"""`ccav route` on the default Manhattan scenario, exactly as the README and docs/routing.md print
it: a route that exists, and NO_ROUTE with its reason (start in no γ-rate cell), with and without
--relax."""

from __future__ import annotations

import json
import pathlib
import shlex

import pytest
from conftest import ccav, ccav_in_process


def without_planning_time(text: str) -> list[str]:
    lines = text.splitlines()
    assert lines[-1].startswith("  planning time ") and lines[-1].endswith(
        " ms (--json for every field)"
    )
    return lines[:-1]


def test_the_readme_route_that_exists() -> None:
    """The printed example itself is compared in the last test; here the same answer in JSON."""
    document = json.loads(ccav_in_process("route", "155", "502", "--json").stdout)
    assert document["status"] == "OK" and document["trip_duration_s"] == pytest.approx(
        236.7, abs=0.05
    )
    assert len(document["intersections"]) == 40 and document["intersections"][::39] == [155, 502]
    assert document["covered_fraction"] == 1.0 and document["cells"]


@pytest.mark.slow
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
    """Every `$ ccav route ...` block of the README and of docs/*.md (the quick start shows one,
    docs/routing.md the rest): (arguments, printed lines), each distinct block once."""
    repo = pathlib.Path(__file__).resolve().parents[1]
    examples: list[tuple[list[str], list[str]]] = []
    for page in [repo / "README.md", *sorted((repo / "docs").glob("*.md"))]:
        lines = page.read_text().splitlines()
        for i, line in enumerate(lines):
            if line.startswith("    $ ccav route "):
                block = []
                for out in lines[i + 1 :]:
                    if not out.startswith("    ") or out.startswith("    $ "):
                        break
                    block.append(out[4:])
                example = (shlex.split(line[len("    $ ccav ") :]), block)
                if example not in examples:
                    examples.append(example)
    return examples


@pytest.mark.slow
def test_the_readme_route_examples_are_what_the_cli_prints() -> None:
    examples = readme_examples()
    assert len(examples) >= 3  # README's route; docs/routing.md's NO_ROUTE and best effort
    for arguments, printed in examples:
        result = ccav(*arguments)
        expected = [line for line in printed if not line.startswith("  planning time ")]
        assert without_planning_time(result.stdout) == expected, arguments


@pytest.mark.slow  # five CLI runs
def test_best_effort_and_the_pareto_front_where_no_route_is_fully_covered() -> None:
    """`--best-effort` answers NO_ROUTE's pair with BEST_EFFORT (exit 0) and its uncovered
    stretches; `--pareto K` adds the front; a K above 16 is one line and exit 2."""
    text = ccav("route", "0", "502", "--best-effort", "--pareto", "3")
    assert text.returncode == 0, text.stderr
    lines = text.stdout.splitlines()
    assert lines[0].startswith("BEST_EFFORT: best effort: no CC-feasible route at gamma 55")
    assert any(line.startswith("  uncovered ") for line in lines)
    assert any(line.startswith("  Pareto front    3 routes") for line in lines)
    document = json.loads(
        ccav("route", "0", "502", "--best-effort", "--pareto", "3", "--json").stdout
    )
    stretches = document["uncovered_stretches"]
    assert document["status"] == "BEST_EFFORT" and stretches
    assert document["uncovered_s"] == pytest.approx(sum(s["duration_s"] for s in stretches))
    assert set(stretches[0]) == {"segment_id", "start_m", "end_m", "duration_s"}
    front = document["pareto_front"]
    assert len(front) == 3 and front[-1]["segments"] == document["segments"]
    assert [r["trip_duration_s"] for r in front] == sorted(r["trip_duration_s"] for r in front)
    for k in ("17", "1000000", "-1"):
        refused = ccav("route", "0", "502", "--pareto", k)
        assert refused.returncode == 2 and refused.stdout == ""
        assert refused.stderr.strip().count("\n") == 0 and "pareto_routes" in refused.stderr
