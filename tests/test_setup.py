"""One-command setup: idempotent (a second run skips straight to the job) and what CI runs."""

import argparse
import os
import pathlib
import subprocess
import time

import pytest

from ccav_bringup.commands import test as test_command

REPO = pathlib.Path(__file__).resolve().parents[1]


def test_second_setup_run_does_nothing_and_is_fast() -> None:
    started = time.monotonic()
    result = subprocess.run(
        [str(REPO / "scripts" / "setup.sh")],
        capture_output=True,
        text=True,
        env={k: v for k, v in os.environ.items()},
        check=True,
    )
    elapsed_s = time.monotonic() - started
    assert "installing" not in result.stderr and "building" not in result.stderr, result.stderr
    assert elapsed_s < 5.0, f"warm setup took {elapsed_s:.1f} s"


def test_setup_hashes_the_sources_again_only_after_one_changed() -> None:
    """A run that finds nothing under ccav_ws/src changed since the last complete one leaves
    its mark (.ccav-checked) as it is, without hashing; a source whose status changed (touched
    here: the same content, so nothing is rebuilt) makes the next run hash them again."""
    mark = REPO / "ccav_ws" / "install" / ".ccav-checked"

    def setup() -> str:
        result = subprocess.run(
            [str(REPO / "scripts" / "setup.sh")], capture_output=True, text=True, check=True
        )
        return result.stderr

    assert setup() == "" and mark.is_file()
    checked_ns = mark.stat().st_mtime_ns
    assert setup() == "" and mark.stat().st_mtime_ns == checked_ns
    os.utime(REPO / "ccav_ws" / "src" / "ccav_core" / "ccav_core" / "__init__.py")
    assert setup() == "" and mark.stat().st_mtime_ns > checked_ns


def test_a_venv_chosen_by_another_checkouts_env_is_not_used(tmp_path) -> None:
    """A shell that sourced another checkout's scripts/env.sh exports its venv; this checkout's
    ./ccav must set up and run with its own venv, not create or repoint that one."""
    other = tmp_path / "other_checkout"
    environment = {**os.environ, "CCAV_VENV": str(other / ".venv"), "CCAV_VENV_OF": str(other)}
    result = subprocess.run(
        [str(REPO / "ccav"), "--help"], capture_output=True, text=True, env=environment
    )
    assert result.returncode == 0, result.stderr
    assert not other.exists()
    shim = (REPO / ".venv" / "bin" / "ccav").read_text()
    assert f'CCAV_ROOT="{REPO}"' in shim


def test_ci_runs_exactly_the_readme_test_command() -> None:
    ci = (REPO / ".ci" / "run").read_text()
    commands = [
        line
        for line in ci.splitlines()
        if line.strip() and not line.startswith(("#", "set ", "cd "))
    ]
    assert commands == ["exec ./ccav test"]
    assert "./ccav test" in (REPO / "README.md").read_text()


def test_lock_pins_every_requirement() -> None:
    lock = {
        line.split("==")[0].lower()
        for line in (REPO / "requirements.lock").read_text().splitlines()
        if "==" in line
    }
    wanted = [
        line.split("[")[0].strip().lower().replace("_", "-")
        for line in (REPO / "requirements.in").read_text().splitlines()
        if line.strip() and not line.startswith("#")
    ]
    assert [w for w in wanted if w not in {x.replace("_", "-") for x in lock}] == []


@pytest.mark.parametrize(
    ("jobs", "pytest_args", "expected"),
    [
        (None, [], ["-n", "2", "--dist", "worksteal"]),  # one process per core (2 here)
        (3, ["-k", "route"], ["-n", "3", "--dist", "worksteal"]),
        (1, [], []),  # in this process
        (None, ["-n", "4"], []),  # the user's own choice wins
        (None, ["-n4"], []),
        (None, ["--numprocesses=auto"], []),
        (None, ["-p", "no:xdist"], []),
    ],
)
def test_ccav_test_runs_one_process_per_core_unless_told(
    jobs, pytest_args, expected, monkeypatch
) -> None:
    monkeypatch.setattr(test_command.os, "sched_getaffinity", lambda _pid: {0, 1})
    assert test_command.process_options(jobs, pytest_args) == expected


@pytest.mark.parametrize("text", ["0", "-2", "two", "1.5"])
def test_ccav_test_refuses_a_bad_jobs_count(text) -> None:
    with pytest.raises(argparse.ArgumentTypeError, match="integer >= 1"):
        test_command.jobs_count(text)
