"""The router's fleet API over ROS: /ccav/get_routes (bounded batches, statuses like the core's,
one snapshot per batch) and /ccav/track_route (a cell shrinking under a tracked route sends the
new route as feedback; arrival, cancel, no feasible continuation and bad goals end with a
status)."""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from conftest import SMALL_SCENARIO, spin_until, tree_cpu_s
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.action import ActionClient

from ccav_bringup.launcher import NodeSpec, find_executable
from ccav_core.capacity.bookings import Bookings
from ccav_core.capacity.stays import route_stays
from ccav_core.cctc.association import serving_association
from ccav_core.cells.model_cells import cells_from_model
from ccav_core.cells.types import CellMap
from ccav_core.model.scenario import load_scenario
from ccav_core.routing.batch import SegmentShapes, columns_of, split
from ccav_core.routing.facade import (
    RouteResult,
    RouteStatus,
    build_snapshot,
    route,
    update_snapshot,
)
from ccav_core.routing.tracking import Progress, Reason, TrackStatus, judge
from ccav_msgs.action import TrackRoute
from ccav_msgs.msg import AvState, CellControl, GammaCellMap, RouteRequests, SimClock
from ccav_msgs.srv import GetRoutes
from ccav_ros.conversions import cell_map_to_msg, gamma_topic
from ccav_ros.qos import MAP_QOS, STREAM_QOS
from ccav_ros.route_batch import as_field, columns_of_response, request_columns, view
from ccav_ros.service_calls import call_with_retries

pytestmark = pytest.mark.ros
MAX_BATCH = 200
SCENARIO = load_scenario(str(SMALL_SCENARIO))


def model_maps(revision: int) -> list[CellMap]:
    radio = SCENARIO.radio_model()
    return [
        cells_from_model(
            SCENARIO.network,
            radio,
            SCENARIO.bs_xy_m,
            SCENARIO.esm_speeds_mps,
            g,
            SCENARIO.epsilon,
            SCENARIO.bin_length_m,
            revision=revision,
        )
        for g in SCENARIO.gamma_levels_mbps
    ]


MAPS = model_maps(1)
SNAPSHOT = build_snapshot(SCENARIO.network, SCENARIO.esm_speeds_mps, MAPS)
COVERED = sorted(set().union(*(c.intersections for c in MAPS[1].cells)))


@pytest.fixture
def router(ros_probe, tmp_path, request):
    """The router on the small scenario, with every model cell map published to it: (batch
    client, map publishers, router process). Indirect parameters: more router parameters."""
    spec = NodeSpec(
        "ccav_router",
        "router_node",
        "",
        "router",
        parameters={
            "scenario": str(SMALL_SCENARIO),
            "max_batch_routes": MAX_BATCH,
            "progress_timeout_s": 600.0,
            **getattr(request, "param", {}),
        },
    )
    process = subprocess.Popen(
        [find_executable(spec.package, spec.executable), *spec.ros_args()],
        env=dict(os.environ),
        stdout=open(tmp_path / "router.log", "w"),
        stderr=subprocess.STDOUT,
    )
    try:
        publishers = {
            m.gamma_mbps: ros_probe.create_publisher(
                GammaCellMap, f"/ccav/{gamma_topic(m.gamma_mbps)}", MAP_QOS
            )
            for m in MAPS
        }
        for cell_map in MAPS:
            publish_map(ros_probe, publishers, cell_map)
        client = ros_probe.create_client(GetRoutes, "/ccav/get_routes")
        assert spin_until(ros_probe, client.service_is_ready, what="the batch service")
        start, goal = COVERED[0], COVERED[-1]
        spin_until(  # the maps arrived
            ros_probe,
            lambda: (
                answers(batch(ros_probe, client, requests([(start, goal)])))[0].status.value == 0
            ),
            what="a route once the maps arrived",
        )
    except BaseException:  # no router left running on the domain for the next tests
        process.kill()
        process.wait()
        raise
    yield client, publishers, process
    process.terminate()
    try:
        code = process.wait(timeout=30)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()
        raise
    assert code == 0, (tmp_path / "router.log").read_text()


def publish_map(node, publishers, cell_map: CellMap) -> None:
    stamp = node.get_clock().now().to_msg()
    publishers[cell_map.gamma_mbps].publish(
        cell_map_to_msg(cell_map, stamp, SCENARIO.bin_length_m, 0)
    )


def requests(queries) -> RouteRequests:
    """Columns of (start, goal[, gamma[, algorithm]]) queries (gamma 55, default algorithm)."""
    full = [(*q, 55.0, "")[:4] for q in queries]
    return request_columns(
        [q[0] for q in full], [q[1] for q in full], [q[2] for q in full], [q[3] for q in full]
    )


def batch(node, client, columns: RouteRequests, omit_paths: bool = False) -> GetRoutes.Response:
    answer = call_with_retries(
        node,
        client,
        GetRoutes.Request(requests=columns, omit_paths=omit_paths),
        attempt_timeout_s=20.0,
    )
    assert answer is not None, "no batch response in 3 attempts of 20 s"
    return answer


def answers(response: GetRoutes.Response) -> list[RouteResult]:
    return columns_of_response(response.responses).results()


def test_batch_answers_like_the_core_and_refuses_oversized_batches(ros_probe, router) -> None:
    client, _, _ = router
    n = SCENARIO.network.n_intersections
    queries = [(COVERED[i], COVERED[-1 - i], 55.0, "") for i in range(len(COVERED))]
    queries += [
        (10**6, 0, 55.0, ""),
        (0, -7, 55.0, ""),
        (0, 1, math.nan, ""),
        (0, 1, 500.0, ""),
        (0, 1, 55.0, "teleport"),
        (0, n - 1, 55.0, "shortest_time"),
    ]
    answer = batch(ros_probe, client, requests(queries))
    assert answer.status == GetRoutes.Response.STATUS_OK and answer.message
    results = answers(answer)
    assert len(results) == len(queries)
    paths = split(
        np.column_stack([view(answer.responses.path_x), view(answer.responses.path_y)]),
        view(answer.responses.path_offsets),
    )
    shapes = SegmentShapes.of(SCENARIO.network)  # each polyline checked in the core's tests
    for (start, goal, gamma, algorithm), result, path in zip(queries, results, paths):
        expected = route(SNAPSHOT, start, goal, gamma, algorithm)
        assert result.status == expected.status, (start, goal, gamma, algorithm)
        assert result.message
        assert result.segment_ids == expected.segment_ids
        assert result.intersection_ids == expected.intersection_ids
        assert result.cell_sequence == expected.cell_sequence
        np.testing.assert_array_equal(path, shapes.polylines(columns_of([expected]))[0])
        if expected.status.name == "OK" and expected.segment_ids:
            assert result.trip_duration_s == pytest.approx(expected.trip_duration_s)
            assert len(path) >= len(result.segment_ids) + 1
    lean = batch(ros_probe, client, requests(queries[:1]), omit_paths=True)
    assert answers(lean)[0].status.value == 0 and not lean.responses.path_x
    assert answers(lean)[0].segment_ids == results[0].segment_ids

    too_large = batch(ros_probe, client, requests([(0, 1)] * (MAX_BATCH + 1)))
    assert too_large.status == GetRoutes.Response.STATUS_BATCH_TOO_LARGE
    assert not too_large.responses.status and str(MAX_BATCH) in too_large.message
    assert batch(ros_probe, client, requests([(0, 1)] * MAX_BATCH)).status == 0  # at the bound
    assert batch(ros_probe, client, requests([])).status == 0


def test_batch_refuses_inconsistent_columns_and_snaps_positions(ros_probe, router) -> None:
    """Columns of different lengths refuse the batch whole (a status and a message); positions
    (NONE ids) snap like GetRoute's, a NaN or far position answers OFF_NETWORK."""
    client, _, _ = router
    mismatched = requests([(COVERED[0], COVERED[-1])] * 3)
    mismatched.gamma_mbps = as_field([55.0, 55.0], np.float64)
    refused = batch(ros_probe, client, mismatched)
    assert refused.status == GetRoutes.Response.STATUS_INVALID_BATCH
    assert "gamma_mbps (2)" in refused.message and not refused.responses.status
    extra = requests([(COVERED[0], COVERED[-1])] * 3)
    extra.seed = as_field([1, 2], np.uint32)  # an optional column: 3 entries or none
    assert batch(ros_probe, client, extra).status == GetRoutes.Response.STATUS_INVALID_BATCH

    xy = SCENARIO.network.intersection_xy_m
    goal = COVERED[-1]
    by_position = requests([(-1, goal)] * 3)
    by_position.start_position_x = as_field([xy[COVERED[0], 0] + 1.0, math.nan, 1e9], np.float64)
    by_position.start_position_y = as_field([xy[COVERED[0], 1], 0.0, 0.0], np.float64)
    snapped, nan, far = answers(batch(ros_probe, client, by_position, omit_paths=True))
    assert snapped.segment_ids == route(SNAPSHOT, COVERED[0], goal, 55.0).segment_ids
    assert nan.status.name == far.status.name == "OFF_NETWORK" and "start" in nan.message


def test_cli_route_batch_live_uses_get_routes(ros_probe, router, tmp_path) -> None:
    start, goal = COVERED[0], COVERED[-1]
    lines = [
        json.dumps({"start": start, "goal": goal, "gamma_mbps": 55.0}),
        "not json",
        json.dumps({"start": "x", "goal": goal, "gamma_mbps": 55.0}),
        json.dumps({"start": 10**6, "goal": goal, "gamma_mbps": 55.0, "algorithm": "greedy"}),
        json.dumps({"start": goal, "goal": start, "gamma_mbps": 55.0}),
    ]
    queries = tmp_path / "queries.jsonl"
    queries.write_text("\n".join(lines) + "\n")
    command = [sys.executable, "-m", "ccav_bringup.cli", "route", "--batch", str(queries)]
    live = subprocess.run(
        [*command, "--live", "--batch-size", "2", "--timeout", "60"],
        capture_output=True,
        text=True,
        env=dict(os.environ),
        timeout=120,
    )
    assert live.returncode == 0, live.stderr
    answers = [json.loads(line) for line in live.stdout.splitlines()]
    assert [a["status"] for a in answers] == [
        "OK",
        "INVALID_QUERY",
        "INVALID_QUERY",
        "UNKNOWN_START",
        route(SNAPSHOT, goal, start, 55.0).status.name,
    ]
    assert answers[0]["segments"] == list(route(SNAPSHOT, start, goal, 55.0).segment_ids)


@pytest.mark.parametrize("router", [{"max_batch_work_s": 0.0}], indirect=True)
def test_a_batch_past_its_work_bound_defers_the_rest_and_clients_send_them_again(
    ros_probe, router, tmp_path
) -> None:
    """With a work bound of 0 s, a batch's compiled two_layer pass is answered whole, then one
    request routed one by one (two_layer_paper here) and the rest DEFERRED: a costly batch
    holds the service for its bound at most. `ccav route --batch --live` sends the deferred
    ones again until each has its answer, the offline one."""
    client, _, _ = router
    pairs = [(COVERED[i], COVERED[-1 - i]) for i in range(4)]
    queries = [(s, g, 55.0, "two_layer_paper") for s, g in pairs] + [(*pairs[0], 55.0, "")]
    response = batch(ros_probe, client, requests(queries))
    results = answers(response)
    statuses = [r.status.name for r in results]
    assert statuses[1:4] == ["DEFERRED"] * 3 and "3 of them deferred" in response.message
    assert statuses[0] == route(SNAPSHOT, *pairs[0], 55.0, "two_layer_paper").status.name
    assert statuses[4] == route(SNAPSHOT, *pairs[0], 55.0).status.name  # the compiled pass
    assert "max_batch_work_s" in results[1].message
    lines = tmp_path / "queries.jsonl"
    lines.write_text(
        "".join(
            json.dumps({"start": s, "goal": g, "gamma_mbps": 55.0, "algorithm": a}) + "\n"
            for s, g, _, a in queries
        )
    )
    live = subprocess.run(
        [sys.executable, "-m", "ccav_bringup.cli", "route", "--batch", str(lines), "--live"],
        capture_output=True,
        text=True,
        env=dict(os.environ),
        timeout=120,
    )
    documents = [json.loads(line) for line in live.stdout.splitlines()]
    assert [d["status"] for d in documents] == [
        route(SNAPSHOT, s, g, 55.0, a).status.name for s, g, _, a in queries
    ], live.stderr
    for (s, g, _, a), document in zip(queries, documents):
        assert document["segments"] == list(route(SNAPSHOT, s, g, 55.0, a).segment_ids)


def test_every_batch_is_answered_on_one_snapshot(ros_probe, router) -> None:
    """Cell maps of changing revisions arrive while batches are answered: each batch's answers
    carry one revision, and the revisions do change between batches."""
    client, publishers, _ = router
    stop = threading.Event()
    maps = [dataclasses.replace(MAPS[1], revision=r) for r in range(10, 14)]

    def churn() -> None:
        i = 0
        while not stop.is_set():
            publish_map(ros_probe, publishers, maps[i % len(maps)])
            i += 1
            stop.wait(0.005)

    start, goal = COVERED[0], COVERED[-1]
    thread = threading.Thread(target=churn)
    thread.start()
    seen = set()
    try:
        for _ in range(15):
            answer = batch(ros_probe, client, requests([(start, goal)] * MAX_BATCH), True)
            revisions = set(view(answer.responses.cell_map_revision).tolist())
            assert len(revisions) == 1, revisions
            seen |= revisions
    finally:
        stop.set()
        thread.join()
    assert len(seen) > 1, "the cell map never changed between batches"


def erased(cell_map: CellMap, segment: int) -> CellMap:
    """The map with one RS taken out of every cell (its runs and the core nodes on it), as a
    report stream erasing that stretch would."""
    cells = tuple(
        dataclasses.replace(
            cell,
            segments=tuple(s for s in cell.segments if s.segment_id != segment),
            full_segments=cell.full_segments - {segment},
            core_nodes=tuple(q for q in cell.core_nodes if q.segment_id != segment),
        )
        for cell in cell_map.cells
    )
    return dataclasses.replace(cell_map, cells=cells, revision=cell_map.revision + 1)


def track_pair(progress_at: tuple[int, ...] = (0,)):
    """A start/goal pair and an RS of its route (after the RSs of ``progress_at``) whose erasure
    re-routes the AV from each RS of ``progress_at``, by the core's decision
    (ccav_core.routing.tracking.judge): the pair, its first route, the RS and the verdicts."""
    for start in COVERED:
        for goal in reversed(COVERED):
            first = route(SNAPSHOT, start, goal, 55.0)
            for segment in first.segment_ids[max(progress_at) + 1 :]:
                changed = update_snapshot(
                    SNAPSHOT, cell_maps=[MAPS[0], erased(MAPS[1], segment), MAPS[2]]
                )
                verdicts = [
                    judge(changed, first.segment_ids, Progress(i, 0.0), goal, 55.0, "", 0.1)
                    for i in progress_at
                ]
                if all(v.reason is Reason.INFEASIBLE for v in verdicts):
                    return start, goal, first, segment, verdicts
    raise AssertionError(
        f"no RS erasure re-routes a covered pair of the small scenario {progress_at}"
    )


class Tracker:
    """An action client collecting one goal's feedback; its waits last while ``progress`` (the
    router's CPU) moves."""

    HANDSHAKE_ATTEMPTS = 5

    def __init__(self, node, progress) -> None:
        self.node, self.progress = node, progress
        self.client = ActionClient(node, TrackRoute, "/ccav/track_route")
        assert spin_until(
            node, self.client.server_is_ready, what="the track_route server", progress=progress
        )
        self._handshake()

    def _handshake(self) -> None:
        """One goal's first feedback received, then cancelled: proof that the router's feedback
        writer has matched this client's reader. `server_is_ready` sees only this side's match
        (the router's writers known here); the router learns of the reader separately, and
        feedback it publishes before then is lost (seen at load 20). A goal whose feedback does
        not come while the router idles is cancelled and sent again."""
        start, goal = COVERED[0], COVERED[-1]
        for attempt in range(self.HANDSHAKE_ATTEMPTS):
            handle, result, feedback = self.send(
                start, goal, trip_id=10**9 + attempt, av_id="probe"
            )
            with contextlib.suppress(AssertionError):  # lost: cancel, send again
                spin_until(self.node, feedback.__len__, timeout_s=5.0, progress=self.progress)
            handle.cancel_goal_async()
            spin_until(self.node, result.done, what="the handshake goal's end")
            if feedback:
                return
        raise AssertionError(f"no feedback of {self.HANDSHAKE_ATTEMPTS} handshake goals")

    def send(self, start: int, goal: int, trip_id: int, av_id: str = "av_1", **fields):
        feedback = []
        goal_future = self.client.send_goal_async(
            TrackRoute.Goal(
                start_intersection=start,
                goal_intersection=goal,
                gamma_mbps=fields.pop("gamma", 55.0),
                av_id=av_id,
                trip_id=trip_id,
                **fields,
            ),
            feedback_callback=lambda message: feedback.append(message.feedback),
        )
        handle = spin_until(
            self.node,
            lambda: goal_future.done() and goal_future.result(),
            what="the goal's acceptance",
            progress=self.progress,
        )
        assert handle.accepted
        return handle, handle.get_result_async(), feedback

    def result(self, result_future):
        return spin_until(
            self.node,
            lambda: result_future.done() and result_future.result(),
            what="the goal's result",
            progress=self.progress,
        ).result


@pytest.fixture
def tracker(ros_probe, router):
    """A Tracker on the probe; its action client is destroyed after the test (the probe's
    node.destroy_node leaves an action client, which keeps the probe's DDS participant, with
    its map publishers, alive in this process for the next tests on the domain)."""
    process = router[2]
    tracker = Tracker(ros_probe, progress=lambda: tree_cpu_s(process.pid))
    yield tracker
    tracker.client.destroy()


def test_a_cell_shrinking_under_a_tracked_route_reroutes_then_it_arrives(
    ros_probe, router, tracker
) -> None:
    _, publishers, _ = router
    start, goal, first, segment, (verdict,) = track_pair()
    states = ros_probe.create_publisher(AvState, "/ccav/track_progress", STREAM_QOS)
    handle, result_future, feedback = tracker.send(start, goal, trip_id=1)
    spin_until(ros_probe, lambda: feedback, what="the first route", progress=tracker.progress)
    assert feedback[0].reason == TrackRoute.Feedback.REASON_INITIAL
    assert list(feedback[0].segment_ids) == list(first.segment_ids)
    assert feedback[0].intersection_ids[0] == start and feedback[0].intersection_ids[-1] == goal

    publish_map(ros_probe, publishers, erased(MAPS[1], segment))
    spin_until(ros_probe, lambda: len(feedback) > 1, what="the re-route", progress=tracker.progress)
    new = feedback[1]
    assert new.reason == TrackRoute.Feedback.REASON_INFEASIBLE and new.message
    assert tuple(new.segment_ids) == verdict.segment_ids and segment not in new.segment_ids
    assert new.route_revision == 1 and new.cell_map_revision == MAPS[1].revision + 1
    assert new.remaining_duration_s == pytest.approx(verdict.remaining_s)

    last = new.segment_ids[-1]
    for index in (0, len(new.segment_ids) - 1):  # progress, then arrival at the goal
        state = AvState(av_id="av_1", trip_id=1, segment_id=new.segment_ids[index])
        state.offset_m = float(SCENARIO.network.segment_length_m[last]) if index else 0.0
        states.publish(state)
    result = tracker.result(result_future)
    assert result.status == TrackStatus.ARRIVED and result.reroutes == 1
    assert tuple(result.segment_ids) == verdict.segment_ids


def test_a_reroute_the_av_missed_is_sent_again_from_where_it_drives(
    ros_probe, router, tracker
) -> None:
    """The AV left the RS a re-route starts on before it came, so it drives on its first route:
    its progress there takes the track back to that route and re-routes it from its RS."""
    _, publishers, _ = router
    start, goal, first, segment, (missed, again) = track_pair(progress_at=(0, 1))
    states = ros_probe.create_publisher(AvState, "/ccav/track_progress", STREAM_QOS)
    handle, result_future, feedback = tracker.send(start, goal, trip_id=8)
    spin_until(ros_probe, lambda: feedback, what="the first route", progress=tracker.progress)
    publish_map(ros_probe, publishers, erased(MAPS[1], segment))
    spin_until(ros_probe, lambda: len(feedback) > 1, what="the re-route", progress=tracker.progress)
    assert tuple(feedback[1].segment_ids) == missed.segment_ids

    states.publish(AvState(av_id="av_1", trip_id=8, segment_id=first.segment_ids[1]))
    spin_until(
        ros_probe, lambda: len(feedback) > 2, what="the second re-route", progress=tracker.progress
    )
    resent = feedback[2]
    assert resent.reason == TrackRoute.Feedback.REASON_INFEASIBLE and resent.route_revision == 2
    assert tuple(resent.segment_ids) == again.segment_ids[1:]  # from the RS the AV is on
    assert segment not in resent.segment_ids

    last = resent.segment_ids[-1]
    arrival = AvState(av_id="av_1", trip_id=8, segment_id=last)
    arrival.offset_m = float(SCENARIO.network.segment_length_m[last])
    states.publish(arrival)
    result = tracker.result(result_future)
    assert result.status == TrackStatus.ARRIVED and result.reroutes == 2
    assert tuple(result.segment_ids) == again.segment_ids


def test_cancel_no_continuation_and_bad_goals_end_with_a_status(ros_probe, router, tracker) -> None:
    _, publishers, _ = router
    start, goal = COVERED[0], COVERED[-1]
    handle, canceled, _ = tracker.send(start, goal, trip_id=2)
    cancel = handle.cancel_goal_async()
    spin_until(ros_probe, cancel.done, what="the cancel answer")
    assert tracker.result(canceled).status == TrackStatus.CANCELED

    n = SCENARIO.network.n_intersections
    for fields, status in (
        (dict(start=n + 5), TrackRoute.Result.STATUS_UNKNOWN_START),
        (dict(av_id="x" * 100), TrackStatus.INVALID_GOAL),
        (dict(algorithm="shortest_time"), TrackStatus.INVALID_GOAL),
        (dict(algorithm="teleport"), TrackRoute.Result.STATUS_UNKNOWN_ALGORITHM),
        (dict(gamma=math.inf), TrackRoute.Result.STATUS_INVALID_GAMMA),
    ):
        args = dict(start=start, goal=goal, trip_id=3) | fields
        _, result_future, _ = tracker.send(args.pop("start"), args.pop("goal"), **args)
        result = tracker.result(result_future)
        assert result.status == status and result.message, fields

    route_given = route(SNAPSHOT, start, goal, 55.0).segment_ids
    _, own, feedback = tracker.send(start, goal, trip_id=5, segment_ids=list(route_given))
    spin_until(ros_probe, lambda: feedback, what="the first route", progress=tracker.progress)
    assert tuple(feedback[0].segment_ids) == route_given  # the AV's own route is tracked
    detour = (*route_given[:-1], *route_given[:-1])  # does not end at the goal
    _, bad, _ = tracker.send(start, goal, trip_id=6, segment_ids=list(detour))
    assert tracker.result(bad).status == TrackStatus.INVALID_GOAL

    _, dead_end, feedback = tracker.send(start, goal, trip_id=4)
    spin_until(ros_probe, lambda: feedback, what="the first route", progress=tracker.progress)
    empty = tuple(
        dataclasses.replace(
            c, intersections=frozenset(), segments=(), full_segments=frozenset(), core_nodes=()
        )
        for c in MAPS[1].cells
    )  # every cell gone
    publish_map(ros_probe, publishers, dataclasses.replace(MAPS[1], cells=empty, revision=50))
    result = tracker.result(dead_end)
    assert result.status == TrackStatus.NO_CONTINUATION and "no feasible" in result.message
    assert len(feedback) == 1  # no new route was sent
    assert tracker.result(own).status == TrackStatus.NO_CONTINUATION  # it was tracked too


def test_a_best_effort_goal_is_tracked_until_coverage_allows(ros_probe, router, tracker) -> None:
    """TrackRoute with best_effort where no fully covered route exists at 70 Mbit/s: tracked on
    the best-effort route (feedback STATUS_BEST_EFFORT, its uncovered stretches), then OK on a
    fully covered route once the 70 Mbit/s cells cover one (REASON_COVERED)."""
    _, publishers, _ = router
    n = SCENARIO.network.n_intersections
    start, goal = next(
        (s, g)
        for s in range(n)
        for g in range(n)
        if s != g and route(SNAPSHOT, s, g, 70.0).status is RouteStatus.NO_ROUTE
    )
    first = route(SNAPSHOT, start, goal, 70.0, best_effort=True)
    handle, result_future, feedback = tracker.send(
        start, goal, trip_id=7, gamma=70.0, best_effort=True
    )
    spin_until(ros_probe, lambda: feedback, what="the first route", progress=tracker.progress)
    initial = feedback[0]
    assert initial.reason == TrackRoute.Feedback.REASON_INITIAL
    assert initial.status == RouteStatus.BEST_EFFORT == first.status
    assert tuple(initial.segment_ids) == first.segment_ids
    assert initial.uncovered_s == pytest.approx(first.uncovered_s) and first.uncovered_s > 0
    assert len(initial.uncovered_stretches) == len(first.uncovered_stretches)

    wider = dataclasses.replace(  # the 55 Mbit/s cells, served at 70
        MAPS[1],
        gamma_mbps=70.0,
        cells=tuple(dataclasses.replace(c, gamma_mbps=70.0) for c in MAPS[1].cells),
        revision=70,
    )
    changed = update_snapshot(SNAPSHOT, cell_maps=[MAPS[0], MAPS[1], wider])
    verdict = judge(
        changed, first.segment_ids, Progress(0, 0.0), goal, 70.0, "", 0.1, True, first.status
    )
    assert verdict.reason is Reason.COVERED and verdict.status is RouteStatus.OK
    publish_map(ros_probe, publishers, wider)
    spin_until(
        ros_probe, lambda: len(feedback) > 1, what="the covered route", progress=tracker.progress
    )
    covered = feedback[1]
    assert covered.reason == TrackRoute.Feedback.REASON_COVERED
    assert covered.status == RouteStatus.OK and not covered.uncovered_stretches
    assert tuple(covered.segment_ids) == verdict.segment_ids
    cancel = handle.cancel_goal_async()
    spin_until(ros_probe, cancel.done, what="the cancel answer")
    assert tracker.result(result_future).status == TrackStatus.CANCELED


def cpu_s(pid: int) -> float:
    """User + system CPU time of a process so far (/proc/<pid>/stat)."""
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def test_open_tracked_goals_leave_the_router_idle(ros_probe, router, tracker) -> None:
    """A tracked goal waits for its end without a waiting coroutine, which rclpy's executor would
    resume on every spin: with goals open and nothing happening, the router idles."""
    _, _, process = router
    start, goal = COVERED[0], COVERED[-1]
    goals = [tracker.send(start, goal, trip_id=100 + k) for k in range(50)]
    settled = time.monotonic() + 1.0
    spin_until(ros_probe, lambda: time.monotonic() > settled, what="a second")
    assert not any(result.done() for _, result, _ in goals), "a goal ended: not tracked"
    before_s = cpu_s(process.pid)
    time.sleep(3.0)
    busy_s = cpu_s(process.pid) - before_s
    assert busy_s < 0.5, f"the router used {busy_s:.2f} s of CPU in 3 s with 50 goals open"


def test_a_batch_never_fills_a_bs_beyond_n_and_capacity_blind_stays_one_flag_away(
    ros_probe, router
) -> None:
    """Every BS publishes N = 1: the batch's answers, each seeing the holds of those before it,
    never put two AVs under one BS at once (checked on their own stays); capacity_blind answers
    as the paper does."""
    client, _publishers, _process = router
    controls = [
        ros_probe.create_publisher(CellControl, f"/ccav/bs_{bs}/cell_control", MAP_QOS)
        for bs in range(len(SCENARIO.bs_xy_m))
    ]
    for bs, publisher in enumerate(controls):
        publisher.publish(
            CellControl(
                bs_id=bs, optimal_speed_mps=10.0, max_controllable_avs=1, lanes=1, road_area_m2=1.0
            )
        )
    bad = ros_probe.create_publisher(CellControl, "/ccav/bs_0/cell_control", MAP_QOS)
    clock = ros_probe.create_publisher(SimClock, "/ccav/sim_clock", 10)
    clock.publish(SimClock(clock=Time(sec=1000)))
    seen: dict[str, str] = {}
    ros_probe.create_subscription(
        DiagnosticArray,
        "/diagnostics",
        lambda m: seen.update(
            {v.key: v.value for s in m.status if "router" in s.name for v in s.values}
        ),
        10,
    )
    spin_until(
        ros_probe,
        lambda: all(f"capacity_bs_{bs}" in seen for bs in range(len(controls))),
        what="the router's capacities",
    )
    bad.publish(CellControl(bs_id=0, optimal_speed_mps=10.0, max_controllable_avs=-3))
    start, goal = COVERED[0], COVERED[-1]
    columns = requests([(start, goal)] * 4)
    columns.capacity_blind = [False, False, False, True]
    results = answers(batch(ros_probe, client, columns, omit_paths=True))
    blind = route(SNAPSHOT, start, goal, 55.0)
    assert results[0].segment_ids == blind.segment_ids and results[0].departure_delay_s == 0
    assert results[3].segment_ids == blind.segment_ids and results[3].departure_delay_s == 0
    association = serving_association(SCENARIO.network, MAPS[1])
    table = Bookings()
    for k, result in enumerate(results[:3]):
        assert result.status in (RouteStatus.OK, RouteStatus.NO_CAPACITY), result.message
        if result.status is RouteStatus.OK:
            stays = route_stays(
                association,
                SCENARIO.network,
                SCENARIO.esm_speeds_mps,
                result.segment_ids,
                1000.0 + result.departure_delay_s,
            )
            table.book(k, stays, 1e9)
    assert any(r.departure_delay_s > 0 or r.segment_ids != blind.segment_ids for r in results[1:3])
    for bs in range(len(controls)):
        assert table.peak(bs, -math.inf, math.inf) <= 1, f"BS {bs} holds two AVs at once"
    spin_until(
        ros_probe,
        lambda: int(seen.get("rejected_invalid_cell_control", 0)) >= 1,
        what="the bad cell control counted",
    )


@pytest.mark.parametrize("router", [{"progress_timeout_s": 100.0}], indirect=True)
def test_a_track_times_out_on_the_fleets_simulated_clock_not_the_wall(
    ros_probe, router, tracker
) -> None:
    """progress_timeout_s (100 s) counts the fleet's /ccav/sim_clock: a track lives through 90 s
    of simulated time without progress (a fleet whose clock stands still while a route batch is
    answered sends none), and ends PROGRESS_TIMEOUT as soon as the clock passes 100 s (with a
    wall-clock timeout it would take 100 s of wall time)."""
    seen: dict[str, str] = {}
    published = [0]  # the router's /diagnostics messages: its 1 s timers' progress

    def on_diagnostics(message: DiagnosticArray) -> None:
        router_values = [v for s in message.status if "router" in s.name for v in s.values]
        if router_values:
            published[0] += 1
            seen.update({v.key: v.value for v in router_values})

    ros_probe.create_subscription(DiagnosticArray, "/diagnostics", on_diagnostics, 10)
    clock = ros_probe.create_publisher(SimClock, "/ccav/sim_clock", 10)
    spin_until(ros_probe, lambda: clock.get_subscription_count() > 0, what="the router's clock")

    def clock_at(seconds: int, confirmations: int) -> None:
        """The router's clock at ``seconds``, confirmed by the clock-back refusal of
        ``seconds - 1`` sent after it (counted on /diagnostics; one reliable publisher, in
        order)."""
        clock.publish(SimClock(clock=Time(sec=seconds)))
        clock.publish(SimClock(clock=Time(sec=seconds - 1)))
        spin_until(
            ros_probe,
            lambda: int(seen.get("rejected_clock_back", 0)) >= confirmations,
            what=f"the router's clock at {seconds} s",
        )

    clock_at(1000, 1)
    start, goal = COVERED[0], COVERED[-1]
    states = ros_probe.create_publisher(AvState, "/ccav/track_progress", STREAM_QOS)
    _handle, lives, feedback = tracker.send(start, goal, trip_id=9)
    spin_until(ros_probe, lambda: feedback, what="the first route", progress=tracker.progress)
    _handle, times_out, _ = tracker.send(start, goal, trip_id=10)
    clock_at(1090, 2)
    swept = published[0] + 2  # two more 1 s diagnostics: the 1 s expiry sweep ran since
    spin_until(ros_probe, lambda: published[0] >= swept, what="an expiry sweep")
    assert not lives.done() and not times_out.done()  # 90 s of simulated time without progress
    last = feedback[0].segment_ids[-1]
    arrival = AvState(av_id="av_1", trip_id=9, segment_id=last)
    arrival.offset_m = float(SCENARIO.network.segment_length_m[last])
    arrival.header.stamp = Time(sec=1090)
    spin_until(ros_probe, lambda: states.get_subscription_count() > 0, what="the router's progress")
    states.publish(arrival)
    assert tracker.result(lives).status == TrackStatus.ARRIVED
    clock_at(1101, 3)
    assert tracker.result(times_out).status == TrackStatus.PROGRESS_TIMEOUT
