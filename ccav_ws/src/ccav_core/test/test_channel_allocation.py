"""Tests of Lemma 2's channel allocation across cells."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from ccav_core.cctc.channel_allocation import (
    EQUAL_SPLIT,
    Cell,
    ChannelAllocationError,
    Objective,
    Road,
    RoadSegment,
    allocate,
    allocate_channels,
    allocate_or_share,
    allocation_flows,
    equal_split,
)

SLOW = settings(max_examples=40, deadline=None)
KAPPA = 6.745330305  # the paper's per-channel cell flow at v* (test_cctc): 0.3 * v* AV/min


def two_cell(kappa_red: float = KAPPA, kappa_green: float = KAPPA) -> tuple[list[Cell], list[Road]]:
    """Fig. traffic2: red cell = 2 horizontal lanes; green = 2 horizontal + 2 vertical lanes."""
    cells = [Cell("red", kappa_red, 2), Cell("green", kappa_green, 4)]
    roads = [
        Road("horizontal", (RoadSegment("red", 2), RoadSegment("green", 2))),
        Road("vertical", (RoadSegment("green", 2),)),
    ]
    return cells, roads


def test_paper_two_cell_example() -> None:
    # Same v and N function, C_g = 2 C_r, L_g = 2 L_r: both cells have flow kappa per channel.
    # eq. (lm2): kappa B_g = 2 kappa B_r -> B_g = 2 B_r = 2/3 B_0. Horizontal flow: min(kappa B_r,
    # kappa B_g / 2) = kappa B_0 / 3 (equal split: kappa B_0 / 4); vertical: the same. Gain 4/3.
    cells, roads = two_cell()
    result = allocate_channels(cells, roads, 10.0)
    assert result.channels["green"] == pytest.approx(2 * result.channels["red"], rel=1e-9)
    assert result.channels["green"] == pytest.approx(20 / 3, rel=1e-9)
    assert result.flows.flows_matched
    expected_flows = {"horizontal": 10 / 3 * KAPPA, "vertical": 10 / 3 * KAPPA}
    assert result.flows.road_flows_av_per_min == pytest.approx(expected_flows)
    assert result.flows.throughput_av_per_min == pytest.approx(20 / 3 * KAPPA, rel=1e-9)  # 44.9689
    baseline = allocation_flows(cells, roads, equal_split(cells, 10.0))
    assert not baseline.flows_matched
    assert baseline.throughput_av_per_min == pytest.approx(5 * KAPPA, rel=1e-12)  # 33.7267
    gain = result.flows.throughput_av_per_min / baseline.throughput_av_per_min - 1
    assert gain == pytest.approx(1 / 3, rel=1e-9)
    assert result.objective == "max_total_throughput"
    assert result.granularity_channels == 0.0
    assert "Optimal" in result.solver_status


@SLOW
@given(
    kappa_red=st.floats(0.1, 100.0),
    kappa_green=st.floats(0.1, 100.0),
    total=st.floats(0.5, 200.0),
    objective=st.sampled_from(list(Objective)),
)
def test_two_cell_solves_eq_lm2(
    kappa_red: float, kappa_green: float, total: float, objective: Objective
) -> None:
    # matched: kappa_r B_r = kappa_g B_g / 2 with B_r + B_g = B_0 -> B_r = B_0 kappa_g / (2 kappa_r + kappa_g)
    cells, roads = two_cell(kappa_red, kappa_green)
    result = allocate_channels(cells, roads, total, objective=objective)
    expected_red = total * kappa_green / (2 * kappa_red + kappa_green)
    assert result.channels["red"] == pytest.approx(expected_red, rel=1e-6)
    assert sum(result.channels.values()) == pytest.approx(total, rel=1e-9)
    assert result.flows.flows_matched


def test_whole_channels_milp() -> None:
    # B_0 = 10 whole channels: (B_r, B_g) = (3, 7) gives 3 kappa + 3.5 kappa = 6.5 kappa; (4, 6)
    # gives 3 kappa + 3 kappa. The continuous optimum 20/3 kappa is out of reach.
    cells, roads = two_cell()
    whole = allocate_channels(cells, roads, 10.0, granularity_channels=1.0)
    assert whole.channels == {"red": 3.0, "green": 7.0}
    assert whole.flows.throughput_av_per_min == pytest.approx(6.5 * KAPPA, rel=1e-9)
    assert not whole.flows.flows_matched  # matched only to within one channel's flow
    assert whole.granularity_channels == 1.0
    # Max-min: (3, 7), (4, 6) and (3, 6) with a channel idle all reach t = 3 kappa; the second stage
    # (max total at that level) picks (3, 7).
    fair = allocate_channels(
        cells, roads, 10.0, objective=Objective.MAX_MIN_FAIRNESS, granularity_channels=1.0
    )
    assert fair.channels == {"red": 3.0, "green": 7.0}
    # a third of a channel reaches the continuous optimum exactly
    thirds = allocate_channels(cells, roads, 10.0, granularity_channels=1 / 3)
    assert thirds.channels["red"] == pytest.approx(10 / 3, rel=1e-9)
    assert thirds.flows.throughput_av_per_min == pytest.approx(20 / 3 * KAPPA, rel=1e-9)


def test_idle_cell_gets_no_channels_and_objectives_are_named() -> None:
    cells, roads = two_cell()
    cells.append(Cell("empty", KAPPA, 3))
    for objective in Objective:
        result = allocate_channels(cells, roads, 10.0, objective=objective)
        assert result.channels["empty"] == pytest.approx(0.0, abs=1e-9)
        assert result.channels["green"] == pytest.approx(20 / 3, rel=1e-9)
        assert result.objective == objective.value


def test_demand_weights() -> None:
    # Two independent one-lane roads in two one-lane cells, flow 1 per channel.
    cells = [Cell("a", 1.0, 1), Cell("b", 1.0, 1)]
    roads = [Road("r1", (RoadSegment("a", 1),)), Road("r2", (RoadSegment("b", 1),))]
    weights = {"r1": 1.0, "r2": 3.0}
    # 3 whole channels, max-min: level 1 needs (1, 1); the second stage also uses the third channel
    whole = allocate_channels(
        cells, roads, 3.0, objective=Objective.MAX_MIN_FAIRNESS, granularity_channels=1.0
    )
    assert sorted(whole.channels.values()) == [1.0, 2.0]
    # max-min with shares 1 : 3 -> f_2 = 3 f_1 -> B = (2.5, 7.5)
    fair = allocate_channels(
        cells, roads, 10.0, objective=Objective.MAX_MIN_FAIRNESS, demand_weights=weights
    )
    assert fair.channels == pytest.approx({"a": 2.5, "b": 7.5}, rel=1e-6)
    assert fair.objective == "max_min_fairness_weighted"
    # the weighted total f_1 + 3 f_2 puts every channel on r2
    total = allocate_channels(cells, roads, 10.0, demand_weights=weights)
    assert total.channels == pytest.approx({"a": 0.0, "b": 10.0}, abs=1e-9)
    assert total.objective == "max_total_throughput_weighted"


@SLOW
@given(
    lanes=st.lists(
        st.tuples(st.integers(1, 4), st.integers(0, 3), st.floats(0.5, 50.0)),
        min_size=1,
        max_size=5,
    ),
    total=st.floats(1.0, 50.0),
)
def test_single_road_chain_is_matched(lanes: list[tuple[int, int, float]], total: float) -> None:
    # A road through cells with l_i of their L_i = l_i + extra_i lanes: F_i = (l_i / L_i) phi_i B_i
    # equal in every cell -> B_i proportional to L_i / (l_i phi_i).
    cells = [Cell(f"c{i}", phi, n + extra) for i, (n, extra, phi) in enumerate(lanes)]
    road = Road("r", tuple(RoadSegment(f"c{i}", n) for i, (n, _, _) in enumerate(lanes)))
    result = allocate_channels(cells, [road], total)
    share = np.array([(n + extra) / (n * phi) for n, extra, phi in lanes])
    expected = total * share / share.sum()
    assert [result.channels[c.name] for c in cells] == pytest.approx(expected, rel=1e-6)
    assert result.flows.flows_matched
    split = allocation_flows(cells, [road], equal_split(cells, total))
    assert result.flows.throughput_av_per_min >= split.throughput_av_per_min * (1 - 1e-9)


def inconsistent() -> tuple[list[Cell], list[Road]]:
    # r1: a(1 lane) -> b(1), r2: b(1) -> c(1), r3: a(2) -> c(1). Equal flows need
    # B_b = 2/3 B_a (r1), B_c = B_b (r2) and B_c = 4/3 B_a (r3): only B = 0.
    cells = [Cell("a", 1.0, 3), Cell("b", 1.0, 2), Cell("c", 1.0, 2)]
    roads = [
        Road("r1", (RoadSegment("a", 1), RoadSegment("b", 1))),
        Road("r2", (RoadSegment("b", 1), RoadSegment("c", 1))),
        Road("r3", (RoadSegment("a", 2), RoadSegment("c", 1))),
    ]
    return cells, roads


def test_inconsistent_geometry_needs_bottleneck_mode() -> None:
    cells, roads = inconsistent()
    with pytest.raises(ChannelAllocationError, match="match_flows=False"):
        allocate_channels(cells, roads, 10.0)
    result = allocate_channels(
        cells, roads, 10.0, match_flows=False, objective=Objective.MAX_MIN_FAIRNESS
    )
    assert not result.flows.flows_matched
    assert min(result.flows.road_flows_av_per_min.values()) > 0
    assert sum(result.channels.values()) <= 10.0 * (1 + 1e-9)


def test_unmatchable_flows_leave_no_crossed_cell_without_channels() -> None:
    """Where no allocation equalises every road, the bottlenecks' total alone gives c0 nothing
    (road r0 then carries nothing); allocate_or_share's max-min fallback gives every cell a
    road crosses channels (and says so)."""
    cells = [Cell("c0", 1.0, 3), Cell("c1", 5.0, 2), Cell("c2", 2.0, 3)]
    roads = [
        Road("r0", (RoadSegment("c0", 1), RoadSegment("c1", 1), RoadSegment("c2", 1))),
        Road("r1", (RoadSegment("c1", 1), RoadSegment("c2", 2))),
    ]
    with pytest.raises(ChannelAllocationError):
        allocate_channels(cells, roads, 10.0)
    assert allocate_channels(cells, roads, 10.0, match_flows=False).channels["c0"] == 0.0
    shared, objective = allocate_or_share(cells, roads, 10.0)
    assert objective == "max_min_fairness (flows not matchable on every road)"
    assert (
        min(shared.channels.values()) > 0 and min(shared.flows.road_flows_av_per_min.values()) > 0
    )
    assert sum(shared.channels.values()) <= 10.0 * (1 + 1e-9)
    matched, objective = allocate_or_share(*two_cell(), 10.0)  # matchable: Lemma 2's own
    assert objective == "max_total_throughput" and matched.flows.flows_matched


def test_the_equal_split_objective_is_the_baseline_not_lemma_2() -> None:
    cells, roads = two_cell()
    split, objective = allocate(cells, roads, 10.0, objective=EQUAL_SPLIT)
    assert objective == EQUAL_SPLIT and split.channels == equal_split(cells, 10.0)
    assert split.flows == allocation_flows(cells, roads, split.channels)
    assert not split.flows.flows_matched
    lemma2, objective = allocate(cells, roads, 10.0)
    assert objective == "max_total_throughput" and lemma2.flows.flows_matched
    assert lemma2.flows.throughput_av_per_min > split.flows.throughput_av_per_min
    with pytest.raises(ChannelAllocationError, match="objective"):
        allocate(cells, roads, 10.0, objective="equal")
    with pytest.raises(ChannelAllocationError, match="no roads"):
        allocate(cells, [], 10.0, objective=EQUAL_SPLIT)


def networks(max_cells: int) -> st.SearchStrategy:
    """(cell count, per-channel flows, roads as [(cell, lanes), ...]) for `build`."""
    return st.integers(2, max_cells).flatmap(
        lambda n_cells: st.tuples(
            st.just(n_cells),
            st.lists(st.floats(0.5, 20.0), min_size=n_cells, max_size=n_cells),
            st.lists(
                st.lists(
                    st.tuples(st.integers(0, n_cells - 1), st.integers(1, 2)),
                    min_size=1,
                    max_size=4,
                    unique_by=lambda segment: segment[0],
                ),
                min_size=1,
                max_size=4,
            ),
        )
    )


def build(
    spec: tuple[int, list[float], list[list[tuple[int, int]]]],
) -> tuple[list[Cell], list[Road]]:
    n_cells, phis, road_specs = spec
    used = [0] * n_cells
    for segments in road_specs:
        for cell, lanes in segments:
            used[cell] += lanes
    cells = [Cell(f"c{i}", phis[i], max(used[i], 1)) for i in range(n_cells)]
    roads = [
        Road(f"r{j}", tuple(RoadSegment(f"c{cell}", lanes) for cell, lanes in segments))
        for j, segments in enumerate(road_specs)
    ]
    return cells, roads


@SLOW
@given(spec=networks(5), total=st.floats(5.0, 30.0), seed=st.integers(0, 2**32 - 1))
def test_bottleneck_lp_beats_random_allocations_and_milp(spec, total: float, seed: int) -> None:
    cells, roads = build(spec)
    lp = allocate_channels(cells, roads, total, match_flows=False)
    assert sum(lp.channels.values()) <= total * (1 + 1e-9)
    rng = np.random.default_rng(seed)
    for shares in rng.dirichlet(np.ones(len(cells)), size=20):
        random = allocation_flows(cells, roads, {c.name: total * s for c, s in zip(cells, shares)})
        assert random.throughput_av_per_min <= lp.flows.throughput_av_per_min * (1 + 1e-7)
    # at least one whole channel for each of a road's (<= 5) cells fits into B_0 >= 5
    milp = allocate_channels(cells, roads, total, match_flows=False, granularity_channels=1.0)
    assert all(float(b).is_integer() for b in milp.channels.values())
    assert sum(milp.channels.values()) <= math.floor(total + 1e-9)
    assert milp.flows.throughput_av_per_min <= lp.flows.throughput_av_per_min * (1 + 1e-7)


@SLOW
@given(spec=networks(5), total=st.floats(1.0, 30.0))
def test_max_min_is_fair_and_pareto(spec, total: float) -> None:
    cells, roads = build(spec)
    fair = allocate_channels(
        cells, roads, total, match_flows=False, objective=Objective.MAX_MIN_FAIRNESS
    )
    best = allocate_channels(cells, roads, total, match_flows=False)
    fair_min = min(fair.flows.road_flows_av_per_min.values())
    assert fair_min >= min(best.flows.road_flows_av_per_min.values()) * (1 - 1e-6)
    assert fair.flows.throughput_av_per_min <= best.flows.throughput_av_per_min * (1 + 1e-7)
    # the equal split can be no fairer
    split = allocation_flows(cells, roads, equal_split(cells, total))
    assert min(split.road_flows_av_per_min.values()) <= fair_min * (1 + 1e-6)


@SLOW
@given(spec=networks(3), total=st.integers(3, 8), objective=st.sampled_from(list(Objective)))
@example(  # the integrality tolerance once lifted the kept fair level above every whole point
    spec=(3, [2.5, 0.5, 2.0], [[(0, 2), (1, 1)], [(2, 1)], [(0, 2), (1, 1)]]),
    total=8,
    objective=Objective.MAX_MIN_FAIRNESS,
)
def test_whole_channel_optimum_by_enumeration(spec, total: int, objective: Objective) -> None:
    # every whole-channel allocation with sum <= B_0: the MILP's point is optimal and Pareto-optimal
    cells, roads = build(spec)
    try:
        result = allocate_channels(
            cells,
            roads,
            float(total),
            objective=objective,
            granularity_channels=1.0,
            match_flows=False,
        )
    except ChannelAllocationError:  # some road crosses more cells than there are channels
        assert max(len(road.segments) for road in roads) > total
        return
    found = np.array([result.flows.road_flows_av_per_min[road.name] for road in roads])
    score = (
        (lambda f: f.sum()) if objective is Objective.MAX_TOTAL_THROUGHPUT else (lambda f: f.min())
    )
    for counts in itertools.product(range(total + 1), repeat=len(cells)):
        if sum(counts) > total:
            continue
        flows = allocation_flows(cells, roads, {c.name: float(b) for c, b in zip(cells, counts)})
        other = np.array([flows.road_flows_av_per_min[road.name] for road in roads])
        assert score(other) <= score(found) * (1 + 1e-9) + 1e-12
        dominates = np.all(other >= found * (1 - 1e-9)) and np.any(
            other > found * (1 + 1e-9) + 1e-12
        )
        assert not dominates, (counts, result.channels)


@pytest.mark.parametrize(
    ("cells", "roads", "total", "message"),
    [
        ([Cell("a", 1.0, 1)], [], 10.0, "no roads"),
        ([], [Road("r", (RoadSegment("a", 1),))], 10.0, "no cells"),
        ([Cell("a", 1.0, 1)], [Road("r", (RoadSegment("x", 1),))], 10.0, "unknown cell 'x'"),
        ([Cell("a", 1.0, 1)], [Road("r", ())], 10.0, "crosses no cell"),
        ([Cell("a", 1.0, 1)], [Road("r", (RoadSegment("a", 1),))], 0.0, "total_channels"),
        ([Cell("a", 1.0, 1)], [Road("r", (RoadSegment("a", 1),))], -3.0, "total_channels"),
        ([Cell("a", 1.0, 1)], [Road("r", (RoadSegment("a", 1),))], math.nan, "total_channels"),
        ([Cell("a", 0.0, 1)], [Road("r", (RoadSegment("a", 1),))], 10.0, "flow_per_channel"),
        ([Cell("a", 1.0, 0)], [Road("r", (RoadSegment("a", 1),))], 10.0, "lanes"),
        ([Cell("a", 1.0, 1)], [Road("r", (RoadSegment("a", 0),))], 10.0, "lanes"),
        ([Cell("a", 1.0, 1)], [Road("r", (RoadSegment("a", 2),))], 10.0, "more than its 1"),
        (
            [Cell("a", 1.0, 1), Cell("a", 1.0, 1)],
            [Road("r", (RoadSegment("a", 1),))],
            10.0,
            "cell names",
        ),
        (
            [Cell("a", 1.0, 2)],
            [Road("r", (RoadSegment("a", 1),)), Road("r", (RoadSegment("a", 1),))],
            10.0,
            "road names",
        ),
    ],
)
def test_malformed_problems_raise(cells, roads, total, message: str) -> None:
    with pytest.raises(ChannelAllocationError, match=message):
        allocate_channels(cells, roads, total)


def test_bad_options_raise() -> None:
    cells, roads = two_cell()
    with pytest.raises(ChannelAllocationError, match="granularity_channels"):
        allocate_channels(cells, roads, 10.0, granularity_channels=0.0)
    with pytest.raises(ChannelAllocationError, match="exceeds total_channels"):
        allocate_channels(cells, roads, 10.0, granularity_channels=20.0)
    # one whole channel in 1.5, but the horizontal road needs one in each of its two cells
    with pytest.raises(ChannelAllocationError, match="too few channels"):
        allocate_channels(cells, roads[:1], 1.5, granularity_channels=1.0)
    with pytest.raises(ChannelAllocationError, match="demand_weights"):
        allocate_channels(cells, roads, 10.0, demand_weights={"horizontal": 1.0})
    with pytest.raises(ChannelAllocationError, match="demand weights"):
        allocate_channels(cells, roads, 10.0, demand_weights={"horizontal": 1.0, "vertical": 0.0})
    with pytest.raises(ChannelAllocationError, match="channels must be given"):
        allocation_flows(cells, roads, {"red": 1.0})
    with pytest.raises(ChannelAllocationError, match="finite and >= 0"):
        allocation_flows(cells, roads, {"red": 1.0, "green": -1.0})
    assert issubclass(ChannelAllocationError, ValueError)
