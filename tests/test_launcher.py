"""The launcher starts a graph of real node processes, supervises it (restarts with backoff and a
budget, or stops all on failure) and stops it with no orphans left."""

from __future__ import annotations

import os
import pathlib
import signal
import subprocess
import sys
from dataclasses import replace

import pytest
from conftest import graph_node_names, pid_alive, start_graph, tree_cpu_s, wait_for

from ccav_bringup.bag import bag_info
from ccav_bringup.launcher import Launcher, Process, RestartPolicy
from ccav_ros.runtime import EXIT_NO_DISCOVERY_RANGE

GRAPH = {
    "/ccav/ratemap",
    "/ccav/router",
    "/ccav/allocator",
    "/ccav/bs_0/cell_controller",
    "/ccav/bs_1/cell_controller",
    "/ccav/recorder",
}


def start_launcher(tmp_path: pathlib.Path, *options: str) -> subprocess.Popen:
    return start_graph(tmp_path, "--bag", str(tmp_path / "graph.mcap"), *options)


def children(pid: int, standbys: bool = False) -> list[int]:
    """The node processes a launcher started (and, when `standbys`, its warm standbys). A child
    still between fork and exec (a standby being started) has the launcher's own command line:
    it is no node process yet."""
    path = pathlib.Path(f"/proc/{pid}/task/{pid}/children")
    found = [int(p) for p in path.read_text().split()] if path.exists() else []
    launcher = pathlib.Path(f"/proc/{pid}/cmdline").read_bytes()
    commands = {p: pathlib.Path(f"/proc/{p}/cmdline").read_bytes() for p in found}
    return [
        p
        for p, command in commands.items()
        if command != launcher and (standbys or b"--standby" not in command)
    ]


def environment_of(pid: int) -> dict[str, str]:
    raw = pathlib.Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
    return dict(item.decode().split("=", 1) for item in raw if b"=" in item)


@pytest.mark.ros
def test_launcher_starts_every_node_as_a_process_and_sigint_stops_all(ros_probe, tmp_path) -> None:
    launcher = start_launcher(tmp_path, "--compose", "none")
    try:
        wait_for(
            lambda: graph_node_names(ros_probe) >= GRAPH,
            what="the whole graph",
            progress=lambda: tree_cpu_s(launcher.pid),
        )
        pids = children(launcher.pid)
        assert len(pids) == len(GRAPH), [  # one process per node, one controller per BS
            pathlib.Path(f"/proc/{p}/cmdline").read_bytes()[:200] for p in pids
        ]
        for pid in pids:
            assert environment_of(pid)["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"
            assert environment_of(pid)["ROS_DOMAIN_ID"] == os.environ["ROS_DOMAIN_ID"]
        wait_for(
            lambda: len(children(launcher.pid, standbys=True)) == len(GRAPH) + 2,
            what="the standbys of the router and the rate map",
        )
        pids = children(launcher.pid, standbys=True)
        launcher.send_signal(signal.SIGINT)
        assert launcher.wait(timeout=60) == 0, (tmp_path / "launcher.log").read_text()
        assert not [pid for pid in pids if pid_alive(pid)]  # the standby too
    finally:
        launcher.kill()
    info = bag_info(tmp_path / "graph.mcap")
    assert info.complete  # the recorder finalised the file on the way down


@pytest.mark.ros
@pytest.mark.parametrize("compose, processes", [("all", 2), ("controllers", 5)])
def test_composed_graph_has_the_same_nodes_in_fewer_processes(
    ros_probe, tmp_path, compose, processes
) -> None:
    """--compose all: one container + the recorder; controllers (the default): every controller
    in one container, the rate map, router, allocator and recorder alone."""
    launcher = start_launcher(
        tmp_path, *(("--compose", compose) if compose != "controllers" else ())
    )
    try:
        wait_for(lambda: graph_node_names(ros_probe) >= GRAPH, what="the composed graph")
        pids = children(launcher.pid)
        assert len(pids) == processes
        launcher.send_signal(signal.SIGTERM)
        assert launcher.wait(timeout=60) == 0, (tmp_path / "launcher.log").read_text()
        assert not [pid for pid in pids if pid_alive(pid)]
    finally:
        launcher.kill()
    assert bag_info(tmp_path / "graph.mcap").complete


@pytest.mark.ros
def test_with_stop_on_failure_a_node_that_dies_stops_the_graph(ros_probe, tmp_path) -> None:
    launcher = start_launcher(tmp_path, "--stop-on-failure")
    try:
        wait_for(
            lambda: graph_node_names(ros_probe) >= GRAPH,
            what="the whole graph",
            progress=lambda: tree_cpu_s(launcher.pid),
        )
        pids = children(launcher.pid)
        router = next(
            pid for pid in pids if "router_node" in pathlib.Path(f"/proc/{pid}/cmdline").read_text()
        )
        os.kill(router, signal.SIGKILL)
        assert launcher.wait(timeout=60) == 1
        assert not [pid for pid in pids if pid_alive(pid)]
    finally:
        launcher.kill()
    log = (tmp_path / "launcher.log").read_text()
    assert "/ccav/router" in log and "killed by signal 9" in log
    assert bag_info(tmp_path / "graph.mcap").complete


@pytest.mark.ros
def test_a_node_refuses_to_start_without_a_discovery_range(tmp_path) -> None:
    from ccav_bringup.launcher import find_executable
    from ccav_ros.runtime import EXIT_NO_DISCOVERY_RANGE

    environment = {k: v for k, v in os.environ.items() if k != "ROS_AUTOMATIC_DISCOVERY_RANGE"}
    result = subprocess.run(
        [find_executable("ccav_router", "router_node")],
        env=environment,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == EXIT_NO_DISCOVERY_RANGE
    assert "ROS_AUTOMATIC_DISCOVERY_RANGE is not set" in result.stderr


# ---------------------------------------------------------------------- supervision, no ROS
SERVE = "import signal, time; signal.signal(signal.SIGINT, lambda *_: exit(0)); time.sleep(60)"  # a node


def python_process(label: str, code: str, **options) -> Process:
    return Process(label, [sys.executable, "-c", code], **options)


def test_a_dying_process_is_restarted_with_backoff_until_its_budget_is_spent(
    tmp_path, capfd
) -> None:
    """It dies at once every time: restarted max_restarts times with doubling delays, then the
    launcher gives up, says so and stops the rest; a sibling is never restarted."""
    starts = tmp_path / "starts"
    crasher = python_process(
        "crasher",
        f"import time; open({str(starts)!r}, 'a').write(f'{{time.monotonic()}}\\n'); "
        "raise SystemExit(3)",
        respawn=True,
    )
    sibling = python_process("sibling", SERVE, respawn=True)
    policy = RestartPolicy(initial_delay_s=0.05, max_delay_s=0.2, max_restarts=4, window_s=30.0)
    launcher = Launcher([crasher, sibling], grace_period_s=5.0, restart_policy=policy)
    launcher.start()
    sibling_pid = sibling.popen.pid
    assert launcher.wait(poll_period_s=0.01) == 1
    started = [float(line) for line in starts.read_text().split()]
    assert len(started) == 1 + policy.max_restarts
    gaps = [b - a for a, b in zip(started, started[1:])]
    assert all(
        gap >= policy.delay_s(i) for i, gap in enumerate(gaps)
    )  # 0.05, 0.1, 0.2, 0.2 s at least
    assert (
        sibling.popen.pid == sibling_pid and not sibling.restarts_s and not pid_alive(sibling_pid)
    )
    err = capfd.readouterr().err
    assert "crasher" in err and "exit status 3" in err and "restarting in 0.05 s" in err
    assert "giving up after 4 restarts within 30 s" in err


def test_supervision_restarts_only_what_died_and_the_graph_keeps_running(tmp_path) -> None:
    """One death, one restart; the job's clean exit then ends the graph normally (status 0)."""
    flag = tmp_path / "died_once"
    flaky = python_process(
        "flaky",
        f"import os, time, pathlib; f = pathlib.Path({str(flag)!r})\n"
        "if not f.exists(): f.touch(); os._exit(1)\n" + SERVE,
        respawn=True,
    )
    job = python_process("job", "import time; time.sleep(1.5)", ends_graph=True)
    launcher = Launcher(
        [flaky, job], grace_period_s=5.0, restart_policy=RestartPolicy(initial_delay_s=0.05)
    )
    launcher.start()
    first_pid = flaky.popen.pid
    assert launcher.wait(poll_period_s=0.01) == 0
    assert len(flaky.restarts_s) == 1 and flaky.popen.pid != first_pid
    assert not pid_alive(flaky.popen.pid)


@pytest.mark.parametrize("case", ["stop_on_failure", "configuration_refused", "job_failed"])
def test_deaths_that_are_never_restarted_stop_the_graph(case) -> None:
    """Supervision off; a node refusing its configuration (exit 78); a job that fails."""
    status = EXIT_NO_DISCOVERY_RANGE if case == "configuration_refused" else 2
    dying = python_process(
        "dying",
        f"raise SystemExit({status})",
        respawn=case != "job_failed",
        ends_graph=case == "job_failed",
    )
    policy = None if case == "stop_on_failure" else RestartPolicy(initial_delay_s=0.01)
    launcher = Launcher(
        [dying, python_process("other", SERVE, respawn=True)],
        grace_period_s=5.0,
        restart_policy=policy,
    )
    launcher.start()
    assert launcher.wait(poll_period_s=0.01) == 1
    assert not dying.restarts_s and f"exit status {status}" in launcher.failure


def test_a_launcher_that_ignores_sigint_still_stops_its_children_with_it(capfd) -> None:
    """A launcher started with SIGINT ignored (nohup, a background job) does not pass that on:
    a node still starting up when the graph stops ends on SIGINT, not after the grace period."""
    dying = python_process("dying", "raise SystemExit(2)", respawn=True)
    starting = python_process("starting", "import time; time.sleep(0.5)\n" + SERVE, respawn=True)
    launcher = Launcher([dying, starting], grace_period_s=5.0, restart_policy=None)
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        launcher.start()
        assert launcher.wait(poll_period_s=0.01) == 1
    finally:
        signal.signal(signal.SIGINT, previous)
    # ended by SIGINT: in its sleep (-SIGINT), or in the interpreter's start-up, where an
    # unhandled KeyboardInterrupt exits with status 1; SIGINT ignored, it would run on until
    # the grace period's SIGTERM ("did not stop")
    assert starting.popen.returncode in (-signal.SIGINT, 1)
    assert "did not stop" not in capfd.readouterr().err


@pytest.mark.parametrize("death", ["kill -9", "exit status 1"])
def test_the_fleet_job_is_restarted_when_it_dies_and_its_clean_exit_ends_the_graph(
    tmp_path, death
) -> None:
    """The graph's fleet, as planned for `ccav launch`, played by a small job: killed (or
    failing) in its first life, it is restarted, and its second life's exit 0 ends the graph
    normally while a node keeps running throughout."""
    from ccav_bringup.graph import ccav_graph, default_params_file
    from ccav_bringup.launcher import plan_processes

    specs = ccav_graph(range(1), default_params_file(), fleet={}, state_dir=tmp_path)
    (fleet,) = [p for p in plan_processes(specs) if p.ends_graph]
    assert fleet.label == "/ccav/fleet" and fleet.respawn
    (spec,) = [s for s in specs if s.ends_graph]  # where a restarted fleet finds its trips
    assert pathlib.Path(spec.parameters["trip_journal_path"]).parent == tmp_path
    lives = tmp_path / "lives"
    die = "os.kill(os.getpid(), signal.SIGKILL)" if death == "kill -9" else "raise SystemExit(1)"
    job = replace(
        fleet,
        command=[
            sys.executable,
            "-c",
            f"import os, pathlib, signal; f = pathlib.Path({str(lives)!r})\n"
            "f.write_text(f.read_text() + 'x' if f.exists() else 'x')\n"
            f"if len(f.read_text()) == 1: {die}\n",
        ],
    )
    node = python_process("node", SERVE, respawn=True)
    launcher = Launcher(
        [node, job], grace_period_s=5.0, restart_policy=RestartPolicy(initial_delay_s=0.01)
    )
    launcher.start()
    node_pid = node.popen.pid
    assert launcher.wait(poll_period_s=0.01) == 0 and launcher.stop_reason == "job done"
    assert lives.read_text() == "xx" and len(job.restarts_s) == 1
    assert node.popen.pid == node_pid and not node.restarts_s


def test_a_job_that_gave_up_is_not_restarted() -> None:
    """Exit 69 (ccav_ros.runtime.EXIT_GAVE_UP: the fleet without a cell map after its survey):
    a restart would only survey and wait again."""
    from ccav_ros.runtime import EXIT_GAVE_UP

    job = python_process("job", f"raise SystemExit({EXIT_GAVE_UP})", respawn=True, ends_graph=True)
    launcher = Launcher(
        [job, python_process("other", SERVE, respawn=True)],
        grace_period_s=5.0,
        restart_policy=RestartPolicy(initial_delay_s=0.01),
    )
    launcher.start()
    assert launcher.wait(poll_period_s=0.01) == 1
    assert not job.restarts_s and f"exit status {EXIT_GAVE_UP}" in launcher.failure


def test_a_restart_wakes_the_warm_standby_and_a_new_one_is_prepared(tmp_path) -> None:
    """The standby has started (and imported) before the death; the restart only wakes it."""
    log = tmp_path / "log"
    node = (
        f"import os, sys; open({str(log)!r}, 'a').write(f'{{os.getpid()}} {{sys.argv[1]}}\\n'); "
        + SERVE
    )
    standby = (
        f"import os, sys; open({str(log)!r}, 'a').write(f'{{os.getpid()}} waiting\\n'); "
        "line = sys.stdin.readline()\nif not line: raise SystemExit(0)\n"
        f"open({str(log)!r}, 'a').write(f'{{os.getpid()}} woken\\n'); " + SERVE
    )
    process = Process(
        "node",
        [sys.executable, "-c", node, "fresh"],
        respawn=True,
        standby_command=[sys.executable, "-c", standby],
    )
    launcher = Launcher(
        [process],
        grace_period_s=5.0,
        restart_policy=RestartPolicy(initial_delay_s=0.01),
        standby_delay_s=0.3,
    )
    launcher.start()
    first = process.popen.pid
    supervise = launcher.poll  # what wait() does each period, here step by step
    wait_for(
        lambda: supervise() or (process.standby and "waiting" in log.read_text()),
        10.0,
        0.01,
        "a standby",
    )
    spare = process.standby.pid
    os.kill(first, signal.SIGKILL)
    wait_for(lambda: supervise() or process.popen.pid == spare, 5.0, 0.01, "the standby woken")
    wait_for(
        lambda: supervise() or (process.standby and process.standby.pid != spare),
        5.0,
        0.01,
        "the next standby",
    )
    next_spare = process.standby.pid
    assert launcher.stop() == 0
    lines = log.read_text().split("\n")
    assert (
        f"{first} fresh" in lines and f"{spare} woken" in lines and f"{next_spare} waiting" in lines
    )
    assert f"{next_spare} woken" not in lines  # stopped without starting
    assert not any(pid_alive(p) for p in (first, spare, next_spare))


def test_with_an_output_every_line_of_every_child_and_of_the_launcher_goes_there() -> None:
    """The CLI's progress line stays clean: the children's stdout and stderr (merged, line by
    line, unbuffered) and the launcher's own messages all pass through `output`."""
    lines: list[str] = []
    talker = python_process(
        "talker",
        "import sys; print('to stdout'); print('to stderr', file=sys.stderr); raise SystemExit(4)",
        respawn=True,
    )
    job = python_process("job", "import time; time.sleep(1.0)", ends_graph=True)
    launcher = Launcher(
        [talker, job],
        grace_period_s=5.0,
        restart_policy=RestartPolicy(initial_delay_s=5.0),  # not restarted before the job ends
        output=lines.append,
    )
    launcher.start()
    assert launcher.wait(poll_period_s=0.01) == 1  # the talker's own exit status 4 at the stop
    assert "to stdout\n" in lines and "to stderr\n" in lines
    assert any("talker" in line and "exit status 4" in line for line in lines)


def test_log_levels_reach_each_process_and_a_container_takes_its_most_verbose_nodes() -> None:
    from ccav_bringup.graph import ccav_graph, default_params_file
    from ccav_bringup.launcher import NodeSpec, plan_processes

    specs = ccav_graph(range(2), default_params_file(), fleet={}, quiet=True)
    assert {s.name: s.log_level for s in specs if s.ends_graph} == {"fleet": ""}  # its milestones
    assert {s.log_level for s in specs if not s.ends_graph} == {"warn"}
    processes = {p.label: p.command for p in plan_processes(specs, "controllers")}
    router = processes["/ccav/router"]
    assert router[router.index("--log-level") + 1] == "warn"
    assert processes["component_container[2 nodes]"][-3:] == ["--ros-args", "--log-level", "warn"]
    assert "--log-level" not in processes["/ccav/fleet"]
    composed = plan_processes(specs, "all")[0]  # the fleet runs alone: the rest stays quiet
    assert composed.command[-3:] == ["--ros-args", "--log-level", "warn"]
    loud = [replace(specs[0], log_level="info"), *specs[1:3]]
    assert plan_processes(loud, "all")[0].command[-1] == "info"
    assert "--log-level" not in ccav_graph(range(2), default_params_file())[0].ros_args()
    with pytest.raises(ValueError, match="log_level"):
        NodeSpec("p", "e", "m:C", "n", log_level="loud")


def test_a_node_that_sigint_does_not_stop_is_asked_for_its_stacks_then_terminated(tmp_path) -> None:
    """The launcher's escalation: SIGINT, then (after the grace period) the stack-dump signal the
    nodes' runtime registers with faulthandler and SIGTERM, never SIGTERM alone to dump."""
    from ccav_bringup import launcher as launcher_module
    from ccav_ros import runtime

    assert launcher_module.STACK_DUMP_SIGNAL == runtime.STACK_DUMP_SIGNAL
    dumped = tmp_path / "dumped"
    stuck = python_process(
        "stuck",
        "import faulthandler, signal, time\n"
        "signal.signal(signal.SIGINT, lambda *_: None)\n"  # a node stuck: SIGINT does nothing
        # as ccav_ros.runtime registers it (to a file here)
        f"faulthandler.register(signal.SIGUSR1, file=open({str(dumped)!r}, 'w'), all_threads=True)\n"
        "open(" + repr(str(tmp_path / "ready")) + ", 'w').close()\n"
        "while True: time.sleep(0.01)\n",
        dumps_stacks=True,
    )
    launcher = Launcher([stuck], grace_period_s=0.5, restart_policy=None)
    launcher.start()
    wait_for(lambda: (tmp_path / "ready").exists(), 30.0, 0.01, "the stuck process")
    assert launcher.stop() == 1
    assert "most recent call first" in dumped.read_text()  # its stacks, before SIGTERM
    assert stuck.popen.returncode == -signal.SIGTERM
