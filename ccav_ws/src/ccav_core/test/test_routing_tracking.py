"""Tracked routes (ccav_core.routing.tracking): keep a route still inside the cells, re-route
when a cell shrinks under it or a faster feasible route appears beyond the threshold, end when
no feasible continuation exists; progress location, arrival and remaining time."""

import numpy as np
import pytest
from test_routing_helpers import walk_is_cc_feasible

from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing.facade import RouteStatus, build_snapshot, route, update_snapshot
from ccav_core.routing.tracking import (
    Progress,
    Reason,
    advanced,
    arrived,
    given_route,
    judge,
    locate,
    remaining_duration_s,
    remaining_feasible,
)

NETWORK = manhattan_grid(avenues=6, streets=10, block_length_m=200.0, block_width_m=100.0)
BS_XY = [(300.0, 200.0), (700.0, 200.0), (300.0, 700.0), (700.0, 700.0)]  # two ways round
RADII_M = (300.0,) * 4


def cells(radii_m, revision=0):
    return disc_cell_map(NETWORK, BS_XY, radii_m, gamma_mbps=55.0, revision=revision)


START = min(cells(RADII_M).cells[0].intersections)  # in the first cell
GOAL = max(cells(RADII_M).cells[-1].intersections)  # in the last


@pytest.fixture(scope="module")
def tracked():
    """The first route and its snapshot (uniform speed: every route's time is its length)."""
    esm = np.full(NETWORK.n_segments, 10.0)
    snapshot = build_snapshot(NETWORK, esm, [cells(RADII_M)])
    first = route(snapshot, START, GOAL, 55.0)
    assert first.status is RouteStatus.OK and len(first.segment_ids) > 6
    return snapshot, first


def test_an_unchanged_map_keeps_the_route(tracked):
    snapshot, first = tracked
    for index in range(len(first.segment_ids)):
        verdict = judge(snapshot, first.segment_ids, Progress(index, 0.0), GOAL, 55.0, "", 0.05)
        assert verdict.reason is None and not verdict.no_continuation, verdict
        assert remaining_feasible(snapshot.maps[0], first.segment_ids, Progress(index, 0.0))


def shrunk_under(snapshot, first):
    """The first radius cut of the cell the first route crosses between the start's and the
    goal's that takes a remaining RS of it out of every cell while a CC route still exists."""
    assert len(first.cell_sequence) == 3
    for radius in np.arange(290.0, 100.0, -10.0):
        radii = list(RADII_M)
        radii[first.cell_sequence[1]] = radius
        shrunk = update_snapshot(snapshot, cell_maps=[cells(radii, 1)])
        if not remaining_feasible(shrunk.maps[0], first.segment_ids, Progress(1, 0.0)) and (
            route(shrunk, START, GOAL, 55.0).status is RouteStatus.OK
        ):
            return shrunk
    raise AssertionError("no shrink of the middle cell cuts the first route")


def test_a_cell_shrinking_under_the_route_reroutes_from_the_current_segment(tracked):
    snapshot, first = tracked
    shrunk = shrunk_under(snapshot, first)
    progress = Progress(1, 30.0)
    verdict = judge(shrunk, first.segment_ids, progress, GOAL, 55.0, "two_layer", 0.05)
    assert verdict.reason is Reason.INFEASIBLE and not verdict.no_continuation
    assert verdict.segment_ids[:2] == first.segment_ids[:2]  # the RSs driven and the current one
    head = int(NETWORK.segment_to[first.segment_ids[1]])
    rest = verdict.segment_ids[2:]
    assert rest == verdict.candidate.segment_ids and rest[-1] in np.flatnonzero(
        NETWORK.segment_to == GOAL
    )
    intersections = (head, *NETWORK.segment_to[list(rest)].tolist())
    assert walk_is_cc_feasible(NETWORK, shrunk.maps[0].cell_map, intersections, rest)
    assert NETWORK.forbidden_moves(verdict.segment_ids) == 0
    # The continuation is the fastest CC route from the head on the new map (the facade's).
    assert verdict.candidate.trip_duration_s == route(shrunk, head, GOAL, 55.0).trip_duration_s
    expected_s = (NETWORK.segment_length_m[first.segment_ids[1]] - 30.0) / 10.0 + (
        verdict.candidate.trip_duration_s
    )
    assert verdict.remaining_s == pytest.approx(expected_s)


def test_no_feasible_continuation_ends_the_tracking(tracked):
    snapshot, first = tracked
    only_first_cell = update_snapshot(snapshot, cell_maps=[cells((300.0, 1.0, 1.0, 1.0), 2)])
    verdict = judge(only_first_cell, first.segment_ids, Progress(1, 0.0), GOAL, 55.0, "", 0.05)
    assert verdict.no_continuation and verdict.reason is None
    assert "no feasible continuation" in verdict.message


def test_a_faster_feasible_route_replaces_the_route_only_beyond_the_threshold(tracked):
    snapshot, first = tracked
    slowed = snapshot.esm_speeds_mps.copy()
    slowed[list(first.segment_ids[2:])] = 2.0  # the first route's rest now crawls
    changed = update_snapshot(snapshot, esm_speeds_mps=slowed, esm_revision=1)
    progress = Progress(1, 0.0)
    kept_s = remaining_duration_s(changed, first.segment_ids, progress)
    verdict = judge(changed, first.segment_ids, progress, GOAL, 55.0, "", 0.05)
    assert verdict.reason is Reason.FASTER
    assert verdict.saved_s == pytest.approx(kept_s - verdict.remaining_s)
    assert verdict.saved_s > 0.05 * kept_s
    ratio = verdict.saved_s / kept_s
    above = judge(changed, first.segment_ids, progress, GOAL, 55.0, "", ratio + 0.01)
    assert above.reason is None and not above.no_continuation


def test_progress_location_arrival_and_remaining_time(tracked):
    snapshot, first = tracked
    ids = first.segment_ids
    assert locate(ids, Progress(0, 0.0), ids[3]) == 3
    assert locate(ids, Progress(4, 0.0), ids[3]) is None  # behind the AV: never back
    assert locate(ids, Progress(0, 0.0), -7) is None
    last = len(ids) - 1
    length_m = float(NETWORK.segment_length_m[ids[last]])
    assert arrived(snapshot, ids, Progress(last, length_m))
    assert not arrived(snapshot, ids, Progress(last, length_m - 1.0))
    assert not arrived(snapshot, ids, Progress(last - 1, 1e9))
    assert arrived(snapshot, (), Progress(0, 0.0))
    total_s = float(np.sum(NETWORK.segment_length_m[list(ids)]) / 10.0)
    assert remaining_duration_s(snapshot, ids, Progress(0, 0.0)) == pytest.approx(total_s)
    assert remaining_duration_s(snapshot, ids, Progress(0, 50.0)) == pytest.approx(total_s - 5.0)


def test_a_clients_route_is_tracked_only_when_it_drives_from_start_to_goal(tracked):
    snapshot, first = tracked
    ids = first.segment_ids
    given = given_route(snapshot, START, GOAL, 55.0, "two_layer", ids)
    assert given.status is RouteStatus.OK and given.segment_ids == ids
    assert given.intersection_ids == first.intersection_ids
    assert given.trip_duration_s == pytest.approx(first.trip_duration_s)
    assert given.cell_map_revision == snapshot.maps[0].cell_map.revision
    for bad in ((), ids[1:], ids[:-1], (*ids[:2], *ids[3:]), (*ids[:-1], 10**6)):
        assert given_route(snapshot, START, GOAL, 55.0, "", bad) is None, bad


def test_progress_reports_off_route_malformed_huge_or_stale_are_refused(tracked):
    _, first = tracked
    ids, lengths = first.segment_ids, NETWORK.segment_length_m
    here = Progress(2, 40.0)
    length_m = float(lengths[ids[2]])
    assert advanced(lengths, ids, here, ids[2], 60.0) == Progress(2, 60.0)
    assert advanced(lengths, ids, here, ids[4], 0.0) == Progress(4, 0.0)
    for segment_id, offset_m in (
        (ids[1], 0.0),  # behind the AV
        (-3, 0.0),  # no such RS on the route
        (ids[2], 30.0),  # behind on the same RS: stale or replayed
        (ids[2], float("nan")),
        (ids[2], float("inf")),
        (ids[2], -1.0),
        (ids[2], length_m + 1.0),  # beyond the RS: would fake an arrival on the last one
        (ids[-1], 1e300),
    ):
        assert advanced(lengths, ids, here, segment_id, offset_m) is None, (segment_id, offset_m)
