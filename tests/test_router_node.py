"""The router node over ROS: routes equal the core's, and every bad request gets its status."""

from __future__ import annotations

import json
import math
import os
import subprocess

import pytest
from conftest import SMALL_SCENARIO, ccav, spin_until

from ccav_bringup.launcher import NodeSpec, find_executable
from ccav_core.cells.model_cells import cells_from_model
from ccav_core.model.scenario import load_scenario
from ccav_core.routing.facade import build_snapshot, route
from ccav_msgs.msg import GammaCellMap
from ccav_msgs.srv import GetRoute
from ccav_ros.conversions import cell_map_to_msg, gamma_topic
from ccav_ros.qos import MAP_QOS
from ccav_ros.service_calls import call_with_retries

pytestmark = pytest.mark.ros
R = GetRoute.Response


def call(node, client, **fields) -> GetRoute.Response:
    request = GetRoute.Request(
        start_intersection=fields.pop("start", 0),
        goal_intersection=fields.pop("goal", 1),
        gamma_mbps=fields.pop("gamma", 55.0),
        **fields,
    )
    response = call_with_retries(node, client, request, attempt_timeout_s=10.0)
    assert response is not None, "no route response in 3 attempts of 10 s"
    return response


@pytest.fixture
def router(ros_probe, tmp_path):
    spec = NodeSpec(
        "ccav_router", "router_node", "", "router", parameters={"scenario": str(SMALL_SCENARIO)}
    )
    process = subprocess.Popen(
        [find_executable(spec.package, spec.executable), *spec.ros_args()],
        env=dict(os.environ),
        stdout=open(tmp_path / "router.log", "w"),
        stderr=subprocess.STDOUT,
    )
    try:
        client = ros_probe.create_client(GetRoute, "/ccav/get_route")
        assert spin_until(ros_probe, client.service_is_ready, what="the router service")
    except BaseException:  # no router left running on the domain for the next tests
        process.kill()
        process.wait()
        raise
    yield client
    process.terminate()
    assert process.wait(timeout=30) == 0, (tmp_path / "router.log").read_text()


def publish_model_maps(ros_probe):
    """The small scenario's model cell maps of every gamma level, published to the router:
    (scenario, maps, the core's snapshot of them, the publishers, to keep)."""
    scenario = load_scenario(str(SMALL_SCENARIO))
    radio = scenario.radio_model()
    maps = [
        cells_from_model(
            scenario.network,
            radio,
            scenario.bs_xy_m,
            scenario.esm_speeds_mps,
            g,
            scenario.epsilon,
            scenario.bin_length_m,
            revision=1,
        )
        for g in scenario.gamma_levels_mbps
    ]
    publishers = [
        ros_probe.create_publisher(GammaCellMap, f"/ccav/{gamma_topic(m.gamma_mbps)}", MAP_QOS)
        for m in maps
    ]
    for publisher, cell_map in zip(publishers, maps):
        publisher.publish(
            cell_map_to_msg(
                cell_map, ros_probe.get_clock().now().to_msg(), scenario.bin_length_m, 0
            )
        )
    snapshot = build_snapshot(scenario.network, scenario.esm_speeds_mps, maps)
    return scenario, maps, snapshot, publishers


def test_router_answers_bad_requests_with_status_codes_and_routes_like_the_core(
    ros_probe, router
) -> None:
    client = router
    assert call(ros_probe, client).status == R.STATUS_NO_CELL_MAP  # before any cell map
    scenario, maps, snapshot, _publishers = publish_model_maps(ros_probe)
    covered = sorted(set().union(*(c.intersections for c in maps[1].cells)))
    start, goal = covered[0], covered[-1]
    expected = route(snapshot, start, goal, 55.0)
    assert expected.status.name == "OK"
    response = spin_until(
        ros_probe,
        lambda: (r := call(ros_probe, client, start=start, goal=goal)).status == R.STATUS_OK and r,
        what="a route once the maps arrived",
    )
    assert response.trip_duration_s == pytest.approx(expected.trip_duration_s)
    assert list(response.segment_ids) == list(expected.segment_ids)
    assert response.covered_fraction == pytest.approx(1.0) and response.gamma_used_mbps == 55.0
    assert (
        response.path.header.frame_id == "map"
        and len(response.path.poses) >= len(response.segment_ids) + 1
    )
    assert response.planning_time_s > 0 and response.algorithm == "two_layer"

    same = call(ros_probe, client, start=start, goal=start)
    assert (
        same.status == R.STATUS_OK
        and list(same.intersection_ids) == [start]
        and same.trip_duration_s == 0.0
    )
    assert call(ros_probe, client, start=10**6).status == R.STATUS_UNKNOWN_START
    assert call(ros_probe, client, goal=-7).status == R.STATUS_UNKNOWN_GOAL
    for gamma in (math.nan, -1.0, 0.0, math.inf):
        assert call(ros_probe, client, gamma=gamma).status == R.STATUS_INVALID_GAMMA
    assert call(ros_probe, client, gamma=500.0).status == R.STATUS_GAMMA_UNAVAILABLE
    unknown = call(ros_probe, client, algorithm="teleport")
    assert unknown.status == R.STATUS_UNKNOWN_ALGORITHM and "teleport" in unknown.message
    far = GetRoute.Request.NONE
    off = call(ros_probe, client, start=far, start_position=_point(1e6, 1e6))
    assert off.status == R.STATUS_OFF_NETWORK and off.message
    xy = scenario.network.intersection_xy_m[start]
    snapped = call(
        ros_probe, client, start=far, start_position=_point(xy[0] + 3.0, xy[1] - 2.0), goal=goal
    )
    assert snapped.status == R.STATUS_OK and snapped.intersection_ids[0] == start
    relaxed = call(ros_probe, client, start=start, goal=goal, gamma=45.0)  # served by the 55 map
    assert relaxed.status == R.STATUS_OK and relaxed.gamma_used_mbps == 55.0
    for algorithm in ("shortest_time", "greedy", "greedy_cc", "two_layer_paper"):
        answer = call(ros_probe, client, start=start, goal=goal, algorithm=algorithm, seed=3)
        assert answer.status in (R.STATUS_OK, R.STATUS_NO_ROUTE) and answer.algorithm == algorithm
    assert call(ros_probe, client, start=start, goal=goal).status == R.STATUS_OK  # still serving
    live = ccav("route", str(start), str(goal), "--live", "--json", timeout_s=120)
    assert live.returncode == 0, live.stderr
    answer = json.loads(live.stdout)  # `ccav route --live`: what `ros2 service call` would do
    assert answer["status"] == "OK" and answer["segments"] == list(expected.segment_ids)


def _point(x: float, y: float):
    from geometry_msgs.msg import Point

    return Point(x=x, y=y)


def test_router_answers_best_effort_and_pareto_fronts(ros_probe, router) -> None:
    """GetRoute with best_effort where no fully covered route exists: STATUS_BEST_EFFORT and
    its uncovered stretches, as the core's; a Pareto front on request; k = 10^6 refused;
    GetRoutes carries both (columns, fronts with offsets); `ccav route --live --best-effort`."""
    from ccav_msgs.srv import GetRoutes
    from ccav_ros.route_batch import columns_of_response, request_columns, view

    scenario, maps, snapshot, _publishers = publish_model_maps(ros_probe)
    n = scenario.network.n_intersections
    pairs = [(s, g) for s in range(n) for g in range(n) if s != g]
    start, goal = next(p for p in pairs if route(snapshot, *p, 70.0).status.name == "NO_ROUTE")
    expected = route(snapshot, start, goal, 70.0, best_effort=True, pareto_routes=4)
    assert expected.status.name == "BEST_EFFORT" and expected.uncovered_stretches
    response = spin_until(
        ros_probe,
        lambda: (
            (r := call(ros_probe, router, start=start, goal=goal, gamma=70.0, best_effort=True))
            .status == R.STATUS_BEST_EFFORT and r
        ),
        what="a best-effort route once the maps arrived",
    )  # fmt: skip
    assert list(response.segment_ids) == list(expected.segment_ids) and response.path.poses
    assert response.uncovered_s == pytest.approx(expected.uncovered_s) and expected.uncovered_s > 0
    assert [(s.segment_id, s.start_m, s.end_m) for s in response.uncovered_stretches] == [
        (s.segment_id, s.start_m, s.end_m) for s in expected.uncovered_stretches
    ]
    assert "best effort" in response.message and len(response.pareto_front.status) == 0
    plain = call(ros_probe, router, start=start, goal=goal, gamma=70.0)
    assert plain.status == R.STATUS_NO_ROUTE and not plain.uncovered_stretches
    front = call(
        ros_probe, router, start=start, goal=goal, gamma=70.0, best_effort=True, pareto_routes=4
    )
    routes = columns_of_response(front.pareto_front).results()
    assert [r.segment_ids for r in routes] == [r.segment_ids for r in expected.pareto_front]
    assert routes[-1].segment_ids == expected.segment_ids and len(view(front.pareto_front.path_x))
    refused = call(ros_probe, router, start=start, goal=goal, gamma=70.0, pareto_routes=10**6)
    assert refused.status == R.STATUS_INVALID_PARETO_ROUTES and "pareto_routes" in refused.message

    batch = ros_probe.create_client(GetRoutes, "/ccav/get_routes")
    assert spin_until(ros_probe, batch.service_is_ready, what="the batch service")
    requests = request_columns(
        [start, start, start], [goal, goal, goal], [70.0] * 3,
        best_effort=[True, False, True], pareto_routes=[0, 0, 3],
    )  # fmt: skip
    answer = call_with_retries(
        ros_probe, batch, GetRoutes.Request(requests=requests), attempt_timeout_s=10.0
    )
    assert answer is not None and answer.status == GetRoutes.Response.STATUS_OK, answer
    results = columns_of_response(answer.responses).results()
    assert [r.status.name for r in results] == ["BEST_EFFORT", "NO_ROUTE", "BEST_EFFORT"]
    assert results[0].uncovered_stretches == expected.uncovered_stretches
    three = route(snapshot, start, goal, 70.0, best_effort=True, pareto_routes=3).pareto_front
    assert list(answer.pareto_fronts_offsets) == [0, 0, 0, len(three)]
    fronts = columns_of_response(answer.pareto_fronts).results()
    assert fronts[-1].segment_ids == expected.segment_ids

    live = ccav(
        "route", str(start), str(goal), "--gamma", "70", "--best-effort", "--live", "--json",
        timeout_s=120,
    )  # fmt: skip
    assert live.returncode == 0, live.stderr
    document = json.loads(live.stdout)
    assert document["status"] == "BEST_EFFORT" and document["segments"] == list(
        expected.segment_ids
    )
    assert len(document["uncovered_stretches"]) == len(expected.uncovered_stretches)
