"""The fleet asks again for routes the router could not give yet (docs/robustness.md): NO_CELL_MAP,
GAMMA_UNAVAILABLE and no answer (the router restarting) are retried with a bounded backoff
(ccav_core.sim.route_retry); a trip is recorded as not routed only on a final status or once
its retries are spent. The fleet node runs in process against a stand-in router; its wall
clock (the node's and its route requests') is the test's, so the backoff is stepped, never slept."""

from __future__ import annotations

import pytest
from conftest import in_process_fleet
from fuzz_strategies import SCENARIO
from rclpy.task import Future

from ccav_core.routing.batch import columns_of
from ccav_core.routing.result import RouteResult, RouteStatus
from ccav_msgs.srv import GetRoutes
from ccav_ros.route_batch import response_columns

pytestmark = pytest.mark.ros

SEGMENT = 0
TRIP = (
    "shortest_time_0",
    0,
    "shortest_time",
    int(SCENARIO.network.segment_from[SEGMENT]),
    int(SCENARIO.network.segment_to[SEGMENT]),
)


class StandInRouter:
    """The fleet's /ccav/get_routes client: the test answers each call (or not)."""

    def __init__(self) -> None:
        self.ready = True
        self.calls: list[Future] = []
        self.abandoned: list[Future] = []

    def service_is_ready(self) -> bool:
        return self.ready

    def call_async(self, _request: GetRoutes.Request) -> Future:
        self.calls.append(Future())
        return self.calls[-1]

    def remove_pending_request(self, future: Future) -> None:
        self.abandoned.append(future)

    def answer(self, status: RouteStatus, call: int = -1) -> None:
        result = RouteResult(status, status.name, "shortest_time")
        if status is RouteStatus.OK:
            length_m = float(SCENARIO.network.segment_length_m[SEGMENT])
            result = RouteResult(
                status,
                "",
                "shortest_time",
                intersection_ids=TRIP[3:],
                segment_ids=(SEGMENT,),
                trip_duration_s=length_m / 10.0,
                length_m=length_m,
                covered_fraction=1.0,
            )
        self.calls[call].set_result(
            GetRoutes.Response(responses=response_columns(columns_of([result])))
        )


@pytest.fixture
def fleet(ros_context):
    """A fleet in its trips phase with one trip queued, a stand-in router and a settable clock."""
    from ccav_sim.fleet_node import Phase

    node = in_process_fleet(
        ros_context,
        track_routes=False,
        max_route_retries=3,
        route_retry_s=1.0,
        route_retry_max_s=2.0,
        route_timeout_s=5.0,
    )
    node.now_s = 1000.0
    node._wall_s = node.route_requests.wall_s = lambda: node.now_s
    node.route_requests.client = StandInRouter()
    node.phase, node._queue = Phase.TRIPS, [TRIP]
    node.trips_per_algorithm, node.algorithms = 1, ["shortest_time"]
    try:
        yield node
    finally:
        node.destroy_node()


def test_no_map_yet_is_asked_again_after_the_backoff_then_driven(fleet) -> None:
    router = fleet.route_requests.client
    fleet._trips_tick()
    router.answer(RouteStatus.NO_CELL_MAP)  # the router restarted, its maps not in yet
    fleet._trips_tick()
    assert not fleet.results and fleet.route_requests.retrying == [TRIP]
    t_s = fleet.t_s
    fleet._tick()  # the clock stands still while the trip waits for its route
    assert fleet.t_s == t_s
    fleet.now_s += 0.99
    fleet._trips_tick()
    assert len(router.calls) == 1  # not before its backoff (1 s)
    fleet.now_s += 0.01
    fleet._trips_tick()
    assert len(router.calls) == 2
    router.answer(RouteStatus.GAMMA_UNAVAILABLE)
    fleet._trips_tick()
    fleet.now_s += 2.0  # the second retry's backoff: 2 s
    fleet._trips_tick()
    router.answer(RouteStatus.OK)
    fleet._trips_tick()
    assert TRIP[0] in fleet.fleet.active and not fleet.results
    assert fleet._diagnostics.counts["route_retries"] == 2
    assert "route_retries_exhausted" not in fleet._diagnostics.counts


def test_a_router_that_left_is_given_up_at_once_and_asked_again_when_back(fleet) -> None:
    router = fleet.route_requests.client
    fleet._trips_tick()
    router.ready = False  # killed with the batch in flight: no answer will come
    fleet._trips_tick()
    assert router.abandoned == router.calls and fleet.route_requests.retrying == [TRIP]
    fleet.now_s += 10.0
    fleet._trips_tick()
    assert len(router.calls) == 1 and fleet._queue == [TRIP]  # waits for the router
    router.ready = True
    fleet._trips_tick()
    router.answer(RouteStatus.OK)
    fleet._trips_tick()
    assert TRIP[0] in fleet.fleet.active and not fleet.results


def test_a_trip_is_not_routed_once_its_retries_are_spent_or_its_status_is_final(fleet) -> None:
    router = fleet.route_requests.client
    for _ in range(4):  # the first answer and 3 retries
        fleet._trips_tick()
        router.answer(RouteStatus.NO_CELL_MAP)
        fleet._trips_tick()
        fleet.now_s += 2.0
    assert [r.trip_id for r in fleet.results] == [0] and not fleet.route_requests.retrying
    counts = fleet._diagnostics.counts
    assert (counts["route_retries"], counts["route_retries_exhausted"]) == (3, 1)
    fleet._queue = [TRIP[:1] + (1,) + TRIP[2:]]
    fleet._trips_tick()
    router.answer(RouteStatus.NO_ROUTE)  # final: never asked again
    fleet._trips_tick()
    assert [r.trip_id for r in fleet.results] == [0, 1] and counts["route_retries"] == 3


def test_a_batch_without_an_answer_is_resent_then_backed_off(fleet) -> None:
    router = fleet.route_requests.client
    fleet._trips_tick()
    for _ in range(2):  # CALL_ATTEMPTS: resent at once while the reply path may be discovered
        fleet.now_s += 5.01
        fleet._trips_tick()
    assert len(router.calls) == 3 and fleet._diagnostics.counts["route_request_retries"] == 2
    fleet.now_s += 5.01
    fleet._trips_tick()
    assert fleet.route_requests.retrying == [TRIP] and not fleet.results
    assert fleet._diagnostics.counts["route_retries"] == 1


def test_a_slow_batchs_answer_after_its_resend_is_taken(fleet) -> None:
    """The first send was only slow (a long capacity-aware search): its answer, coming after
    the resend, routes the trips; the resend is abandoned, not waited for."""
    router = fleet.route_requests.client
    fleet._trips_tick()
    fleet.now_s += 5.01
    fleet._trips_tick()
    assert len(router.calls) == 2 and not router.abandoned
    router.answer(RouteStatus.OK, call=0)
    fleet._trips_tick()
    assert TRIP[0] in fleet.fleet.active and not fleet.results
    assert router.abandoned == [router.calls[1]] and not fleet.route_requests.pending


def test_a_batch_write_that_rmw_refuses_is_resent_at_the_next_check(fleet) -> None:
    """Fast DDS refuses a request write now and then under load (RCLError "cannot publish
    data"): the fleet counts it and resends at its next check, as for a lost request."""
    from rclpy._rclpy_pybind11 import RCLError

    router, refusals = (
        fleet.route_requests.client,
        [RCLError("Failed to send request: cannot publish data")],
    )

    def refusing_call(request: GetRoutes.Request) -> Future:
        if refusals:
            raise refusals.pop()
        return StandInRouter.call_async(router, request)

    router.call_async = refusing_call
    fleet._trips_tick()  # refused, then resent by the same tick's check (no route timeout)
    counts = fleet._diagnostics.counts
    assert (counts["error_request_failed"], counts["route_request_retries"]) == (1, 1)
    assert len(router.calls) == 1 and not router.calls[0].done()
    router.answer(RouteStatus.OK)
    fleet._trips_tick()
    assert TRIP[0] in fleet.fleet.active and not fleet.results
