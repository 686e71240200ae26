"""numba's cache of the kernels is kept per version of the ccav_core sources: a kernel loaded
from the cache runs the current code of the kernels it calls in other modules, which numba's
own check (the text of the kernel's file alone) would miss."""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

import ccav_core

CALLER = """from ccav_core.kernels import kernel
from ccav_core.probe_callee import value


@kernel
def twice():
    return 2 * value()
"""
CALLEE = """from ccav_core.kernels import kernel


@kernel
def value():
    return {}
"""


def run_caller(root: pathlib.Path) -> int:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["PYTHONPATH"] = f"{root}{os.pathsep}{env.get('PYTHONPATH', '')}"
    script = "from ccav_core.probe_caller import twice; print(twice())"
    done = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True
    )
    return int(done.stdout)


@pytest.mark.slow
def test_a_cached_kernel_runs_the_current_code_of_the_kernels_it_calls(tmp_path):
    package = tmp_path / "ccav_core"
    package.mkdir()
    for name in ("__init__.py", "kernels.py", "sources.py"):
        shutil.copy(pathlib.Path(ccav_core.__file__).parent / name, package / name)
    (package / "probe_caller.py").write_text(CALLER)
    (package / "probe_callee.py").write_text(CALLEE.format(1))
    assert run_caller(tmp_path) == 2
    assert run_caller(tmp_path) == 2  # from the cache
    cached = list((package / "__pycache__").glob("numba-*"))
    assert len(cached) == 1 and list(cached[0].rglob("*.nbi")), "nothing cached"
    (package / "probe_callee.py").write_text(CALLEE.format(5))  # the caller's file unchanged
    assert run_caller(tmp_path) == 10
    assert len(list((package / "__pycache__").glob("numba-*"))) == 2
