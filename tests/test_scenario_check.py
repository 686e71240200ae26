"""`ccav scenario check`: network size, allowed moves, components and warnings, in one report."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from conftest import ccav


def test_check_of_the_default_grid() -> None:
    result = ccav("scenario", "check")
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "561 RIs, 2120 RSs" in out and "8116 allowed (2120 U-turns), all moves allowed" in out
    assert "components: 1 " in out and "561 RIs (100.0 %)" in out and "warning" not in out


@pytest.fixture()
def osm_scenario(tmp_path) -> Path:
    sumo = pytest.importorskip("sumo")
    net = Path(sumo.SUMO_HOME) / "tools" / "game" / "A10KW" / "osm.net.xml"
    if not net.is_file():
        pytest.skip("A10KW/osm.net.xml is not in this SUMO package")
    scenario = tmp_path / "a10.yaml"
    scenario.write_text(
        f"name: a10\nnetwork: {{kind: sumo, path: {json.dumps(str(net))}}}\n"
        "base_stations: {count: 4}\n"
    )
    return scenario


def test_check_of_an_osm_network_reports_components_and_warns(osm_scenario) -> None:
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import scenario_check

    result = ccav("scenario", "check", "--scenario", str(osm_scenario))
    assert result.returncode == 0, result.stderr
    report = scenario_check(load_scenario(str(osm_scenario)))
    network = load_scenario(str(osm_scenario)).network
    assert (
        report["allowed_moves"] == len(network.move_from_segment)
        and report["move_rules"] == "explicit"
    )
    assert report["largest_component"] == len(network.largest_component) < report["intersections"]
    assert sum(report["component_sizes"]) <= report["intersections"]
    out = result.stdout
    assert f"{report['intersections']} RIs, {report['segments']} RSs" in out
    assert (
        f"{report['allowed_moves']} allowed" in out
        and f"components: {report['components']} " in out
    )
    assert "warning: only" in out and "largest strongly connected component" in out


def test_check_of_a_broken_network_is_one_line(tmp_path) -> None:
    (tmp_path / "city.net.xml").write_bytes(b'<net version="1.20"><edge id="a"')
    scenario = tmp_path / "city.yaml"
    scenario.write_text("network: {kind: sumo, path: city.net.xml}\n")
    result = ccav("scenario", "check", "--scenario", str(scenario))
    assert result.returncode == 2 and result.stdout == ""
    assert result.stderr.count("\n") == 1 and "city.net.xml is not valid XML" in result.stderr
