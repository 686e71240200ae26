"""The offline CLI: scenario export, route --batch on the exported cells, cells, cctc figures."""

from __future__ import annotations

import csv
import json

import pytest
from conftest import SMALL_SCENARIO, ccav

from ccav_core.routing.registry import ALGORITHMS


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    path = tmp_path_factory.mktemp("export") / "small.json"
    result = ccav(
        "scenario",
        "export",
        "--scenario",
        str(SMALL_SCENARIO),
        "--gamma",
        "55",
        "--output",
        str(path),
    )
    assert result.returncode == 0, result.stderr
    return json.loads(path.read_text())


def test_export_has_the_documented_keys_and_consistent_ids(exported) -> None:
    assert exported["gamma_mbps"] == 55.0 and 0 < exported["epsilon"] < 1
    ri_ids = {i["id"] for i in exported["intersections"]}
    assert ri_ids == set(range(len(exported["intersections"])))
    for s in exported["segments"]:
        assert {"id", "from", "to", "length_m", "speed_mps"} <= set(s) and {
            s["from"],
            s["to"],
        } <= ri_ids
    lengths = {s["id"]: s["length_m"] for s in exported["segments"]}
    assert {b["id"] for b in exported["base_stations"]} == {c["bs_id"] for c in exported["cells"]}
    for cell in exported["cells"]:
        assert set(cell["intersections"]) <= ri_ids
        for piece in cell["segments"]:
            assert 0.0 <= piece["start_m"] < piece["end_m"] <= lengths[piece["id"]] + 1e-9
        for core in cell["core_nodes"]:
            assert set(core) == {"neighbour_cell_id", "intersection", "segment", "offset_m"}
            assert (core["intersection"] is None) != (core["segment"] is None)


def test_export_lists_every_allowed_move(exported) -> None:
    ends = {s["id"]: (s["from"], s["to"]) for s in exported["segments"]}
    pairs = {tuple(p) for p in exported["connections"]}
    assert len(pairs) == len(exported["connections"])
    # The grid has no move rules: every pair of RSs meeting at an RI, U-turns included.
    assert pairs == {(a, b) for a in ends for b in ends if ends[a][1] == ends[b][0]}


def test_batch_routes_stay_inside_the_exported_cells(exported) -> None:
    inside = sorted(set().union(*(c["intersections"] for c in exported["cells"])))
    queries = [
        {"start": inside[0], "goal": inside[-1], "gamma_mbps": 55.0, "algorithm": a, "seed": 1}
        for a in ALGORITHMS
    ]
    lines = (
        "\n".join(json.dumps(q) for q in queries) + "\nnot json\n" + json.dumps({"start": 0}) + "\n"
    )
    result = ccav("route", "--batch", "-", "--scenario", str(SMALL_SCENARIO), stdin=lines)
    assert result.returncode == 0, result.stderr
    answers = [json.loads(line) for line in result.stdout.splitlines()]
    assert len(answers) == len(queries) + 2  # one line per query, in order
    assert [a["status"] for a in answers[-2:]] == ["INVALID_QUERY", "INVALID_QUERY"]
    covered = {}  # segment -> covered intervals, from the export
    for cell in exported["cells"]:
        for piece in cell["segments"]:
            covered.setdefault(piece["id"], []).append((piece["start_m"], piece["end_m"]))
    lengths = {s["id"]: s["length_m"] for s in exported["segments"]}
    speeds = {s["id"]: s["speed_mps"] for s in exported["segments"]}
    two_layer = answers[0]
    for answer in answers[: len(queries)]:
        assert {
            "status",
            "trip_duration_s",
            "intersections",
            "segments",
            "covered_fraction",
            "gamma_used_mbps",
            "planning_time_s",
        } <= set(answer)
    assert two_layer["status"] == "OK" and two_layer["covered_fraction"] == pytest.approx(1.0)
    assert two_layer["trip_duration_s"] == pytest.approx(
        sum(lengths[s] / speeds[s] for s in two_layer["segments"])
    )
    for segment in two_layer["segments"]:  # every metre of the route is inside some exported cell
        pieces = sorted(covered[segment])
        reach = 0.0
        for start_m, end_m in pieces:
            assert start_m <= reach + 1e-6
            reach = max(reach, end_m)
        assert reach >= lengths[segment] - 1e-6
    shortest = next(a for a in answers if a["algorithm"] == "shortest_time")
    assert two_layer["trip_duration_s"] >= shortest["trip_duration_s"] - 1e-9


def test_cells_prints_coverage_statistics() -> None:
    result = ccav("cells", "--scenario", str(SMALL_SCENARIO), "--gamma", "55")
    assert result.returncode == 0, result.stderr
    assert "covered:" in result.stdout and "G_BS" in result.stdout


def test_cctc_figures_writes_the_documented_csvs(tmp_path) -> None:
    result = ccav("cctc", "figures", "--output", str(tmp_path))
    assert result.returncode == 0, result.stderr
    for name in ("traffic_020", "traffic_040"):
        assert (tmp_path / f"{name}.png").stat().st_size > 0
        with open(tmp_path / f"{name}.csv") as file:
            rows = list(csv.DictReader(file))
        assert list(rows[0]) == [
            "approach",
            "alpha",
            "f_c_hz",
            "lambda_m_t_m",
            "throughput_av_per_min",
        ]
        assert {r["approach"] for r in rows} == {"naive", "lemma1", "lemma1_2"}


def test_algorithms_lists_the_registry() -> None:
    result = ccav("algorithms", "--json")
    assert result.returncode == 0, result.stderr
    rows = json.loads(result.stdout)
    assert [r["name"] for r in rows] == list(ALGORITHMS)
    assert [r["name"] for r in rows if r["default"]] == ["two_layer"]
    assert {r["name"] for r in rows if r["is_cc"]} == {n for n, a in ALGORITHMS.items() if a.is_cc}
    greedy_cc = next(r for r in rows if r["name"] == "greedy_cc")  # not CC, and says why
    assert not greedy_cc["is_cc"] and "switches to Greedy w/o CC" in greedy_cc["description"]
    assert all(r["description"] and "``" not in r["description"] for r in rows)
