"""Capacity-aware admission on a grid (ccav_core.capacity): answers unchanged without bookings,
never under a full BS with them (checked on the answer's own stays), the N = 0 case against a
static Dijkstra that drops every piece the BS serves, held departures within the bound, holds
claimed by tracked goals, and hostile bookings refused and counted."""

import math

import numpy as np
import pytest
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra

from ccav_core.capacity.bookings import BookingLimits, BookingRefused, Bookings
from ccav_core.capacity.planner import CapacityGraph, CapacityPlanner, CapacitySettings
from ccav_core.capacity.search import allowed
from ccav_core.capacity.stays import Stay, route_stays
from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing.facade import RouteStatus, build_snapshot, route

NETWORK = manhattan_grid(avenues=6, streets=10, block_length_m=200.0, block_width_m=100.0)
BS_XY = [(300.0, 200.0), (700.0, 200.0), (300.0, 700.0), (700.0, 700.0)]
CELLS = disc_cell_map(NETWORK, BS_XY, (300.0,) * 4, gamma_mbps=55.0)
SNAPSHOT = build_snapshot(NETWORK, np.full(NETWORK.n_segments, 10.0), [CELLS])
START = min(CELLS.cells[0].intersections)
GOAL = max(CELLS.cells[-1].intersections)


def blind():
    answer = route(SNAPSHOT, START, GOAL, 55.0)
    assert answer.status is RouteStatus.OK
    return answer


def planner(**settings) -> CapacityPlanner:
    return CapacityPlanner(NETWORK, CapacitySettings(**settings))


def stays_of(p: CapacityPlanner, answer, depart_s=0.0):
    association = p.association(CELLS)
    return route_stays(
        association,
        NETWORK,
        SNAPSHOT.esm_speeds_mps,
        answer.segment_ids,
        depart_s + answer.departure_delay_s,
    )


def test_without_limits_or_bookings_the_answer_is_the_capacity_blind_one():
    p, answer = planner(), blind()
    assert p.admit(SNAPSHOT, answer, START, GOAL, 0.0) is answer
    for bs in range(4):
        p.set_capacity(bs, 5)
    assert p.admit(SNAPSHOT, answer, START, GOAL, 0.0) is answer


def fill(p: CapacityPlanner, bs_id: int, from_s: float, to_s: float, avs: int) -> None:
    for k in range(avs):
        p.bookings.book(("filler", bs_id, k), [Stay(bs_id, from_s, to_s)], to_s + 10.0)


def test_a_full_bs_on_the_route_is_avoided_and_the_answer_never_meets_it():
    p, answer = planner(max_departure_delay_s=600.0), blind()
    for bs in range(4):
        p.set_capacity(bs, 2)
    first = stays_of(p, answer)
    crossed = sorted({s.bs_id for s in first[1:-1]}) or [first[0].bs_id]
    fill(p, crossed[0], 0.0, 400.0, 2)
    aware = p.admit(SNAPSHOT, answer, START, GOAL, 0.0)
    assert aware.status is RouteStatus.OK and aware.covered_fraction == pytest.approx(1.0)
    full = p.bookings.full(p.limits())
    assert all(allowed(full.get(s.bs_id), s.entry_s, s.exit_s) for s in stays_of(p, aware))
    assert aware.segment_ids != answer.segment_ids or aware.departure_delay_s > 0
    arrival = aware.departure_delay_s + aware.trip_duration_s
    assert arrival >= answer.trip_duration_s - 1e-9
    assert arrival <= answer.trip_duration_s + 600.0


def test_a_bs_with_n_zero_is_never_entered_the_fastest_route_without_its_road():
    p, answer = planner(), blind()
    for bs in range(4):
        p.set_capacity(bs, 5)
    barred = stays_of(p, answer)[1].bs_id
    p.set_capacity(barred, 0)
    aware = p.admit(SNAPSHOT, answer, START, GOAL, 0.0)
    # oracle: a static Dijkstra on the expansion without the pieces the barred BS serves
    graph = CapacityGraph(SNAPSHOT.maps[0].layered, p.association(CELLS))
    keep = np.array(
        [all(bs != barred for bs, _a, _b in graph.occupancy(e)) for e in range(len(graph.heads))]
    )
    tails = np.repeat(np.arange(len(graph.indptr) - 1), np.diff(graph.indptr))
    size = len(graph.indptr) - 1
    static = csr_array((graph.time_s[keep], (tails[keep], graph.heads[keep])), shape=(size, size))
    best_s = dijkstra(static, indices=graph.total + START)[graph.total + graph.n + GOAL]
    if math.isinf(best_s):
        assert aware.status is RouteStatus.NO_CAPACITY
    else:
        assert aware.status is RouteStatus.OK and aware.departure_delay_s == 0.0
        assert aware.trip_duration_s == pytest.approx(best_s)
        assert barred not in {s.bs_id for s in stays_of(p, aware)}


def test_a_start_under_a_full_bs_departs_when_it_frees_or_not_beyond_the_bound():
    p = planner(max_departure_delay_s=120.0, departure_step_s=5.0, margin_s=4.0)
    answer = blind()
    for bs in range(4):
        p.set_capacity(bs, 1)
    origin_bs = stays_of(p, answer)[0].bs_id
    fill(p, origin_bs, 0.0, 42.0, 1)
    aware = p.admit(SNAPSHOT, answer, START, GOAL, 0.0)
    # full until 42 s, held 4 s longer, and the new stay's own 4 s: the 5 s step at 50 s
    assert aware.status is RouteStatus.OK and aware.departure_delay_s == 50.0
    assert aware.trip_duration_s == pytest.approx(answer.trip_duration_s)  # same road, later
    fill(p, origin_bs, 0.0, 1000.0, 1)
    refused = p.admit(SNAPSHOT, answer, START, GOAL, 0.0)
    assert refused.status is RouteStatus.NO_CAPACITY and p.counters["refused_no_capacity"] == 1


def test_back_to_back_answers_see_each_other_and_a_tracked_goal_claims_its_hold():
    p, answer = planner(max_departure_delay_s=600.0), blind()
    for bs in range(4):
        p.set_capacity(bs, 1)
    p.advance(0.0)
    first = p.admit(SNAPSHOT, answer, START, GOAL, 0.0)
    assert first is answer
    p.hold(SNAPSHOT, first, 0.0)
    second = p.admit(SNAPSHOT, answer, START, GOAL, 0.0)
    assert second.status is RouteStatus.OK and second is not answer
    full = p.bookings.full(p.limits())
    assert all(allowed(full.get(s.bs_id), s.entry_s, s.exit_s) for s in stays_of(p, second))
    p.track(("av0", 1), SNAPSHOT, 55.0, first.segment_ids, 0.0, 0.0, first=True)
    assert len(p.bookings) == 1 and ("av0", 1) in p.bookings  # the hold became the booking
    # its own booking does not block the goal's own re-planning
    assert p.admit(SNAPSHOT, answer, START, GOAL, 0.0, exclude=("av0", 1)) is answer
    p.release(("av0", 1))
    assert p.admit(SNAPSHOT, answer, START, GOAL, 0.0) is answer


def test_bookings_expire_and_hostile_bookings_are_refused_and_bounded():
    table = Bookings(
        BookingLimits(max_bookings=2, max_stays=3, horizon_s=100.0, max_clock_jump_s=5.0)
    )
    table.advance(0.0)
    table.book("a", [Stay(0, 0.0, 10.0)], expires_s=5.0)
    assert table.occupancy(0, 1.0) == 1 and table.occupancy(0, 10.0) == 0  # half-open stays
    for bad, reason in (
        ([Stay(0, 500.0, 510.0)], "booking_out_of_horizon"),
        ([Stay(0, -500.0, 1.0)], "booking_out_of_horizon"),
        ([Stay(0, 5.0, 1.0)], "booking_bad_time"),
        ([Stay(0, math.nan, 1.0)], "booking_bad_time"),
        ([Stay(0, 1.0, 2.0)] * 4, "booking_too_long"),
    ):
        with pytest.raises(BookingRefused) as refused:
            table.book("b", bad, 10.0)
        assert refused.value.reason == reason and "b" not in table
    table.book("b", [Stay(1, 0.0, 50.0)], 60.0)
    with pytest.raises(BookingRefused) as refused:
        table.book("c", [Stay(1, 0.0, 1.0)], 60.0)
    assert refused.value.reason == "booking_table_full"
    with pytest.raises(BookingRefused) as refused:
        table.advance(-10.0)
    assert refused.value.reason == "booking_clock_jump"
    assert table.advance(6.0) == ["a"] and len(table) == 1  # "a" expired (its AV went silent)
    assert table.advance(50.0) == ["b"] and len(table) == 0  # "b" ended
    assert not table.release("unknown")


def test_full_windows_are_where_occupancy_reaches_the_limit():
    table = Bookings()
    table.advance(0.0)
    for key, (a, b) in enumerate([(0, 10), (5, 15), (10, 20), (30, 40)]):
        table.book(key, [Stay(0, float(a), float(b))], 100.0)
    starts, ends = table.full({0: 2})[0]
    assert starts.tolist() == [5.0] and ends.tolist() == [15.0]  # 2 on [5, 15), 1 elsewhere
    assert table.full({0: 3}) == {}
    starts, ends = table.full({0: 2}, exclude=1)[0] if table.full({0: 2}, exclude=1) else ([], [])
    assert list(starts) == []  # without booking 1 nobody overlaps
    assert table.peak(0, 0.0, 100.0) == 2 and table.entries(0, 0.0, 12.0) == 3


def test_the_margin_holds_every_booked_stay_so_a_handover_below_the_limit_counts():
    """Limit 2: A under the BS until 50 s as B enters at 50 s (never 2 at once as booked). A new
    stay from 50 s would make 3 as soon as A leaves a second late; with every stay held the
    2 s margin longer at each end, A and B overlap on [48, 52): full there, the new stay's own
    margin widens it to [46, 54)."""
    table = Bookings()
    table.advance(0.0)
    table.book("A", [Stay(0, 0.0, 50.0)], 200.0)
    table.book("B", [Stay(0, 50.0, 100.0)], 200.0)
    assert table.full({0: 2}) == {}  # as booked, at most one AV at a time
    starts, ends = table.full({0: 2}, margin_s=2.0)[0]
    assert starts.tolist() == [46.0] and ends.tolist() == [54.0]
    assert not allowed((starts, ends), 50.0, 100.0) and allowed((starts, ends), 54.0, 100.0)
    assert table.full({0: 2}, exclude="A", margin_s=2.0) == {}  # A re-planning its own route
    assert table.occupancy_steps(0)[0].tolist() == [0.0, 50.0, 50.0, 100.0]  # kept as booked


def test_a_tracked_av_may_keep_its_own_booking_but_not_move_into_a_full_bs():
    p, answer = planner(), blind()
    for bs in range(4):
        p.set_capacity(bs, 1)
    p.advance(0.0)
    p.track(("av0", 1), SNAPSHOT, 55.0, answer.segment_ids, 0.0, 0.0, first=True)
    assert p.allows(("av0", 1), SNAPSHOT, 55.0, answer.segment_ids, 0.0, 0.0)  # its own
    assert not p.allows(("av1", 1), SNAPSHOT, 55.0, answer.segment_ids, 0.0, 0.0)  # taken
    assert p.allows(("av1", 1), SNAPSHOT, 55.0, answer.segment_ids, 0.0, 1e4)  # after it


def test_an_n_that_drops_is_counted_with_its_overbooking_and_held_answers_admit_again():
    p, answer = planner(max_departure_delay_s=600.0), blind()
    for bs in range(4):
        p.set_capacity(bs, 2)
    p.advance(0.0)
    holds = []
    for _ in range(2):  # two answers on the same route: within N = 2
        admitted = p.admit(SNAPSHOT, answer, START, GOAL, 0.0)
        assert admitted is answer
        holds.append(p.hold(SNAPSHOT, admitted, 0.0))
    assert p.limit_drops == 0 and None not in holds
    crossed = stays_of(p, answer)[0].bs_id
    p.set_capacity(crossed, 1)
    assert p.limit_drops == 1 and p.counters["capacity_n_dropped"] == 1
    assert p.counters["capacity_overbooked_by_n_drop"] == 1  # two booked, one allowed now
    p.set_capacity(crossed, 3)  # a rise is no drop
    assert p.limit_drops == 1
    p.set_capacity(crossed, 1)
    p.release_holds(holds)
    assert len(p.bookings) == 0
    first = p.admit(SNAPSHOT, answer, START, GOAL, 0.0)
    p.hold(SNAPSHOT, first, 0.0)
    second = p.admit(SNAPSHOT, answer, START, GOAL, 0.0)
    assert first is answer and second is not answer  # the second now detours, waits or not
    if second.status is RouteStatus.OK:
        full = p.bookings.full(p.limits(), margin_s=p.settings.margin_s)
        assert all(allowed(full.get(s.bs_id), s.entry_s, s.exit_s) for s in stays_of(p, second))


class DropsNOnEntry:
    """A lock around each admission of a batch; on its ``at``-th entry a cell control lowers
    ``bs_id``'s N first, as one arriving while the batch is answered does."""

    def __init__(self, p: CapacityPlanner, bs_id: int, n: int, at: int) -> None:
        self.p, self.bs_id, self.n, self.at, self.entries = p, bs_id, n, at, 0

    def __enter__(self) -> None:
        self.entries += 1
        if self.entries == self.at:
            self.p.set_capacity(self.bs_id, self.n)

    def __exit__(self, *_exc) -> None:
        return None


def test_a_batch_whose_n_drops_while_it_is_answered_is_admitted_again_under_the_new_n():
    p, answer = planner(max_departure_delay_s=600.0), blind()
    for bs in range(4):
        p.set_capacity(bs, 2)
    p.advance(0.0)
    crossed = stays_of(p, answer)[0].bs_id
    requests = [(answer, START, GOAL)] * 2
    # entry 1 reads the drop count, 2 admits the first answer, 3 (N drops) the second
    lock = DropsNOnEntry(p, crossed, 1, at=3)
    first, second = p.admit_batch(SNAPSHOT, [answer] * 2, requests, 0.0, lock)
    assert p.counters["capacity_batch_readmitted"] == 1
    assert first is answer and second is not answer
    assert len(p.bookings) == (2 if second.status is RouteStatus.OK else 1)  # no stale holds
    # the property that matters: no BS booked above its new limit anywhere
    assert all(p.bookings.peak(bs, -math.inf, math.inf) <= n for bs, n in p.limits().items())
    # without a drop one pass: both on the route within N = 2
    q = planner()
    for bs in range(4):
        q.set_capacity(bs, 2)
    q.advance(0.0)
    assert q.admit_batch(SNAPSHOT, [answer] * 2, requests, 0.0, DropsNOnEntry(q, 0, 2, 0)) == [
        answer,
        answer,
    ]
    assert q.counters["capacity_batch_readmitted"] == 0


def test_a_late_av_whose_booking_ended_is_booked_again_not_counted_without_a_hold():
    p, answer = planner(), blind()
    for bs in range(4):
        p.set_capacity(bs, 2)
    p.advance(0.0)
    p.hold(SNAPSHOT, answer, 0.0)
    p.track(("av0", 1), SNAPSHOT, 55.0, answer.segment_ids, 0.0, 0.0, first=True)
    assert p.counters["holds_claimed"] == 1
    booked_arrival_s = p.bookings.stays(("av0", 1))[-1].exit_s
    p.advance(booked_arrival_s + 1.0)  # the AV is late: its booking ended
    assert ("av0", 1) not in p.bookings
    rest = answer.segment_ids[len(answer.segment_ids) // 2 :]
    p.track(("av0", 1), SNAPSHOT, 55.0, rest, 0.0, booked_arrival_s + 1.0, first=False)
    assert ("av0", 1) in p.bookings
    assert p.counters["bookings_renewed"] == 1 and p.counters["tracks_without_hold"] == 0
