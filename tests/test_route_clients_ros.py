"""Route clients over ROS (docs/security.md): a secure router answers only route requests a
keyring client signed (anonymous ones where anonymous_clients allows), refuses forged and
replayed ones whatever that says, and bounds each client's routing by its budget."""

from __future__ import annotations

import json
import time

import pytest
from conftest import SMALL_SCENARIO, ccav, spin_until
from test_router_node import publish_model_maps
from test_security_ros import start_node, stop_node

from ccav_core.trust import identities, key_files
from ccav_msgs.msg import RouteRequests
from ccav_msgs.srv import GetRoute, GetRoutes
from ccav_ros.message_signing import sign_client_request

pytestmark = pytest.mark.ros
R = GetRoute.Response


def ask(node, client, request):
    """One call, no resend (a resent signed request would be a replay)."""
    future = client.call_async(request)
    return spin_until(node, lambda: future.done() and future.result(), 60.0, "the answer")


def route_request(start: int = 0, goal: int = 1) -> GetRoute.Request:
    return GetRoute.Request(start_intersection=start, goal_intersection=goal, gamma_mbps=55.0)


def batch_request() -> GetRoutes.Request:
    return GetRoutes.Request(
        requests=RouteRequests(start_intersection=[0], goal_intersection=[1], gamma_mbps=[55.0])
    )


@pytest.mark.parametrize("anonymous", [False, True])
def test_route_requests_need_a_clients_signature(ros_probe, tmp_path, anonymous) -> None:
    process, keys = start_node(
        tmp_path, "ccav_router", "router_node", "router", "on", anonymous_clients=anonymous
    )
    try:
        single = ros_probe.create_client(GetRoute, "/ccav/get_route")
        batch = ros_probe.create_client(GetRoutes, "/ccav/get_routes")
        assert spin_until(ros_probe, lambda: single.service_is_ready() and batch.service_is_ready())
        key = key_files.load_keyring(keys / key_files.KEYRING_FILE).clients[identities.CLI_CLIENT]

        def signed(request, service: str, with_key: bytes = key):
            return sign_client_request(
                request, identities.CLI_CLIENT, service, time.time_ns(), with_key
            )

        answered = R.STATUS_NO_CELL_MAP  # no cell map published: past the client check
        unsigned = ask(ros_probe, single, route_request())
        assert unsigned.status == (answered if anonymous else R.STATUS_UNAUTHENTICATED)
        if not anonymous:
            assert "--keys" in unsigned.message
        genuine = signed(route_request(), "/ccav/get_route")
        assert ask(ros_probe, single, genuine).status == answered
        assert ask(ros_probe, single, genuine).status == R.STATUS_UNAUTHENTICATED  # a replay
        forged = signed(route_request(), "/ccav/get_route", bytes(32))
        assert ask(ros_probe, single, forged).status == R.STATUS_UNAUTHENTICATED
        other_service = signed(route_request(), "/ccav/get_routes")  # signed for the batch service
        assert ask(ros_probe, single, other_service).status == R.STATUS_UNAUTHENTICATED

        B = GetRoutes.Response
        assert ask(ros_probe, batch, batch_request()).status == (
            B.STATUS_OK if anonymous else B.STATUS_UNAUTHENTICATED
        )
        answer = ask(ros_probe, batch, signed(batch_request(), "/ccav/get_routes"))
        assert answer.status == B.STATUS_OK and list(answer.responses.status) == [answered]
    finally:
        stop_node(process, tmp_path, "router")


# Not root-caused: once in four fresh-clone suite runs the router process aborted as it stopped,
# after every assertion on its answers had passed ("terminate called without an active
# exception", exit -6); rerun, so a repeated abort still fails.
@pytest.mark.flaky(reruns=2)
def test_a_clients_spent_budget_defers_its_requests_not_anothers(ros_probe, tmp_path) -> None:
    """A budget of 1 ms refilled at 1 ms/s: a client's routes are served until they have spent
    it, then deferred with the wait; another client is served."""
    process, _ = start_node(
        tmp_path,
        "ccav_router",
        "router_node",
        "router",
        "off",  # the claimed key_id names the budget
        client_work_rate=0.001,
        client_work_burst_s=0.001,
    )
    try:
        single = ros_probe.create_client(GetRoute, "/ccav/get_route")
        batch = ros_probe.create_client(GetRoutes, "/ccav/get_routes")
        assert spin_until(ros_probe, lambda: single.service_is_ready() and batch.service_is_ready())
        scenario, _maps, _snapshot, _publishers = publish_model_maps(ros_probe)
        goal = scenario.network.n_intersections - 1

        def as_client(request, client: str):
            request.key_id = client
            return request

        assert spin_until(
            ros_probe,
            lambda: (
                ask(ros_probe, single, as_client(route_request(0, goal), "busy")).status
                == R.STATUS_OK
            ),
            what="a route once the maps are in",
        )
        for _ in range(200):  # each route spends its planning time; 1 ms/s refills little
            deferred = ask(ros_probe, single, as_client(route_request(0, goal), "busy"))
            if deferred.status != R.STATUS_OK:
                break
        assert deferred.status == R.STATUS_DEFERRED and "send it again in" in deferred.message
        answer = ask(ros_probe, batch, as_client(batch_request(), "busy"))
        assert list(answer.responses.status) == [R.STATUS_DEFERRED]
        assert ask(ros_probe, single, as_client(route_request(0, goal), "other")).status == (
            R.STATUS_OK
        )
    finally:
        stop_node(process, tmp_path, "router")


def test_ccav_route_live_signs_with_the_runs_keys(ros_probe, tmp_path) -> None:
    """`ccav route --live --keys DIR` signs as client_cli and is answered; without --keys a
    secure router refuses it (with the hint); --keys without --live, or a directory without a
    keyring, is refused before anything is sent."""
    process, keys = start_node(tmp_path, "ccav_router", "router_node", "router", "on")
    try:
        single = ros_probe.create_client(GetRoute, "/ccav/get_route")
        assert spin_until(ros_probe, single.service_is_ready)
        query = ("route", "0", "1", "--scenario", str(SMALL_SCENARIO), "--live", "--json")
        signed = ccav(*query, "--keys", str(keys), timeout_s=120)
        assert json.loads(signed.stdout)["status"] == "NO_CELL_MAP", signed.stderr
        anonymous = ccav(*query, timeout_s=120)
        document = json.loads(anonymous.stdout)
        assert document["status"] == "UNAUTHENTICATED" and "--keys" in document["message"]
    finally:
        stop_node(process, tmp_path, "router")
    no_live = ccav("route", "0", "1", "--keys", str(keys))
    assert no_live.returncode == 2 and "--keys signs --live requests" in no_live.stderr
    no_keyring = ccav("route", "0", "1", "--live", "--keys", str(tmp_path))
    assert no_keyring.returncode == 2 and "keyring.json" in no_keyring.stderr
