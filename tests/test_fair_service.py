"""A fair service answers its callers in turn (ccav_ros.fair_service): one caller's calls in
flight do not queue another's behind them, a call beyond its caller's queue bound is dropped and
counted, and a handler's exception leaves the service serving."""

from __future__ import annotations

import pytest
import rclpy
from conftest import Deadline
from rclpy.executors import SingleThreadedExecutor

from ccav_msgs.srv import GetRoute
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.fair_service import FairService
from ccav_ros.qos import SERVICE_QOS

pytestmark = pytest.mark.ros


def served(context, max_queued: int, handler=None):
    """A node serving GetRoute fairly by the request's key_id; its handler echoes the
    request's trip (start_intersection) in ``top_layer_paths``."""
    node = rclpy.create_node("fair_server", context=context)
    counters = DiagnosticCounters(node)

    def echo(request, response, client):
        response.top_layer_paths = request.start_intersection
        response.message = client
        return response

    FairService(
        node,
        GetRoute,
        "/fair/get_route",
        handler or echo,
        lambda request: request.key_id,
        SERVICE_QOS,
        max_queued,
        counters,
    )
    return node, counters


def call_all(context, server, calls: list[tuple[str, int]], until):
    """Send ``calls`` (key_id, number) from one client node at once, spin the server and the
    client until ``until(answers)``, and return the answers as (key_id, number) in the order
    they arrived."""
    client_node = rclpy.create_node("fair_client", context=context)
    client = client_node.create_client(GetRoute, "/fair/get_route", qos_profile=SERVICE_QOS)
    executor = SingleThreadedExecutor(context=context)
    for node in (server, client_node):
        executor.add_node(node)
    answers: list[tuple[str, int]] = []

    def spin(predicate, what: str) -> None:
        deadline = Deadline(30.0, progress=lambda: len(answers))  # while answers come
        while deadline.open():
            executor.spin_once(timeout_sec=0.05)
            if predicate():
                return
        raise deadline.expired(what)

    try:
        spin(client.service_is_ready, "the service")
        for key_id, number in calls:
            request = GetRoute.Request(key_id=key_id, start_intersection=number)
            client.call_async(request).add_done_callback(
                lambda f: answers.append((f.result().message, f.result().top_layer_paths))
            )
        spin(lambda: until(answers), "the answers")
    finally:
        executor.shutdown()
        client_node.destroy_node()
    return answers


def test_a_callers_call_is_not_queued_behind_another_callers_flood(ros_context) -> None:
    server, _ = served(ros_context, max_queued=1_000)
    try:
        flood = [("flooder", n) for n in range(200)]
        answers = call_all(ros_context, server, [*flood, ("fleet", 0)], lambda a: len(a) == 201)
    finally:
        server.destroy_node()
    assert sorted(answers) == sorted([*flood, ("fleet", 0)])  # every call answered, once
    assert [n for key, n in answers if key == "flooder"] == list(range(200))  # in order
    # first come, first served would answer it last (201st); in turn, within the first rounds
    assert answers.index(("fleet", 0)) < 50, answers.index(("fleet", 0))


def test_calls_beyond_a_callers_queue_bound_are_dropped_and_counted(ros_context) -> None:
    server, counters = served(ros_context, max_queued=3)
    dropped = lambda: counters.counts["dropped_queue_full_fair_get_route"]  # noqa: E731
    try:
        calls = [("flooder", n) for n in range(40)] + [("fleet", 0)]
        answers = call_all(ros_context, server, calls, lambda a: len(a) + dropped() == 41)
    finally:
        server.destroy_node()
    assert dropped() > 0 and len(answers) + dropped() == 41  # none lost uncounted
    assert ("fleet", 0) in answers  # another caller's bound is its own


def test_a_handler_that_raises_leaves_the_service_serving(ros_context) -> None:
    def fragile(request, response, client):
        if request.start_intersection == 1:
            raise ValueError("boom")
        response.top_layer_paths = request.start_intersection
        response.message = client
        return response

    server, counters = served(ros_context, max_queued=100, handler=fragile)
    try:
        answers = call_all(
            ros_context,
            server,
            [("a", 0), ("a", 1), ("a", 2)],
            lambda a: len(a) == 2 and counters.counts["errors_fair_get_route"] == 1,
        )
    finally:
        server.destroy_node()
    assert answers == [("a", 0), ("a", 2)]
