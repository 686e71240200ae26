"""Every package.xml (format 3) declares what the package's Python imports need.

Each absolute import in a package's modules (<pkg>/<pkg>/**.py, launch files) must be an
exec_depend or depend of that package; each import in its tests (<pkg>/test) must also be
allowed by test_depend. Imports are read with ast (inside functions too), the standard library
and the package itself are skipped, and every other import name must be in IMPORT_KEYS (the
rosdep key, or the ROS package of the same name), so an import added without a dependency fails.
"""

from __future__ import annotations

import ast
import pathlib
import sys
import xml.etree.ElementTree as ET

import pytest
from conftest import REPO

SRC = REPO / "ccav_ws" / "src"
ROS_PACKAGES = {
    "rclpy",
    "rcl_interfaces",
    "builtin_interfaces",
    "std_msgs",
    "geometry_msgs",
    "nav_msgs",
    "diagnostic_msgs",
    "action_msgs",
    "service_msgs",
    "visualization_msgs",
    "rosgraph_msgs",
    "ccav_msgs",
    "ccav_core",
    "ccav_ros",
    "ccav_ratemap",
    "ccav_router",
    "ccav_cell_controller",
    "ccav_sim",
    "ccav_sumo",
    "ccav_bringup",
}
# import name -> rosdep key (ros/rosdistro rosdep/python.yaml; the *-pip keys that rosdistro lacks
# are defined in ccav_ws/rosdep.yaml)
IMPORT_KEYS = {
    "numpy": "python3-numpy",
    "scipy": "python3-scipy",
    "networkx": "python3-networkx",
    "numba": "python3-numba",
    "matplotlib": "python3-matplotlib",
    "yaml": "python3-yaml",
    "tqdm": "python3-tqdm",
    "dask": "python3-dask-distributed-pip",
    "cryptography": "python3-cryptography",
    "pytest": "python3-pytest",
    "hypothesis": "python3-hypothesis",
    "rosbags": "python3-rosbags-pip",
    "mcap": "python3-mcap-pip",
    "mcap_ros2": "python3-mcap-ros2-support-pip",
    "sumolib": "python3-sumolib-pip",
    "sumo": "python3-eclipse-sumo-pip",
    "libsumo": "python3-libsumo-pip",
    "traci": "python3-traci-pip",
    "tornado": "python3-tornado",
    "foxglove": "python3-foxglove-sdk-pip",
    **{name: name for name in ROS_PACKAGES},
}
RUN_TAGS = ("depend", "exec_depend")
TEST_TAGS = (*RUN_TAGS, "test_depend")
PACKAGES = sorted(
    p.parent.name for p in SRC.glob("*/package.xml") if (p.parent / "setup.py").exists()
)


def imports(files: list[pathlib.Path]) -> dict[str, pathlib.Path]:
    """Top-level names of the absolute imports in `files` -> one file importing it, minus the
    standard library and modules next to the importing file (test helpers)."""
    found: dict[str, pathlib.Path] = {}
    for path in files:
        local = {p.stem for p in path.parent.glob("*.py")}
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                top = name.split(".")[0]
                if top not in sys.stdlib_module_names and top != "__future__" and top not in local:
                    found.setdefault(top, path)
    return found


def dependencies(package: str, tags: tuple[str, ...]) -> set[str]:
    root = ET.parse(SRC / package / "package.xml").getroot()
    assert root.get("format") == "3", f"{package}: package.xml is not format 3"
    return {element.text.strip() for tag in tags for element in root.iter(tag)}


@pytest.mark.parametrize("package", PACKAGES)
def test_imports_are_declared_dependencies(package) -> None:
    directory = SRC / package
    missing = []
    for files, tags in (
        (
            sorted((directory / package).rglob("*.py")) + sorted(directory.glob("launch/*.py")),
            RUN_TAGS,
        ),
        (sorted(directory.glob("test/**/*.py")), TEST_TAGS),
    ):
        declared = dependencies(package, tags)
        for name, path in sorted(imports(files).items()):
            assert name == package or name in IMPORT_KEYS, (
                f"{path.relative_to(REPO)} imports {name}: add its rosdep key to IMPORT_KEYS"
            )
            if name != package and IMPORT_KEYS[name] not in declared:
                tag = tags[-1]
                missing.append(
                    f"<{tag}>{IMPORT_KEYS[name]}</{tag}> ({path.relative_to(REPO)} imports {name})"
                )
    assert not missing, f"{package}/package.xml lacks " + ", ".join(missing)


def test_the_checker_sees_a_missing_dependency(tmp_path) -> None:
    module = tmp_path / "m.py"
    module.write_text(
        "def f():\n    import tqdm.auto\n    from numpy import array\n    from . import x\n"
    )
    assert set(imports([module])) == {"tqdm", "numpy"}


def test_project_rosdep_keys_are_defined() -> None:
    """The *-pip keys rosdistro lacks are in ccav_ws/rosdep.yaml (rosdistro has python3-rosbags-pip)."""
    import yaml

    defined = set(yaml.safe_load((REPO / "ccav_ws" / "rosdep.yaml").read_text()))
    used = {
        key
        for package in PACKAGES
        for key in dependencies(package, TEST_TAGS)
        if key.endswith("-pip")
    }
    assert used - {"python3-rosbags-pip"} <= defined
