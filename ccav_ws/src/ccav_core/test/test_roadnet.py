"""Tests of the road network model, the Manhattan grid generator and scenario loading."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ccav_core.model.bs_placement import lattice_positions
from ccav_core.model.roadnet import RoadNetwork, RoadNetworkError, manhattan_grid
from ccav_core.model.scenario import load_scenario
from ccav_core.model.scenario_errors import ScenarioError

PAPER_GRID = manhattan_grid()


def brute_force_distance(net: RoadNetwork, xy: np.ndarray) -> np.ndarray:
    """Distance from each point to the nearest polyline piece, by exhaustive search."""
    best = np.full(len(xy), np.inf)
    for i in range(net.n_segments):
        shape = net.segment_shape(i)
        a, d = shape[:-1], np.diff(shape, axis=0)
        rel = xy[:, None, :] - a
        t = np.clip((rel * d).sum(-1) / (d**2).sum(-1), 0, 1)
        best = np.minimum(best, np.linalg.norm(rel - t[..., None] * d, axis=-1).min(axis=1))
    return best


def test_paper_grid_sizes_and_geometry():
    net = PAPER_GRID
    assert (net.n_intersections, net.n_segments) == (561, 2120)
    assert net.bounding_box_m() == (0.0, 0.0, 2500.0, 5000.0)
    assert sorted(set(net.segment_length_m.tolist())) == [100.0, 250.0]
    assert (net.segment_lanes == 2).all() and (net.segment_reverse >= 0).all()
    assert net.segment_length_m.sum() == pytest.approx(2 * (11 * 5000 + 51 * 2500))
    reverse = net.segment_reverse
    assert (reverse[reverse] == np.arange(net.n_segments)).all()
    assert (net.segment_from[reverse] == net.segment_to).all()
    assert net.coincides_with_reverse.all()
    # RI (s, a) = s * 11 + a sits at (250 a, 100 s); every inner RI has 4 out-segments
    assert net.intersection_xy_m[5 * 11 + 3].tolist() == [750.0, 500.0]
    assert np.bincount(net.segment_from, minlength=561).max() == 4


def test_one_way_grid_alternates_directions():
    net = manhattan_grid(4, 5, two_way=False)
    assert (net.segment_reverse == -1).all() and not net.coincides_with_reverse.any()
    heading = net.heading_at(np.arange(net.n_segments), 0.0)
    avenue = heading[:, 0] == 0
    x = net.intersection_xy_m[net.segment_from, 0]
    y = net.intersection_xy_m[net.segment_from, 1]
    north = heading[:, 1] > 0
    assert (north[avenue] == ((x[avenue] / 250) % 2 == 0)).all()
    east = heading[:, 0] > 0
    assert (east[~avenue] == ((y[~avenue] / 100) % 2 == 0)).all()


@pytest.mark.slow
def test_large_grid_has_the_stated_size():  # size only: timings belong to the benchmarks
    net = manhattan_grid(1000, 1000)
    assert net.n_intersections == 10**6 and net.n_segments == 4 * 999 * 1000


def test_immutable():
    net = manhattan_grid(3, 3)
    with pytest.raises(AttributeError):
        net.segment_length_m = np.ones(net.n_segments)
    with pytest.raises(ValueError):
        net.segment_length_m[0] = 1.0
    with pytest.raises(ValueError):
        net.intersection_xy_m[0, 0] = 1.0


def test_constructor_copies_and_validates():
    xy = np.array([[0.0, 0.0], [100.0, 0.0]])
    fields = dict(
        intersection_xy_m=xy,
        segment_from=[0, 1],
        segment_to=[1, 0],
        segment_length_m=[100.0, 100.0],
        segment_lanes=[1, 1],
        segment_speed_limit_mps=[10.0, 10.0],
        segment_reverse=[1, 0],
        shape_xy_m=[[0, 0], [100, 0], [100, 0], [0, 0]],
        shape_offsets=[0, 2, 4],
    )
    net = RoadNetwork(**fields)
    xy[0, 0] = 5.0  # the caller's array stays writable and the network is unaffected
    assert net.intersection_xy_m[0, 0] == 0.0
    for field, value in (
        ("segment_length_m", [100.0, -1.0]),
        ("segment_reverse", [1, -1]),
        ("segment_to", [1, 7]),
        ("shape_offsets", [0, 1, 4]),
        ("segment_lanes", [0, 1]),
    ):
        with pytest.raises(RoadNetworkError, match=field):
            RoadNetwork(**{**fields, field: value})
    with pytest.raises(RoadNetworkError, match="avenues"):
        manhattan_grid(1, 5)
    with pytest.raises(RoadNetworkError, match="block_width_m"):
        manhattan_grid(3, 5, block_width_m=0.0)


def test_point_heading_and_polyline_scaling():
    # An L-shaped polyline of 20 m drawn length for a segment whose file length is 40 m.
    net = RoadNetwork(
        intersection_xy_m=[[0, 0], [10, 10]],
        segment_from=[0],
        segment_to=[1],
        segment_length_m=[40.0],
        segment_lanes=[1],
        segment_speed_limit_mps=[10.0],
        segment_reverse=[-1],
        shape_xy_m=[[0, 0], [10, 0], [10, 10]],
        shape_offsets=[0, 3],
    )
    assert net.point_at(0, [0.0, 10.0, 20.0, 30.0, 40.0, 99.0]).tolist() == [
        [0, 0],
        [5, 0],
        [10, 0],
        [10, 5],
        [10, 10],
        [10, 10],
    ]
    assert net.heading_at(0, [5.0, 35.0]).tolist() == [[1, 0], [0, 1]]
    segment, offset, distance = net.project([[4.0, 1.0], [12.0, 6.0]])
    assert segment.tolist() == [0, 0]
    np.testing.assert_allclose(offset, [8.0, 32.0])
    np.testing.assert_allclose(distance, [1.0, 2.0])


@settings(max_examples=30, deadline=None)
@given(
    segment=st.integers(0, 2119),
    fraction=st.floats(0, 1),
    side=st.floats(-4.0, 4.0).filter(lambda s: abs(s) > 1e-3),
)
def test_project_inverts_point_at(segment, fraction, side):
    net = PAPER_GRID
    offset = fraction * net.segment_length_m[segment]
    heading = net.heading_at(segment, offset)
    normal = np.array([-heading[1], heading[0]])
    xy = net.point_at(segment, offset) + side * normal
    seg, off, dist = net.project(xy)
    # Inner points project back onto the same road (this direction or its coincident twin).
    if 5.0 < offset < net.segment_length_m[segment] - 5.0:
        assert seg in (segment, net.segment_reverse[segment])
        expected = offset if seg == segment else net.segment_length_m[segment] - offset
        assert off == pytest.approx(expected, abs=1e-6)
        assert dist == pytest.approx(abs(side), abs=1e-6)
    np.testing.assert_allclose(np.linalg.norm(net.point_at(seg, off) - xy), dist, atol=1e-9)


def test_project_is_exact_nearest_and_vectorised():
    net = manhattan_grid(4, 5)
    rng = np.random.default_rng(0)
    xy = rng.uniform((-50, -50), (800, 450), size=(3000, 2))
    segment, offset, distance = net.project(xy)
    np.testing.assert_allclose(distance, brute_force_distance(net, xy), atol=1e-9)
    back = np.linalg.norm(net.point_at(segment, offset) - xy, axis=1)
    np.testing.assert_allclose(back, distance, atol=1e-9)
    grid_seg, _, grid_dist = net.project(xy.reshape(30, 100, 2), max_distance_m=10.0)
    assert grid_seg.shape == (30, 100)
    assert ((grid_seg.ravel() == -1) == (distance > 10.0)).all()
    assert np.isinf(grid_dist.ravel()[distance > 10.0]).all()
    seg, off, dist = net.project([[np.nan, 0.0]])
    assert seg[0] == -1 and np.isnan(off[0]) and np.isinf(dist[0])


def test_segments_near():
    net = PAPER_GRID
    segment, offset, distance = net.segments_near((500.0, 400.0), 1.0)  # an inner RI
    assert len(segment) == 4  # four roads meet; one id per coincident pair
    assert np.allclose(distance, 0.0)
    assert set(net.segment_from[segment].tolist() + net.segment_to[segment].tolist()) >= {
        4 * 11 + 2
    }


def test_nearest_intersection():
    net = PAPER_GRID
    xy = [[3.0, 4.0], [240.0, 95.0], [125.0, 50.0], [np.nan, 0.0]]
    ids = net.nearest_intersection(xy, tolerance_m=20.0)
    assert ids.tolist() == [0, 12, -1, -1]
    assert net.nearest_intersection([[125.0, 50.0]]).tolist() in ([0], [1], [11], [12])


def test_the_direct_nearest_intersection_is_the_k_d_trees() -> None:
    """``nearest_intersection`` compares every RI without scipy where that decides as the k-d
    tree does (a clear nearest, a distance clear of the tolerance): the same ids as the tree,
    on random positions and on exact ties (those left to the tree)."""
    net = manhattan_grid(11, 51)
    tree = net._intersection_tree
    x0, y0, x1, y1 = net.bounding_box_m()
    rng = np.random.default_rng(3)
    random_xy = rng.uniform([x0 - 300, y0 - 300], [x1 + 300, y1 + 300], (500, 2))
    ties_xy = net.intersection_xy_m[:20] + [125.0, 50.0]  # block centres: four RIs as near
    for xy in (random_xy, ties_xy):
        for tolerance_m in (np.inf, 60.0):
            distance, index = tree.query(xy, k=1, distance_upper_bound=tolerance_m)
            expected = np.where(np.isfinite(distance), index, -1)
            assert (net.nearest_intersection(xy, tolerance_m) == expected).all()
    assert net._nearest_by_scan(random_xy, np.inf) is not None  # decided without the tree
    assert net._nearest_by_scan(ties_xy, np.inf) is None


def test_to_networkx():
    net = manhattan_grid(3, 4)
    graph = net.to_networkx()
    assert graph.number_of_nodes() == net.n_intersections
    assert graph.number_of_edges() == net.n_segments
    for s in (0, 5, net.n_segments - 1):
        data = graph.edges[int(net.segment_from[s]), int(net.segment_to[s])]
        assert data["segment_id"] == s and data["length_m"] == net.segment_length_m[s]
    assert graph.nodes[4]["xy_m"] == (250.0, 100.0)


# ---------------------------------------------------------------------- scenarios
def test_default_scenario_is_the_papers_manhattan():
    scenario = load_scenario()
    assert (scenario.network.n_intersections, scenario.network.n_segments) == (561, 2120)
    assert scenario.bs_xy_m.shape == (21, 2) and scenario.radio.antennas == 128
    assert scenario.gamma_levels_mbps == (40.0, 55.0, 70.0) and scenario.gamma_mbps == 55.0
    assert scenario.bin_length_m == 10.0 and scenario.radio.csi_delay_s == 1e-3
    assert set(np.unique(scenario.esm_speeds_mps).tolist()) == {10.0, 20.0, 30.0}
    # uniform 3 x 7 lattice, snapped to RIs
    ids = scenario.network.nearest_intersection(scenario.bs_xy_m, tolerance_m=1e-9)
    assert (ids >= 0).all()
    assert sorted(set(scenario.bs_xy_m[:, 0].tolist())) == [500.0, 1250.0, 2000.0]
    assert len(set(scenario.bs_xy_m[:, 1].tolist())) == 7
    # the same seed gives the same ESM; another seed another one
    assert (scenario.esm.speeds(scenario.network) == scenario.esm_speeds_mps).all()
    assert (scenario.esm.speeds(scenario.network, seed=99) != scenario.esm_speeds_mps).any()
    assert scenario.radio_model() is scenario.radio_model()


def test_lattice_positions():
    xy = lattice_positions(21, (0.0, 0.0, 2500.0, 5000.0))
    assert len(xy) == 21 and len(set(xy[:, 0].round(6))) == 3 and len(set(xy[:, 1].round(6))) == 7
    xy = lattice_positions(5, (0.0, 0.0, 1000.0, 1000.0))
    assert len(xy) == 5 and len({tuple(p) for p in xy.round(6)}) == 5


def write(tmp_path: Path, text: str) -> str:
    path = tmp_path / "scenario.yaml"
    path.write_text(text)
    return str(path)


def test_scenario_variants(tmp_path):
    scenario = load_scenario(
        write(
            tmp_path,
            """
network: {avenues: 4, streets: 5, two_way: false}
base_stations: {placement: explicit, positions_m: [[10.0, 20.0], [700, 400]], snap_to_intersection: false}
radio: {carrier_frequency_hz: 3.5e9, users_per_bs: 4}
esm: {kind: constant, speed_mps: 15}
""",
        )
    )
    assert scenario.network.n_intersections == 20 and (scenario.network.segment_reverse == -1).all()
    assert scenario.bs_xy_m.tolist() == [[10.0, 20.0], [700.0, 400.0]]
    assert scenario.radio.carrier_frequency_hz == 3.5e9 and scenario.radio.users_per_bs == 4
    assert (scenario.esm_speeds_mps == 15.0).all()
    random_bs = load_scenario(
        write(
            tmp_path,
            "seed: 3\nbase_stations: {placement: random, count: 4}\nesm: {kind: speed_limit}\n",
        )
    )
    assert random_bs.bs_xy_m.shape == (4, 2) and (random_bs.esm_speeds_mps == 30.0).all()
    per_segment = load_scenario(
        write(
            tmp_path,
            "network: {avenues: 2, streets: 2}\nbase_stations: {count: 2}\nesm: {kind: "
            "per_segment, speeds_mps: [1, 2, 3, 4, 5, 6, 7, 8]}\n",
        )
    )
    assert per_segment.esm_speeds_mps.tolist() == [1, 2, 3, 4, 5, 6, 7, 8]


@pytest.mark.parametrize(
    "text, key",
    [
        ("network: {avenuez: 3}", "network.avenuez"),
        ("network: {avenues: 1}", "network.avenues"),
        ("network: {avenues: 2.5}", "network.avenues"),
        ("network: {kind: sumo, path: missing.net.xml}", "network.path"),
        ("network: {kind: tram}", "network.kind"),
        ("base_stations: {count: 0}", "base_stations.count"),
        ("base_stations: {antennas: 0}", "base_stations.antennas"),
        ("base_stations: {antennas: 4}", "radio.users_per_bs"),
        (
            "base_stations: {placement: explicit, positions_m: [[1, 2, 3]]}",
            "base_stations.positions_m",
        ),
        ("radio: {bandwidth_hz: -1}", "radio.bandwidth_hz"),
        ("radio: {antennas: 64}", "radio.antennas"),
        ("radio: {frequency: 2}", "radio.frequency"),
        ("gamma_levels_mbps: [55, 40]", "gamma_levels_mbps"),
        ("gamma_mbps: 60", "gamma_mbps"),
        ("epsilon: 1.5", "epsilon"),
        ("bin_length_m: 0", "bin_length_m"),
        ("min_samples: 0", "min_samples"),
        ("esm: {kind: constant}", "esm.speed_mps"),
        ("esm: {kind: per_segment, speeds_mps: [1, 2]}", "esm.speeds_mps"),
        ("esm: {kind: random, speeds_mps: [10, -1]}", "esm.speeds_mps.1"),
        ("seed: -1", "seed"),
        ("colour: blue", "colour"),
        ("[1, 2]", "scenario"),
        ("network: [", "path"),
    ],
)
def test_bad_scenarios_name_the_key(tmp_path, text, key):
    with pytest.raises(ScenarioError) as error:
        load_scenario(write(tmp_path, text))
    assert str(error.value).startswith(key + ":"), str(error.value)
    assert isinstance(error.value, ValueError)


def test_missing_scenario_file():
    with pytest.raises(ScenarioError, match="^path:"):
        load_scenario("/nonexistent/scenario.yaml")
