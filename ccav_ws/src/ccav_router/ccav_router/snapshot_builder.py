"""The router's routing-snapshot builds, on a thread of their own beside the node's executor.

rclpy's multi-threaded executor polls while a callback runs, so a build run as a callback beside
the query callbacks competed with that polling (measured: a Manhattan map built in 35 s instead
of 5.5 s at load 13-18, scripts/bench_router_restart.py). The router's executor is therefore
single-threaded; its map and ESM callbacks only hand their validated inputs to the builder
(``submit``), whose thread builds each new snapshot (ccav_core.routing.facade.update_snapshot)
while the executor keeps answering on the previous one. Inputs that arrive during a build are
built together in the next one (the transient-local maps and ESM a restarted router receives at
once: one build, not one per message). The map of ``first_gamma_mbps`` (the gamma the fleet
asks for) goes first: while the snapshot lacks it, a gamma the snapshot lacks too waits for it
(at most ``first_gamma_wait_s`` after the first map still waiting was handed in) and is built
afterwards, in one build with the other waiting ones, so a restarted router answers its first
routes after one map's build. Each finished build (or its ValueError: the previous snapshot is
kept, that build's inputs dropped) is handed to ``on_built`` on the executor (a guard
condition), which swaps the snapshot in. With ``interpreted`` (the router's warm standby) the
builds run the kernels as Python (ccav_core.kernels.interpreted: same snapshot, no numba).
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from rclpy.node import Node

from ccav_core.cells.types import CellMap
from ccav_core.kernels import interpreted
from ccav_core.routing.facade import RoutingSnapshot, update_snapshot

FIRST_GAMMA_WAIT_S = 3.0  # at load 22 a woken router took the gamma-55 map > 1 s after gamma 40


@dataclass(frozen=True)
class Built:
    """One build's outcome: the new snapshot, or the error that kept the previous one."""

    snapshot: RoutingSnapshot | None
    error: ValueError | None
    build_s: float


class SnapshotBuilder:
    """Builds routing snapshots from the latest submitted cell maps and ESM (module docstring)."""

    def __init__(
        self,
        node: Node,
        initial: RoutingSnapshot,
        first_gamma_mbps: float,
        on_built: Callable[[Built], None],
        first_gamma_wait_s: float = FIRST_GAMMA_WAIT_S,
        interpreted: bool = False,
    ) -> None:
        self._latest = initial  # the last snapshot built (the builder thread's)
        self._first_gamma_mbps, self._first_gamma_wait_s = first_gamma_mbps, first_gamma_wait_s
        self._on_built = on_built
        self._interpreted = interpreted  # the kernels run as Python (no numba) in the builds
        self._changed = threading.Condition()
        self._maps: dict[float, tuple[CellMap, float]] = {}  # gamma -> (map, monotonic handed in)
        self._esm: tuple[np.ndarray, int] | None = None  # (speeds, revision)
        self._done: list[Built] = []
        self._building = False
        self._closed = False
        self._guard = node.create_guard_condition(self._deliver)
        threading.Thread(target=self._run, name="snapshot_builder", daemon=True).start()

    def submit(
        self,
        cell_map: CellMap | None = None,
        esm: tuple[np.ndarray, int] | None = None,
    ) -> None:
        """Hand in a gamma's new cell map and/or a new ESM (speeds, revision); a later one of
        the same kind replaces one not built yet."""
        with self._changed:
            if cell_map is not None:
                self._maps[cell_map.gamma_mbps] = (cell_map, time.monotonic())
            if esm is not None:
                self._esm = esm
            self._changed.notify()

    @property
    def busy(self) -> bool:
        """Inputs handed in and not yet built into a snapshot handed to ``on_built``."""
        with self._changed:
            return bool(self._maps or self._esm is not None or self._building or self._done)

    def close(self) -> None:
        """Stop building (a build under way finishes, unreported)."""
        with self._changed:
            self._closed = True
            self._changed.notify()

    def _ready(self) -> tuple[dict[float, CellMap], tuple[np.ndarray, int] | None] | None:
        """The inputs to build now (taken from the pending ones), or None: nothing to build
        yet. Called with the lock held."""
        if not self._maps and self._esm is None:
            return None
        have, first = set(self._latest.gammas_mbps), self._first_gamma_mbps
        waited_s = time.monotonic() - min((t for _m, t in self._maps.values()), default=0.0)

        def held(gamma: float) -> bool:  # a gamma lacked, behind the first
            if gamma in have or gamma == first or first in have:
                return False
            return first in self._maps or waited_s < self._first_gamma_wait_s

        taken = {g: m for g, (m, _t) in self._maps.items() if not held(g)}
        if not taken and self._esm is None:
            return None
        for g in taken:
            del self._maps[g]
        esm, self._esm = self._esm, None
        return taken, esm

    def _run(self) -> None:
        while True:
            with self._changed:
                while not self._closed and (inputs := self._ready()) is None:
                    self._changed.wait(timeout=self._wake_in_s())
                if self._closed:
                    return
                self._building = True
            cell_maps, esm = inputs
            started = time.perf_counter()
            maps = {m.gamma_mbps: m.cell_map for m in self._latest.maps} | cell_maps
            try:
                with interpreted() if self._interpreted else contextlib.nullcontext():
                    snapshot = update_snapshot(
                        self._latest,
                        cell_maps=list(maps.values()),
                        **(
                            {}
                            if esm is None
                            else {"esm_speeds_mps": esm[0], "esm_revision": esm[1]}
                        ),
                    )
            except ValueError as error:
                built = Built(None, error, time.perf_counter() - started)
            else:
                self._latest = snapshot
                built = Built(snapshot, None, time.perf_counter() - started)
            with self._changed:
                self._building = False
                if self._closed:
                    return
                self._done.append(built)
            self._guard.trigger()

    def _wake_in_s(self) -> float | None:
        """How long until a held-back map stops waiting (None: until something is handed in)."""
        if not self._maps:
            return None
        oldest = min(handed_in for _m, handed_in in self._maps.values())
        return max(0.0, oldest + self._first_gamma_wait_s - time.monotonic()) + 1e-3

    def _deliver(self) -> None:
        """On the executor: each finished build to ``on_built``, in order."""
        with self._changed:
            done, self._done = self._done, []
        for built in done:
            self._on_built(built)
