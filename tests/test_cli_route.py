"""`ccav route` on the default Manhattan scenario, exactly as the README prints it: a route that
exists, and NO_ROUTE with its reason (start in no γ-rate cell), with and without --relax."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest


def ccav(*arguments: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "ccav_bringup.cli", *arguments],
        text=True,
        capture_output=True,
        env=dict(os.environ),
        timeout=300,
    )


def without_planning_time(text: str) -> list[str]:
    lines = text.splitlines()
    assert lines[-1].startswith("  planning time ") and lines[-1].endswith(
        " ms (--json for every field)"
    )
    return lines[:-1]


def test_the_readme_route_that_exists() -> None:
    result = ccav("route", "155", "502")
    assert result.returncode == 0, result.stderr
    assert without_planning_time(result.stdout) == [
        "OK: two_layer route at gamma 55 Mbit/s",
        "  duration        236.7 s",
        "  length          4800 m",
        "  covered         100.0 % of the trip time inside the gamma 55 Mbit/s cells",
        "  cells crossed   14 (BS 6 → 9 → 6 → 9 → … → 17 → 20 → 17 → 20)",
        "  RIs             40: 155 → 166 → 177 → 188 → … → 469 → 480 → 491 → 502",
        "  RSs             39",
    ]
    document = json.loads(
        ccav("route", "155", "502", "--json").stdout
    )  # the same answer, every field
    assert document["status"] == "OK" and document["trip_duration_s"] == pytest.approx(
        236.7, abs=0.05
    )
    assert len(document["intersections"]) == 40 and document["intersections"][::39] == [155, 502]
    assert len(document["cells"]) == 14 and document["covered_fraction"] == 1.0


def test_the_readme_no_route_says_the_start_is_in_no_cell() -> None:
    result = ccav("route", "0", "502")
    assert result.returncode == 1, result.stderr
    assert without_planning_time(result.stdout) == [
        "NO_ROUTE: no CC-feasible route at gamma 55 Mbit/s; start is in no γ-rate cell",
        "  hint: --relax retries on the scenario's lower gamma levels; it helps only where that end lies in "
        "one of their cells",
    ]
    relaxed = ccav("route", "0", "502", "--relax")
    assert relaxed.returncode == 1, relaxed.stderr
    assert without_planning_time(relaxed.stdout) == [
        "NO_ROUTE: no CC-feasible route at gamma 55 Mbit/s (relaxed down to 40); start is in no γ-rate cell"
    ]
    document = json.loads(ccav("route", "0", "502", "--json").stdout)
    assert (
        document["status"] == "NO_ROUTE"
        and document["intersections"] == []
        and document["length_m"] is None
    )
