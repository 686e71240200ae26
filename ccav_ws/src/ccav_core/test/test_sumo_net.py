"""Tests of the SUMO .net.xml loader on a grid made by SUMO's netgenerate."""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

sumolib = pytest.importorskip("sumolib")

from ccav_core.model.scenario import load_scenario  # noqa: E402 (after the skip)
from ccav_core.model.sumo_net import SumoNetError, load_sumo_net  # noqa: E402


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
    subprocess.run(
        [
            binary,
            "--grid",
            "--grid.x-number",
            "4",
            "--grid.y-number",
            "3",
            "--grid.x-length",
            "200",
            "--grid.y-length",
            "100",
            "--default.lanenumber",
            "2",
            "--default.speed",
            "13.89",
            "--no-turnarounds",
            "true",
            "-o",
            str(path),
        ],
        check=True,
        capture_output=True,
        timeout=60,
    )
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
        assert (
            segment == i
            and offset == pytest.approx(mid)
            and distance == pytest.approx(0.0, abs=1e-9)
        )
    graph = net.to_networkx()
    assert graph.number_of_edges() == net.n_segments


def test_scenario_with_sumo_net(tmp_path, grid_net):
    shutil.copy(grid_net, tmp_path / "city.net.xml")
    scenario_file = tmp_path / "scenario.yaml"
    scenario_file.write_text(
        "network: {kind: sumo, path: city.net.xml}\nbase_stations: {count: 2}\n"
        "esm: {kind: speed_limit}\n"
    )
    scenario = load_scenario(str(scenario_file))
    assert scenario.network.n_segments == 34 and scenario.bs_xy_m.shape == (2, 2)
    np.testing.assert_allclose(scenario.esm_speeds_mps, 13.89)


def test_grid_net_connections_are_the_allowed_moves(grid_net):
    net = load_sumo_net(grid_net)
    raw = sumolib.net.readNet(str(grid_net))
    expected = {
        (edge.getID(), target.getID())
        for edge in raw.getEdges(withInternal=False)
        for target in edge.getOutgoing()
    }
    a, b = net.allowed_moves()
    names = net.segment_names
    assert {(names[i], names[j]) for i, j in zip(a.tolist(), b.tolist())} == expected
    assert net.has_move_restrictions and (net.segment_to[a] == net.segment_from[b]).all()
    # netgenerate --no-turnarounds: no U-turn anywhere, so every arrival is a restricted state.
    assert not (net.segment_from[a] == net.segment_to[b]).any()
    assert net.forbidden_moves([0, int(net.segment_reverse[0])]) == 1
    label, sizes = net.strong_components()
    assert (label == 0).all() and sizes.tolist() == [12]


def osm_net(relative: str) -> Path:
    import sumo

    path = Path(sumo.SUMO_HOME) / relative
    if not path.is_file():
        pytest.skip(f"{relative} is not in this SUMO package")
    return path


def test_bad_files(tmp_path):
    with pytest.raises(SumoNetError, match="^path: no such SUMO network file: .*missing.net.xml"):
        load_sumo_net(tmp_path / "missing.net.xml")
    broken = tmp_path / "broken.net.xml"
    broken.write_text("<net><edge id='a'")
    with pytest.raises(SumoNetError, match="^path: .*broken.net.xml is not valid XML"):
        load_sumo_net(broken)
    empty = tmp_path / "empty.net.xml"
    empty.write_text('<net version="1.20"></net>')
    with pytest.raises(SumoNetError, match="empty.net.xml has no normal edges"):
        load_sumo_net(empty)
    unversioned = tmp_path / "unversioned.net.xml"
    unversioned.write_text('<net><edge id="a"/></net>')
    with pytest.raises(SumoNetError, match="unversioned.net.xml is not a netconvert network"):
        load_sumo_net(unversioned)
    blank = tmp_path / "blank.net.xml"
    blank.write_text("")
    with pytest.raises(SumoNetError, match="^path: .*blank.net.xml is not valid XML"):
        load_sumo_net(blank)
    other = tmp_path / "routes.rou.xml"
    other.write_text('<routes><vehicle id="v"/></routes>')
    with pytest.raises(SumoNetError, match="not a SUMO network \\(root element <routes>"):
        load_sumo_net(other)
    folder = tmp_path / "folder.net.xml"
    folder.mkdir()
    with pytest.raises(SumoNetError, match="^path: no such SUMO network file"):
        load_sumo_net(folder)


@pytest.mark.parametrize("cut", [0.3, 0.7, 0.999])
def test_truncated_real_network(tmp_path, cut):
    data = osm_net("tools/game/DRT/osm.net.xml").read_bytes()
    truncated = tmp_path / "osm.net.xml"
    truncated.write_bytes(data[: int(cut * len(data))])
    with pytest.raises(SumoNetError) as caught:
        load_sumo_net(truncated)
    message = str(caught.value)
    assert message.startswith(f"path: {truncated} ") and "\n" not in message
    assert "not valid XML" in message or "cannot read" in message


def test_truncated_gzip_and_garbage(tmp_path):
    import gzip

    data = gzip.compress(osm_net("tools/game/bs3d/bs.net.xml").read_bytes())
    cut = tmp_path / "bs.net.xml.gz"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(SumoNetError, match="^path: .*bs.net.xml.gz"):
        load_sumo_net(cut)
    garbage = tmp_path / "garbage.net.xml.gz"
    garbage.write_bytes(b"not gzip at all")
    with pytest.raises(SumoNetError, match="^path: cannot read .*garbage.net.xml.gz"):
        load_sumo_net(garbage)


def test_no_edges_for_the_vehicle_class():
    with pytest.raises(
        SumoNetError, match="osm.net.xml has no normal edges usable by vclass 'ship'"
    ):
        load_sumo_net(osm_net("tools/game/DRT/osm.net.xml"), "ship")


def test_a_scenario_names_the_bad_network(tmp_path):
    from ccav_core.model.scenario_errors import ScenarioError

    (tmp_path / "city.net.xml").write_text("<net><edge")
    scenario_file = tmp_path / "scenario.yaml"
    scenario_file.write_text("network: {kind: sumo, path: city.net.xml}\n")
    with pytest.raises(ScenarioError, match="^network.path: .*city.net.xml is not valid XML"):
        load_scenario(str(scenario_file))


def test_osm_networks_load_with_their_connections():
    for relative in (
        "tools/game/DRT/osm.net.xml",
        "tools/game/bs3d/bs.net.xml",
        "tools/game/A10KW/osm.net.xml",
    ):
        path = osm_net(relative)
        net = load_sumo_net(path)
        raw = sumolib.net.readNet(str(path))
        names = set(net.segment_names)
        expected = {
            (e.getID(), t.getID())
            for e in raw.getEdges(withInternal=False)
            if e.getID() in names
            for t, connections in e.getOutgoing().items()
            if t.getID() in names
            and any(
                c.getFromLane().allows("passenger") and c.getToLane().allows("passenger")
                for c in connections
            )
        }
        a, b = net.allowed_moves()
        assert len(a) == len(expected) > net.n_segments
        label, sizes = net.strong_components()
        assert sizes[0] >= 0.4 * net.n_intersections and (np.diff(sizes) <= 0).all()


def test_lanes_count_only_what_the_vehicle_class_may_use():
    """The shipped city's OSM edges carry sidewalks; L (traffic control) counts car lanes only."""
    import sumolib

    path = Path(__file__).resolve().parents[1] / "ccav_core" / "scenarios" / "city.net.xml"
    network = load_sumo_net(path)
    edges = {edge.getID(): edge for edge in sumolib.net.readNet(str(path)).getEdges()}
    all_lanes = np.array([edges[name].getLaneNumber() for name in network.segment_names])
    car_lanes = np.array(
        [
            sum(lane.allows("passenger") for lane in edges[name].getLanes())
            for name in network.segment_names
        ]
    )
    assert (network.segment_lanes == car_lanes).all() and (car_lanes >= 1).all()
    assert (car_lanes < all_lanes).sum() > 0  # sidewalks exist and are not counted
