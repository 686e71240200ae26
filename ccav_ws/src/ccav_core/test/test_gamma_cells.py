"""Tests of gamma-rate cell construction, the model ground truth and the report estimator."""

import dataclasses
from dataclasses import replace

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from test_routing_turns import sumo_file

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.bs_graph import bs_graph
from ccav_core.cells.builder import CellBuilder
from ccav_core.cells.estimator import RateMapEstimator
from ccav_core.cells.model_cells import cells_from_model, model_covered_bins
from ccav_core.cells.types import CellMap, IdSet, RateMapError
from ccav_core.model.radio import RadioModel
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.model.scenario import load_scenario

SCENARIO = load_scenario()
GRID = SCENARIO.network
RADIO = SCENARIO.radio_model()
LAYOUT = BinLayout(GRID, SCENARIO.bin_length_m)
ESM = SCENARIO.esm_speeds_mps


# ---------------------------------------------------------------------- helpers
def oracle_members(builder: CellBuilder, covered: np.ndarray, b: int) -> tuple[set[int], set[int]]:
    """The cell of BS b by the documented adjacency rules (the paper's): the component of its
    covered bins that holds a covered anchor bin (the BS node joins them all), or nothing."""
    anchors = set(builder.anchors[b].tolist())
    return next(
        (comp for comp in bs_components(builder, covered, b) if comp[0] & anchors),
        (set(), set()),
    )


def cell_bins(layout: BinLayout, cell) -> set[int]:
    """The bins of a cell's runs (``bin_index`` maps a run's start to its first bin exactly)."""
    bins = set()
    for cover in cell.segments:
        first = layout.bin_index(cover.segment_id, cover.start_m)
        last = layout.bin_index(cover.segment_id, cover.end_m - 1e-9)
        bins.update(range(int(first), int(last) + 1))
    return bins


def check_cell_map(
    layout: BinLayout, builder: CellBuilder, cells: CellMap, covered: np.ndarray
) -> None:
    """Every structural property of a CellMap built from ``covered``."""
    net = layout.network
    members = []
    for b, cell in enumerate(cells.cells):
        assert cell.bs_id == b and tuple(builder.bs_xy_m[b]) == cell.bs_xy_m
        bins = cell_bins(layout, cell)
        assert {int(x) for x in np.flatnonzero(covered[:, b])} >= bins  # never an uncovered bin
        expected_bins, expected_ris = oracle_members(builder, covered, b)
        assert bins == expected_bins and set(cell.intersections) == expected_ris  # contiguous
        if bins:
            assert bins & set(builder.anchors[b].tolist())  # contains its BS
        full = {
            s
            for s in range(net.n_segments)
            if set(range(layout.segment_bin_offsets[s], layout.segment_bin_offsets[s + 1])) <= bins
        }
        assert set(cell.full_segments) == full
        for s in cell.full_segments:
            assert {int(net.segment_from[s]), int(net.segment_to[s])} <= set(cell.intersections)
        assert cell.covered_length_m == pytest.approx(
            sum(layout.bin_end_m[i] - layout.bin_start_m[i] for i in bins)
        )
        members.append((bins, set(cell.intersections)))
    graph = bs_graph(cells, touching=False)
    assert set(graph.nodes) == set(range(len(cells.cells)))
    for a, cell in enumerate(cells.cells):
        for core in cell.core_nodes:
            b = core.neighbour_cell_id
            assert graph.has_edge(a, b)
            if core.intersection_id is not None:
                assert core.segment_id is None and core.offset_m is None
                assert (
                    core.intersection_id in members[a][1] and core.intersection_id in members[b][1]
                )
                assert core.xy_m == tuple(net.intersection_xy_m[core.intersection_id])
            else:
                shared = int(layout.bin_index(core.segment_id, core.offset_m))
                assert shared in members[a][0] and shared in members[b][0]
                np.testing.assert_allclose(core.xy_m, net.point_at(core.segment_id, core.offset_m))
                for c in (a, b):  # the midpoint lies in both cells' covered runs
                    assert any(
                        cover.segment_id == core.segment_id
                        and cover.start_m <= core.offset_m <= cover.end_m
                        for cover in cells.cells[c].segments
                    )
    for a, b in graph.edges:
        shares = (members[a][0] & members[b][0]) or (members[a][1] & members[b][1])
        assert shares
        assert graph.edges[a, b]["core_nodes"]
        assert any(core.neighbour_cell_id == a for core in cells.cells[b].core_nodes)
    for a in range(len(members)):
        for b in range(a + 1, len(members)):
            if (members[a][0] & members[b][0]) or (members[a][1] & members[b][1]):
                assert graph.has_edge(a, b)


def small_world(dims, block, bin_length, bs_spec, rule="paper"):
    net = manhattan_grid(dims[0], dims[1], block_length_m=block[0], block_width_m=block[1])
    x1, y1 = block[0] * (dims[0] - 1), block[1] * (dims[1] - 1)
    bs_xy = [
        net.intersection_xy_m[v % net.n_intersections] if kind == 0 else (u * x1, w * y1)
        for kind, v, u, w in bs_spec
    ]
    layout = BinLayout(net, bin_length)
    return layout, CellBuilder(layout, np.array(bs_xy, dtype=float), rule)


world = st.tuples(
    st.tuples(st.integers(2, 5), st.integers(2, 5)),
    st.sampled_from([(100.0, 60.0), (250.0, 100.0), (40.0, 40.0)]),
    st.sampled_from([10.0, 25.0, 45.0, 300.0]),
    st.lists(
        st.tuples(st.integers(0, 1), st.integers(0, 100), st.floats(0, 1), st.floats(0, 1)),
        min_size=1,
        max_size=4,
    ),
)


# ---------------------------------------------------------------------- cell construction
@settings(max_examples=40, deadline=None)
@given(world=world, seed=st.integers(0, 2**32 - 1), density=st.floats(0.3, 1.0))
def test_cells_from_random_masks_are_contiguous_and_consistent(world, seed, density):
    layout, builder = small_world(*world)
    covered = np.random.default_rng(seed).random((layout.n_bins, builder.n_bs)) < density
    cells = builder.build(covered, 55.0, 0.05, revision=3, esm_revision=7)
    assert (cells.revision, cells.esm_revision, cells.gamma_mbps) == (3, 7, 55.0)
    check_cell_map(layout, builder, cells, covered)


@settings(max_examples=40, deadline=None)
@given(
    world=world,
    seed=st.integers(0, 2**32 - 1),
    density=st.floats(0.4, 1.0),
    keep=st.floats(0.5, 1.0),
)
def test_smaller_covered_sets_give_nested_cells(world, seed, density, keep):
    layout, builder = small_world(*world)
    rng = np.random.default_rng(seed)
    covered_low = rng.random((layout.n_bins, builder.n_bs)) < density  # e.g. gamma1
    covered_high = covered_low & (rng.random(covered_low.shape) < keep)  # gamma2 > gamma1
    low = builder.build(covered_low, 40.0, 0.05)
    high = builder.build(covered_high, 55.0, 0.05)
    for big, small in zip(low.cells, high.cells):
        assert cell_bins(layout, small) <= cell_bins(layout, big)
        assert small.intersections <= big.intersections and small.full_segments <= big.full_segments


def bs_components(builder: CellBuilder, covered: np.ndarray, b: int) -> list[tuple[set, set]]:
    """Every connected component (bins, RIs) of BS b's covered bins by the documented adjacency
    rules (the BS node joins its covered anchor bins), with networkx."""
    layout, net = builder.layout, builder.layout.network
    graph = nx.Graph()
    for i in range(net.n_segments):
        first, stop = int(layout.segment_bin_offsets[i]), int(layout.segment_bin_offsets[i + 1])
        for j in range(first, stop):
            if covered[j, b]:
                graph.add_node(j)
        for j in range(first, stop - 1):
            if covered[j, b] and covered[j + 1, b]:
                graph.add_edge(j, j + 1)
        if covered[first, b]:
            graph.add_edge(first, ("ri", int(net.segment_from[i])))
        if covered[stop - 1, b]:
            graph.add_edge(stop - 1, ("ri", int(net.segment_to[i])))
    for a in builder.anchors[b]:
        if covered[a, b]:
            graph.add_edge("bs", int(a))
    return [
        ({n for n in c if isinstance(n, int)}, {n[1] for n in c if isinstance(n, tuple)})
        for c in nx.connected_components(graph)
    ]


def check_coverage_cell_map(
    layout: BinLayout, builder: CellBuilder, cells: CellMap, covered: np.ndarray
) -> None:
    """The ``coverage`` rule: every cell is a whole component of its BS's covered bins, the
    cells hold every covered bin, the BS's own component (the paper's cell) is one of them, and
    two cells have core nodes exactly where they share an RI or a bin or touch end to end."""
    net = layout.network
    components = {b: bs_components(builder, covered, b) for b in {c.bs_id for c in cells.cells}}
    members = []
    for c, cell in enumerate(cells.cells):
        assert cell.cell_id == c and tuple(builder.bs_xy_m[cell.bs_id]) == cell.bs_xy_m
        bins = cell_bins(layout, cell)
        assert bins and (bins, set(cell.intersections)) in components[cell.bs_id]
        members.append((bins, set(cell.intersections), cell.bs_id))
    assert [m[2] for m in members] == sorted(m[2] for m in members)  # numbered by BS
    held = set().union(*(m[0] for m in members)) if members else set()
    assert held == {int(i) for i in np.flatnonzero(covered.any(axis=1))}  # every covered bin
    for b in range(builder.n_bs):
        paper_cell = oracle_members(builder, covered, b)[0]
        if paper_cell:  # the paper's cell of BS b is a cell
            assert any(m[0] == paper_cell and m[2] == b for m in members)

    ends_inside: list[dict[int, list[float]]] = []  # per cell: segment -> its runs' inner ends
    starts: list[dict[int, list[float]]] = []  # per cell: segment -> its runs' starts
    for cell in cells.cells:
        ends_inside.append({})
        starts.append({})
        for run in cell.segments:
            if 0 < run.end_m < net.segment_length_m[run.segment_id]:
                ends_inside[-1].setdefault(run.segment_id, []).append(run.end_m)
            starts[-1].setdefault(run.segment_id, []).append(run.start_m)

    def touching(a: int, b: int) -> bool:
        """A run of cell a ends inside a segment where one of cell b's starts."""
        return any(
            abs(end_m - start_m) <= 1e-6
            for segment in ends_inside[a].keys() & starts[b].keys()
            for end_m in ends_inside[a][segment]
            for start_m in starts[b][segment]
        )

    graph = bs_graph(cells)
    for a in range(len(members)):
        for b in range(a + 1, len(members)):
            connected = bool(
                (members[a][0] & members[b][0])
                or (members[a][1] & members[b][1])
                or touching(a, b)
                or touching(b, a)
            )
            has_core = any(k.neighbour_cell_id == b for k in cells.cells[a].core_nodes)
            assert connected == has_core == graph.has_edge(a, b), (a, b)
            assert has_core == any(k.neighbour_cell_id == a for k in cells.cells[b].core_nodes)
    for cell in cells.cells:
        for core in cell.core_nodes:
            if core.segment_id is not None:  # inside a run of both cells
                for c in (cell.cell_id, core.neighbour_cell_id):
                    assert any(
                        cover.segment_id == core.segment_id
                        and cover.start_m - 1e-6 <= core.offset_m <= cover.end_m + 1e-6
                        for cover in cells.cells[c].segments
                    )


@settings(max_examples=40, deadline=None)
@given(world=world, seed=st.integers(0, 2**32 - 1), density=st.floats(0.05, 1.0))
def test_coverage_cells_keep_every_covered_bin(world, seed, density):
    layout, builder = small_world(*world, rule="coverage")
    covered = np.random.default_rng(seed).random((layout.n_bins, builder.n_bs)) < density
    cells = builder.build(covered, 55.0, 0.05)
    check_coverage_cell_map(layout, builder, cells, covered)


REAL_NETS = ("city", "tools/game/DRT/osm.net.xml", "tools/game/bs3d/bs.net.xml")


@pytest.mark.parametrize("net", REAL_NETS, ids=lambda net: net.split("/")[-2:][0])
def test_coverage_cells_of_real_nets_are_whole_components(net, tmp_path):
    """OSM nets (the packaged city, SUMO's DRT and bs3d with a 9-BS lattice at the scenario's
    gamma): bins of 5 m to 10 m, single-bin segments down to 0.2 m (internal junction lanes)
    and twin carriageways. Each cell is a whole component of its BS's covered bins."""
    if net == "city":
        scenario = load_scenario("city")
    else:
        scenario_file = tmp_path / "scenario.yaml"
        scenario_file.write_text(
            f"network: {{kind: sumo, path: '{sumo_file(net)}'}}\n"
            "base_stations: {count: 9}\nesm: {kind: random}\n"
        )
        scenario = load_scenario(str(scenario_file))
    layout = BinLayout(scenario.network, scenario.bin_length_m)
    covered = model_covered_bins(
        layout, scenario.radio_model(), scenario.esm_speeds_mps, scenario.gamma_mbps,
        scenario.epsilon,
    )  # fmt: skip
    builder = CellBuilder(layout, scenario.bs_xy_m, "coverage")
    cells = builder.build(covered, scenario.gamma_mbps, scenario.epsilon)
    assert len(cells.cells) > builder.n_bs  # several components per BS: the rule matters here
    check_coverage_cell_map(layout, builder, cells, covered)


@settings(max_examples=25, deadline=None)
@given(
    world=world,
    seed=st.integers(0, 2**32 - 1),
    density=st.floats(0.2, 1.0),
    keep=st.floats(0.5, 1.0),
)
def test_smaller_covered_sets_give_nested_coverage(world, seed, density, keep):
    layout, builder = small_world(*world, rule="coverage")
    rng = np.random.default_rng(seed)
    covered_low = rng.random((layout.n_bins, builder.n_bs)) < density
    covered_high = covered_low & (rng.random(covered_low.shape) < keep)

    def held(cells: CellMap) -> set[int]:
        return set().union(set(), *(cell_bins(layout, c) for c in cells.cells))

    low, high = builder.build(covered_low, 40.0, 0.05), builder.build(covered_high, 55.0, 0.05)
    assert held(high) <= held(low)


@pytest.mark.slow
def test_coverage_cells_of_real_shadowing_and_the_bad_inputs():
    """The default scenario's model cells under both rules: the coverage cells hold every
    covered bin and the paper's cells among them; a BS covering every bin gives one cell
    per BS, thousands of single-bin pockets a bounded map, an unknown rule a clear error."""
    covered = model_covered_bins(LAYOUT, RADIO, ESM, 55.0, SCENARIO.epsilon)
    builder = CellBuilder(LAYOUT, SCENARIO.bs_xy_m, "coverage")
    cells = builder.build(covered, 55.0, SCENARIO.epsilon)
    check_coverage_cell_map(LAYOUT, builder, cells, covered)
    paper = CellBuilder(LAYOUT, SCENARIO.bs_xy_m, "paper").build(covered, 55.0, 0.05)
    assert sum(c.covered_length_m for c in paper.cells) < sum(
        c.covered_length_m for c in cells.cells
    )
    everything = builder.build(np.ones_like(covered), 55.0, 0.05)
    assert [c.bs_id for c in everything.cells] == list(range(builder.n_bs))
    pockets = np.zeros_like(covered)
    pockets[::2, :] = True  # every other bin, for every BS: ~18,000 pockets per BS
    noisy = builder.build(pockets, 55.0, 0.05)
    assert len(noisy.cells) <= covered.shape[0]  # redundant pockets dropped: one per bin at most
    assert set().union(*(cell_bins(LAYOUT, c) for c in noisy.cells)) >= set(
        np.flatnonzero(pockets.any(axis=1)).tolist()
    )
    with pytest.raises(RateMapError, match="cell_rule"):
        CellBuilder(LAYOUT, SCENARIO.bs_xy_m, "largest")


def test_anchor_bins():
    layout, builder = small_world((3, 3), (100.0, 60.0), 10.0, [(0, 4, 0, 0), (1, 0, 0.25, 0.0)])
    net = layout.network
    # BS 0 at the centre RI: the end bins of its 8 segments
    touching = np.flatnonzero((net.segment_from == 4) | (net.segment_to == 4))
    expected = {
        int(layout.segment_bin_offsets[s])
        if net.segment_from[s] == 4
        else int(layout.segment_bin_offsets[s + 1] - 1)
        for s in touching
    }
    assert set(builder.anchors[0].tolist()) == expected and len(expected) == 8
    # BS 1 at (50, 0), mid-street: the bins of both directions under it
    segment = int(np.flatnonzero((net.segment_from == 0) & (net.segment_to == 1))[0])
    assert set(builder.anchors[1].tolist()) == {
        int(layout.bin_index(segment, 50.0)),
        int(layout.bin_index(net.segment_reverse[segment], 50.0)),
    }


def test_bin_layout():
    net = manhattan_grid(2, 2, block_length_m=95.0, block_width_m=10.0)
    layout = BinLayout(net, 10.0)
    assert np.diff(layout.segment_bin_offsets).tolist() == [1, 1, 1, 1, 10, 10, 10, 10]
    assert layout.n_bins == 44 and layout.bin_segment.tolist()[:5] == [0, 1, 2, 3, 4]
    assert layout.bin_end_m[13] == pytest.approx(9.5 * 10) and layout.bin_start_m[4] == 0.0
    assert layout.bin_index([4, 4, 4], [0.0, 9.6, 200.0]).tolist() == [4, 5, 13]
    np.testing.assert_allclose(layout.bin_center_xy_m[4], [4.75, 0.0])
    with pytest.raises(RateMapError, match="^bin_length_m:"):
        BinLayout(net, 0.0)


def test_bin_index_is_exact_at_bin_boundaries():
    """A bin's start maps to that bin and the offset just below it to the bin before, though
    offset / size rounds: 257.62 m (a DRT segment) in 26 bins puts bin 13 at 128.81 m, and
    128.81 / 9.9085 = 12.999999999999998."""
    layout = BinLayout(manhattan_grid(2, 2, block_length_m=257.62, block_width_m=101.35), 10.0)
    segment, bins = layout.bin_segment, np.arange(layout.n_bins)
    assert (layout.bin_index(segment, layout.bin_start_m) == bins).all()
    inner = layout.bin_start_m > 0
    below = np.nextafter(layout.bin_start_m[inner], -np.inf)
    assert (layout.bin_index(segment[inner], below) == bins[inner] - 1).all()
    last = layout.segment_bin_offsets[1:] - 1
    ends = layout.bin_end_m[last]
    assert (layout.bin_index(np.arange(layout.network.n_segments), ends) == last).all()  # clipped


def test_cell_types_are_frozen():
    cells = cells_from_model(
        GRID, RADIO, SCENARIO.bs_xy_m, np.full(GRID.n_segments, 10.0), 55.0, 0.05
    )
    cell = cells.cells[0]
    for obj, field in ((cells, "revision"), (cell, "segments"), (cell.segments[0], "end_m")):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(obj, field, 0)
    assert isinstance(cell.intersections, IdSet) and isinstance(cell.full_segments, IdSet)
    with pytest.raises(ValueError):
        cell.intersections.ids[0] = -1  # read-only


@given(st.lists(st.integers(0, 50), max_size=30), st.lists(st.integers(0, 50), max_size=30))
def test_id_sets_behave_as_frozensets(a, b):
    ids, other = IdSet.of(a), frozenset(b)
    assert ids == frozenset(a) and frozenset(a) == ids and hash(ids) == hash(frozenset(a))
    assert list(ids) == sorted(set(a)) and len(ids) == len(set(a))
    assert all((x in ids) == (x in a) for x in range(-1, 52)) and "1" not in ids
    for op in ("__sub__", "__and__", "__or__", "__xor__"):
        result = getattr(ids, op)(other)
        assert isinstance(result, IdSet) and result == getattr(frozenset(a), op)(other)
    assert (ids == IdSet.of(b)) == (set(a) == set(b)) and ids.isdisjoint(b) == set(a).isdisjoint(b)
    assert IdSet.of(ids) is ids and IdSet.of(np.array(a, np.int64)) == ids


# ---------------------------------------------------------------------- ground truth
@pytest.mark.slow
def test_model_cells_of_the_default_scenario():
    builder = CellBuilder(LAYOUT, SCENARIO.bs_xy_m, "paper")
    previous = None
    for gamma in SCENARIO.gamma_levels_mbps:
        covered = model_covered_bins(LAYOUT, RADIO, ESM, gamma, SCENARIO.epsilon)
        cells = cells_from_model(
            GRID, RADIO, SCENARIO.bs_xy_m, ESM, gamma, SCENARIO.epsilon, cell_rule="paper"
        )
        assert cells == builder.build(covered, gamma, SCENARIO.epsilon)
        check_cell_map(LAYOUT, builder, cells, covered)
        assert sum(len(c.core_nodes) for c in cells.cells) > 0 or gamma == 70.0
        if previous is not None:  # gamma1 < gamma2: the gamma1 cell contains the gamma2 cell
            for big, small in zip(previous.cells, cells.cells):
                assert cell_bins(LAYOUT, small) <= cell_bins(LAYOUT, big)
                assert small.intersections <= big.intersections
        previous = cells
    assert not all(cell.is_empty for cell in previous.cells)


@pytest.mark.slow
def test_cells_judge_each_segment_at_its_esm_speed():
    slow = model_covered_bins(LAYOUT, RADIO, np.full(GRID.n_segments, 10.0), 55.0, 0.05)
    fast = model_covered_bins(LAYOUT, RADIO, np.full(GRID.n_segments, 30.0), 55.0, 0.05)
    mixed = model_covered_bins(LAYOUT, RADIO, ESM, 55.0, 0.05)
    speed = ESM[LAYOUT.bin_segment]
    np.testing.assert_array_equal(mixed[speed == 10.0], slow[speed == 10.0])
    np.testing.assert_array_equal(mixed[speed == 30.0], fast[speed == 30.0])
    assert fast.sum() < slow.sum()


def test_cells_from_model_checks_its_inputs():
    with pytest.raises(RateMapError, match="^esm_speeds_mps:"):
        cells_from_model(GRID, RADIO, SCENARIO.bs_xy_m, ESM[:-1], 55.0, 0.05)
    with pytest.raises(RateMapError, match="^epsilon:"):
        cells_from_model(GRID, RADIO, SCENARIO.bs_xy_m, ESM, 55.0, 0.0)
    with pytest.raises(RateMapError, match="^radio:"):
        cells_from_model(manhattan_grid(3, 3), RADIO, SCENARIO.bs_xy_m, ESM, 55.0, 0.05)


# ---------------------------------------------------------------------- estimator
def new_estimator(**kwargs) -> RateMapEstimator:
    min_samples = kwargs.pop("min_samples", SCENARIO.min_samples)
    return RateMapEstimator(
        GRID,
        SCENARIO.bs_xy_m,
        SCENARIO.bin_length_m,
        SCENARIO.speed_classes_mps,
        SCENARIO.gamma_levels_mbps,
        min_samples,
        **kwargs,
    )


@pytest.mark.slow
def test_noiseless_reports_reproduce_the_model_cells():
    quiet = RadioModel(
        GRID,
        SCENARIO.bs_xy_m,
        replace(SCENARIO.radio, hardening_scale=0.0, measurement_noise_std=0.0),
        SCENARIO.seed,
    )
    estimator = new_estimator(min_samples=2)
    # two reports per bin and BS, at the bin centre and at the segment's ESM speed
    segment = np.repeat(LAYOUT.bin_segment, quiet.n_bs)
    offset = np.repeat(0.5 * (LAYOUT.bin_start_m + LAYOUT.bin_end_m), quiet.n_bs)
    xy = np.repeat(LAYOUT.bin_center_xy_m, quiet.n_bs, axis=0)
    bs = np.tile(np.arange(quiet.n_bs), LAYOUT.n_bins)
    rate = quiet.sample_rate_mbps(
        np.arange(quiet.n_bs)[None, :],
        LAYOUT.bin_center_xy_m[:, None, :],
        ESM[LAYOUT.bin_segment][:, None],
        np.random.default_rng(0),
    ).ravel()
    for _ in range(2):
        assert estimator.add_reports(
            bs, xy[:, 0], xy[:, 1], ESM[segment], rate, segment, offset
        ) == len(bs)
    for gamma in SCENARIO.gamma_levels_mbps:
        expected = cells_from_model(GRID, quiet, SCENARIO.bs_xy_m, ESM, gamma, SCENARIO.epsilon)
        estimated = estimator.cells(gamma, SCENARIO.epsilon, ESM, esm_revision=5)
        assert estimated.cells == expected.cells
        assert (estimated.revision, estimated.esm_revision) == (estimator.revision, 5)
        np.testing.assert_array_equal(
            estimator.covered_bins(gamma, SCENARIO.epsilon, ESM),
            model_covered_bins(LAYOUT, quiet, ESM, gamma, SCENARIO.epsilon),
        )


@pytest.mark.slow
def test_noisy_reports_estimate_the_model_cells():
    """Realistic reports (random positions in the bins, the model's fluctuation) on a small map."""
    net = manhattan_grid(4, 6)
    bs_xy = net.intersection_xy_m[[5, 18]]
    radio = RadioModel(net, bs_xy, SCENARIO.radio, seed=4)
    esm = np.random.default_rng(0).choice([10.0, 20.0, 30.0], net.n_segments)
    estimator = RateMapEstimator(
        net, bs_xy, 10.0, (10.0, 20.0, 30.0), (40.0, 55.0, 70.0), min_samples=20
    )
    layout = estimator.layout
    rng = np.random.default_rng(1)
    reports = 150 * layout.n_bins
    bins = rng.integers(0, layout.n_bins, reports)
    segment = layout.bin_segment[bins]
    offset = rng.uniform(layout.bin_start_m[bins], layout.bin_end_m[bins])
    xy = net.point_at(segment, offset)
    bs = rng.integers(0, 2, reports)
    rate = radio.sample_rate_mbps(bs, xy, esm[segment], rng)
    assert (
        estimator.add_reports(bs, xy[:, 0], xy[:, 1], esm[segment], rate) == reports
    )  # map-matched
    truth = model_covered_bins(layout, radio, esm, 55.0, 0.05)
    estimate = estimator.covered_bins(55.0, 0.05, esm)
    assert (estimate == truth).mean() > 0.95


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), fraction=st.floats(0.05, 0.9), min_samples=st.integers(1, 5))
def test_cells_never_include_unknown_bins(seed, fraction, min_samples):
    net = manhattan_grid(3, 4)
    bs_xy = net.intersection_xy_m[[4, 7]]
    estimator = RateMapEstimator(net, bs_xy, 25.0, (10.0, 30.0), (55.0,), min_samples=min_samples)
    layout = estimator.layout
    rng = np.random.default_rng(seed)
    known = np.flatnonzero(rng.random(layout.n_bins) < fraction)
    reports = np.repeat(known, rng.integers(0, 2 * min_samples + 1, len(known)))
    segment = layout.bin_segment[reports]
    offset = rng.uniform(layout.bin_start_m[reports], layout.bin_end_m[reports])
    bs = rng.integers(0, 2, len(reports))
    esm = np.full(net.n_segments, 10.0)
    estimator.add_reports(
        bs,
        np.zeros(len(reports)),
        np.zeros(len(reports)),
        np.full(len(reports), 11.0),
        np.full(len(reports), 100.0),
        segment,
        offset,
    )
    counts = estimator.sample_counts(esm)
    covered = estimator.covered_bins(55.0, 0.05, esm)
    assert not (covered & (counts < min_samples)).any()
    assert np.isnan(estimator.coverage_estimate(55.0, esm)[counts < min_samples]).all()
    cells = estimator.cells(55.0, 0.05, esm)
    for cell in cells.cells:
        assert all(counts[i, cell.bs_id] >= min_samples for i in cell_bins(layout, cell))
    # the same reports judged at another speed class are unknown
    assert not estimator.covered_bins(55.0, 0.05, np.full(net.n_segments, 30.0)).any()


def test_ingestion_validates_and_counts_rejections():
    estimator = new_estimator(min_samples=1)
    segment = np.array([0, 5, -1, -1, 3, 7, 9999, 2, 4, 6, 8])
    offset = np.array([10.0, 50.0, np.nan, np.nan, 500.0, 20.0, 1.0, 5.0, 5.0, 5.0, 5.0])
    x = np.array([0.0, 0.0, 0.0, 1125.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, np.nan])
    y = np.array([0.0, 0.0, 52.0, 50.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    bs = np.array([0, 1, 2, 3, 4, 25, 0, 0, 0, -1, 0])
    speed = np.array([10.0, 20.0, 30.0, 10.0, 10.0, 10.0, 10.0, np.nan, 10.0, 10.0, 10.0])
    rate = np.array([60.0, 60.0, 60.0, 60.0, 60.0, 60.0, 60.0, 60.0, -5.0, 60.0, 60.0])
    offset_before = offset.copy()
    accepted = estimator.add_reports(bs, x, y, speed, rate, segment, offset)
    np.testing.assert_array_equal(offset, offset_before)  # the caller's arrays are left alone
    assert accepted == 4  # rows 0, 1, 2 (map-matched), 10 (direct: its NaN x is not needed)
    assert dict(estimator.rejections) == {
        "malformed_batch": 0,
        "invalid_bs": 2,
        "invalid_value": 2,
        "out_of_bounds": 0,
        "invalid_segment": 1,
        "invalid_offset": 1,
        "off_network": 1,
    }
    assert estimator.reports_accepted == 4 and estimator.revision == 1
    # row 2 was map-matched to the avenue x = 0 at y = 52 and counted for both directions
    avenue = np.flatnonzero((GRID.segment_from == 0) & (GRID.segment_to == 11))[0]
    both = [LAYOUT.bin_index(avenue, 52.0), LAYOUT.bin_index(GRID.segment_reverse[avenue], 48.0)]
    assert estimator.counts[2, both, 2].sum() == 2
    assert estimator.counts.sum() == 5
    assert estimator.add_reports([0, 1], [0.0], [0.0], [1.0], [1.0]) == 0
    assert estimator.add_reports(["a"], [0.0], [0.0], [1.0], [1.0]) == 0
    assert estimator.rejections["malformed_batch"] == 3 and estimator.revision == 1
    with pytest.raises(RateMapError, match="^gamma_mbps:"):
        estimator.cells(50.0, 0.05, ESM)
    with pytest.raises(RateMapError, match="^esm_speeds_mps:"):
        estimator.cells(55.0, 0.05, ESM[:3])
    with pytest.raises(RateMapError, match="^speed_classes_mps:"):
        RateMapEstimator(GRID, SCENARIO.bs_xy_m, speed_classes_mps=(10.0, 10.0))
    with pytest.raises(RateMapError, match="^min_samples:"):
        RateMapEstimator(GRID, SCENARIO.bs_xy_m, min_samples=0)


def test_counts_are_per_speed_class_and_gamma_level():
    estimator = new_estimator(min_samples=1)
    # rates 30 (< every level), 50 (> 40), 60 (> 55), 80 (> 70) at speeds 12, 20, 30, 100 m/s,
    # i.e. speed classes 10, 20, 30, 30 (the fastest at or below)
    estimator.add_reports(
        np.zeros(4),
        np.zeros(4),
        np.zeros(4),
        [12.0, 20.0, 30.0, 100.0],
        [30.0, 50.0, 60.0, 80.0],
        np.zeros(4),
        np.full(4, 1.0),
    )
    assert estimator.counts[:, 0, 0].tolist() == [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1]]
    esm = np.full(GRID.n_segments, 30.0)
    assert [estimator.coverage_estimate(g, esm)[0, 0] for g in (40.0, 55.0, 70.0)] == [
        1.0,
        1.0,
        0.5,
    ]
    assert np.isnan(estimator.coverage_estimate(55.0, esm)[0, 1])  # no reports for BS 1


def test_estimator_memory_and_batch_ingestion():  # speeds: bench/bench_ratemap.py
    estimator = new_estimator()
    assert estimator.memory_bytes < 200e6
    assert estimator.bytes_per_bin == 21 * 3 * 4 * 4
    rng = np.random.default_rng(0)
    n = 1_000_000
    segment = rng.integers(0, GRID.n_segments, n)
    offset = rng.uniform(0, 1, n) * GRID.segment_length_m[segment]
    xy = GRID.point_at(segment, offset)
    bs, speed = rng.integers(0, 21, n), rng.choice([10.0, 20.0, 30.0], n)
    rate = rng.uniform(0, 120, n)
    assert estimator.add_reports(bs, xy[:, 0], xy[:, 1], speed, rate, segment, offset) == n
    assert estimator.reports_accepted == n
