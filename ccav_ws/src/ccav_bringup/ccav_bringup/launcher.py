"""Starts the CCAV node graph as supervised processes (there is no `ros2 launch` here).

Each node is a `NodeSpec`; by default every node is a process of its own (one controller
process per BS), started like `ros2 run` would (the package's executable with
`--ros-args -r __node:= -r __ns:= --params-file ... -p ...`). Nodes can instead be composed
into component-container processes. SIGINT/SIGTERM stop every child cleanly (SIGINT, then
after a grace period SIGUSR1, so that a stuck node prints every thread's stack, and SIGTERM,
then SIGKILL; the recorder last, so it finalises its file with everything). Children die with
the launcher (PDEATHSIG).

Supervision, like `respawn: true` in a ROS launch file: a child that dies on its own is
reported with its exit status and restarted after an exponential backoff (`RestartPolicy`),
while the others keep running. A child that exceeds its restart budget (or refuses its
configuration, exit status 78, or gives up on its work, 69: `FINAL_EXIT_STATUSES`) ends the
graph with a failure, as does any death when supervision is off (`restart_policy=None`:
`ccav launch --stop-on-failure`). A job (`ends_graph`, the simulated fleet) is supervised the
same way: its clean exit (status 0) ends the graph normally, its death by a signal or a
non-zero status restarts it (what a restarted fleet does with the trips done:
ccav_sim.fleet_node).

A node whose restart must be quick (`standby`: the router and the rate map) gets a warm standby: a component
container that has already started Python and imported the node's modules, and waits on its
stdin; a restart wakes it (a newline) instead of starting a process from nothing, and a new
standby is prepared `standby_delay_s` later, off the critical path.
"""

from __future__ import annotations

import atexit
import contextlib
import ctypes
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field

import yaml

COMPOSE_MODES = ("none", "controllers", "all")
LOG_LEVELS = ("debug", "info", "warn", "error", "fatal")  # rcutils severities, most verbose first
NAMESPACE = "/ccav"
STANDBY_DELAY_S = 5.0  # after the start or a restart, before a (new) warm standby is prepared
STANDBY_NAME = "ccav-standby"  # /proc/<pid>/comm of a waiting standby
# ccav_ros.runtime.STACK_DUMP_SIGNAL (not imported: the launcher stays free of rclpy), sent before
# SIGTERM to a node process that SIGINT did not stop
STACK_DUMP_SIGNAL = signal.SIGUSR1
STACK_DUMP_S = 0.5  # given to the dump before SIGTERM
_PR_SET_PDEATHSIG = 1
# ccav_ros.runtime's EXIT_CONFIGURATION_REFUSED (EX_CONFIG) and EXIT_GAVE_UP (EX_UNAVAILABLE):
# a restart would end the same way
FINAL_EXIT_STATUSES = (os.EX_CONFIG, os.EX_UNAVAILABLE)


@dataclass(frozen=True)
class NodeSpec:
    """One node: how to run it alone (package/executable) and composed (plugin class)."""

    package: str
    executable: str
    plugin: str  # "module:Class", for the component container
    name: str
    namespace: str = NAMESPACE
    params_files: tuple[str, ...] = ()
    parameters: dict = field(default_factory=dict)
    ends_graph: bool = False  # its clean exit (status 0) stops the graph: OnProcessExit -> Shutdown
    respawn: bool = True  # restarted when it dies (a job too: only its clean exit is its end)
    threads: int = (
        1  # executor threads it needs (rclpy's multi-threaded executor polls: only where needed)
    )
    standby: bool = False  # keep a warm standby process for fast restarts (when it runs alone)
    log_level: str = ""  # rcutils severity of its process's loggers ("": the default, info)

    def __post_init__(self) -> None:
        if self.log_level and self.log_level not in LOG_LEVELS:
            raise ValueError(f"log_level must be one of {LOG_LEVELS} or '', not {self.log_level!r}")

    @property
    def fully_qualified_name(self) -> str:
        return f"{self.namespace.rstrip('/')}/{self.name}"

    def ros_args(self) -> list[str]:
        """Node-specific `--ros-args`: remaps, parameter files, then the overrides.

        The overrides go in a parameter file of their own after the others (as `ros2 launch`
        does), because rcl lets a node's entry in a parameter file win over `-p` arguments.
        """
        args = ["--ros-args", "-r", f"__node:={self.name}", "-r", f"__ns:={self.namespace}"]
        if self.log_level:
            args += ["--log-level", self.log_level]
        for params_file in self.params_files:
            args += ["--params-file", params_file]
        if self.parameters:
            args += [
                "--params-file",
                str(_overrides_file(self.fully_qualified_name, self.parameters)),
            ]
        return args


def _overrides_file(node: str, parameters: dict) -> pathlib.Path:
    """A parameter file holding `parameters` for `node` (in a directory removed at exit)."""
    global _OVERRIDES_DIR
    if _OVERRIDES_DIR is None:
        _OVERRIDES_DIR = pathlib.Path(tempfile.mkdtemp(prefix="ccav_params_"))
        atexit.register(shutil.rmtree, _OVERRIDES_DIR, ignore_errors=True)
    path = _OVERRIDES_DIR / (node.strip("/").replace("/", "__") + ".yaml")
    path.write_text(yaml.safe_dump({node: {"ros__parameters": parameters}}))
    return path


_OVERRIDES_DIR: pathlib.Path | None = None


def find_executable(package: str, executable: str) -> str:
    """`<prefix>/lib/<package>/<executable>` on AMENT_PREFIX_PATH (what `ros2 run` runs)."""
    for prefix in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep):
        candidate = pathlib.Path(prefix, "lib", package, executable)
        if prefix and candidate.is_file() and os.access(candidate, os.X_OK):
            return str(candidate)
    raise FileNotFoundError(
        f"no executable {package}/{executable} on AMENT_PREFIX_PATH "
        "(is the workspace built? run ./ccav)"
    )


def _forward_lines(pipe, output: Callable[[str], None]) -> None:
    """Hand each line a child writes to `output` until it closes its end."""
    with pipe:
        for line in iter(pipe.readline, b""):
            output(line.decode(errors="replace"))


def _die_with_parent() -> None:
    """In the child before exec: die with the launcher, and stop on SIGINT, the stop signal,
    even when the launcher's own shell ignores it (nohup, a background job: exec keeps an
    ignored signal ignored, so a child still starting up would miss it for the grace period)."""
    ctypes.CDLL("libc.so.6", use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@dataclass(frozen=True)
class RestartPolicy:
    """Respawn with exponential backoff and a budget (systemd's StartLimitBurst/IntervalSec).

    The n-th restart within `window_s` waits `min(max_delay_s, initial_delay_s * 2 ** (n - 1))`;
    a death after `max_restarts` restarts within `window_s` is final.
    """

    initial_delay_s: float = 0.1
    max_delay_s: float = 5.0
    max_restarts: int = 5
    window_s: float = 60.0

    def delay_s(self, recent_restarts: int) -> float:
        return min(self.max_delay_s, self.initial_delay_s * 2**recent_restarts)


@dataclass
class Process:
    label: str
    command: list[str]
    popen: subprocess.Popen | None = None
    is_recorder: bool = False
    ends_graph: bool = False
    respawn: bool = False
    restarts_s: list[float] = field(default_factory=list)  # monotonic times of its restarts
    restart_at_s: float | None = None  # a restart is scheduled for this monotonic time
    standby_command: list[str] | None = None  # a warm standby of this process, woken on restart
    standby: subprocess.Popen | None = None
    standby_due_s: float | None = None  # prepare a standby at this monotonic time
    dumps_stacks: bool = False  # a CCAV node process: STACK_DUMP_SIGNAL prints its threads' stacks


def plan_processes(specs: Sequence[NodeSpec], compose: str = "none") -> list[Process]:
    """Group the nodes into processes: each alone, or composed into containers."""
    if compose not in COMPOSE_MODES:
        raise ValueError(f"compose must be one of {COMPOSE_MODES}, not {compose!r}")

    def composable(spec: NodeSpec) -> bool:
        if spec.package == "ccav_bringup" or spec.ends_graph:  # the recorder and the job run alone
            return False
        return compose == "all" or (
            compose == "controllers" and spec.executable == "cell_controller_node"
        )

    def container(group: Sequence[NodeSpec], *options: str) -> list[str]:
        # logger levels are the process's: the container's is its most verbose node's
        levels = {s.log_level for s in group}
        level = "" if "" in levels else min(levels, key=LOG_LEVELS.index)
        return [
            find_executable("ccav_bringup", "component_container"),
            *options,
            "--threads",
            str(max(s.threads for s in group)),
            "--nodes",
            json.dumps([asdict(s) for s in group]),
            *(("--ros-args", "--log-level", level) if level else ()),
        ]

    processes = [
        Process(
            spec.fully_qualified_name,
            [find_executable(spec.package, spec.executable), *spec.ros_args()],
            is_recorder=spec.package == "ccav_bringup",
            ends_graph=spec.ends_graph,
            dumps_stacks=True,
            respawn=spec.respawn,
            standby_command=(
                container([spec], "--standby") if spec.standby and spec.respawn else None
            ),
        )
        for spec in specs
        if not composable(spec)
    ]
    grouped = [spec for spec in specs if composable(spec)]
    if grouped:
        processes.insert(
            0,
            Process(
                f"component_container[{len(grouped)} nodes]",
                container(grouped),
                respawn=all(s.respawn for s in grouped),
                dumps_stacks=True,
            ),
        )
    return processes


class Launcher:
    """Starts processes, supervises (restarts) them, stops them cleanly."""

    def __init__(
        self,
        processes: Sequence[Process],
        grace_period_s: float = 10.0,
        environment: dict[str, str] | None = None,
        restart_policy: RestartPolicy | None = RestartPolicy(),
        standby_delay_s: float = STANDBY_DELAY_S,
        output: Callable[[str], None] | None = None,
    ) -> None:
        self.processes = list(processes)
        # None: the children write to this process's stdout/stderr; else each line they write
        # (stdout and stderr merged) is handed to `output`, e.g. a progress display's
        self.output = output
        self.standby_delay_s = standby_delay_s
        self.grace_period_s = grace_period_s
        self.restart_policy = restart_policy
        self.environment = dict(os.environ if environment is None else environment)
        # never start DDS here without an explicit discovery range (loopback by default)
        self.environment.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        if output is not None:  # the children write to a pipe: every line as soon as it is made
            self.environment.setdefault("PYTHONUNBUFFERED", "1")
            self.environment.setdefault("RCUTILS_LOGGING_BUFFERED_STREAM", "1")  # line buffered
        self.failure: str | None = None
        # why wait() returned: "signal", "failure", "job done" (the fleet's clean end), "stop_when"
        self.stop_reason: str | None = None
        self._stopping = False

    def start(self) -> None:
        for process in self.processes:
            process.popen = self._popen(process.command)
            if process.standby_command:
                process.standby_due_s = time.monotonic() + self.standby_delay_s

    def _popen(self, command: list[str], **options) -> subprocess.Popen:
        if self.output is not None:
            options.update(stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        popen = subprocess.Popen(
            command,
            env=self.environment,
            start_new_session=True,
            preexec_fn=_die_with_parent,
            **options,
        )
        if self.output is not None:
            threading.Thread(
                target=_forward_lines, args=(popen.stdout, self.output), daemon=True
            ).start()
        return popen

    def _restart(self, process: Process, now_s: float) -> None:
        """Wake the warm standby if there is one (then prepare the next), else start anew."""
        standby, process.standby = process.standby, None
        if standby is not None and standby.poll() is None:
            try:
                standby.stdin.write(b"start\n")
                standby.stdin.close()
                process.popen = standby
            except OSError:  # it died meanwhile
                process.popen = self._popen(process.command)
        else:
            process.popen = self._popen(process.command)
        if process.standby_command:
            process.standby_due_s = now_s + self.standby_delay_s

    def _prepare_standby(self, process: Process, now_s: float) -> None:
        if (
            process.standby_due_s is not None
            and now_s >= process.standby_due_s
            and not self._stopping
        ):
            process.standby_due_s = None
            process.standby = self._popen(process.standby_command, stdin=subprocess.PIPE)

    def _say(self, text: str) -> None:
        """One line of the launcher's own (through `output` when the children's go there)."""
        if self.output is not None:
            self.output(text)
        else:
            print(text, file=sys.stderr)

    def pids(self) -> list[int]:
        return [p.popen.pid for p in self.processes if p.popen is not None]

    def job_done(self) -> bool:
        """A process whose clean exit ends the graph has exited cleanly."""
        return any(p.ends_graph and p.popen and p.popen.poll() == 0 for p in self.processes)

    def poll(self) -> str | None:
        """Restart what died (when due); return why the graph must stop, or None while it runs."""
        now_s = time.monotonic()
        for process in self.processes:
            self._prepare_standby(process, now_s)
            if process.restart_at_s is not None:
                if now_s >= process.restart_at_s:
                    process.restart_at_s = None
                    process.restarts_s.append(now_s)
                    woken = process.standby is not None
                    self._restart(process, now_s)
                    self._say(
                        f"[ccav launch] restarted {process.label} (pid {process.popen.pid}"
                        f"{', warm standby' if woken else ''})"
                    )
                continue
            status = process.popen.poll() if process.popen else None
            if status is None or self._stopping or (process.ends_graph and status == 0):
                continue
            how = f"killed by signal {-status}" if status < 0 else f"exit status {status}"
            died = f"{process.label} (pid {process.popen.pid}) exited unexpectedly: {how}"
            policy = self.restart_policy
            # e.g. EX_CONFIG: the node refused its configuration (ccav_ros.runtime's loopback guard)
            if policy is None or not process.respawn or status in FINAL_EXIT_STATUSES:
                return died
            process.restarts_s = [t for t in process.restarts_s if now_s - t < policy.window_s]
            recent = len(process.restarts_s)
            if recent >= policy.max_restarts:
                return f"{died}; giving up after {recent} restarts within {policy.window_s:g} s"
            delay_s = policy.delay_s(recent)
            process.restart_at_s = now_s + delay_s
            self._say(
                f"[ccav launch] {died}; restarting in {delay_s:.2f} s (restart {recent + 1} of at most "
                f"{policy.max_restarts} within {policy.window_s:g} s)"
            )
        return None

    def wait(self, stop_when: Callable[[], bool] | None = None, poll_period_s: float = 0.1) -> int:
        """Supervise until a signal, a final failure, or `stop_when()`; return the status."""
        stop_signal: list[int] = []
        handlers = {
            s: signal.signal(s, lambda signum, _f: stop_signal.append(signum))
            for s in (signal.SIGINT, signal.SIGTERM)
        }
        self.stop_reason = "signal"
        try:
            while not stop_signal:
                self.failure = self.poll()
                if self.failure:
                    self.stop_reason = "failure"
                    break
                if self.job_done():
                    self.stop_reason = "job done"
                    break
                if stop_when is not None and stop_when():
                    self.stop_reason = "stop_when"
                    break
                time.sleep(poll_period_s)
        finally:
            for signum, handler in handlers.items():
                signal.signal(signum, handler)
        if self.failure:
            self._say(f"[ccav launch] {self.failure}; stopping the graph")
        status = self.stop()
        return 1 if self.failure else status

    def stop(self) -> int:
        """SIGINT every node process, then the recorder; escalate after the grace period."""
        self._stopping = True
        for process in self.processes:
            process.restart_at_s = process.standby_due_s = None
            if process.standby is not None:
                process.standby.stdin.close()  # end of input: a standby exits without starting
        nodes = [p for p in self.processes if p.popen and not p.is_recorder]
        recorders = [p for p in self.processes if p.popen and p.is_recorder]
        status = 0
        for group in (nodes, recorders):
            for process in group:
                if process.popen.poll() is None:
                    process.popen.send_signal(signal.SIGINT)
            for process in group:
                status = max(status, self._reap(process))
        for process in self.processes:
            if process.standby is not None:
                try:
                    process.standby.wait(timeout=self.grace_period_s)
                except subprocess.TimeoutExpired:
                    process.standby.kill()
                    process.standby.wait()
        return status

    def _reap(self, process: Process) -> int:
        for escalate in (signal.SIGTERM, signal.SIGKILL):
            try:
                code = process.popen.wait(timeout=self.grace_period_s)
                break
            except subprocess.TimeoutExpired:
                self._say(f"[ccav launch] {process.label} did not stop; sending {escalate.name}")
                if escalate == signal.SIGTERM and process.dumps_stacks:  # why it is stuck
                    process.popen.send_signal(STACK_DUMP_SIGNAL)
                    with contextlib.suppress(subprocess.TimeoutExpired):  # written before
                        process.popen.wait(timeout=STACK_DUMP_S)  # SIGTERM can end it
                    if process.popen.poll() is not None:
                        code = process.popen.returncode
                        break
                process.popen.send_signal(escalate)
        else:
            code = process.popen.wait()
        return 0 if code == 0 else 1
