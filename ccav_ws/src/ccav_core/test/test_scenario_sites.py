"""Scenario-level behaviour for real networks: packaged scenarios by name, BS sites (distinct,
from operator files, degenerate placement), self-contained scenario YAML, bad network files."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np
import pytest
import yaml

from ccav_core.model.bs_placement import snap_to_distinct_intersections
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.model.scenario import (
    load_scenario,
    load_scenario_text,
    packaged_scenarios,
    self_contained_yaml,
)
from ccav_core.model.scenario_errors import PlacementError, ScenarioError

pytest.importorskip("sumolib")


def write(folder: Path, text: str, name: str = "scenario.yaml") -> str:
    path = folder / name
    path.write_text(text)
    return str(path)


@pytest.fixture(scope="module")
def city():
    return load_scenario("city")


def test_packaged_city_loads_by_name_with_its_operator_sites(city) -> None:
    assert {"manhattan", "city"} <= set(packaged_scenarios())
    assert (
        load_scenario("city.yaml").name == "city" and load_scenario("manhattan").name == "manhattan"
    )
    net = city.network
    assert (net.n_intersections, net.n_segments) == (138, 250)
    assert len(city.bs_xy_m) == 4 and len(city.bs_names) == 4 and not city.warnings
    ids = net.nearest_intersection(city.bs_xy_m, tolerance_m=1e-9)
    assert (ids >= 0).all() and len(set(ids.tolist())) == 4  # each on its own junction
    folder = Path(city.source).parent
    assert "© OpenStreetMap contributors" in (folder / "CITY_ATTRIBUTION.md").read_text()
    assert (folder / "city.net.xml").stat().st_size < 300_000
    with pytest.raises(
        ScenarioError, match="^path: no such scenario file or packaged scenario: nowhere .*city"
    ):
        load_scenario("nowhere")
    with pytest.raises(ScenarioError, match=r"\(did you mean city\?\)$"):
        load_scenario("citty")


def test_colliding_sites_snap_to_distinct_intersections_and_warn(tmp_path, caplog) -> None:
    net = manhattan_grid(avenues=3, streets=3)  # RIs every 250 m x 100 m
    xy = np.array([[10.0, 10.0], [20.0, 5.0], [240.0, 0.0]])  # the first two share RI 0
    ids, notes = snap_to_distinct_intersections(net, xy)
    assert ids[0] == 0 and ids[2] == 1 and ids[1] not in (0, 1) and len(set(ids.tolist())) == 3
    assert any("BS 1 shares its nearest intersection 0" in note for note in notes)
    with caplog.at_level(logging.WARNING, logger="ccav_core.model.scenario"):
        scenario = load_scenario(
            write(
                tmp_path,
                "network: {avenues: 3, streets: 3}\n"
                "base_stations: {placement: explicit, positions_m: "
                "[[10, 10], [20, 5], [240, 0]]}\n",
            )
        )
    assert len({tuple(p) for p in scenario.bs_xy_m.tolist()}) == 3
    assert scenario.warnings and scenario.warnings[0].startswith(
        "base_stations.positions_m: BS 1 shares"
    )
    assert "BS placement" in caplog.text
    with pytest.raises(
        PlacementError, match="^base_stations.count: 10 BSs but only 9 intersections"
    ):
        load_scenario(
            write(tmp_path, "network: {avenues: 3, streets: 3}\nbase_stations: {count: 10}\n")
        )
    with pytest.raises(PlacementError, match="^base_stations.positions_m: two BSs on one site"):
        load_scenario(
            write(
                tmp_path,
                "base_stations: {placement: explicit, snap_to_intersection: false, "
                "positions_m: [[5, 5], [9, 9], [5, 5]]}\n",
            )
        )


def test_lattice_over_an_irregular_area_warns_where_no_road_is_near(tmp_path) -> None:
    net = manhattan_grid(avenues=2, streets=21, block_length_m=2000.0)  # two far avenues
    ids, notes = snap_to_distinct_intersections(
        net, np.array([[0.0, 1000.0], [1000.0, 1000.0], [2000.0, 1000.0]])
    )
    assert len(set(ids.tolist())) == 3
    assert any(
        note.startswith("BS 1 snapped 10") and "no road near it" in note for note in notes
    )  # >= 1000 m
    assert not any(note.startswith(("BS 0 snapped", "BS 2 snapped")) for note in notes)


def test_sites_from_csv_and_geojson_files(city, tmp_path) -> None:
    (tmp_path / "sites.csv").write_text("x_m,y_m,name\n260,90,alpha\n490,210,beta\n")
    base = (
        "network: {avenues: 3, streets: 3}\nbase_stations: {placement: explicit, sites_file: %s}\n"
    )
    csv_sites = load_scenario(write(tmp_path, base % "sites.csv"))
    assert csv_sites.bs_xy_m.tolist() == [
        [250.0, 100.0],
        [500.0, 200.0],
    ] and csv_sites.bs_names == ("alpha", "beta")
    features = {
        "type": "FeatureCollection",
        "features": [
            {
                "type": "Feature",
                "geometry": {"type": "Point", "coordinates": [0.0, 200.0]},
                "properties": {"name": "n"},
            },
            {
                "type": "Feature",
                "geometry": {"type": "Point", "coordinates": [500.0, 0.0]},
                "properties": {"id": 7},
            },
        ],
    }
    (tmp_path / "sites.geojson").write_text(json.dumps(features))
    geo = load_scenario(write(tmp_path, base % "sites.geojson"))
    assert geo.bs_xy_m.tolist() == [[0.0, 200.0], [500.0, 0.0]] and geo.bs_names == ("n", "7")
    (tmp_path / "bad.csv").write_text("x_m,y_m\n1,2\nthree,4\n")
    with pytest.raises(ScenarioError, match="^base_stations.sites_file: line 3: needs numbers"):
        load_scenario(write(tmp_path, base % "bad.csv"))
    far = {
        "type": "FeatureCollection",
        "features": [
            {
                "type": "Feature",
                "geometry": {"type": "Point", "coordinates": [13.5, 52.4]},
                "properties": {},
            }
        ],
    }
    (tmp_path / "lonlat.geojson").write_text(json.dumps(far))
    with pytest.raises(ScenarioError, match="^base_stations.sites_file: .*longitude/latitude"):
        load_scenario(
            write(
                tmp_path,
                f"network: {{kind: sumo, path: {city.network_file}}}\n"
                "base_stations: {placement: explicit, sites_file: lonlat.geojson}\n",
            )
        )
    (tmp_path / "line.geojson").write_text(
        json.dumps({"type": "LineString", "coordinates": [[0, 0], [1, 1]]})
    )
    with pytest.raises(
        ScenarioError, match="^base_stations.sites_file: feature 0: must be a Point"
    ):
        load_scenario(write(tmp_path, base % "line.geojson"))
    with pytest.raises(ScenarioError, match="^base_stations.sites_file: no such sites file"):
        load_scenario(write(tmp_path, base % "missing.csv"))
    with pytest.raises(
        ScenarioError, match="^base_stations.positions_m: explicit placement needs exactly one"
    ):
        load_scenario(write(tmp_path, "base_stations: {placement: explicit}\n"))


def test_self_contained_yaml_loads_anywhere_with_the_same_network_bss_and_esm(
    city, tmp_path
) -> None:
    text = self_contained_yaml(city)
    embedded = yaml.safe_load(text)["network"]["embedded"]
    assert embedded["encoding"] == "gzip+base64" and len(embedded["sha256"]) == 64
    copy = load_scenario_text(text)  # no base directory: nothing but the text
    for name in (
        "intersection_xy_m",
        "segment_from",
        "segment_to",
        "segment_length_m",
        "segment_lanes",
        "segment_speed_limit_mps",
        "segment_reverse",
        "shape_xy_m",
    ):
        np.testing.assert_array_equal(getattr(copy.network, name), getattr(city.network, name))
    assert copy.network.segment_names == city.network.segment_names
    np.testing.assert_array_equal(copy.bs_xy_m, city.bs_xy_m)
    np.testing.assert_array_equal(copy.esm_speeds_mps, city.esm_speeds_mps)
    assert copy.bs_names == city.bs_names and self_contained_yaml(copy) == text
    grid = load_scenario(None)
    np.testing.assert_array_equal(
        load_scenario_text(self_contained_yaml(grid)).bs_xy_m, grid.bs_xy_m
    )
    tampered = text.replace(embedded["sha256"], "0" * 64)
    with pytest.raises(ScenarioError, match="^network.embedded.sha256: does not match"):
        load_scenario_text(tampered)
    with pytest.raises(
        ScenarioError,
        match="^network.path: relative path 'city.net.xml' in a scenario read from text",
    ):
        load_scenario_text(city.text)
    (tmp_path / "net.net.xml").write_bytes(Path(city.network_file).read_bytes())
    edited = load_scenario(
        write(tmp_path, "network: {kind: sumo, path: net.net.xml}\nbase_stations: {count: 2}\n")
    )
    (tmp_path / "net.net.xml").write_text("<net/>")  # not the network that was loaded any more
    with pytest.raises(
        ScenarioError, match="^network.path: .* changed since the scenario was loaded"
    ):
        self_contained_yaml(edited)


@pytest.mark.parametrize(
    "network, message",
    [
        (
            "{kind: sumo, path: missing.net.xml}",
            r"^network.path: no such SUMO network file: .*missing.net.xml",
        ),
        ("{kind: sumo, path: broken.net.xml}", r"^network\.\w+: "),
        (
            "{kind: sumo, path: city.net.xml, vclass: 3}",
            r"^network.vclass: must be a SUMO vehicle class name",
        ),
        ("{kind: sumo}", r"^network.path: missing"),
    ],
)
def test_bad_network_files_give_one_typed_line(city, tmp_path, network, message) -> None:
    (tmp_path / "city.net.xml").write_bytes(Path(city.network_file).read_bytes())
    (tmp_path / "broken.net.xml").write_bytes(
        Path(city.network_file).read_bytes()[:5000]
    )  # truncated
    with pytest.raises(ScenarioError, match=message) as error:
        load_scenario(write(tmp_path, f"network: {network}\n"))
    assert "\n" not in str(error.value)
