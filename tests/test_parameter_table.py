"""The parameter table is the one source: the packaged parameter file is generated from it,
`ccav params` lists every row, and no node declares a default, description or range of its
own (static checks, no ROS; the runtime check of each node's declarations is in
test_parameters.py)."""

from __future__ import annotations

import ast

import yaml
from conftest import REPO

from ccav_bringup import cli
from ccav_ros import parameter_table
from ccav_ros.parameter_table import FROM_SCENARIO, NODES, TABLE, node_parameters, spec

PARAMS_FILE = REPO / "ccav_ws/src/ccav_bringup/config/ccav.params.yaml"
DECLARING_SOURCES = {  # file -> the node whose rows it declares
    "ccav_ratemap/ccav_ratemap/ratemap_node.py": "ratemap",
    "ccav_router/ccav_router/router_node.py": "router",
    "ccav_router/ccav_router/route_service.py": "router",
    "ccav_router/ccav_router/route_tracker.py": "router",
    "ccav_router/ccav_router/capacity.py": "router",
    "ccav_router/ccav_router/clients.py": "router",
    "ccav_router/ccav_router/standby.py": "router",
    "ccav_bringup/ccav_bringup/view_node.py": "view",
    "ccav_bringup/ccav_bringup/foxglove_node.py": "foxglove_bridge",
    "ccav_cell_controller/ccav_cell_controller/allocator_node.py": "allocator",
    "ccav_cell_controller/ccav_cell_controller/cell_controller_node.py": "cell_controller",
    "ccav_sim/ccav_sim/fleet_node.py": "fleet",
    "ccav_sumo/ccav_sumo/sumo_fleet_node.py": "fleet",
    "ccav_bringup/ccav_bringup/recorder_node.py": "recorder",
}


def test_the_packaged_parameter_file_is_the_tables() -> None:
    text = PARAMS_FILE.read_text()
    assert text == parameter_table.params_yaml(), "regenerate it: ccav params --yaml > ..."
    document = yaml.safe_load(text)
    listed = {(key, name) for key, scope in document.items() for name in scope["ros__parameters"]}
    sections = parameter_table.YAML_SECTIONS
    expected = {
        (sections[r.node], r.name) for r in TABLE if r.default != FROM_SCENARIO and not r.per_run
    }
    assert listed == expected


def test_rows_are_unique_typed_and_within_their_range() -> None:
    keys = [(r.node, r.name) for r in TABLE]
    assert len(keys) == len(set(keys))
    for row in TABLE:
        assert row.description.strip() and row.node in (*NODES, parameter_table.EVERY_NODE)
        if row.default != FROM_SCENARIO and isinstance(row.default, (int, float)):
            assert row.min is None or row.default >= row.min, row.name
            assert row.max is None or row.default <= row.max, row.name
        if row.default == FROM_SCENARIO:
            assert row.min is not None, row.name  # its bound's type is the parameter's
        if row.unit and row.unit != "1":
            assert f"[{row.unit}" in row.description, row.name  # the description states it


def test_ccav_params_lists_every_row_name_first(capsys) -> None:
    for node in NODES:
        try:
            cli.main(["params", node])
        except SystemExit as done:
            assert done.code == 0
        lines = capsys.readouterr().out.splitlines()
        assert [line.split("  ")[0] for line in lines] == [
            f"{node}.{r.name}" for r in node_parameters(node)
        ]
    try:
        cli.main(["params", "rooter"])
    except SystemExit as done:
        assert done.code == 2
    assert "(did you mean router?)" in capsys.readouterr().err


SHARED_DECLARING = {  # declare() itself, and the rows every node has (its first argument)
    "ccav_ros/ccav_ros/parameters.py",
    "ccav_ros/ccav_ros/scenario_param.py",
    "ccav_ros/ccav_ros/security.py",
}


def test_every_file_that_declares_parameters_is_checked() -> None:
    source = REPO / "ccav_ws/src"
    declaring = {
        str(path.relative_to(source))
        for path in source.glob("*/*/*.py")
        if "declare(" in path.read_text()
    }
    assert declaring - SHARED_DECLARING == set(DECLARING_SOURCES)


def test_nodes_declare_only_names_and_run_time_hooks() -> None:
    """Each declare() call names a row of its node and passes no description, range or
    read-only flag; a default only for a FROM_SCENARIO row."""
    hooks = {"check", "on_change", "constraints"}
    for relative, node in DECLARING_SOURCES.items():
        tree = ast.parse((REPO / "ccav_ws/src" / relative).read_text())
        calls = [
            c
            for c in ast.walk(tree)
            if isinstance(c, ast.Call) and getattr(c.func, "id", None) == "declare"
        ]
        assert calls, relative
        for call in calls:
            assert len(call.args) == 2, (relative, call.lineno)
            if not isinstance(call.args[1], ast.Constant):
                continue  # a loop over names of the table (the controller's model)
            row = spec(node, call.args[1].value)
            allowed = hooks | ({"default"} if row.default == FROM_SCENARIO else set())
            allowed |= {"max"} if row.name == "bs_id" else set()
            assert {k.arg for k in call.keywords} <= allowed, (relative, row.name)
