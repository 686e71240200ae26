"""`ccav eval`'s tracking report: per algorithm, the tracked trips, their re-routes by reason, P_c
as driven against on their first routes, and the trips the re-routes saved or lost."""

import math

import pytest

from ccav_bringup.evaluate import format_tracking, tracking_summaries
from ccav_msgs.msg import TripResult

INFEASIBLE, FASTER = 1, 2  # TrackRoute.Feedback.REASON_*


def trip(algorithm, reasons, covered, first, found=True, tracked=True):
    return TripResult(
        algorithm=algorithm,
        route_found=found,
        tracked=tracked,
        reroutes=len(reasons),
        reroute_reasons=list(reasons),
        covered_fraction=covered,
        success=found and covered == 1.0,
        first_route_covered_fraction=first,
    )


def test_tracked_trips_reroutes_by_reason_and_trips_saved_or_lost() -> None:
    trips = [
        trip("two_layer", [INFEASIBLE, FASTER], 1.0, 0.8),  # saved
        trip("two_layer", [INFEASIBLE], 0.9, 0.6),
        trip("two_layer", [FASTER], 0.9, 1.0),  # lost
        trip("two_layer", [], 0.5, 0.5),  # tracked, not re-routed: not in the P_c statistics
        trip("two_layer", [INFEASIBLE] * 3, 0.0, math.nan, found=False),  # no route: ignored
        trip("shortest_time", [], 0.7, 0.7, tracked=False),  # not tracked: no summary
        trip("greedy_cc", [], 1.0, 1.0),
    ]
    greedy_cc, two_layer = tracking_summaries(trips)
    assert (two_layer.algorithm, two_layer.tracked_trips, two_layer.rerouted_trips) == (
        "two_layer",
        4,
        3,
    )
    assert two_layer.reroutes_by_reason == {"faster": 2, "infeasible": 2}
    assert two_layer.reroutes == 4
    assert two_layer.covered_fraction == pytest.approx((2.8 / 3, 0.9))
    assert two_layer.first_route_covered_fraction == pytest.approx((2.4 / 3, 0.8))
    assert two_layer.coverage_saved == pytest.approx(0.4 / 3)
    assert (two_layer.saved_trips, two_layer.lost_trips) == (1, 1)
    assert "4 tracked trips, 4 re-routes (2 faster, 2 infeasible) in 3 trips" in format_tracking(
        two_layer
    )
    assert "trips saved 1, lost 1" in format_tracking(two_layer)
    assert (greedy_cc.tracked_trips, greedy_cc.reroutes, greedy_cc.saved_trips) == (1, 0, 0)
    assert math.isnan(greedy_cc.coverage_saved)
    assert format_tracking(greedy_cc) == "greedy_cc: 1 tracked trips, 0 re-routes (none) in 0 trips"


def test_action_record_counts_reroutes_by_algorithm_from_feedback_and_goal_events() -> None:
    """`ccav eval`'s re-routes from the recorded action: feedback with route_revision > 0,
    attributed to the algorithm of the goal's send_goal event ("?" without one)."""
    from ccav_bringup.evaluate import ActionRecord, format_action_record
    from ccav_bringup.view_scene import FEEDBACK_TOPIC, SEND_GOAL_EVENT_TOPIC
    from ccav_msgs.action import TrackRoute

    record = ActionRecord()
    event = TrackRoute.Impl.SendGoalService.Event()
    request = TrackRoute.Impl.SendGoalService.Request()
    request.goal_id.uuid = [1] * 16
    request.goal.algorithm = "greedy_cc"
    event.request = [request]
    assert record.wants(SEND_GOAL_EVENT_TOPIC)
    record.take(SEND_GOAL_EVENT_TOPIC, event)
    for goal, revision, reason in ((1, 0, 0), (1, 1, 1), (1, 2, 2), (2, 0, 0), (2, 1, 1)):
        feedback = TrackRoute.Impl.FeedbackMessage()
        feedback.goal_id.uuid = [goal] * 16
        feedback.feedback.route_revision, feedback.feedback.reason = revision, reason
        record.take(FEEDBACK_TOPIC, feedback)
    assert not record.wants("/ccav/av_states")
    assert record.by_algorithm() == {
        "?": {"infeasible": 1},
        "greedy_cc": {"faster": 1, "infeasible": 1},
    }
    assert "greedy_cc 2 (1 faster, 1 infeasible)" in format_action_record(record)
