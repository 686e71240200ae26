"""Bookings widened for the arrival error (ccav_core.capacity.arrival_margin): a stay's margin
grows with its lead, and routes admitted with the margin never share a BS beyond N while their
AVs run early or late within it, where the same routes admitted without it do."""

import numpy as np
import pytest

from ccav_core.capacity.arrival_margin import ArrivalMargin
from ccav_core.capacity.planner import CapacityPlanner, CapacitySettings
from ccav_core.capacity.stays import Stay, route_stays
from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing.facade import RouteStatus, build_snapshot, route

NETWORK = manhattan_grid(avenues=6, streets=10, block_length_m=200.0, block_width_m=100.0)
BS_XY = [(300.0, 200.0), (700.0, 200.0), (300.0, 700.0), (700.0, 700.0)]
CELLS = disc_cell_map(NETWORK, BS_XY, (300.0,) * 4, gamma_mbps=55.0)
SPEEDS = np.full(NETWORK.n_segments, 10.0)
SNAPSHOT = build_snapshot(NETWORK, SPEEDS, [CELLS])
START = min(CELLS.cells[0].intersections)
GOAL = max(CELLS.cells[-1].intersections)


def test_a_stay_widens_by_its_lead_times_the_rates_and_not_at_all_without_them():
    margin = ArrivalMargin(early_per_s=0.1, late_per_s=0.25)
    stays = (Stay(5, 80.0, 100.0), Stay(3, 100.0, 140.0), Stay(4, 140.0, 200.0))
    assert margin.widened(stays, now_s=100.0) == (
        Stay(5, 80.0, 100.0),  # over by now: as it was
        Stay(3, 100.0, 150.0),  # begins now: no earlier; ends 40 s ahead: 10 s later
        Stay(4, 136.0, 225.0),
    )
    assert ArrivalMargin().widened(stays, 100.0) == stays
    # a BS visited twice, its widened visits overlapping: one stay (the AV counts once in N)
    back = (Stay(3, 100.0, 140.0), Stay(4, 140.0, 150.0), Stay(3, 150.0, 160.0))
    assert margin.widened(back, now_s=100.0) == (Stay(3, 100.0, 175.0), Stay(4, 136.0, 162.5))


def driven_stays(p: CapacityPlanner, answer, depart_s: float, pace: float) -> tuple[Stay, ...]:
    """The stays of an AV that drives its answer ``pace`` times as long as planned."""
    return route_stays(
        p.association(CELLS),
        NETWORK,
        SPEEDS / pace,
        answer.segment_ids,
        depart_s + answer.departure_delay_s,
    )


def most_avs_at_once(stays_by_av: list[tuple[Stay, ...]], bs_id: int) -> int:
    events = sorted(
        (t, step)
        for stays in stays_by_av
        for s in stays
        if s.bs_id == bs_id and s.exit_s > s.entry_s
        for t, step in ((s.entry_s, 1), (s.exit_s, -1))
    )
    return int(max(np.cumsum([step for _t, step in events]), default=0))


def admitted_pair(rate: float):
    """Two AVs asked the same trip at once, N = 1 everywhere, margins at ``rate``."""
    p = CapacityPlanner(
        NETWORK,
        CapacitySettings(
            max_departure_delay_s=1200.0,
            margin_s=0.0,
            arrival=ArrivalMargin(early_per_s=rate, late_per_s=rate),
        ),
    )
    for bs in range(4):
        p.set_capacity(bs, 1)
    p.advance(0.0)
    blind = route(SNAPSHOT, START, GOAL, 55.0)
    answers = []
    for _ in range(2):
        answer = p.admit(SNAPSHOT, blind, START, GOAL, 0.0)
        assert answer.status is RouteStatus.OK
        p.hold(SNAPSHOT, answer, 0.0)
        answers.append(answer)
    return p, answers


@pytest.mark.parametrize("paces", [(1.2, 0.8), (1.2, 1.0), (1.0, 0.8), (1.2, 1.2)])
def test_avs_admitted_with_the_margin_never_share_a_bs_while_within_it(paces):
    p, answers = admitted_pair(0.2)
    driven = [driven_stays(p, a, 0.0, pace) for a, pace in zip(answers, paces)]
    assert max(most_avs_at_once(driven, bs) for bs in range(4)) == 1


def test_without_the_margin_the_late_and_the_early_av_meet():
    p, answers = admitted_pair(0.0)
    driven = [driven_stays(p, a, 0.0, pace) for a, pace in zip(answers, (1.2, 0.8))]
    assert max(most_avs_at_once(driven, bs) for bs in range(4)) == 2
