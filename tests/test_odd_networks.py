"""Odd networks are refused up front (docs/networks.md): `ccav scenario check`, `ccav demo` and
`ccav launch` say in one line why a network cannot be used, before any node starts; `scenario
check` reports the closest BSs and the minimum distance snapping keeps; the fleet node refuses
such a scenario with a logged error instead of a traceback."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import ccav, ccav_in_process
from test_cli_errors import assert_one_line

ONE_WAY_2X2 = "network: {avenues: 2, streets: 2, two_way: false}\nbase_stations: {count: 1}\n"
NO_TRIP = (
    "network: no trip is possible: no strongly connected component holds 2 or more of its 4 RIs"
)


def one_ri_graph(folder: Path) -> Path:
    """A Nav2 route graph of one node and one loop edge around a block back to it."""
    loop = [[0.0, 0.0], [100.0, 0.0], [100.0, 100.0], [0.0, 0.0]]
    features = [
        {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0.0, 0.0]},
         "properties": {"id": 1}},
        {"type": "Feature", "geometry": {"type": "LineString", "coordinates": loop},
         "properties": {"id": 10, "startid": 1, "endid": 1}},
    ]  # fmt: skip
    path = folder / "one.geojson"
    path.write_text(json.dumps({"type": "FeatureCollection", "features": features}))
    return path


@pytest.fixture(scope="module")
def scenarios(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("odd")
    (folder / "one_way.yaml").write_text(ONE_WAY_2X2)
    (folder / "one_ri.yaml").write_text(
        f"network: {{kind: nav2, path: {one_ri_graph(folder)}}}\nbase_stations: {{count: 1}}\n"
    )
    (folder / "crowded.yaml").write_text(
        "network: {avenues: 2, streets: 2}\nbase_stations: {count: 5}\n"
    )
    (folder / "far_site.yaml").write_text(
        "network: {avenues: 3, streets: 3}\n"
        "base_stations: {placement: explicit, positions_m: [[10, 10], [260, 5000]]}\n"
    )
    (folder / "close.yaml").write_text(
        "network: {avenues: 2, streets: 2, block_length_m: 1000, block_width_m: 10}\n"
        "base_stations: {placement: explicit, positions_m: [[0, -400], [0, 400]]}\n"
    )
    return folder


CASES = {  # scenario: the one line, after `ccav: scenario: `
    "one_way": NO_TRIP + " (no RI lies on a cycle;",
    "one_ri": "network: no trip is possible: no strongly connected component holds 2 or more "
    "of its 1 RIs (the largest holds 1 RI;",
    "crowded": "base_stations.count: 5 BSs but only 4 intersections to place them on",
    "far_site": "base_stations.positions_m: BS 1 at (260.0, 5000.0) m has no road within 500 m",
}
COMMANDS = {
    "check": ("scenario", "check"),
    "demo": ("demo", "--no-record", "--insecure"),
    "launch": ("launch", "--simulate", "--no-record", "--insecure", "--duration", "60"),
}


@pytest.mark.parametrize("command", list(COMMANDS))
@pytest.mark.parametrize("name", list(CASES))
def test_an_unusable_network_is_one_line_before_any_node_starts(scenarios, name, command) -> None:
    result = ccav_in_process(
        *COMMANDS[command], "--scenario", str(scenarios / f"{name}.yaml"), cwd=scenarios
    )
    assert_one_line(result, f"ccav: scenario: {CASES[name]}")
    assert "[ccav] starting" not in result.stderr and not (scenarios / "bags").exists()
    if command != "check" or name in ("crowded", "far_site"):  # refused while loading
        assert result.stdout == ""
    else:  # the report first, then the reason
        assert "strongly connected components: " in result.stdout


def test_check_reports_the_closest_bss_and_warns_below_the_minimum(scenarios) -> None:
    result = ccav("scenario", "check", "--scenario", str(scenarios / "close.yaml"))
    assert result.returncode == 0, result.stderr
    assert (
        "closest BSs: 0 and 1, 10 m apart (snapped: the minimum is 400 m, closer pairs are warned)"
        in result.stdout
    )
    assert "warning: base_stations.positions_m: BS 0 and BS 1 snapped 10 m apart" in result.stdout
    grid = ccav("scenario", "check")
    assert grid.returncode == 0 and "closest BSs: " in grid.stdout and "warning" not in grid.stdout


@pytest.mark.ros  # an in-process fleet node
def test_the_fleet_refuses_an_unusable_network_with_a_logged_error(
    scenarios, ros_context, monkeypatch
) -> None:
    from rclpy.parameter import Parameter

    import ccav_sim.fleet_node as fleet_node
    from ccav_core.cells.types import CellMap
    from ccav_core.model.scenario_errors import UnusableNetworkError
    from ccav_sim.trip_plan import plan_trips

    stops: list[int] = []
    monkeypatch.setattr(fleet_node, "request_stop", lambda exit_status=0: stops.append(exit_status))
    node = fleet_node.FleetNode(
        context=ros_context,
        namespace="/ccav",
        parameter_overrides=[
            Parameter("scenario", value=str(scenarios / "one_way.yaml")),
            Parameter("exit_when_done", value=False),
        ],
    )
    try:
        assert node.phase is fleet_node.Phase.DONE and stops == [78]  # never restarted
        with pytest.raises(UnusableNetworkError, match="no trip is possible"):
            plan_trips(
                node.scenario,
                CellMap(55.0, 0.05, (), 0, 0),
                node.trips_per_algorithm,
                node.algorithms,
                node.rng,
                node.get_logger().info,
            )
    finally:
        node.destroy_node()
