"""The offline commands' cell cache: a warm run takes the built maps from it; an entry is keyed
by everything the map depends on; a corrupt entry is rebuilt with a log line; concurrent runs
leave a valid entry. No ROS: the small grid, in process and in two child processes."""

from __future__ import annotations

import dataclasses
import json
import os
import pickle
import subprocess
import sys

import pytest
from conftest import SMALL_SCENARIO

from ccav_core import offline
from ccav_core.model.scenario import load_scenario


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
    for entry in entries:
        assert pickle.loads(entry.read_bytes()).gamma_mbps > 0
