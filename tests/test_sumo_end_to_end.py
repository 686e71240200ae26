"""`ccav demo --sim sumo` on the small grid: SUMO drives every routed AV, and the recording shows it.

Asserted from the bag alone: every route the router answered was driven by SUMO unchanged (none
rejected), the trips' reports sit at the AVs' SUMO positions (lanes beside the road's centre line,
where the kinematic fleet would put them on it), each result's duration and P_c follow from the
AV states SUMO produced, and `ccav eval` of the bag prints the table the live run printed.
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections import defaultdict

import numpy as np
import pytest
from conftest import SMALL_SCENARIO
from rclpy.serialization import deserialize_message

from ccav_bringup.bag import iter_raw_messages
from ccav_core.model.scenario import load_scenario_text
from ccav_core.routing.registry import PAPER_COMPARISON as ALGORITHMS
from ccav_core.sim.trip import best_coverage_probability
from ccav_ros.interfaces import interface_class
from ccav_ros.route_batch import columns_of_response

pytestmark = [pytest.mark.ros, pytest.mark.slow]
TRIPS = 2
STEP_S = 1.0  # the fleet's step_s (ccav.params.yaml), SUMO's step length


def _stamp_s(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def _table(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith("|")]


def test_sumo_demo_drives_every_route_and_results_follow_the_sumo_trajectories(
    ros_domain, tmp_path
) -> None:
    bag = tmp_path / "sumo.mcap"
    environment = dict(os.environ)
    command = [sys.executable, "-m", "ccav_bringup.cli"]
    demo = subprocess.run(
        [
            *command,
            "demo",
            "--sim",
            "sumo",
            "--scenario",
            str(SMALL_SCENARIO),
            "--trips",
            str(TRIPS),
            "--bag",
            str(bag),
            "--output",
            str(tmp_path / "live"),
        ],
        env=environment,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert demo.returncode == 0, demo.stderr[-3000:]
    assert "SUMO network" in demo.stderr and "route rejected" not in demo.stderr

    messages = defaultdict(list)
    for topic, type_name, data, _log, _publish in iter_raw_messages(bag):
        messages[topic].append(deserialize_message(data, interface_class(type_name)))
    scenario = load_scenario_text(messages["/ccav/scenario"][-1].data)
    results = messages["/ccav/trip_results"]
    assert len(results) == TRIPS * len(ALGORITHMS)

    # every route the router gave was accepted by SUMO and driven as given
    requests, responses = {}, {}  # the fleet plans in GetRoutes batches (answers in order)
    for event in messages["/ccav/get_routes/_service_event"]:
        key = (bytes(event.info.client_gid), event.info.sequence_number)
        for batch in event.request:
            requests[key] = batch.requests
        for batch in event.response:
            responses[key] = batch.responses
    answered = {
        (algorithm, seed): list(answer.segment_ids)
        for key, batch in responses.items()
        for algorithm, seed, answer in zip(
            requests[key].algorithm,
            requests[key].seed,
            columns_of_response(batch).results(),
        )
        if answer.status == 0  # STATUS_OK
    }
    routed = [r for r in results if r.route_found]
    assert routed and len(routed) == len({(r.algorithm, r.trip_id) for r in routed})
    assert {(r.algorithm, r.trip_id) for r in routed} == set(answered)
    for result in routed:
        assert list(result.segment_ids) == answered[(result.algorithm, result.trip_id)]

    # AV states: one per SUMO step of each AV, at SUMO's lane positions
    states = defaultdict(list)
    for state in messages["/ccav/av_states"]:
        states[(state.av_id, state.trip_id)].append(state)
    xy = np.array([(s.pose.position.x, s.pose.position.y) for s in messages["/ccav/av_states"]])
    to_centre_m = np.array(
        [min(abs(x - round(x / 250.0) * 250.0), abs(y - round(y / 100.0) * 100.0)) for x, y in xy]
    )
    assert (to_centre_m > 1.0).mean() > 0.9  # on SUMO's lanes, beside the centre lines

    # reports of the trips: at the AV states' positions and times (SUMO's samples)
    at = {
        (round(_stamp_s(s.header.stamp), 3), s.pose.position.x, s.pose.position.y)
        for s in messages["/ccav/av_states"]
    }
    first_trip_s = min(_stamp_s(s.header.stamp) for s in messages["/ccav/av_states"])
    trip_reports = [
        (round(stamp * 1e-9, 3), x, y)
        for batch in messages["/ccav/rate_report_batches"]
        if _stamp_s(batch.header.stamp) >= first_trip_s - 1e-6  # published in the trips phase
        for stamp, x, y in zip(batch.stamps_ns, batch.x_m, batch.y_m)
    ]
    assert trip_reports and all(report in at for report in trip_reports)

    # duration and P_c from the trajectory: the first sample stands for the insertion step too
    radio = scenario.radio_model()
    for result in routed:
        trajectory = sorted(
            states[(result.av_id, result.trip_id)], key=lambda s: _stamp_s(s.header.stamp)
        )
        t_s = np.array([_stamp_s(s.header.stamp) for s in trajectory])
        assert np.allclose(np.diff(t_s), STEP_S)
        arrival_s = _stamp_s(result.header.stamp)
        assert arrival_s == pytest.approx(t_s[-1] + STEP_S, abs=1e-6)
        assert result.trip_duration_s == pytest.approx(len(t_s) * STEP_S + STEP_S, abs=1e-6)
        weights = np.full(len(t_s), STEP_S)
        weights[0] += STEP_S
        positions = np.array([(s.pose.position.x, s.pose.position.y) for s in trajectory])
        speeds = np.array([s.speed_mps for s in trajectory])
        covered = (
            best_coverage_probability(radio, positions, speeds, result.gamma_mbps)
            >= 1.0 - scenario.epsilon
        )
        assert result.covered_fraction == pytest.approx(
            float(np.dot(covered, weights) / weights.sum()), abs=1e-9
        )

    # the bag replays into the table the live run printed
    replay = subprocess.run(
        [*command, "eval", str(bag), "--output", str(tmp_path / "replay")],
        env=environment,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert replay.returncode == 0, replay.stderr[-3000:]
    assert _table(replay.stdout) == _table(demo.stdout)
    assert sum("| Two Layer |" in line for line in _table(demo.stdout)) == 1
    assert "Traffic flows (Lemma 1, Lemma 2)" in demo.stdout  # the flows section, both runs
