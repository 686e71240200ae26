"""The measured run of tracked routes: on the packaged grid_shrink scenario a BS's transmit power
drops while the AVs drive, their reports erase part of its cell, and the router re-routes the
tracked trips whose remaining route left the cells. Observed live (re-route feedback, cell maps)
and from the recording (trip results, `ccav eval`)."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import yaml
from conftest import spin_until
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from ccav_bringup.evaluate import evaluate
from ccav_bringup.graph import default_params_file
from ccav_core.model.scenario import load_scenario
from ccav_core.routing.registry import ALGORITHMS
from ccav_msgs.action import TrackRoute
from ccav_msgs.msg import GammaCellMap
from ccav_ros.conversions import cell_map_from_msg

pytestmark = [pytest.mark.ros, pytest.mark.slow]
SCENARIO = load_scenario("grid_shrink")
NETWORK = SCENARIO.network
COVERED_TOLERANCE_M = 1e-6
EVERY_MESSAGE = QoSProfile(  # every map and feedback, not the last only
    depth=1000, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE
)


def inside_segments(cell_map) -> set[int]:
    """RSs wholly inside the union of a map's cells."""
    runs: dict[int, list[tuple[float, float]]] = {}
    for cell in cell_map.cells:
        for run in cell.segments:
            runs.setdefault(run.segment_id, []).append((run.start_m, run.end_m))
    inside = set()
    for segment, parts in runs.items():
        reached = 0.0
        for start, end in sorted(parts):
            if start > reached + COVERED_TOLERANCE_M:
                break
            reached = max(reached, end)
        if reached >= NETWORK.segment_length_m[segment] - COVERED_TOLERANCE_M:
            inside.add(segment)
    return inside


def legal_drive(trip) -> bool:
    """A driven route: consecutive RSs from the start to the goal with allowed moves only."""
    ids = list(trip.segment_ids)
    return (
        int(NETWORK.segment_from[ids[0]]) == trip.start_intersection
        and int(NETWORK.segment_to[ids[-1]]) == trip.goal_intersection
        and bool(np.all(NETWORK.segment_to[ids[:-1]] == NETWORK.segment_from[ids[1:]]))
        and NETWORK.forbidden_moves(ids) == 0
    )


def test_a_cell_shrinking_under_tracked_trips_reroutes_them_inside_the_known_cells(
    ros_probe, tmp_path
) -> None:
    maps: dict[int, set[int]] = {}  # cell map revision -> RSs inside its cells
    feedback: list = []
    ros_probe.create_subscription(
        GammaCellMap,
        "/ccav/cell_maps/gamma_55",
        lambda m: maps.setdefault(
            m.revision, inside_segments(cell_map_from_msg(m, NETWORK.segment_length_m))
        ),
        EVERY_MESSAGE,
    )
    ros_probe.create_subscription(
        TrackRoute.Impl.FeedbackMessage,
        "/ccav/track_route/_action/feedback",
        lambda m: feedback.append(m.feedback),
        EVERY_MESSAGE,
    )
    bag = tmp_path / "shrink.mcap"
    log = open(tmp_path / "demo.log", "w")
    params = yaml.safe_load(default_params_file().read_text())
    # the tracked algorithm and the fastest one: the greedy baselines' wandering trips (up to
    # 740 s of simulated driving) would make up most of the run
    params["/ccav/fleet"]["ros__parameters"]["algorithms"] = ["two_layer", "shortest_time"]
    params_file = tmp_path / "shrink.params.yaml"
    params_file.write_text(yaml.safe_dump(params))
    demo = subprocess.Popen(
        [sys.executable, "-m", "ccav_bringup.cli", "demo", "--scenario", "grid_shrink"]
        + ["--sim-rate", "10", "--trips", "20", "--bag", str(bag)]
        + ["--params-file", str(params_file), "--output", str(tmp_path / "figures")],
        stdout=log,
        stderr=subprocess.STDOUT,
    )
    try:
        spin_until(ros_probe, lambda: demo.poll() is not None, timeout_s=900, what="the demo")
    finally:
        if demo.poll() is None:
            demo.terminate()
            demo.wait(timeout=60)
    output = (tmp_path / "demo.log").read_text()
    assert demo.returncode == 0, output[-3000:]
    assert "radio event at t = 10 s of the trips: BS 1" in output

    # Every route sent lies inside the cells of a map the router had when it planned it: a
    # first route inside a map up to its feedback's revision, a re-route's continuation (after
    # the RS the AV is on) inside the map of its revision.
    reroutes = [f for f in feedback if f.reason == TrackRoute.Feedback.REASON_INFEASIBLE]
    assert reroutes, "no re-route was sent"
    for sent in feedback:
        if sent.reason == TrackRoute.Feedback.REASON_INITIAL:
            known = [
                inside for revision, inside in maps.items() if revision <= sent.cell_map_revision
            ]
            assert any(set(sent.segment_ids) <= inside for inside in known), sent
        else:
            assert set(sent.segment_ids[1:]) <= maps[sent.cell_map_revision], sent
        assert NETWORK.forbidden_moves(list(sent.segment_ids)) == 0

    evaluation = evaluate(bag, tmp_path / "eval")
    (two_layer,) = [s for s in evaluation.tracking if s.algorithm == "two_layer"]
    assert two_layer.reroutes_by_reason.get("infeasible", 0) >= 1
    assert f"{two_layer.tracked_trips} tracked trips" in output  # `ccav demo` printed it
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        trips = [
            reader.deserialize(raw, c.msgtype)
            for c, _t, raw in reader.messages()
            if c.topic == "/ccav/trip_results"
        ]
    driven = [t for t in trips if t.route_found]
    assert all(legal_drive(t) for t in driven)
    rerouted = [t for t in driven if t.reroutes]
    assert all(ALGORITHMS[t.algorithm].is_cc and t.tracked for t in rerouted)
    # a re-route never cost coverage against keeping the first route, in at least one trip
    assert any(t.covered_fraction >= t.first_route_covered_fraction for t in rerouted)
