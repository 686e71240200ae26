"""Tests of the SUMO .net.xml loader on a grid made by SUMO's netgenerate."""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

sumolib = pytest.importorskip("sumolib")

from ccav_core.scenario import load_scenario  # noqa: E402
from ccav_core.sumo_net import SumoNetError, load_sumo_net  # noqa: E402


def netgenerate_binary() -> str | None:
    try:
        import sumo

        candidate = Path(sumo.SUMO_HOME) / "bin" / "netgenerate"
        if candidate.is_file() and os.access(candidate, os.X_OK):
            return str(candidate)
    except ImportError:
        pass
    return shutil.which("netgenerate")


@pytest.fixture(scope="module")
def grid_net(tmp_path_factory) -> Path:
    binary = netgenerate_binary()
    if binary is None:
        pytest.skip("SUMO netgenerate is not available")
    path = tmp_path_factory.mktemp("sumo") / "grid.net.xml"
    subprocess.run([binary, "--grid", "--grid.x-number", "4", "--grid.y-number", "3",
                    "--grid.x-length", "200", "--grid.y-length", "100", "--default.lanenumber", "2",
                    "--default.speed", "13.89", "--no-turnarounds", "true", "-o", str(path)],
                   check=True, capture_output=True, timeout=60)
    return path


def test_grid_net_loads(grid_net):
    net = load_sumo_net(grid_net)
    raw = sumolib.net.readNet(str(grid_net), withInternal=True)
    internal = [e for e in raw.getEdges(withInternal=True) if e.getFunction() == "internal"]
    assert internal, "netgenerate should have made internal junction edges"
    # 4 x 3 junctions; 3 * 3 + 4 * 2 = 17 two-way roads = 34 normal edges; internal edges dropped
    assert net.n_intersections == 12 and net.n_segments == 34
    assert not any(name.startswith(":") for name in net.segment_names)
    assert (net.segment_lanes == 2).all()
    np.testing.assert_allclose(net.segment_speed_limit_mps, 13.89)
    for i in range(net.n_segments):
        edge = raw.getEdge(net.segment_names[i])
        assert net.segment_length_m[i] == pytest.approx(edge.getLength())
        np.testing.assert_allclose(net.segment_shape(i), np.array(edge.getShape()))
        assert net.intersection_names[net.segment_from[i]] == edge.getFromNode().getID()
        assert net.intersection_names[net.segment_to[i]] == edge.getToNode().getID()
    # Lengths exclude the junction areas, so they are a little shorter than the block sides.
    xy = net.intersection_xy_m
    side = np.linalg.norm(xy[net.segment_to] - xy[net.segment_from], axis=1)
    assert set(np.round(side).tolist()) == {100.0, 200.0}
    assert ((net.segment_length_m < side) & (net.segment_length_m > side - 25.0)).all()
    reverse = net.segment_reverse
    assert (reverse >= 0).all() and (reverse[reverse] == np.arange(net.n_segments)).all()
    assert not net.coincides_with_reverse.any()  # SUMO draws each direction on its own side


def test_grid_net_map_matching_picks_the_driving_side(grid_net):
    net = load_sumo_net(grid_net)
    for i in range(net.n_segments):
        mid = 0.5 * net.segment_length_m[i]
        segment, offset, distance = net.project(net.point_at(i, mid))
        assert segment == i and offset == pytest.approx(mid) and distance == pytest.approx(0.0, abs=1e-9)
    graph = net.to_networkx()
    assert graph.number_of_edges() == net.n_segments


def test_scenario_with_sumo_net(tmp_path, grid_net):
    shutil.copy(grid_net, tmp_path / "city.net.xml")
    scenario_file = tmp_path / "scenario.yaml"
    scenario_file.write_text("network: {kind: sumo, path: city.net.xml}\nbase_stations: {count: 2}\n"
                             "esm: {kind: speed_limit}\n")
    scenario = load_scenario(str(scenario_file))
    assert scenario.network.n_segments == 34 and scenario.bs_xy_m.shape == (2, 2)
    np.testing.assert_allclose(scenario.esm_speeds_mps, 13.89)


def test_bad_files(tmp_path):
    with pytest.raises(SumoNetError, match="^path:"):
        load_sumo_net(tmp_path / "missing.net.xml")
    broken = tmp_path / "broken.net.xml"
    broken.write_text("<net><edge id='a'")
    with pytest.raises(SumoNetError, match="^path:"):
        load_sumo_net(broken)
    empty = tmp_path / "empty.net.xml"
    empty.write_text('<net version="1.20"></net>')
    with pytest.raises(SumoNetError, match="no normal edges"):
        load_sumo_net(empty)
