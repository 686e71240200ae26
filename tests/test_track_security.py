"""A rogue participant cannot steer a tracked route: with security on, /ccav/track_route goals
must be signed by a keyring AV (others are rejected before acceptance; each AV's goals are
rate-limited), and /ccav/track_progress is taken only when signed with the key of its goal
(forged, replayed, unsigned progress is ignored and counted). With security off the same rogue
ends another AV's tracked route by reporting its arrival (the test could fail)."""

from __future__ import annotations

import secrets
import time

import pytest
from conftest import spin_until
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.action import ActionClient
from test_security_ros import MODES, SCENARIO, counters, now_stamp, start_node, stop_node

from ccav_core.cells.model_cells import cells_from_model
from ccav_core.routing.facade import RouteStatus, build_snapshot, route
from ccav_core.routing.tracking import TrackStatus
from ccav_core.trust import identities, key_files
from ccav_msgs.action import TrackRoute
from ccav_msgs.msg import AvState, GammaCellMap
from ccav_msgs.srv import GetRoute
from ccav_ros.conversions import cell_map_to_msg, gamma_topic
from ccav_ros.message_signing import mac_av_message, signed_map_bytes
from ccav_ros.qos import MAP_QOS, STREAM_QOS

pytestmark = pytest.mark.ros
VICTIM, OTHER = identities.av_ids(2)


def signed(message, key_id: str, key: bytes, sequence: int | None = None):
    """What an AV sends: key_id, a rising sequence and the HMAC of its key (ccav_ros.security)."""
    return mac_av_message(message, key_id, sequence or time.time_ns(), key)


def model_cells():
    return {
        g: cells_from_model(
            SCENARIO.network,
            SCENARIO.radio_model(),
            SCENARIO.bs_xy_m,
            SCENARIO.esm_speeds_mps,
            g,
            SCENARIO.epsilon,
            SCENARIO.bin_length_m,
            revision=1,
        )
        for g in SCENARIO.gamma_levels_mbps
    }


def tracked_pair(cells) -> tuple[int, int, tuple[int, ...]]:
    """A start and goal inside the cells with a CC route of at least two RSs."""
    snapshot = build_snapshot(SCENARIO.network, SCENARIO.esm_speeds_mps, list(cells.values()))
    covered = sorted(set().union(*(c.intersections for c in cells[55.0].cells)))
    for start in covered:
        for goal in reversed(covered):
            answer = route(snapshot, start, goal, 55.0)
            if answer.status is RouteStatus.OK and len(answer.segment_ids) >= 2:
                return start, goal, answer.segment_ids
    raise AssertionError("no CC route of two RSs in the small scenario")


@pytest.mark.parametrize("security", MODES)
def test_forged_replayed_or_unsigned_progress_cannot_end_another_avs_track(
    ros_probe, tmp_path, security
) -> None:
    process, keys = start_node(
        tmp_path, "ccav_router", "router_node", "router", security, anonymous_clients=True
    )
    try:
        keyring = key_files.load_keyring(keys / key_files.KEYRING_FILE)
        diagnostics = []
        ros_probe.create_subscription(
            DiagnosticArray, "/diagnostics", lambda m: diagnostics.extend(m.status), 10
        )
        cells = model_cells()
        ratemap_key = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap"))
        stamp = ros_probe.get_clock().now().to_msg()
        for g, cell_map in cells.items():
            topic = f"/ccav/{gamma_topic(g)}"
            ros_probe.create_publisher(GammaCellMap, topic, MAP_QOS).publish(
                signed_map_bytes(
                    cell_map_to_msg(cell_map, stamp, SCENARIO.bin_length_m, 0),
                    topic,
                    "ratemap",
                    ratemap_key,
                )
            )
        start, goal, segments = tracked_pair(cells)
        router = ros_probe.create_client(GetRoute, "/ccav/get_route")
        assert spin_until(ros_probe, router.service_is_ready, what="the router service")

        def routes_on_the_maps() -> bool:  # every gamma's map has reached the router
            ask = GetRoute.Request(start_intersection=start, goal_intersection=goal)
            answers = []
            for gamma in SCENARIO.gamma_levels_mbps:
                ask.gamma_mbps = gamma
                future = router.call_async(ask)
                answers.append(spin_until(ros_probe, lambda f=future: f.done() and f.result()))
            return all(  # each on its own gamma's map (a higher one would also answer)
                (a.cell_map_revision, a.gamma_used_mbps) == (1, g)
                for a, g in zip(answers, SCENARIO.gamma_levels_mbps, strict=True)
            )

        spin_until(ros_probe, routes_on_the_maps, what="the router's cell maps")
        client = ActionClient(ros_probe, TrackRoute, "/ccav/track_route")
        assert spin_until(ros_probe, client.server_is_ready, what="the track_route server")

        def send(goal_message: TrackRoute.Goal):
            feedback = []
            future = client.send_goal_async(
                goal_message, feedback_callback=lambda m: feedback.append(m.feedback)
            )
            handle = spin_until(ros_probe, lambda: future.done() and future.result())
            return handle.get_result_async(), feedback

        def result_of(future) -> TrackRoute.Result:
            return spin_until(ros_probe, lambda: future.done() and future.result()).result

        def track_goal(trip_id: int) -> TrackRoute.Goal:
            return TrackRoute.Goal(
                start_intersection=start,
                goal_intersection=goal,
                gamma_mbps=55.0,
                av_id=VICTIM,
                trip_id=trip_id,
                segment_ids=list(segments),
            )

        if security == "on":  # goals unsigned or signed with a key not in the keyring are
            for forged in (  # rejected before acceptance (no goal handle, no result)
                track_goal(1),
                signed(track_goal(1), VICTIM, secrets.token_bytes(32)),
            ):
                future = client.send_goal_async(forged)
                assert not spin_until(ros_probe, lambda f=future: f.done() and f.result()).accepted
            insider = signed(track_goal(2), OTHER, keyring.avs[OTHER])  # claims the victim's id
            refused = result_of(send(insider)[0])
            assert refused.status == TrackStatus.UNAUTHENTICATED and refused.message
        goal_message = track_goal(2)
        if security == "on":
            signed(goal_message, VICTIM, keyring.avs[VICTIM])
        result_future, feedback = send(goal_message)
        spin_until(ros_probe, lambda: feedback, what="the first route")
        assert feedback[0].reason == TrackRoute.Feedback.REASON_INITIAL

        progress = ros_probe.create_publisher(AvState, "/ccav/track_progress", STREAM_QOS)
        spin_until(  # volatile: a message published before the router's reader matched is lost
            ros_probe, progress.get_subscription_count, what="the router's progress reader"
        )

        def state(segment: int, offset_m: float) -> AvState:
            message = AvState(av_id=VICTIM, trip_id=2, segment_id=segment, offset_m=offset_m)
            message.header.stamp = now_stamp()
            return message

        last = segments[-1]
        arrival_m = float(SCENARIO.network.segment_length_m[last])
        if security == "off":  # the attack works: a rogue's arrival ends the victim's track
            progress.publish(state(last, arrival_m))
            result = result_of(result_future)
            assert result.status == TrackStatus.ARRIVED
            return
        genuine = signed(state(segments[0], 1.0), VICTIM, keyring.avs[VICTIM])
        progress.publish(genuine)
        attacks = {
            "unsigned": state(last, arrival_m),
            "wrong_key": signed(state(last, arrival_m), OTHER, keyring.avs[OTHER]),
            "bad_mac": signed(state(last, arrival_m), VICTIM, secrets.token_bytes(32)),
            "replayed": genuine,  # the same message again
        }
        for reason, forged in attacks.items():
            progress.publish(forged)
            spin_until(
                ros_probe,
                lambda reason=reason: (
                    counters(diagnostics, "/ccav/router").get(f"rejected_progress_{reason}") == "1"
                ),
                what=f"the {reason} progress counted",
            )
        assert not result_future.done()  # the track goes on
        assert counters(diagnostics, "/ccav/router").get("rejected_track_goal_unsigned") == "1"
        assert counters(diagnostics, "/ccav/router").get("rejected_track_goal_bad_mac") == "1"
        assert counters(diagnostics, "/ccav/router").get("rejected_track_goal_other_av") == "1"
        progress.publish(signed(state(last, arrival_m), VICTIM, keyring.avs[VICTIM]))
        result = result_of(result_future)
        assert result.status == TrackStatus.ARRIVED and result.reroutes == 0
    finally:
        stop_node(process, tmp_path, "router")


def test_an_avs_goals_beyond_its_bucket_are_rejected(ros_probe, tmp_path) -> None:
    """track_goal_burst 2 and a slow refill: of one AV's three signed goals sent at once the
    third is rejected (rejected_track_goal_rate_limited) while another AV's goal is accepted."""
    process, keys = start_node(
        tmp_path,
        "ccav_router",
        "router_node",
        "router",
        "on",
        track_goal_burst=2.0,
        track_goal_rate=0.001,
    )
    try:
        keyring = key_files.load_keyring(keys / key_files.KEYRING_FILE)
        diagnostics = []
        ros_probe.create_subscription(
            DiagnosticArray, "/diagnostics", lambda m: diagnostics.extend(m.status), 10
        )
        client = ActionClient(ros_probe, TrackRoute, "/ccav/track_route")
        assert spin_until(ros_probe, client.server_is_ready, what="the track_route server")

        def accepted(av_id: str, trip_id: int) -> bool:
            goal = TrackRoute.Goal(start_intersection=0, goal_intersection=1, av_id=av_id)
            goal.trip_id = trip_id
            future = client.send_goal_async(signed(goal, av_id, keyring.avs[av_id]))
            return spin_until(ros_probe, lambda: future.done() and future.result()).accepted

        assert [accepted(VICTIM, trip) for trip in (1, 2, 3)] == [True, True, False]
        assert accepted(OTHER, 1)
        spin_until(
            ros_probe,
            lambda: (
                counters(diagnostics, "/ccav/router").get("rejected_track_goal_rate_limited") == "1"
            ),
            what="the rate-limited goal counted",
        )
    finally:
        stop_node(process, tmp_path, "router")
