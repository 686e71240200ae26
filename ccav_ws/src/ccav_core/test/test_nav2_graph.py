"""Nav2 route graphs (nav2_route GeoJSON) as road networks, alone and in a scenario."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ccav_core.cells.model_cells import cells_from_model
from ccav_core.model.nav2_graph import load_nav2_graph
from ccav_core.model.scenario import load_scenario, load_scenario_text, self_contained_yaml
from ccav_core.model.scenario_errors import ScenarioError
from ccav_core.sim.fleet import survey_segments


def node(node_id: int, x: float, y: float) -> dict:
    return {
        "type": "Feature",
        "geometry": {"type": "Point", "coordinates": [x, y]},
        "properties": {"id": node_id, "frame": "map"},
    }


def edge(edge_id: int, start: int, end: int, coordinates=None, **metadata) -> dict:
    geometry = (
        {"type": "MultiLineString"}
        if coordinates is None
        else {"type": "MultiLineString", "coordinates": [coordinates]}
    )
    return {
        "type": "Feature",
        "geometry": geometry,
        "properties": {"id": edge_id, "startid": start, "endid": end, "metadata": metadata},
    }


def grid_graph(side: int = 3, spacing_m: float = 200.0) -> dict:
    """side x side nodes; every neighbour pair joined both ways (no geometry), plus a curved one-way
    edge, ids unique across nodes and edges as nav2_route requires."""
    features = [
        node(10 + r * side + c, c * spacing_m, r * spacing_m)
        for r in range(side)
        for c in range(side)
    ]
    next_id = 100
    for r in range(side):
        for c in range(side):
            a = 10 + r * side + c
            for b in ([a + 1] if c + 1 < side else []) + ([a + side] if r + 1 < side else []):
                features += [edge(next_id, a, b), edge(next_id + 1, b, a)]
                next_id += 2
    features.append(
        edge(
            next_id, 10, 14, [[0.0, 0.0], [0.0, 100.0], [spacing_m, spacing_m]], speed_limit_mps=8.0
        )
    )
    features.append(node(99, 5000.0, 5000.0))  # joined by no edge: not an RI
    return {"type": "FeatureCollection", "name": "graph", "features": features}


def test_a_nav2_graph_loads_as_directed_segments_with_shared_centre_lines(tmp_path) -> None:
    path = tmp_path / "graph.geojson"
    path.write_text(json.dumps(grid_graph()))
    net = load_nav2_graph(path, lanes=2, speed_limit_mps=10.0)
    assert net.n_intersections == 9 and net.n_segments == 2 * 12 + 1
    assert set(net.intersection_names) == {str(10 + k) for k in range(9)}
    two_way = net.segment_reverse >= 0
    assert two_way.sum() == 24 and net.coincides_with_reverse[two_way].all()
    np.testing.assert_allclose(net.segment_length_m[two_way], 200.0)
    curved = net.segment_names.index(str(100 + 24))
    assert net.segment_reverse[curved] == -1
    assert net.segment_length_m[curved] == pytest.approx(100.0 + np.hypot(200.0, 100.0))
    assert (
        net.segment_speed_limit_mps[curved] == 8.0
        and (net.segment_speed_limit_mps[two_way] == 10.0).all()
    )
    assert (net.segment_lanes == 2).all()
    assert len(survey_segments(net)) == 12 + 1  # one drive per shared centre line, as on the grid


def test_a_nav2_scenario_has_cells_and_embeds_its_graph(tmp_path) -> None:
    (tmp_path / "graph.geojson").write_text(json.dumps(grid_graph(side=5, spacing_m=150.0)))
    (tmp_path / "s.yaml").write_text(
        "network: {kind: nav2, path: graph.geojson, speed_limit_mps: 12.0}\n"
        "base_stations: {count: 2}\nesm: {kind: speed_limit}\n"
    )
    scenario = load_scenario(str(tmp_path / "s.yaml"))
    cells = cells_from_model(
        scenario.network,
        scenario.radio_model(),
        scenario.bs_xy_m,
        scenario.esm_speeds_mps,
        55.0,
        scenario.epsilon,
    )
    assert not any(cell.is_empty for cell in cells.cells)
    copy = load_scenario_text(self_contained_yaml(scenario))  # no file needed any more
    np.testing.assert_array_equal(copy.network.shape_xy_m, scenario.network.shape_xy_m)
    np.testing.assert_array_equal(
        copy.network.segment_speed_limit_mps, scenario.network.segment_speed_limit_mps
    )


@pytest.mark.parametrize(
    "document, message",
    [
        ("not json", r"^network.path: .* is not a GeoJSON file"),
        (
            {"type": "Point", "coordinates": [0, 0]},
            r"^network.path: .*g.geojson: not a GeoJSON FeatureCollection",
        ),
        (
            {
                "type": "FeatureCollection",
                "features": [node(1, 0, 0), node(2, 1, 0), edge(3, 1, 7)],
            },
            r"^network.path: .*: edge 3: node 7 is not a node of the graph",
        ),
        (
            {"type": "FeatureCollection", "features": [node(1, 0, 0), node(1, 1, 0)]},
            r"^network.path: .*: features\[1\].properties.id: node id 1 appears twice",
        ),
        (
            {
                "type": "FeatureCollection",
                "features": [node(1, 0, 0), node(2, 0, 0), edge(3, 1, 2)],
            },
            r"^network.path: .*: edge 3: has zero length",
        ),
        (
            {
                "type": "FeatureCollection",
                "features": [
                    node(1, 0, 0),
                    {
                        "type": "Feature",
                        "geometry": {"type": "Point", "coordinates": [0, 1]},
                        "properties": {"id": "two"},
                    },
                ],
            },
            r"^network.path: .*: features\[1\].properties.id: must be an integer",
        ),
    ],
)
def test_bad_nav2_graphs_give_one_typed_line(tmp_path, document, message) -> None:
    (tmp_path / "g.geojson").write_text(
        document if isinstance(document, str) else json.dumps(document)
    )
    with pytest.raises(ScenarioError, match=message) as error:
        load_scenario(str(Path(tmp_path) / _scenario(tmp_path)))
    assert "\n" not in str(error.value)


def _scenario(folder: Path) -> str:
    (folder / "s.yaml").write_text(
        "network: {kind: nav2, path: g.geojson}\nbase_stations: {count: 1}\n"
    )
    return "s.yaml"
