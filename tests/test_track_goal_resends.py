"""The fleet's TrackRoute goals are not lost silently (docs/robustness.md): a goal without a
response within `track_goal_timeout_s` (dropped under a flood of other goals, or the router
restarting) is signed and sent again after the route retries' backoff; the first send accepted
is tracked and a later acceptance cancelled; once the retries are spent the trip drives
untracked, counted. The fleet node runs in process against a stand-in action client; its wall clock is the
test's, so the backoff is stepped, never slept."""

from __future__ import annotations

import pytest
from conftest import in_process_fleet
from fuzz_strategies import SCENARIO
from rclpy.task import Future

pytestmark = pytest.mark.ros

SEGMENT = 0
START, GOAL = int(SCENARIO.network.segment_from[SEGMENT]), int(SCENARIO.network.segment_to[SEGMENT])


class Handle:
    """A goal handle as rclpy's ActionClient answers it."""

    def __init__(self, accepted: bool) -> None:
        self.accepted, self.cancelled = accepted, False

    def get_result_async(self) -> Future:
        return Future()

    def cancel_goal_async(self) -> Future:
        self.cancelled = True
        return Future()


class StandInTrackServer:
    """The fleet's /ccav/track_route client: the test answers each goal (or not)."""

    def __init__(self) -> None:
        self.sent: list[tuple[int, Future]] = []  # (the goal's sequence when sent, response)

    def server_is_ready(self) -> bool:
        return True

    def send_goal_async(self, goal, feedback_callback=None) -> Future:
        self.sent.append((goal.sequence, Future()))
        return self.sent[-1][1]

    def answer(self, send: int, accepted: bool = True) -> Handle:
        handle = Handle(accepted)
        self.sent[send][1].set_result(handle)
        return handle


@pytest.fixture
def tracking(ros_context):
    """A fleet's TrackClient with a stand-in server and a settable clock."""
    node = in_process_fleet(
        ros_context,
        max_route_retries=2,
        route_retry_s=1.0,
        route_retry_max_s=2.0,
        track_goal_timeout_s=5.0,
    )
    node.now_s = 1000.0
    client = node.track_client
    client.wall_s = lambda: node.now_s
    client.client = StandInTrackServer()
    try:
        yield node, client
    finally:
        node.destroy_node()


def step(node, client, seconds: float) -> None:
    node.now_s += seconds
    client.resend_unanswered()


def test_an_unanswered_goal_is_sent_again_and_a_late_answer_is_cancelled(tracking) -> None:
    node, client = tracking
    server, counts = client.client, node._diagnostics.counts
    client.track("av_0", 7, "two_layer", START, GOAL, [SEGMENT])
    step(node, client, 4.9)
    assert len(server.sent) == 1  # within the timeout: waiting
    step(node, client, 0.2)  # timed out: due again after the backoff's first delay (1 s)
    step(node, client, 0.9)
    assert len(server.sent) == 1
    step(node, client, 0.2)
    assert len(server.sent) == 2 and counts["track_goals_resent"] == 1
    driven = server.answer(1)
    late = server.answer(0)  # the first send's response, after the second's
    assert late.cancelled and not driven.cancelled
    assert client._tracked["av_0"] is driven
    step(node, client, 60.0)
    assert len(server.sent) == 2 and "track_goals_unanswered" not in counts


def test_a_slow_first_send_accepted_after_its_refused_resend_is_tracked(tracking) -> None:
    """Only slow, not lost: the router tracks the first send and so refuses the resend (this
    av_id and trip_id are already tracked); the first send's late acceptance is the track."""
    node, client = tracking
    server = client.client
    client.track("av_0", 7, "two_layer", START, GOAL, [SEGMENT])
    step(node, client, 5.1)
    step(node, client, 1.0)
    assert len(server.sent) == 2
    server.answer(1, accepted=False)
    assert client._tracked["av_0"] is None  # still waiting for the first send
    first = server.answer(0)
    assert client._tracked["av_0"] is first and not first.cancelled
    step(node, client, 60.0)
    assert len(server.sent) == 2


def test_a_goal_every_send_of_which_is_refused_drives_untracked(tracking) -> None:
    node, client = tracking
    server = client.client
    client.track("av_0", 7, "two_layer", START, GOAL, [SEGMENT])
    step(node, client, 5.1)
    step(node, client, 1.0)
    server.answer(0, accepted=False)
    assert "av_0" in client._tracked  # the resend may still be accepted
    server.answer(1, accepted=False)
    assert "av_0" not in client._tracked


def test_a_goal_never_answered_drives_untracked_once_its_retries_are_spent(tracking) -> None:
    node, client = tracking
    server, counts = client.client, node._diagnostics.counts
    client.track("av_0", 7, "two_layer", START, GOAL, [SEGMENT])
    for _ in range(30):
        step(node, client, 1.0)
    assert len(server.sent) == 3 and counts["track_goals_resent"] == 2  # max_route_retries
    assert counts["track_goals_unanswered"] == 1 and "av_0" not in client._tracked
    late = server.answer(2)
    assert late.cancelled  # given up on: a late acceptance is cancelled, never driven
    assert "av_0" not in client._tracked
