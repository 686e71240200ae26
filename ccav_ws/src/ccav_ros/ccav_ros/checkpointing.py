"""Periodic checkpoints of a node's core state, restored when the node starts (after a crash).

`PeriodicCheckpoint` restores once at construction (a missing file: start empty; an invalid
one: log an error, count `rejected_checkpoint_<reason>` in /diagnostics and start empty: never
half-loaded), then every `period_s` copies the state when it changed (on the executor thread,
a memory copy) and writes it on a background thread (ccav_core.checkpoint: atomic rename,
versioned, checksummed; signed and verified with `signer`/`verifier`, e.g. the node's key with
security on), and writes a last one on `close()`. A kill -9 therefore loses what
arrived since the last completed write: at most `period_s` plus one write.
"""

from __future__ import annotations

import pathlib
import threading
import time
from collections.abc import Callable

from rclpy.node import Node

from ccav_core import checkpoint
from ccav_ros.diagnostics import DiagnosticCounters

StateGetter = Callable[
    [], tuple[object, dict, dict]
]  # -> (revision: any comparable, arrays, metadata)
StateSetter = Callable[
    [dict, dict], None
]  # (arrays, metadata); raises ValueError when they do not fit


class PeriodicCheckpoint:
    """Checkpoint `get_state()` to `path` every `period_s` when its revision changed."""

    def __init__(
        self,
        node: Node,
        diagnostics: DiagnosticCounters,
        path: str,
        kind: str,
        period_s: float,
        get_state: StateGetter,
        set_state: StateSetter,
        signer: checkpoint.Signer | None = None,
        verifier: checkpoint.Verifier | None = None,
    ) -> None:
        self._node, self._diagnostics = node, diagnostics
        self._signer, self._verifier = signer, verifier
        self.path, self._kind, self._get_state = pathlib.Path(path), kind, get_state
        self._saved_revision: object = None
        self._writer: threading.Thread | None = None
        self._outcome: tuple[object, int, float] | OSError | None = None
        self._restore(set_state)
        node.create_timer(period_s, self._save_async)

    def _restore(self, set_state: StateSetter) -> None:
        log = self._node.get_logger()
        try:
            arrays, metadata = checkpoint.load(self.path, self._kind, self._verifier)
            set_state(arrays, metadata)
        except checkpoint.CheckpointError as error:
            if error.reason == "missing":
                log.info(f"no checkpoint at {self.path}: starting empty")
                return
            self._reject(error.reason, error)
            return
        except ValueError as error:  # a valid file whose content does not fit this configuration
            self._reject("content", error)
            return
        self._saved_revision = self._get_state()[0]
        self._diagnostics.values["checkpoint_restored_revision"] = str(self._saved_revision)
        log.info(f"restored {self._kind} from {self.path} (revision {self._saved_revision})")

    def _reject(self, reason: str, error: Exception) -> None:
        self._diagnostics.increment(f"rejected_checkpoint_{reason}")
        self._node.get_logger().error(f"ignoring checkpoint ({reason}): {error}; starting empty")

    def _save_async(self) -> None:
        if self._writer is not None:
            if self._writer.is_alive():
                return  # the previous write is still running; the next period catches up
            self._report()
        revision, arrays, metadata = self._get_state()
        if revision == self._saved_revision:
            return
        arrays = {name: value.copy() for name, value in arrays.items()}  # a consistent copy
        self._writer = threading.Thread(
            target=self._write, args=(revision, arrays, metadata), daemon=True
        )
        self._writer.start()

    def _write(self, revision: object, arrays: dict, metadata: dict) -> None:
        """Write one checkpoint (any thread); the outcome goes to /diagnostics in `_report`."""
        started = time.perf_counter()
        try:
            size = checkpoint.save(self.path, self._kind, arrays, metadata, self._signer)
        except OSError as error:
            self._outcome = error
            self._node.get_logger().error(
                f"checkpoint write to {self.path} failed: {error}", throttle_duration_sec=10.0
            )
            return
        self._saved_revision = revision
        self._outcome = (revision, size, time.perf_counter() - started)

    def _report(self) -> None:
        """Counters of the last finished write (on the executor thread, which publishes them)."""
        outcome, self._outcome, self._writer = self._outcome, None, None
        if isinstance(outcome, OSError):
            self._diagnostics.increment("error_checkpoint_write")
        elif outcome is not None:
            revision, size, elapsed_s = outcome
            self._diagnostics.increment("checkpoints_written")
            self._diagnostics.values.update(
                checkpoint_revision=str(revision),
                checkpoint_bytes=str(size),
                checkpoint_write_s=f"{elapsed_s:.3f}",
            )

    def close(self) -> None:
        """Wait for a running write, then write the latest state (a clean stop loses nothing)."""
        if self._writer is not None:
            self._writer.join()
        revision, arrays, metadata = self._get_state()
        if revision != self._saved_revision:
            self._write(revision, arrays, metadata)
