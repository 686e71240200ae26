"""The CLI's progress monitor (ROS shell of `ccav_bringup.progress`): a node of its own
context, spun on a thread of the `ccav demo` / `ccav launch --simulate` process, that reads the
fleet's /diagnostics and draws the run's phase on a `ProgressDisplay`.

It only displays (nothing the graph decides depends on it), publishes nothing (no /rosout, no
parameter services) and stops with the graph."""

from __future__ import annotations

import threading

from ccav_bringup.progress import ProgressDisplay, fleet_status

FLEET_STATUS_NAME = "/ccav/fleet"  # DiagnosticStatus.name of the fleet (its fully qualified name)


class ProgressMonitor:
    """`start()` subscribes to /diagnostics on a thread; `stop()` ends it (idempotent)."""

    def __init__(self, display: ProgressDisplay) -> None:
        self.display = display
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._ready = threading.Event()
        self.error: str | None = None  # why it could not run (the run goes on without it)

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name="ccav-progress", daemon=True)
        self._thread.start()
        self._ready.wait()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
            self._thread = None
        self.display.close()

    def _run(self) -> None:
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions

        from ccav_ros.qos import STREAM_QOS

        context = rclpy.Context()
        try:
            rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
            node = rclpy.create_node(
                "cli_progress",
                namespace="/ccav",
                context=context,
                enable_rosout=False,
                start_parameter_services=False,
            )
        except Exception as error:  # e.g. a bad ROS_DOMAIN_ID: the graph reports it itself
            self.error = f"{type(error).__name__}: {error}"
            self._ready.set()
            return
        self._ready.set()
        node.create_subscription(DiagnosticArray, "/diagnostics", self._on_diagnostics, STREAM_QOS)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        try:
            while not self._stop.is_set() and context.ok():
                executor.spin_once(timeout_sec=0.1)
        finally:
            executor.shutdown()
            node.destroy_node()
            context.try_shutdown()

    def _on_diagnostics(self, message) -> None:
        for status in message.status:
            if status.name == FLEET_STATUS_NAME:
                progress = fleet_status({kv.key: kv.value for kv in status.values})
                if progress is not None:
                    self.display.update(progress)
