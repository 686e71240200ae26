"""The compiled kernels' decorator: numba's ``njit(cache=True, nogil=True)``, with numba
imported only when a kernel first runs compiled.

``@kernel`` wraps a function written for numba in a ``Kernel``. Its first compiled call
imports numba (0.3-0.7 s on these 2 cores) and makes every kernel defined so far a numba
dispatcher (compiled, or loaded from numba's cache, per argument types as usual); the module
names bound to a ``Kernel`` are then rebound to its dispatcher, so compiled code calls
dispatchers and Python callers pay no wrapper. Inside ``interpreted()``, a kernel not made a
dispatcher yet runs its Python function instead, with the same operations in the same order
(no fast-math), hence the same results: a process that answers one query from a cached
routing snapshot (``ccav route``) needs no numba at all.
"""

from __future__ import annotations

import contextlib
import contextvars
import functools
import sys
import threading
from collections.abc import Callable, Iterator
from typing import Any

NUMBA_OPTIONS = {"cache": True, "nogil": True}
_interpreting = contextvars.ContextVar("ccav_kernels_interpreting", default=False)
_lock = threading.RLock()
_kernels: list[Kernel] = []
_compiling = False  # numba imported: kernels are dispatchers from their definition on


class Kernel:
    """A function compiled with numba on its first compiled call (module docstring)."""

    def __init__(self, function: Callable) -> None:
        functools.update_wrapper(self, function)
        self.py_func = function
        self._dispatcher: Any = None

    def __call__(self, *args: Any) -> Any:
        if self._dispatcher is None and _interpreting.get():
            return self.py_func(*args)
        return self.dispatcher(*args)

    @property
    def dispatcher(self) -> Any:
        """The numba dispatcher (numba imported, every kernel made one, on first use)."""
        if self._dispatcher is None:
            compile_kernels()
        return self._dispatcher

    def __getattr__(self, name: str) -> Any:  # the dispatcher's own, e.g. ``signatures``
        if name.startswith("__"):
            raise AttributeError(name)
        return getattr(self.dispatcher, name)


def kernel(function: Callable) -> Any:
    """``function`` as a kernel: a ``Kernel`` until numba is imported, then a dispatcher."""
    with _lock:
        if _compiling:
            from numba import njit

            return njit(**NUMBA_OPTIONS)(function)
        wrapped = Kernel(function)
        _kernels.append(wrapped)
        return wrapped


def compile_kernels() -> None:
    """Import numba, make every kernel a dispatcher and rebind the module names bound to one
    (the modules of ``ccav_core`` and its users, the kernels' own globals first)."""
    global _compiling
    with _lock:
        if _compiling:
            return
        from numba import njit

        for wrapped in _kernels:
            wrapped._dispatcher = njit(**NUMBA_OPTIONS)(wrapped.py_func)
        namespaces = {id(k.py_func.__globals__): k.py_func.__globals__ for k in _kernels}
        for name, module in list(sys.modules.items()):
            if name.startswith("ccav") and module is not None:
                namespaces.setdefault(id(vars(module)), vars(module))
        for namespace in namespaces.values():
            for name, value in list(namespace.items()):
                if isinstance(value, Kernel):
                    namespace[name] = value._dispatcher
        _compiling = True


@contextlib.contextmanager
def interpreted() -> Iterator[None]:
    """Kernels not compiled yet run as Python inside (same answers, no numba import)."""
    token = _interpreting.set(True)
    try:
        yield
    finally:
        _interpreting.reset(token)
