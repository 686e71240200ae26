"""A fair action server answers goal senders in turn (ccav_ros.fair_action): a flood of goals from
one sender, or of refused goals, does not queue another sender's goal behind it; refused goals
are rejected without reaching the goal callback, and beyond their short queue dropped and
counted; a goal beyond its sender's queue bound is dropped and counted."""

from __future__ import annotations

import pytest
import rclpy
from conftest import Deadline
from rclpy.action import ActionClient, GoalResponse
from rclpy.executors import SingleThreadedExecutor

from ccav_msgs.action import TrackRoute
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.fair_action import REFUSED_QUEUED, FairActionServer
from ccav_ros.qos import ACTION_CLIENT_QOS, ACTION_SERVER_QOS

pytestmark = pytest.mark.ros

REFUSED = "mallory"  # the sender whose goals sender_of refuses


def serving(context, max_queued: int):
    """A node serving TrackRoute fairly by the goal's av_id (REFUSED's goals refused); it
    records the goals its goal callback saw and accepts each, then ends it at once."""
    node = rclpy.create_node("fair_action_server", context=context)
    counters = DiagnosticCounters(node)
    admitted: list[tuple[str, int]] = []

    def admit(goal) -> GoalResponse:
        admitted.append((goal.av_id, goal.trip_id))
        return GoalResponse.ACCEPT

    def end(goal_handle) -> TrackRoute.Result:
        goal_handle.succeed()
        return TrackRoute.Result()

    FairActionServer(
        node,
        TrackRoute,
        "/fair/track_route",
        sender_of=lambda goal: None if goal.av_id == REFUSED else goal.av_id,
        max_queued=max_queued,
        diagnostics=counters,
        goal_callback=admit,
        execute_callback=end,
        handle_accepted_callback=lambda goal_handle: goal_handle.execute(),
        **ACTION_SERVER_QOS,
    )
    return node, counters, admitted


def send_all(context, server, goals: list[tuple[str, int]], until):
    """Send ``goals`` (av_id, trip_id) from one client at once, spin server and client until
    ``until(answers)``; the goal responses as (av_id, trip_id, accepted) in arrival order."""
    client_node = rclpy.create_node("fair_action_client", context=context)
    client = ActionClient(client_node, TrackRoute, "/fair/track_route", **ACTION_CLIENT_QOS)
    executor = SingleThreadedExecutor(context=context)
    for node in (server, client_node):
        executor.add_node(node)
    answers: list[tuple[str, int, bool]] = []

    def spin(predicate, what: str) -> None:
        deadline = Deadline(30.0, progress=lambda: len(answers))  # while answers come
        while deadline.open():
            executor.spin_once(timeout_sec=0.05)
            if predicate():
                return
        raise deadline.expired(what)

    def answered(av_id: str, trip_id: int):
        return lambda f: answers.append((av_id, trip_id, f.result().accepted))

    try:
        spin(client.server_is_ready, "the action server")
        for av_id, trip_id in goals:
            future = client.send_goal_async(TrackRoute.Goal(av_id=av_id, trip_id=trip_id))
            future.add_done_callback(answered(av_id, trip_id))
        spin(lambda: until(answers), "the goal responses")
    finally:
        executor.shutdown()
        client.destroy()
        client_node.destroy_node()
    return answers


def test_a_senders_goal_is_not_queued_behind_another_senders_flood(ros_context) -> None:
    server, _, admitted = serving(ros_context, max_queued=1_000)
    try:
        flood = [("flooder", n) for n in range(150)]
        answers = send_all(ros_context, server, [*flood, ("fleet", 0)], lambda a: len(a) == 151)
    finally:
        server.destroy_node()
    assert sorted(admitted) == sorted([*flood, ("fleet", 0)])  # every goal answered, once
    assert [n for av, n, _ in answers if av == "flooder"] == list(range(150))  # in order
    # first come, first served answers it last (151st); in turn, within the first rounds
    assert [av for av, _, _ in answers].index("fleet") < 30


def test_refused_goals_are_rejected_beside_authentic_ones_and_a_flood_of_them_dropped(
    ros_context,
) -> None:
    server, counters, admitted = serving(ros_context, max_queued=1_000)
    dropped = lambda: counters.counts["dropped_refused_fair_track_route"]  # noqa: E731
    flood = [(REFUSED, n) for n in range(300)]
    try:
        answers = send_all(
            ros_context,
            server,
            [*flood, ("fleet", 0)],
            lambda a: ("fleet", 0, True) in a and len(a) + dropped() == 301,
        )
    finally:
        server.destroy_node()
    assert admitted == [("fleet", 0)]  # no refused goal reached the goal callback
    rejected = [n for av, n, accepted in answers if av == REFUSED and not accepted]
    assert len(rejected) == len(answers) - 1  # every refused goal answered was rejected
    assert len(rejected) >= REFUSED_QUEUED and dropped() > 0  # the rest counted, not lost
    assert len(rejected) + dropped() == 300


def test_goals_beyond_a_senders_queue_bound_are_dropped_and_counted(ros_context) -> None:
    server, counters, _ = serving(ros_context, max_queued=3)
    dropped = lambda: counters.counts["dropped_queue_full_fair_track_route"]  # noqa: E731
    try:
        goals = [("flooder", n) for n in range(40)] + [("fleet", 0)]
        answers = send_all(ros_context, server, goals, lambda a: len(a) + dropped() == 41)
    finally:
        server.destroy_node()
    assert dropped() > 0 and len(answers) + dropped() == 41  # none lost uncounted
    assert ("fleet", 0, True) in answers  # another sender's bound is its own
