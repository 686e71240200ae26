"""The experiment's jobs run in order on this process, on forked worker processes (Linux, one
BLAS thread each) or on the workers of a Dask distributed cluster (``parallel_map``); the
trials' seeds make every schedule give byte-identical files."""

from __future__ import annotations

import ctypes
import gc
import multiprocessing
import os
import sys
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor

from tqdm import tqdm

_WORKER: dict[str, object] = {}  # this process's shared state, set once per worker by _init_worker
OPENBLAS_SET_THREADS = (
    "scipy_openblas_set_num_threads64_",
    "scipy_openblas_set_num_threads",
    "openblas_set_num_threads",
)


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity, e.g. under ``taskset`` or a
    container's cpuset): the experiment's default number of worker processes."""
    return len(os.sched_getaffinity(0))


def _one_blas_thread() -> None:
    """One OpenBLAS thread in this process (Linux): two workers' spin-waiting BLAS threads on two
    cores slow both down."""
    with open("/proc/self/maps") as maps:
        libraries = sorted(
            {line.split()[-1] for line in maps if "openblas" in line.rsplit("/", 1)[-1]}
        )
    for path in libraries:
        library = ctypes.CDLL(path)
        setter = next(
            (getattr(library, name) for name in OPENBLAS_SET_THREADS if hasattr(library, name)),
            None,
        )
        if setter is not None:
            setter(1)


def _init_worker(shared: object, pool: bool) -> None:
    if pool:
        _one_blas_thread()
    _WORKER["shared"] = shared


def _call(job: tuple) -> object:
    """``function(shared, item)`` on this process's shared state (see ``parallel_map``)."""
    function, item = job
    return function(_WORKER["shared"], item)


def _call_on_dask(shared: object, function, item) -> object:
    """``function(shared, item)`` in a Dask worker (one BLAS thread per worker process)."""
    if "blas" not in _WORKER:
        _one_blas_thread()
        _WORKER["blas"] = True
    return function(shared, item)


def parallel_map(
    function, shared: object, items: Sequence, workers: int, scheduler: str | None, desc: str
) -> list:
    """``[function(shared, item) for item in items]``, in order: in this process (workers <= 1),
    on ``workers`` forked processes that inherit ``shared``, or on the Dask distributed
    scheduler at ``scheduler`` (``shared`` scattered once to every worker)."""
    results: list = []
    with tqdm(total=len(items), desc=desc, file=sys.stderr) as bar:
        if scheduler is not None:
            from dask.distributed import Client

            with Client(scheduler, set_as_default=False) as client:
                remote = client.scatter(shared, broadcast=True, hash=False)
                futures = [
                    client.submit(_call_on_dask, remote, function, item, pure=False)
                    for item in items
                ]
                for future in futures:
                    results.append(future.result())
                    bar.update()
        elif workers <= 1:
            _init_worker(shared, pool=False)
            try:
                for item in items:
                    results.append(function(shared, item))
                    bar.update()
            finally:
                _WORKER.clear()
        else:
            # The children must never collect the parent's objects: garbage of a library with
            # threads (e.g. rclpy handles in a process that ran nodes) finalised in a forked
            # child crashes it. So collect here, then freeze every object before the fork
            # (CPython's fork idiom; the children also share those pages instead of copying).
            gc.collect()
            gc.freeze()
            try:
                with ProcessPoolExecutor(
                    workers, multiprocessing.get_context("fork"), _init_worker, (shared, True)
                ) as pool:
                    for result in pool.map(_call, [(function, item) for item in items]):
                        results.append(result)
                        bar.update()
            finally:
                gc.unfreeze()
    return results
