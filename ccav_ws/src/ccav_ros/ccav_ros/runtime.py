"""Process runtime shared by every CCAV node: the loopback guard, signals, spinning.

A node process (or a component container holding several nodes) is started with `run_nodes`,
which refuses to start DDS without an explicit discovery range, turns SIGINT/SIGTERM into a
clean shutdown (each node's `close()` runs, so a recorder finalises its file), and returns
the process exit status.
"""

from __future__ import annotations

import faulthandler
import os
import signal
import sys
import threading
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import rclpy
from rclpy.executors import ExternalShutdownException, MultiThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

STACK_DUMP_SIGNAL = (
    signal.SIGUSR1
)  # every thread's stack to stderr (ccav_bringup.launcher sends it)
DISCOVERY_RANGE_VARIABLE = "ROS_AUTOMATIC_DISCOVERY_RANGE"
# 78: the launcher never restarts a node refusing its configuration
EXIT_CONFIGURATION_REFUSED = os.EX_CONFIG
EXIT_NO_DISCOVERY_RANGE = EXIT_CONFIGURATION_REFUSED
# 69: nor a job that gave up on its work (the fleet without a cell map after its survey): a
# restart would only do the same again
EXIT_GAVE_UP = os.EX_UNAVAILABLE
DISCOVERY_RANGE_HELP = (
    f"{DISCOVERY_RANGE_VARIABLE} is not set: refusing to start DDS, whose default discovery "
    "multicasts on every interface. Set it to LOCALHOST (what ./ccav does), or to SUBNET for "
    "an explicit multi-host deployment (README, 'Multi-host use')."
)

NodeFactory = Callable[[], Node]


@dataclass(frozen=True)
class WarmStandby:
    """A standby process's nodes: ``prepare`` creates the nodes that spin until ``woken``
    answers True (start: ``wake`` creates the process's nodes from them, then they are
    destroyed) or False (exit 0); ``woken`` answers None while it should wait."""

    prepare: Callable[[], list[Node]]
    wake: Callable[[list[Node]], list[Node]]
    woken: Callable[[], bool | None]


_STOP = threading.Event()  # the one stop mechanism: set by a signal or by a node's request
_STOP_STATUS: list[int] = []


def request_stop(exit_status: int = 0) -> None:
    """Ask run_nodes to stop this process cleanly with `exit_status` (a node whose job ended;
    SIGINT/SIGTERM ask with 0). Safe from signal handlers and any thread."""
    _STOP_STATUS.append(exit_status)
    _STOP.set()


def stopping() -> bool:
    """Whether this process was asked to stop (work that can be skipped should be)."""
    return _STOP.is_set()


class DiscoveryRangeNotSet(RuntimeError):
    """The environment does not say how far DDS discovery may reach."""


def require_discovery_range(environ: os._Environ[str] | dict[str, str] = os.environ) -> str:
    """Return the configured discovery range, or raise when it is unset or empty."""
    value = environ.get(DISCOVERY_RANGE_VARIABLE, "").strip()
    if not value:
        raise DiscoveryRangeNotSet(DISCOVERY_RANGE_HELP)
    return value


def run_nodes(
    factories: Sequence[NodeFactory] | WarmStandby,
    args: Sequence[str] | None = None,
    threads: int = 1,
) -> int:
    """Create the nodes (a WarmStandby's after its wake), spin them until SIGINT/SIGTERM, close
    them cleanly; return the status."""
    try:
        require_discovery_range()
    except DiscoveryRangeNotSet as error:
        print(f"[ccav] {error}", file=sys.stderr)
        return EXIT_NO_DISCOVERY_RANGE
    rclpy.init(
        args=list(sys.argv if args is None else args),
        signal_handler_options=SignalHandlerOptions.NO,
    )
    _STOP.clear()
    _STOP_STATUS.clear()
    previous = {
        s: signal.signal(s, lambda _signum, _frame: request_stop())
        for s in (signal.SIGINT, signal.SIGTERM)
    }
    # the launcher sends STACK_DUMP_SIGNAL to a process its SIGINT did not stop within the grace
    # period, before SIGTERM: every thread's stack goes to stderr at once (a C-level handler, so
    # also when the main thread is stuck in C). Not on SIGTERM itself: reading the stacks of
    # running threads can crash the process (a router asked to stop by SIGTERM died with SIGSEGV
    # in the dump while a thread ran numpy)
    faulthandler.register(STACK_DUMP_SIGNAL, all_threads=True)
    nodes: list[Node] = []
    executor = (
        MultiThreadedExecutor(num_threads=threads) if threads > 1 else rclpy.get_global_executor()
    )
    status = 0
    try:
        if isinstance(factories, WarmStandby):
            if not _spin_standby(factories, executor, nodes):
                return status
        else:
            for factory in factories:
                nodes.append(factory())
                executor.add_node(nodes[-1])
        _align_timers(nodes)
        while not _STOP.is_set() and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as error:  # a node failed to start or raised while spinning
        print(f"[ccav] node failure: {type(error).__name__}: {error}", file=sys.stderr)
        traceback.print_exc()
        status = 1
    finally:
        for node in reversed(nodes):
            close = getattr(node, "close", None)
            if callable(close):
                try:
                    close()
                except Exception as error:
                    print(f"[ccav] {node.get_name()}: close failed: {error}", file=sys.stderr)
                    status = status or 1
            executor.remove_node(node)
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
        if _STOP_STATUS:
            status = status or max(_STOP_STATUS)
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        faulthandler.unregister(STACK_DUMP_SIGNAL)
    return status


def _spin_standby(standby: WarmStandby, executor, nodes: list[Node]) -> bool:
    """Spin the standby's prepared nodes until the wake; then the woken nodes replace them in
    ``nodes`` and the executor. False: not woken (end of input or a stop)."""
    nodes.extend(standby.prepare())
    for node in nodes:
        executor.add_node(node)
    while (woken := standby.woken()) is None and not _STOP.is_set() and rclpy.ok():
        executor.spin_once(timeout_sec=0.05)
    if not woken or _STOP.is_set():
        return False
    prepared = list(nodes)
    nodes.clear()
    for node in standby.wake(prepared):
        nodes.append(node)
        executor.add_node(node)
    for node in prepared:
        executor.remove_node(node)
        node.destroy_node()
    return True


def _align_timers(nodes: Sequence[Node]) -> None:
    """Restart every timer now, so timers of equal period (each node's 1 Hz diagnostics and
    periodic work) fire together: one executor wake-up (one wait-set build, the executor's main
    idle cost) per period for all the nodes of a container, not one per timer."""
    for node in nodes:
        for timer in node.timers:
            timer.reset()


def main_for(node_class: type[Node]) -> Callable[[], None]:
    """A console-script `main` that runs one node of `node_class` in its own process."""

    def main() -> None:
        sys.exit(run_nodes([node_class]))

    return main
