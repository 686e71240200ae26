"""Point the ROS wheels' exported CMake files at this venv's Python and numpy headers.

The `*__rosidl_generator_py` CMake exports carry the wheel builder's paths
(/opt/python/cp311-cp311/...), which make CMake's generate step fail with "includes
non-existent path" (quirk 1 of ROS_TOOLCHAIN.md). Idempotent.
"""

import pathlib
import sys
import sysconfig

import numpy

BUILDER_PYTHON_INCLUDE = "/opt/python/cp311-cp311/include/python3.11"
BUILDER_NUMPY_INCLUDE = "/opt/python/cp311-cp311/lib/python3.11/site-packages/numpy/_core/include"


def main(venv: str) -> int:
    replacements = {
        BUILDER_NUMPY_INCLUDE: numpy.get_include(),
        BUILDER_PYTHON_INCLUDE: sysconfig.get_paths()["include"],
    }
    fixed = 0
    for path in pathlib.Path(venv, "share").rglob("*.cmake"):
        text = path.read_text(errors="surrogateescape")
        new = text
        for old, replacement in replacements.items():  # numpy first: it contains the other prefix
            new = new.replace(old, replacement)
        if new != text:
            path.write_text(new, errors="surrogateescape")
            fixed += 1
    print(f"[ccav setup] CMake path fix: {fixed} files rewritten", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
