"""Tracked routes (ccav_core.routing.tracking): keep a route still inside the cells, re-route
when a cell shrinks under it or a faster feasible route appears beyond the threshold, end when
no feasible continuation exists; progress location, arrival and remaining time; re-routes
searched from the current RS's turn state (turn-restricted grids, against the oracle)."""

import networkx as nx
import numpy as np
import pytest
from test_routing_helpers import walk_is_cc_feasible
from test_routing_turns import restricted

from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing.facade import RouteStatus, build_snapshot, route, update_snapshot
from ccav_core.routing.oracle import oracle_graph
from ccav_core.routing.tracking import (
    Progress,
    Reason,
    advanced,
    arrived,
    continuation_from_state,
    first_route,
    followed,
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


def test_best_effort_tracks_the_least_uncovered_route_and_turns_ok_when_covered(tracked):
    """A best-effort goal keeps being best effort where no feasible continuation exists (never
    NO_CONTINUATION), takes a continuation with less uncovered time, and is OK again
    (REASON_COVERED) once the cells cover a route; an OK best-effort goal that loses its
    coverage is announced as best effort."""
    snapshot, first = tracked
    only_first_cell = update_snapshot(snapshot, cell_maps=[cells((300.0, 1.0, 1.0, 1.0), 2)])
    progress = Progress(1, 0.0)
    lost = judge(
        only_first_cell, first.segment_ids, progress, GOAL, 55.0, "", 0.05, best_effort=True
    )
    assert lost.reason is Reason.INFEASIBLE and not lost.no_continuation
    assert lost.status is RouteStatus.BEST_EFFORT and lost.cell_map_revision == 2
    assert lost.segment_ids[:2] == first.segment_ids[:2]
    assert NETWORK.forbidden_moves(lost.segment_ids) == 0
    assert int(NETWORK.segment_to[lost.segment_ids[-1]]) == GOAL
    uncovered = only_first_cell.maps[0].layered.uncovered
    head = int(NETWORK.segment_to[first.segment_ids[1]])
    best = route(only_first_cell, head, GOAL, 55.0, best_effort=True)  # every move allowed
    assert uncovered.uncovered_s(lost.segment_ids[2:]) == pytest.approx(best.uncovered_s)
    assert 0 < best.uncovered_s <= uncovered.uncovered_s(first.segment_ids[2:])
    again = judge(
        only_first_cell, lost.segment_ids, progress, GOAL, 55.0, "", 0.05, True, lost.status
    )
    assert again.reason is None and again.status is RouteStatus.BEST_EFFORT
    assert not again.no_continuation
    covered = judge(snapshot, lost.segment_ids, progress, GOAL, 55.0, "", 0.05, True, lost.status)
    assert covered.reason is Reason.COVERED and covered.status is RouteStatus.OK
    assert remaining_feasible(snapshot.maps[0], covered.segment_ids, progress)
    still = judge(snapshot, first.segment_ids, progress, GOAL, 55.0, "", 0.05, True, lost.status)
    assert still.reason is Reason.COVERED and still.segment_ids == first.segment_ids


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


def test_a_track_starts_on_the_facades_route_or_on_the_clients_own(tracked):
    snapshot, first = tracked
    ids = first.segment_ids
    planned = first_route(snapshot, START, GOAL, 55.0, "two_layer", False, ())
    assert planned.segment_ids == ids and planned.message == first.message
    own = first_route(snapshot, START, GOAL, 55.0, "two_layer", False, ids)
    assert own.message == "the client's route" and own.segment_ids == ids
    assert first_route(snapshot, START, GOAL, 55.0, "two_layer", False, ids[1:]) is None
    unknown = first_route(snapshot, START, GOAL, 55.0, "no_such_algorithm", False, ids)
    assert unknown.status is RouteStatus.UNKNOWN_ALGORITHM  # not replaced by the client's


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


def test_progress_shows_which_route_the_av_drives_after_a_re_route_it_may_have_missed(tracked):
    """A re-route replaces the route after the AV's RS; a report ahead on the replaced route only
    (the re-route reached the AV too late) says it drives that one, and where both go on alike
    the route sent last is taken."""
    _, first = tracked
    old, lengths = first.segment_ids, NETWORK.segment_length_m
    here = Progress(1, 10.0)
    detour = next(  # another RS out of the end of the AV's RS
        int(s)
        for s in np.flatnonzero(NETWORK.segment_from == NETWORK.segment_to[old[1]])
        if s != old[2] and NETWORK.segment_to[s] != NETWORK.segment_from[old[1]]
    )
    new = (*old[:2], detour)
    assert followed(lengths, (new, old), here, old[1], 50.0) == (0, Progress(1, 50.0))
    assert followed(lengths, (new, old), here, detour, 0.0) == (0, Progress(2, 0.0))
    assert followed(lengths, (new, old), here, old[2], 0.0) == (1, Progress(2, 0.0))
    assert followed(lengths, (new, old), here, old[0], 0.0) is None  # behind on both
    assert followed(lengths, (), here, old[1], 50.0) is None


# ---------------------------------------------------------------- re-routes from the turn state
def oracle_from_state_s(graph, layered, current: int, goal: int) -> float:
    """Reference: the oracle's expansion (networkx) searched from the turn state reached at the
    end of RS ``current``, in every cell holding it (inf when the goal is not reached)."""
    state = int(layered.network.turn_states.segment_arrival_state[current])
    searched = graph.copy()
    for cell in range(len(layered.graphs)):
        if (state, cell) in searched:
            searched.add_edge("source", (state, cell), time_s=0.0)
    if "source" not in searched or ("goal", goal) not in searched:
        return np.inf
    try:
        return nx.dijkstra_path_length(searched, "source", ("goal", goal), weight="time_s")
    except nx.NetworkXNoPath:
        return np.inf


def line_graph_walk(network, current: int, goal: int) -> list[int] | None:
    """The fewest-RS legal road walk from the end of RS ``current`` to RI ``goal`` (cells
    ignored), without ``current``; None when there is none."""
    graph = nx.DiGraph(list(zip(*(a.tolist() for a in network.allowed_moves()))))
    ends = [s for s in np.flatnonzero(network.segment_to == goal).tolist() if s in graph]
    if current not in graph:
        return None
    reached = nx.single_source_shortest_path(graph, current)
    walks = [reached[s] for s in ends if s in reached and s != current]
    return min(walks, key=len)[1:] if walks else None


NO_U_TURNS = restricted(
    manhattan_grid(avenues=5, streets=6, block_length_m=100.0, block_width_m=80.0),
    np.random.default_rng(5),
    keep=0.85,
    keep_u_turn=0.0,
)


def forbidden_first_moves(seed: int):
    """(snapshot, current RS, goal) on NO_U_TURNS with random disc cells where the facade's
    route from the end RI of ``current`` starts with a move forbidden after it."""
    rng = np.random.default_rng(seed)
    network = NO_U_TURNS
    x0, y0, x1, y1 = network.bounding_box_m()
    bs_xy = list(zip(rng.uniform(x0, x1, 3), rng.uniform(y0, y1, 3)))
    cell_map = disc_cell_map(network, bs_xy, rng.uniform(120.0, 260.0, 3).tolist(), 55.0)
    esm = rng.choice([10.0, 20.0, 30.0], network.n_segments)
    snapshot = build_snapshot(network, esm, [cell_map])
    for current, goal in zip(
        rng.integers(0, network.n_segments, 60).tolist(),
        rng.integers(0, network.n_intersections, 60).tolist(),
    ):
        head = int(network.segment_to[current])
        answer = route(snapshot, head, goal, 55.0)
        ok = answer.status is RouteStatus.OK and answer.segment_ids
        if ok and network.forbidden_moves([current, answer.segment_ids[0]]):
            yield snapshot, current, goal


def test_the_continuation_from_a_turn_state_is_the_oracles_and_legal():
    checked = found = 0
    for seed in range(12):
        for snapshot, current, goal in forbidden_first_moves(seed):
            prepared = snapshot.maps[0]
            layered = prepared.layered
            reference_s = oracle_from_state_s(oracle_graph(layered), layered, current, goal)
            path = continuation_from_state(prepared, current, goal)
            checked += 1
            if path is None:
                assert reference_s == np.inf
                continue
            found += 1
            network = snapshot.network
            assert network.forbidden_moves([current, *path.segment_ids]) == 0
            assert path.intersection_ids[0] == network.segment_to[current]
            assert path.intersection_ids[-1] == goal
            assert walk_is_cc_feasible(
                network, prepared.cell_map, path.intersection_ids, path.segment_ids
            )
            assert path.trip_duration_s == pytest.approx(reference_s, rel=1e-9)
            # never faster than from the RI's free state, where every move is open
            free = route(snapshot, int(network.segment_to[current]), goal, 55.0)
            assert path.trip_duration_s >= free.trip_duration_s * (1 - 1e-9)
    assert checked >= 20 and found >= 10, (checked, found)


def test_a_reroute_whose_head_route_starts_with_a_forbidden_turn_takes_the_legal_one():
    """Before: the head RI's route (a forbidden first move) ended the tracking; now the fastest
    feasible continuation from the turn state is sent."""
    rerouted = 0
    for seed in range(12):
        for snapshot, current, goal in forbidden_first_moves(seed):
            network, prepared = snapshot.network, snapshot.maps[0]
            best = continuation_from_state(prepared, current, goal)
            walk = line_graph_walk(network, current, goal)
            ids = (current, *(walk or ()))
            if best is None or walk is None or remaining_feasible(prepared, ids, Progress(0, 0.0)):
                continue
            verdict = judge(snapshot, ids, Progress(0, 1.0), goal, 55.0, "two_layer", 0.1)
            assert verdict.reason is Reason.INFEASIBLE and not verdict.no_continuation
            assert verdict.segment_ids == (current, *best.segment_ids)
            assert network.forbidden_moves(verdict.segment_ids) == 0
            assert verdict.candidate.trip_duration_s == best.trip_duration_s
            assert "turn state" in verdict.candidate.message
            rerouted += 1
    assert rerouted >= 3
