"""Handover tolerance (``handover_tolerance_m``): two cells whose covered runs on one segment end
a short uncovered gap apart connect in the gap's middle, only within the tolerance."""

import numpy as np
import pytest
from test_routing_helpers import STRIP, segment_between

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.builder import CellBuilder
from ccav_core.cells.types import RateMapError
from ccav_core.model.cell_rule import MAX_HANDOVER_TOLERANCE_M
from ccav_core.model.scenario import load_scenario_text
from ccav_core.model.scenario_errors import ScenarioError
from ccav_core.routing.facade import build_snapshot, route, route_many
from ccav_core.routing.tracking import Progress, judge, remaining_feasible

GAP_M = 20.0  # segment 1 -> 2: BS 0 covers [0, 40] m, BS 1 covers [60, 100] m


def gap_mask() -> tuple[BinLayout, np.ndarray]:
    """STRIP's bottom street: BS 0 covers 0 <-> 1 and the first 40 m of 1 -> 2, BS 1 covers
    2 <-> 3 and the last 40 m of 1 -> 2; nothing else is covered."""
    layout = BinLayout(STRIP, 10.0)
    covered = np.zeros((layout.n_bins, 2), dtype=bool)

    def cover(bs: int, u: int, v: int, first: int = 0, last: int = 9) -> None:
        start = layout.segment_bin_offsets[segment_between(STRIP, u, v)]
        covered[start + first : start + last + 1, bs] = True

    cover(0, 0, 1), cover(0, 1, 0), cover(0, 1, 2, 0, 3)
    cover(1, 2, 3), cover(1, 3, 2), cover(1, 1, 2, 6, 9)
    return layout, covered


def gap_cells(tolerance_m: float):
    layout, covered = gap_mask()
    bs_xy = STRIP.intersection_xy_m[[0, 3]]
    return CellBuilder(layout, bs_xy, "coverage", tolerance_m).build(covered, 55.0, 0.05)


@pytest.mark.parametrize("tolerance_m", [0.0, 10.0, GAP_M - 0.5])
def test_a_gap_wider_than_the_tolerance_leaves_the_cells_apart(tolerance_m):
    cells = gap_cells(tolerance_m)
    assert len(cells.cells) == 2 and not any(c.core_nodes for c in cells.cells)
    snapshot = build_snapshot(STRIP, np.full(STRIP.n_segments, 10.0), [cells])
    assert route(snapshot, 0, 3, 55.0).status.name == "NO_ROUTE"


@pytest.mark.parametrize("tolerance_m", [GAP_M, 50.0, MAX_HANDOVER_TOLERANCE_M])
def test_within_the_tolerance_the_cells_hand_over_in_the_gap(tolerance_m):
    cells = gap_cells(tolerance_m)
    s12 = segment_between(STRIP, 1, 2)
    for cell, neighbour in ((0, 1), (1, 0)):
        (core,) = cells.cells[cell].core_nodes
        assert (core.neighbour_cell_id, core.segment_id) == (neighbour, s12)
        assert core.offset_m == pytest.approx(50.0)  # the middle of the gap
    assert cells.cells[0].covered_length_m == pytest.approx(240.0)  # the gap stays uncovered
    snapshot = build_snapshot(STRIP, np.full(STRIP.n_segments, 10.0), [cells])
    result = route(snapshot, 0, 3, 55.0)
    assert result.status.name == "OK" and result.cell_sequence == (0, 1)
    assert result.intersection_ids == (0, 1, 2, 3)
    assert result.trip_duration_s == pytest.approx(30.0)
    # The uncovered gap is reported, not hidden: P_c = 1 - 2 s / 30 s.
    assert result.covered_fraction == pytest.approx(1.0 - GAP_M / 300.0)
    assert result.uncovered_s == pytest.approx(2.0)
    (batched,) = route_many(
        snapshot, [(0, 3, 55.0, "two_layer")]
    ).results()  # the compiled batch pass
    assert batched.segment_ids == result.segment_ids
    assert batched.covered_fraction == pytest.approx(result.covered_fraction)
    assert batched.uncovered_s == pytest.approx(2.0)
    assert route(snapshot, 3, 0, 55.0).status.name == "NO_ROUTE"  # 2 -> 1 is uncovered


def test_a_tracked_route_across_a_gap_is_kept():
    snapshot = build_snapshot(STRIP, np.full(STRIP.n_segments, 10.0), [gap_cells(GAP_M)])
    first = route(snapshot, 0, 3, 55.0)
    for index in range(len(first.segment_ids)):
        progress = Progress(index, 0.0)
        assert remaining_feasible(snapshot.maps[0], first.segment_ids, progress)
        verdict = judge(snapshot, first.segment_ids, progress, 3, 55.0, "", 0.05)
        assert verdict.reason is None and not verdict.no_continuation, verdict


def test_without_gaps_cc_routes_stay_fully_covered():
    snapshot = build_snapshot(STRIP, np.full(STRIP.n_segments, 10.0), [gap_cells(0.0)])
    assert not snapshot.maps[0].layered.has_handover_gaps


@pytest.mark.parametrize("tolerance_m", [-1.0, -1e-9, MAX_HANDOVER_TOLERANCE_M + 1, np.nan])
def test_a_tolerance_out_of_range_is_refused(tolerance_m):
    layout, _ = gap_mask()
    with pytest.raises(RateMapError, match="handover_tolerance_m"):
        CellBuilder(layout, STRIP.intersection_xy_m[[0, 3]], "coverage", tolerance_m)


def test_the_paper_rule_has_no_tolerance():
    layout, _ = gap_mask()
    with pytest.raises(RateMapError, match="cell_rule paper"):
        CellBuilder(layout, STRIP.intersection_xy_m[[0, 3]], "paper", 10.0)


def scenario_text(extra: str) -> str:
    return (
        "network: {avenues: 3, streets: 2, block_length_m: 100, block_width_m: 100}\n"
        "base_stations: {placement: explicit, positions_m: [[0, 0], [200, 100]]}\n" + extra
    )


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        ("handover_tolerance_m: -5\n", "handover_tolerance_m: must lie in"),
        ("handover_tolerance_m: 1000\n", "handover_tolerance_m: must lie in"),
        ("handover_tolerance_m: .nan\n", "handover_tolerance_m"),
        ("handover_tolerance_m: ten\n", "handover_tolerance_m"),
        ("cell_rule: paper\nhandover_tolerance_m: 5\n", "must be 0 under cell_rule paper"),
    ],
)
def test_the_scenario_key_is_checked(extra, message):
    with pytest.raises(ScenarioError, match=message):
        load_scenario_text(scenario_text(extra))


def test_the_scenario_key_reaches_the_cells():
    assert load_scenario_text(scenario_text("")).handover_tolerance_m == 0.0
    assert (
        load_scenario_text(scenario_text("handover_tolerance_m: 15\n")).handover_tolerance_m == 15
    )
