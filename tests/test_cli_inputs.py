"""Every CLI input is judged before anything starts: one line `ccav: <message>`, status 2, a
"did you mean" for names; the graph starts (and cells are built) only on valid input. The
commands run in this process (`main`), with the graph's start and the cell build replaced by
failures, so a check that came too late fails the test instead of starting nodes."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import SMALL_SCENARIO, ccav_in_process

from ccav_bringup import cli
from ccav_bringup.commands import common
from ccav_bringup.commands.route_format import NO_CELL_MAP_HINT, batch_status, format_route
from ccav_core.trust import identities, key_files


class Started(AssertionError):
    """Something started that valid input alone may start."""


@pytest.fixture
def nothing_starts(monkeypatch):
    """The graph's start and the model cells' build fail the test."""
    from ccav_bringup import launcher
    from ccav_core import offline

    def started(*_args, **_kwargs):
        raise Started("started before every input was checked")

    monkeypatch.setattr(launcher.Launcher, "start", started)
    monkeypatch.setattr(offline, "model_snapshot", started)
    monkeypatch.setattr(offline, "model_cell_maps", started)


def refused(capsys, *arguments: str) -> str:
    """Run `ccav ARGUMENTS` in process; it must exit 2 with one line on stderr: that line."""
    with pytest.raises(SystemExit) as exit_info:
        cli.main(list(arguments))
    captured = capsys.readouterr()
    assert exit_info.value.code == 2, captured
    assert captured.err.startswith("ccav: ") and captured.err.count("\n") == 1, captured.err
    assert captured.out == ""
    return captured.err.strip()


GRAPH = ("--insecure", "--no-record")


@pytest.mark.parametrize(
    ("arguments", "expected"),
    [
        (("demo", "--trips", "0"), "argument --trips: must be an integer >= 1, not '0'"),
        (("demo", "--trips", "-1"), "argument --trips: must be an integer >= 1, not '-1'"),
        (("demo", "--duration", "0"), "argument --duration: must be a finite number > 0"),
        (
            ("launch", "--params-file", "missing.yaml"),
            "--params-file missing.yaml: No such file or directory",
        ),
        (
            ("launch", "--params-file", "broken.yaml"),
            "broken.yaml: not valid YAML: expected ',' or ']', but got '<stream end>' (line 3)",
        ),
        (("launch", "--params-file", "flat.yaml"), "/ccav/router: needs exactly the key"),
        (("demo", "--output", "/proc/x"), "--output /proc/x: cannot write there"),
        (("demo", "--output", "a_file/out"), "--output a_file/out: cannot write there"),
        (
            ("launch", "--keys", "nokeys"),
            "--keys nokeys: no keyring.json in it (`ccav keys generate --out DIR`",
        ),
        (("launch", "--state-dir", "a_file/state"), "--state-dir a_file/state: cannot write"),
        (
            ("launch", "--keys", "old_keys"),
            "--keys old_keys: its keyring has no route client client_fleet (made before route",
        ),
    ],
)
def test_a_graph_run_refuses_bad_input_before_any_node_starts(
    capsys, nothing_starts, tmp_path, monkeypatch, arguments, expected
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "broken.yaml").write_text("/**:\n  ros__parameters: [unclosed\n")
    (tmp_path / "flat.yaml").write_text("/ccav/router:\n  snap_tolerance_m: 50.0\n")
    (tmp_path / "a_file").write_text("")
    old_keys = tmp_path / "old_keys"  # a keys directory made before route clients
    key_files.provision(old_keys, identities.av_ids(2), range(2))
    keyring = json.loads((old_keys / key_files.KEYRING_FILE).read_text())
    del keyring["clients"]
    key_files.write_key_file(old_keys / key_files.KEYRING_FILE, json.dumps(keyring).encode(), 0o600)
    line = refused(capsys, *arguments, *GRAPH)
    assert expected in line, line
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "a_file",
        "broken.yaml",
        "flat.yaml",
        "old_keys",
    ]


@pytest.mark.parametrize("value", ["300", "abc", "-1", "233"])
@pytest.mark.parametrize(
    "command", [("launch", *GRAPH), ("demo", *GRAPH), ("route", "0", "1", "--live")]
)
def test_a_ros_domain_id_outside_0_to_232_is_refused(
    capsys, nothing_starts, monkeypatch, value, command
) -> None:
    monkeypatch.setenv("ROS_DOMAIN_ID", value)
    line = refused(capsys, *command)
    assert (
        line
        == f"ccav: ROS_DOMAIN_ID={value!r}: must be an integer in [0, 232] (unset it for the default, 0)"
    )


def test_the_domain_check_accepts_what_ros_accepts() -> None:
    for value in ("", "0", "72", "232"):
        common.require_ros_domain_id({"ROS_DOMAIN_ID": value})
    common.require_ros_domain_id({})


@pytest.mark.parametrize(
    ("arguments", "expected"),
    [
        (
            ("route", "155", "99999"),
            "goal 99999 is not an intersection id in [0, 561) (UNKNOWN_GOAL)",
        ),
        (("route", "-3", "502"), "start -3 is not an intersection id in [0, 561) (UNKNOWN_START)"),
        (
            ("route", "155", "502", "--algorithm", "twolayer"),
            "unknown algorithm 'twolayer'; one of ['two_layer', ",
        ),
        (("route", "155", "502", "--seed", "-1"), "route: --seed must be in [0, 4294967295]"),
        (("route", "--batch", "nothere.jsonl"), "ccav: nothere.jsonl: No such file or directory"),
        (("route", "--batch", "empty.jsonl"), "route --batch empty.jsonl: no query in it"),
        (("route", "--batch", "-", "--batch-size", "0"), "argument --batch-size: must be an"),
        (("route", "0", "1", "--live", "--timeout", "-1"), "argument --timeout: must be a"),
    ],
)
def test_a_route_query_is_refused_before_any_cell_is_built(
    capsys, nothing_starts, tmp_path, monkeypatch, arguments, expected
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "empty.jsonl").write_text("\n\n")
    line = refused(capsys, *arguments)
    assert expected in line, line


def test_a_misspelt_algorithm_gets_did_you_mean(capsys, nothing_starts) -> None:
    line = refused(capsys, "route", "155", "502", "--algorithm", "twolayer")
    assert line.endswith("(did you mean two_layer?) (UNKNOWN_ALGORITHM)"), line
    assert "did you mean" not in refused(capsys, "route", "1", "2", "--algorithm", "zzzz")


def test_eval_of_a_missing_file_answers_before_loading_the_evaluation(
    capsys, monkeypatch, tmp_path
) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setitem(sys.modules, "ccav_bringup.evaluate", None)  # importing it would fail
    assert refused(capsys, "eval", "none.mcap") == "ccav: none.mcap: No such file or directory"


def test_batch_lines_default_gamma_carry_their_label_and_the_status_says_if_any_routed(
    tmp_path,
) -> None:
    """Offline, on the small grid: a line without gamma_mbps is routed at the scenario's gamma;
    each answer starts with its line number and the query's id; status 0 when a line routed,
    2 when every line was a bad request, 1 when lines were valid but none routed."""
    from ccav_core.model.scenario import load_scenario

    scenario = load_scenario(str(SMALL_SCENARIO))
    good = json.dumps({"start": 0, "goal": 1, "id": "trip-a", "algorithm": "shortest_time"})
    lines = f"{good}\n\nnot json\n" + json.dumps({"start": 0, "goal": 10**9, "id": 7}) + "\n"

    def batch(text: str) -> subprocess.CompletedProcess:
        (tmp_path / "batch.jsonl").write_text(text)
        return ccav_in_process(
            "route", "--batch", "batch.jsonl", "--scenario", str(SMALL_SCENARIO), cwd=tmp_path
        )

    result = batch(lines)
    assert result.returncode == 0, result.stderr
    answers = [json.loads(line) for line in result.stdout.splitlines()]
    assert [(a["line"], a.get("id"), a["status"]) for a in answers] == [
        (1, "trip-a", "OK"),
        (3, None, "INVALID_QUERY"),
        (4, 7, "UNKNOWN_GOAL"),
    ]
    assert answers[0]["gamma_used_mbps"] == scenario.gamma_mbps
    assert list(answers[0])[:2] == ["line", "id"]
    bad = batch("not json\n" + json.dumps({"start": 0, "goal": 10**9}) + "\n")
    assert bad.returncode == 2 and len(bad.stdout.splitlines()) == 2
    assert bad.stderr == (
        "ccav: route --batch: no line got a route (2 lines: 1 INVALID_QUERY, 1 UNKNOWN_GOAL)\n"
    )


def test_batch_status_of_valid_lines_without_a_route_is_1() -> None:
    assert batch_status([{"status": "NO_ROUTE"}, {"status": "INVALID_QUERY"}]) == 1
    assert batch_status([{"status": "NO_ROUTE"}, {"status": "BEST_EFFORT"}]) == 0
    assert batch_status([{"status": "UNKNOWN_START"}]) == 2


def test_keys_generate_refuses_to_overwrite_without_force(capsys, tmp_path) -> None:
    keys = tmp_path / "keys"
    common_arguments = ("keys", "generate", "--avs", "2", "--out", str(keys))
    scenario = ("--scenario", str(SMALL_SCENARIO))
    with pytest.raises(SystemExit) as first:
        cli.main([*common_arguments, *scenario])
    assert first.value.code == 0 and capsys.readouterr().out.startswith(f"wrote {keys}: 2 AV keys")
    keyring = (keys / "keyring.json").read_bytes()
    line = refused(capsys, *common_arguments, *scenario)
    assert line.startswith(f"ccav: keys generate: {keys} already holds keys (keyring.json and ")
    assert (keys / "keyring.json").read_bytes() == keyring  # untouched
    with pytest.raises(SystemExit) as forced:
        cli.main([*common_arguments, "--force", *scenario])
    assert forced.value.code == 0 and (keys / "keyring.json").read_bytes() != keyring
    capsys.readouterr()
    assert "argument --avs: must be an integer >= 0" in refused(
        capsys, "keys", "generate", "--avs", "-1", "--out", str(keys)
    )


def test_no_cell_map_says_how_to_get_one() -> None:
    document = {"status": "NO_CELL_MAP", "message": "no cell map yet", "planning_time_s": 1e-4}
    assert format_route(document).splitlines()[:2] == [
        "NO_CELL_MAP: no cell map yet",
        NO_CELL_MAP_HINT,
    ]
    assert "ccav launch --simulate" in NO_CELL_MAP_HINT


@pytest.mark.parametrize(
    "command",
    [
        ("demo",),
        ("launch",),
        ("cells",),
        ("route",),
        ("scenario", "export"),
        ("scenario", "check"),
        ("keys", "generate"),
    ],
)
def test_scenario_help_lists_every_packaged_scenario(capsys, command) -> None:
    from ccav_core.model.scenario import packaged_scenarios

    with pytest.raises(SystemExit):
        cli.main([*command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    names = [name.removesuffix(".yaml") for name in packaged_scenarios()]
    assert len(names) >= 4 and "manhattan (default)" in text
    for name in names:
        assert f" {name}" in text.split("packaged scenario's name:")[1], (name, text)


def test_experiment_seed_help_shows_the_seed_the_experiment_uses(capsys) -> None:
    from ccav_bringup.commands import experiment
    from ccav_core.experiments import trial_plan

    assert experiment.DEFAULT_SEED == trial_plan.DEFAULT_SEED
    with pytest.raises(SystemExit):
        cli.main(["experiment", "--help"])
    assert f"master seed (default: {trial_plan.DEFAULT_SEED})" in " ".join(
        capsys.readouterr().out.split()
    )


def test_experiment_jobs_is_a_positive_worker_count(capsys) -> None:
    assert cli.build_parser().parse_args(["experiment", "--jobs", "3"]).jobs == 3
    assert cli.build_parser().parse_args(["experiment"]).jobs is None  # one per core
    with pytest.raises(SystemExit):
        cli.build_parser().parse_args(["experiment", "--jobs", "0"])
    assert "argument --jobs: must be an integer >= 1, not '0'" in capsys.readouterr().err


def test_a_graph_run_knows_whether_it_ended_by_itself() -> None:
    """The launcher says why it stopped: the fleet's clean end (a complete demo) or not."""
    from ccav_bringup.launcher import Launcher, Process

    job = Process("job", [sys.executable, "-c", "pass"], ends_graph=True)
    launcher = Launcher([job], grace_period_s=5.0)
    launcher.start()
    launcher.wait(poll_period_s=0.01)
    assert launcher.stop_reason == "job done"
    sleeper = Process("job", [sys.executable, "-c", "import time; time.sleep(60)"], ends_graph=True)
    launcher = Launcher([sleeper], grace_period_s=5.0)
    launcher.start()
    launcher.wait(stop_when=lambda: sleeper.popen.pid > 0, poll_period_s=0.01)
    assert launcher.stop_reason == "stop_when"


def test_a_partial_evaluation_says_so(capsys) -> None:
    from ccav_bringup.evaluate import Evaluation, print_evaluation

    evaluation = Evaluation([], [], [], 55.0, None, [])
    print_evaluation(evaluation, complete=False)
    assert capsys.readouterr().out.splitlines()[0] == (
        "gamma = 55 Mbit/s, 0 trips (PARTIAL run: stopped before the fleet's last trip)"
    )
    print_evaluation(evaluation)
    assert capsys.readouterr().out.splitlines()[0] == "gamma = 55 Mbit/s, 0 trips"


def test_the_evaluation_names_the_objective_each_recorded_allocation_met() -> None:
    from ccav_bringup.traffic_eval import (
        ALLOCATION_TOPIC,
        TrafficMessages,
        format_allocation_objectives,
    )
    from ccav_msgs.msg import ChannelAllocation

    traffic = TrafficMessages()
    assert format_allocation_objectives(traffic.allocation_objectives()).endswith(
        "none recorded (predictions use the cell controls' channels)"
    )
    fallback = "max_min_fairness (flows not matchable on every road)"
    for label in ("max_total_throughput", fallback, "max_total_throughput", fallback):
        traffic.take(ALLOCATION_TOPIC, ChannelAllocation(objective=label))
    assert traffic.allocation_objectives() == ("max_total_throughput", fallback) * 2
    assert format_allocation_objectives(traffic.allocation_objectives()) == (
        f"channel allocations: 4 recorded, objective max_total_throughput ×2, {fallback} ×2; "
        f"the last: {fallback}"
    )


def test_summary_csv_states_every_share_in_percent(tmp_path) -> None:
    from ccav_core.experiments.metrics import (
        SUMMARY_CSV_COLUMNS,
        TripOutcome,
        summarise,
        summary_csv_rows,
    )

    outcomes = [
        TripOutcome("two_layer", True, 100.0, 1.0),
        TripOutcome("two_layer", True, 90.0, 0.5),
    ]
    path = tmp_path / "summary.csv"
    with open(path, "w", newline="") as file:
        writer = csv.writer(file)
        writer.writerow(SUMMARY_CSV_COLUMNS)
        writer.writerows(summary_csv_rows(summarise(outcomes)))
    (row,) = csv.DictReader(open(path))
    assert [c for c in row if "fraction" in c] == []
    assert float(row["mean_covered_pct"]) == 75.0 and float(row["success_pct"]) == 50.0


def test_the_output_probe_leaves_nothing_behind(tmp_path) -> None:
    target = tmp_path / "a" / "b"
    assert common.require_writable_dir(target, "--output") == target
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(common.InputError, match="cannot write there"):
        common.require_writable_dir(Path("/proc/x"), "--output")


@pytest.mark.parametrize(
    "command", [("demo",), ("eval", "x.mcap"), ("experiment",), ("cctc", "figures")]
)
def test_outputs_go_under_the_repository_whatever_the_current_folder(
    command, tmp_path, monkeypatch
) -> None:
    """Figures land in out/<command> beside bags/ (both under CCAV_ROOT), not in the cwd."""
    monkeypatch.setenv("CCAV_ROOT", str(tmp_path / "repo"))
    monkeypatch.chdir(tmp_path)
    arguments = cli.build_parser().parse_args(list(command))
    name = "eval" if command[0] == "eval" else command[0]
    assert common.output_dir(arguments) == tmp_path / "repo" / "out" / name
    assert common.bags_dir() == tmp_path / "repo" / "bags"
    given = cli.build_parser().parse_args([*command, "--output", "mine"])
    assert common.output_dir(given) == Path("mine")
