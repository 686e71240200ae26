"""The real node graph, briefly, on the small scenario: the recorded bag replays into trips."""

from __future__ import annotations

import re
from collections import Counter

import pytest
from conftest import SMALL_SCENARIO, ccav
from rosbags.highlevel import AnyReader
from rosbags.typesys import Stores, get_typestore

from ccav_bringup.bag import bag_info
from ccav_bringup.evaluate import evaluate
from ccav_core.model.scenario import load_scenario
from ccav_core.routing.registry import ALGORITHMS as REGISTRY
from ccav_core.routing.registry import PAPER_COMPARISON as ALGORITHMS

pytestmark = pytest.mark.ros
TRIPS = 3


def test_demo_graph_records_a_bag_that_replays_into_trips(ros_domain, tmp_path) -> None:
    bag = tmp_path / "demo.mcap"
    result = ccav(
        "demo",
        "--scenario",
        str(SMALL_SCENARIO),
        "--trips",
        str(TRIPS),
        "--bag",
        str(bag),
        "--output",
        str(tmp_path / "figures"),
        timeout_s=600,
    )
    assert result.returncode == 0, result.stderr[-3000:]
    # the trips began once the rate map had judged the whole survey, not after a timeout
    assert "did not settle in time" not in result.stderr and "cells converged" in result.stderr
    # progress, not silence: the trips say where they stand (plain lines, not a terminal here),
    # and of the nodes' info lines only the fleet's milestones are shown
    assert re.search(r"^\[ccav\] trips +\d+% \d+/\d+ trips", result.stderr, re.M)
    assert set(re.findall(r"\[INFO\] \[[0-9.]+\] \[([\w.]+)\]", result.stderr)) == {"ccav.fleet"}
    info = bag_info(bag)
    counts = {t.topic: t.message_count for t in info.topics}
    assert info.complete
    assert counts["/ccav/trip_results"] == TRIPS * len(ALGORITHMS)
    assert counts["/ccav/get_routes/_service_event"] >= 2  # the fleet plans in batches
    assert counts["/ccav/av_states"] > 0 and counts["/ccav/rate_report_batches"] > 0
    assert counts["/ccav/cell_maps/gamma_55"] >= 1 and counts["/ccav/esm"] >= 1

    read: list = []  # the evaluation's progress: MB of the recording read, to the end
    first = evaluate(bag, tmp_path / "eval_1", read.append)
    assert read and {s.phase for s in read} == {"evaluation"} and read[-1].finished
    assert read[-1].total == round(bag.stat().st_size / 1e6, 1)
    second = evaluate(bag, tmp_path / "eval_2")
    assert first.summaries == second.summaries  # replaying the same bag gives the same numbers
    assert {s.algorithm for s in first.summaries} == set(ALGORITHMS)
    assert all(s.trips == TRIPS for s in first.summaries)
    assert {p.name for p in first.figures} >= {"cdf_time.png", "cdf_coverage.png"}
    assert "Two Layer" in result.stdout  # the demo printed the summary table
    with AnyReader([bag], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        trips = [
            reader.deserialize(raw, c.msgtype)
            for c, _t, raw in reader.messages()
            if c.topic == "/ccav/trip_results"
        ]
        states = [
            reader.deserialize(raw, c.msgtype)
            for c, _t, raw in reader.messages()
            if c.topic == "/ccav/track_progress"
        ]
    for trip in trips:
        if trip.route_found:
            assert trip.trip_duration_s > 0 and len(trip.segment_ids) > 0
            assert 0.0 <= trip.covered_fraction <= 1.0
    # The fleet tracked its CC trips over /ccav/track_route: each ended with a progress AvState at
    # the end of its route's last RS (what the router takes as arrival); untracked trips had none.
    # Progress goes under the AV's keyring identity (the key that signs it), trip results under
    # the simulated AV's name: a trip is matched by its id and last RS.
    length_m = load_scenario(str(SMALL_SCENARIO)).network.segment_length_m
    arrived = [s for s in states if s.segment_id >= 0 and s.offset_m == length_m[s.segment_id]]
    found = [t for t in trips if t.route_found]
    assert any(t.algorithm == "two_layer" for t in found)
    assert Counter((s.trip_id, s.segment_id) for s in arrived) == Counter(
        (t.trip_id, t.segment_ids[-1]) for t in found if REGISTRY[t.algorithm].is_cc
    )
    assert all(s.av_id == s.key_id for s in arrived)  # security on: signed by the AV itself
    assert "re-routes" in result.stdout
