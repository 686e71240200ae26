"""Shared fixtures: the loopback discovery policy, a private ROS_DOMAIN_ID, process helpers."""

from __future__ import annotations

import contextlib
import fcntl
import gc
import os
import pathlib
import subprocess
import sys
import time

import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]
HELPERS = pathlib.Path(__file__).resolve().parent / "helpers"
SMALL_SCENARIO = pathlib.Path(__file__).resolve().parent / "data" / "small_grid.yaml"


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The longest tests first (slow, then those starting nodes; otherwise in collection
    order), so that on several processes (``ccav test``: pytest-xdist) none starts last."""
    items.sort(
        key=lambda item: (not item.get_closest_marker("slow"), not item.get_closest_marker("ros"))
    )


@pytest.fixture(scope="session", autouse=True)
def loopback_discovery() -> None:
    """Every node this suite starts inherits this environment: DDS must stay on loopback."""
    assert os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE") == "LOCALHOST", (
        "run the suite with ./ccav test: ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST is required"
    )


@pytest.fixture(scope="session", autouse=True)
def cell_cache(tmp_path_factory) -> pathlib.Path:
    """One cell cache for the session's CLI runs (shared, never the user's ~/.cache)."""
    directory = tmp_path_factory.mktemp("ccav_cache")
    os.environ["CCAV_CACHE_DIR"] = str(directory)
    return directory / "cells"


@pytest.fixture
def ros_domain(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch):
    """A ROS_DOMAIN_ID no other test (in this or a parallel run) holds, set in os.environ; only
    for tests marked `ros` (the quick tier leaves them out: the mark must be accurate)."""
    if request.node.get_closest_marker("ros") is None:
        pytest.fail("this test starts ROS nodes (ros_domain): mark it pytest.mark.ros")
    with private_domain() as domain_id:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(domain_id))
        yield domain_id


@contextlib.contextmanager
def private_domain():
    """A ROS domain id no other holder of this lock (test, run) has, while in the block."""
    for domain_id in range(10, 100):
        lock = open(f"/tmp/ccav-ros-domain-{domain_id}.lock", "w")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            lock.close()
            continue
        try:
            yield domain_id
        finally:
            lock.close()
        return
    pytest.fail("no free ROS domain id")


@pytest.fixture
def ros_context(ros_domain):
    """An rclpy context of its own on the test's private domain, for nodes created in process."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context, domain_id=ros_domain)
    yield context
    rclpy.shutdown(context=context)
    release_ros_handles()


def ccav(
    *arguments: str,
    stdin: str | None = None,
    cwd: pathlib.Path | None = None,
    timeout_s: float = 300,
) -> subprocess.CompletedProcess:
    """Run the `ccav` CLI in a child process (this interpreter, this environment)."""
    return subprocess.run(
        [sys.executable, "-m", "ccav_bringup.cli", *arguments],
        input=stdin,
        text=True,
        cwd=cwd,
        capture_output=True,
        env=dict(os.environ),
        timeout=timeout_s,
    )


def ccav_in_process(
    *arguments: str, cwd: pathlib.Path | None = None
) -> subprocess.CompletedProcess:
    """`ccav` run in this process (its `main`), for inputs refused before anything starts: the
    same status and output as `ccav()` without a child's start-up (seconds on 2 cores)."""
    import contextlib
    import io

    from ccav_bringup import cli

    out, err = io.StringIO(), io.StringIO()
    previous = os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                cli.main(list(arguments))
                status = 0
            except SystemExit as done:
                status = done.code if isinstance(done.code, int) else 1
    finally:
        os.chdir(previous)
    return subprocess.CompletedProcess(["ccav", *arguments], status, out.getvalue(), err.getvalue())


def run_helper(name: str, *args: str, **popen_options) -> subprocess.Popen:
    """Start tests/helpers/<name>.py as a separate process (a real, separate DDS participant)."""
    return subprocess.Popen(
        [sys.executable, str(HELPERS / f"{name}.py"), *args], env=dict(os.environ), **popen_options
    )


class Deadline:
    """``timeout_s`` from now; with ``progress`` (a function whose value changes while the awaited
    work advances, e.g. ``tree_cpu_s`` of the processes doing it), ``timeout_s`` after its last
    change (a loaded machine is slower, not a failure), at most ``max_extensions`` x
    ``timeout_s`` in all. The default progress is the CPU time of the test's child processes
    (the nodes it started): a wait on them lasts while they work."""

    def __init__(self, timeout_s: float, progress=None, max_extensions: float = 10.0) -> None:
        progress = progress or children_cpu_s
        self.timeout_s, self.progress = timeout_s, progress
        self.started = time.monotonic()
        self.deadline = self.started + timeout_s
        self.limit = self.started + max_extensions * timeout_s
        self.last = progress() if progress else None

    def open(self) -> bool:
        """Whether to go on waiting (the deadline moved on if the work progressed)."""
        if self.progress and (now := self.progress()) != self.last:
            self.last, self.deadline = now, min(self.limit, time.monotonic() + self.timeout_s)
        return time.monotonic() < self.deadline

    def expired(self, what: str) -> AssertionError:
        waited_s = time.monotonic() - self.started
        return AssertionError(
            f"timed out after {waited_s:.1f} s ({self.timeout_s} s without progress) waiting "
            f"for {what}"
        )


def wait_for(
    predicate,
    timeout_s: float = 20.0,
    period_s: float = 0.1,
    what: str = "condition",
    progress=None,
):
    """Poll ``predicate`` until truthy (its value), within a ``Deadline``."""
    deadline = Deadline(timeout_s, progress)
    while deadline.open():
        value = predicate()
        if value:
            return value
        time.sleep(period_s)
    raise deadline.expired(what)


def tree_cpu_s(pid: int, resolution_s: float = 0.5, with_root: bool = True) -> float:
    """CPU seconds used by ``pid`` (unless not ``with_root``) and its living descendants,
    rounded to ``resolution_s`` (a progress measure for ``wait_for`` and ``spin_until``: a
    process tree that computes or starts advances; an idle node's timers take a minute to move
    it)."""
    total_ticks, pending = 0, [pid]
    while pending:
        process = pending.pop()
        try:
            fields = pathlib.Path(f"/proc/{process}/stat").read_text().rsplit(")", 1)[1].split()
            found = pathlib.Path(f"/proc/{process}/task/{process}/children").read_text().split()
        except FileNotFoundError:
            continue
        if with_root or process != pid:
            total_ticks += int(fields[11]) + int(fields[12])  # utime, stime
        pending.extend(map(int, found))
    seconds = total_ticks / os.sysconf("SC_CLK_TCK")
    return round(seconds / resolution_s) * resolution_s


def children_cpu_s() -> float:
    """CPU seconds of this test process's descendants (not its own: it spins while it waits)."""
    return tree_cpu_s(os.getpid(), with_root=False)


def pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:  # a zombie has exited; it only waits to be reaped
        return pathlib.Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
    except FileNotFoundError:
        return False


@pytest.fixture
def ros_probe(ros_domain):
    """A node in the test process, on the test's private domain, to observe the graph."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context, domain_id=ros_domain)
    node = rclpy.create_node("ccav_test_probe", context=context)
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.shutdown(context=context)
        release_ros_handles()


def release_ros_handles() -> None:
    """Collect the test's garbage now: rclpy handles held in reference cycles (an action
    client's, its goals') keep a destroyed node's DDS participant, with its transient-local
    publishers, alive in this process until collected, and the next test on the same domain
    would get their messages."""
    gc.collect()


def graph_node_names(node) -> set[str]:
    return {f"{ns.rstrip('/')}/{name}" for name, ns in node.get_node_names_and_namespaces()}


def spin_until(node, predicate, timeout_s: float = 30.0, what: str = "condition", progress=None):
    """Spin `node` (on its own context) until predicate() is truthy (its value), within a
    ``Deadline``."""
    from rclpy.executors import SingleThreadedExecutor

    executor = SingleThreadedExecutor(context=node.context)
    executor.add_node(node)
    deadline = Deadline(timeout_s, progress)
    try:
        while deadline.open():
            executor.spin_once(timeout_sec=0.05)
            value = predicate()
            if value:
                return value
    finally:
        executor.remove_node(node)
        executor.shutdown()  # its guard conditions now, not in a __del__ after rclpy's shutdown
    raise deadline.expired(what)


def in_process_fleet(context, **parameters):
    """A fleet node in this process on the small test scenario, staying up when its trips are
    done, with ``parameters`` (name=value) set too."""
    from rclpy.parameter import Parameter

    from ccav_sim.fleet_node import FleetNode

    defaults = {"scenario": str(SMALL_SCENARIO), "exit_when_done": False}
    return FleetNode(
        context=context,
        namespace="/ccav",
        parameter_overrides=[
            Parameter(name, value=value) for name, value in (defaults | parameters).items()
        ],
    )


def start_graph(tmp_path: pathlib.Path, *options: str) -> subprocess.Popen:
    """`ccav launch` on the small test scenario, logging to tmp_path/launcher.log."""
    log = open(tmp_path / "launcher.log", "w")
    return subprocess.Popen(
        [
            sys.executable,
            "-m",
            "ccav_bringup.cli",
            "launch",
            "--scenario",
            str(SMALL_SCENARIO),
            *options,
        ],
        env=dict(os.environ),
        stdout=log,
        stderr=subprocess.STDOUT,
    )


def stop_graph(launcher: subprocess.Popen) -> int:
    import signal

    if launcher.poll() is None:
        launcher.send_signal(signal.SIGINT)
    try:
        return launcher.wait(timeout=60)
    finally:
        launcher.kill()


class Recorder:
    """Stands in for a publisher: keeps what is published."""

    def __init__(self) -> None:
        self.messages: list = []

    def publish(self, message) -> None:
        self.messages.append(message)


def small_grid_node(node_class, context, **parameters):
    """A ``node_class`` node in ``context`` on the small grid scenario, with ``parameters``."""
    from rclpy.parameter import Parameter

    overrides = [Parameter("scenario", value=str(SMALL_SCENARIO))] + [
        Parameter(k, value=v) for k, v in parameters.items()
    ]
    return node_class(context=context, parameter_overrides=overrides)
