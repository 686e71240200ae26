"""The offline commands' cell cache: a warm run takes the built maps and the routing snapshot
from it; an entry is keyed by everything it depends on; a corrupt entry is rebuilt with a log
line; concurrent runs leave valid entries. No ROS: the small grid, in process and in two child
processes."""

from __future__ import annotations

import dataclasses
import io
import json
import os
import pickle
import subprocess
import sys

import numpy as np
import pytest
from conftest import SMALL_SCENARIO

from ccav_core import offline
from ccav_core.model.scenario import load_scenario, scenario_path
from ccav_core.routing.facade import RoutingSnapshot, route


@pytest.fixture
def scenario():
    return load_scenario(str(SMALL_SCENARIO))


def test_a_warm_call_builds_nothing_and_answers_the_same(scenario, tmp_path, monkeypatch) -> None:
    (cold,) = offline.model_cell_maps(scenario, [55.0], tmp_path)
    assert len(list(tmp_path.glob("*.pickle"))) == 1
    monkeypatch.setattr(offline, "cells_from_model", lambda *a, **k: pytest.fail("rebuilt"))
    (warm,) = offline.model_cell_maps(scenario, [55.0], tmp_path)
    assert warm == cold


def test_the_key_follows_the_gamma_and_the_scenario_content(scenario) -> None:
    key = offline.cell_map_key(scenario, 55.0)
    assert key == offline.cell_map_key(load_scenario(str(SMALL_SCENARIO)), 55.0)
    assert key != offline.cell_map_key(scenario, 40.0)
    moved = dataclasses.replace(scenario, bs_xy_m=scenario.bs_xy_m + 1.0)
    slower = dataclasses.replace(scenario, esm_speeds_mps=scenario.esm_speeds_mps * 0.5)
    edited = dataclasses.replace(scenario, text=scenario.text + "\n# edited\n")
    assert len({key, *(offline.cell_map_key(s, 55.0) for s in (moved, slower, edited))}) == 4


@pytest.mark.parametrize("content", [b"", b"not a pickle", pickle.dumps({"a": 1})])
def test_a_corrupt_entry_is_rebuilt_with_a_log_line(scenario, tmp_path, caplog, content) -> None:
    (built,) = offline.model_cell_maps(scenario, [55.0], tmp_path)
    (entry,) = tmp_path.glob("*.pickle")
    entry.write_bytes(content)
    with caplog.at_level("WARNING", logger="ccav.cell_cache"):
        (rebuilt,) = offline.model_cell_maps(scenario, [55.0], tmp_path)
    assert rebuilt == built and [r.getMessage() for r in caplog.records] == [
        f"cell cache: {entry} "
        + (
            "holds no cell map of gamma 55; rebuilt"
            if content.startswith(b"\x80")
            else f"unreadable ({'EOFError' if not content else 'UnpicklingError'}); rebuilt"
        )
    ]
    assert pickle.loads(entry.read_bytes()) == built  # the entry was written again


def test_a_cache_directory_others_may_write_is_not_used(scenario, tmp_path, caplog) -> None:
    tmp_path.chmod(0o777)
    with caplog.at_level("WARNING", logger="ccav.cell_cache"):
        offline.model_cell_maps(scenario, [55.0], tmp_path)
    assert not list(tmp_path.glob("*.pickle")) and "writable by others" in caplog.text


@pytest.mark.slow  # two CLI processes
def test_concurrent_runs_leave_one_valid_entry(tmp_path) -> None:
    """Two CLI runs building the same map at once: both answer, the entry loads."""
    environment = {**os.environ, "CCAV_CACHE_DIR": str(tmp_path)}
    command = [sys.executable, "-m", "ccav_bringup.cli", "route", "--batch", "-"]
    query = json.dumps({"start": 0, "goal": 1}) + "\n"
    runs = [
        subprocess.Popen(
            [*command, "--scenario", str(SMALL_SCENARIO)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=environment,
        )
        for _ in range(2)
    ]
    outputs = [run.communicate(query, timeout=300) for run in runs]
    assert [run.returncode for run in runs] == [0, 0], outputs
    answers = [json.loads(out) for out, _ in outputs]
    for answer in answers:
        answer.pop("planning_time_s")
    assert answers[0] == answers[1] and answers[0]["status"] == "OK"
    entries = list((tmp_path / "cells").glob("*"))
    assert entries and all(e.suffix == ".pickle" for e in entries)  # no temporary file left
    snapshots = [e for e in entries if e.name.endswith(".snapshot.pickle")]
    assert len(snapshots) == 1  # beside one map per gamma
    for entry in set(entries) - set(snapshots):
        assert pickle.loads(entry.read_bytes()).gamma_mbps > 0
    assert offline.model_snapshot(load_scenario(str(SMALL_SCENARIO)), [55.0], tmp_path / "cells")


def answers(snapshot: RoutingSnapshot, scenario) -> list[dict]:
    """Every pair of RIs of the small grid, as `ccav route --json` answers (no planning time)."""
    n = scenario.network.n_intersections
    documents = []
    for start in range(n):
        for goal in range(n):
            document = offline.result_document(route(snapshot, start, goal, 55.0))
            document.pop("planning_time_s")
            documents.append(document)
    return documents


def test_a_warm_snapshot_is_loaded_not_built_and_answers_the_same(
    scenario, tmp_path, monkeypatch
) -> None:
    cold = offline.model_snapshot(scenario, [40.0, 55.0], tmp_path)
    (entry,) = tmp_path.glob("*.snapshot.pickle")
    assert entry.name == f"{offline.snapshot_key(scenario, [55.0, 40.0])}.snapshot.pickle"
    monkeypatch.setattr(offline, "build_snapshot", lambda *a, **k: pytest.fail("rebuilt"))
    fresh = load_scenario(str(SMALL_SCENARIO))  # another run: its own network object
    warm = offline.model_snapshot(fresh, [55.0, 40.0, 55.0], tmp_path)
    assert warm is not cold and warm.gammas_mbps == cold.gammas_mbps == (40.0, 55.0)
    assert warm.network is fresh.network  # the scenario's, not a copy (stored by reference)
    assert answers(warm, fresh) == answers(cold, scenario)


def test_the_snapshot_key_follows_the_gammas_and_the_scenario_content(scenario) -> None:
    key = offline.snapshot_key(scenario, [40.0, 55.0])
    assert key == offline.snapshot_key(load_scenario(str(SMALL_SCENARIO)), [55.0, 40.0])
    assert key != offline.snapshot_key(scenario, [55.0])
    assert key != offline.cell_map_key(scenario, 55.0)
    moved = dataclasses.replace(scenario, bs_xy_m=scenario.bs_xy_m + 1.0)
    slower = dataclasses.replace(scenario, esm_speeds_mps=scenario.esm_speeds_mps * 0.5)
    edited = dataclasses.replace(scenario, text=scenario.text + "\n# edited\n")
    keys = {offline.snapshot_key(s, [40.0, 55.0]) for s in (moved, slower, edited)}
    assert len({key, *keys}) == 4


def _referring_to_an_unknown_shared_object() -> bytes:
    """A pickle that refers to a shared object by a name no loader provides."""

    class Pickler(pickle.Pickler):
        def persistent_id(self, obj: object) -> str | None:
            return "unknown" if obj == "shared" else None

    buffer = io.BytesIO()
    Pickler(buffer).dump(["shared"])
    return buffer.getvalue()


@pytest.mark.parametrize(
    "content",
    [b"", b"not a pickle", pickle.dumps({"a": 1}), "unknown shared object", "other gammas"],
)
def test_a_corrupt_snapshot_entry_is_rebuilt_with_a_log_line(
    scenario, tmp_path, caplog, content
) -> None:
    built = offline.model_snapshot(scenario, [55.0], tmp_path)
    (entry,) = tmp_path.glob("*.snapshot.pickle")
    if content == "unknown shared object":
        content = _referring_to_an_unknown_shared_object()
    elif content == "other gammas":  # a valid snapshot, of other gammas
        offline.model_snapshot(scenario, [40.0, 55.0], tmp_path)
        (content,) = [e.read_bytes() for e in tmp_path.glob("*.snapshot.pickle") if e != entry]
    entry.write_bytes(content)
    with caplog.at_level("WARNING", logger="ccav.cell_cache"):
        rebuilt = offline.model_snapshot(scenario, [55.0], tmp_path)
    if content[:1] == b"\x80" and b"unknown" not in content:
        expected = f"cell cache: {entry} holds no routing snapshot of gammas [55.0]; rebuilt"
    else:
        error = "EOFError" if not content else "UnpicklingError"
        expected = f"cell cache: {entry} unreadable ({error}); rebuilt"
    assert [r.getMessage() for r in caplog.records] == [expected]
    assert answers(rebuilt, scenario) == answers(built, scenario)
    with caplog.at_level("WARNING", logger="ccav.cell_cache"):
        offline.model_snapshot(scenario, [55.0], tmp_path)  # the entry was written again
    assert len(caplog.records) == 1


def test_only_the_last_written_snapshots_are_kept(scenario, tmp_path) -> None:
    sets = [[55.0], [40.0], [70.0], [40.0, 55.0], [55.0, 70.0], [40.0, 70.0]]
    for i, gammas in enumerate(sets):
        offline.model_snapshot(scenario, gammas, tmp_path)
        entry = tmp_path / f"{offline.snapshot_key(scenario, gammas)}.snapshot.pickle"
        os.utime(entry, (1e9 + i, 1e9 + i))  # written in this order
    kept = {e.name for e in tmp_path.glob("*.snapshot.pickle")}
    assert len(kept) == offline.SNAPSHOT_CACHE_ENTRIES == 4
    assert kept == {f"{offline.snapshot_key(scenario, g)}.snapshot.pickle" for g in sets[-4:]}
    assert len(list(tmp_path.glob("*.pickle"))) == 4 + 3  # the cell maps are all kept


INTERPRETED_QUERIES = """
import json, pathlib, sys
from ccav_core import offline
from ccav_core.kernels import interpreted
from ccav_core.model.scenario import load_scenario
from ccav_core.routing.facade import route
scenario = load_scenario(sys.argv[1])
snapshot = offline.model_snapshot(scenario, json.loads(sys.argv[3]), pathlib.Path(sys.argv[2]))
with interpreted():
    documents = [offline.result_document(route(snapshot, *q[:6], best_effort=q[6], pareto_routes=q[7]))
                 for q in json.load(sys.stdin)]
assert "numba" not in sys.modules, "a kernel ran compiled"
print(json.dumps(documents))
"""


def without_planning_time(document: dict) -> dict:
    return {
        **{k: v for k, v in document.items() if k != "planning_time_s"},
        "pareto_front": [without_planning_time(d) for d in document["pareto_front"]],
    }


def assert_interpreted_answers_are_compiled(scenario_path, gammas, queries, tmp_path) -> None:
    """The queries (start, goal, gamma, algorithm, relax, seed, best effort, Pareto routes)
    answered in a child process from the cached snapshot, its kernels interpreted and numba
    never imported (as `ccav route` answers), equal this process's compiled answers."""
    scenario = load_scenario(str(scenario_path))
    snapshot = offline.model_snapshot(scenario, gammas, tmp_path)  # built: kernels compiled
    compiled = [
        offline.result_document(route(snapshot, *q[:6], best_effort=q[6], pareto_routes=q[7]))
        for q in queries
    ]
    child = subprocess.run(
        [sys.executable, "-c", INTERPRETED_QUERIES, str(scenario_path), str(tmp_path)]
        + [json.dumps(gammas)],
        input=json.dumps(queries),
        capture_output=True,
        text=True,
        check=True,
    )
    interpreted = json.loads(child.stdout)
    assert [without_planning_time(d) for d in interpreted] == [
        without_planning_time(d) for d in json.loads(json.dumps(compiled))
    ]
    assert {d["status"] for d in compiled} >= {"OK", "NO_ROUTE"}


def test_a_query_with_interpreted_kernels_answers_as_the_compiled_ones(tmp_path) -> None:
    from ccav_core.routing.registry import ALGORITHMS

    n = load_scenario(str(SMALL_SCENARIO)).network.n_intersections
    queries = [[s, g, 55.0, "", False, 0, False, 0] for s in range(n) for g in range(n)]
    queries += [
        [s, n - 1 - s, 70.0, name, True, 3, True, 0] for s in range(n) for name in ALGORITHMS
    ]
    queries += [[s, n - 1 - s, 70.0, "", False, 0, False, 3] for s in range(n)]
    assert_interpreted_answers_are_compiled(SMALL_SCENARIO, [40.0, 55.0, 70.0], queries, tmp_path)


@pytest.mark.slow
def test_manhattan_queries_with_interpreted_kernels_answer_as_the_compiled_ones(tmp_path) -> None:
    """The default scenario, as `ccav route` runs it: 100 random pairs at 55 Mbit/s, the
    README's route and docs/routing.md's NO_ROUTE, 12 with best effort at 70 Mbit/s (the small
    grid's test asks every pair)."""
    scenario = load_scenario()
    pairs = np.random.default_rng(7).integers(0, scenario.network.n_intersections, (112, 2))
    queries = [[155, 502, 55.0, "", False, 0, False, 0], [10, 502, 70.0, "", False, 0, False, 0]]
    queries += [[int(s), int(g), 55.0, "", False, 0, False, 0] for s, g in pairs[:100]]
    queries += [[int(s), int(g), 70.0, "", False, 0, True, 0] for s, g in pairs[100:]]
    assert_interpreted_answers_are_compiled(
        scenario_path("manhattan"), [55.0, 70.0], queries, tmp_path
    )


@pytest.mark.parametrize("relax", [False, True])
@pytest.mark.parametrize("gamma_mbps", [40.0, 55.0, 60.0, 55.0 + 1e-10, 80.0])
def test_a_query_on_its_gammas_maps_answers_as_on_every_level(
    scenario, tmp_path, gamma_mbps, relax
) -> None:
    """`ccav route` builds or loads only the maps its query can use (``query_gammas``): the
    same answers as on the snapshot of every gamma level and the query's own."""
    gammas = offline.query_gammas(scenario, gamma_mbps, relax)
    assert gammas == sorted(gammas) and len(gammas) == (
        1 if not relax else 1 + sum(g < gamma_mbps - 1e-9 for g in scenario.gamma_levels_mbps)
    )
    some = offline.model_snapshot(scenario, gammas, tmp_path)
    every = offline.model_snapshot(scenario, [*scenario.gamma_levels_mbps, gamma_mbps], tmp_path)
    n = scenario.network.n_intersections
    for start in range(n):
        for goal in range(n):
            for best_effort in (False, True):
                answers = [
                    offline.result_document(
                        route(snapshot, start, goal, gamma_mbps, "", relax, best_effort=best_effort)
                    )
                    for snapshot in (some, every)
                ]
                assert without_planning_time(answers[0]) == without_planning_time(answers[1])
