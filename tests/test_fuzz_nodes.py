"""Property-based fuzzing of every node's callbacks, in process (the nodes are real rclpy nodes on
a private domain; the tests call their callbacks directly with generated messages).

The properties: no callback raises; the rate map accounts for every report it received
(accepted + rejected by reason + dropped + still queued); the router answers every request
with a status code (never INTERNAL_ERROR) and never echoes a long string; the controllers,
the allocator and the fleet ignore bad maps, allocations and controls and count them.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import SMALL_SCENARIO, Deadline, in_process_fleet
from fuzz_strategies import (
    SCENARIO,
    batches,
    cell_maps,
    controls,
    esms,
    floats,
    int32,
    names,
    reports,
    route_requests,
    valid_cell_map,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message

from ccav_core.trust.validation import MAX_NAME_BYTES
from ccav_msgs.msg import (
    AvState,
    CellControl,
    ChannelAllocation,
    EffectiveSpeedMap,
    GammaCellMap,
    RateReport,
    RateReportArray,
)
from ccav_msgs.srv import GetRoute
from ccav_ros.conversions import esm_to_msg

pytestmark = pytest.mark.ros

FUZZ = settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)


def make(node_class, context, **parameters):
    overrides = [Parameter("scenario", value=str(SMALL_SCENARIO))] + [
        Parameter(k, value=v) for k, v in parameters.items()
    ]
    return node_class(context=context, parameter_overrides=overrides)


def rate_map_balance(node) -> tuple[int, int]:
    """(received, accounted for): accepted + rejected by every reason + dropped + queued."""
    counts = node._diagnostics.counts
    rejected = sum(
        v for k, v in counts.items() if k.startswith("rejected_") and k != "rejected_esm"
    )
    accounted = (
        counts["reports_accepted"] + rejected + counts["dropped_queue_full"] + len(node._queue)
    )
    return counts["reports_received"], accounted


def test_rate_map_callbacks(ros_context) -> None:
    from ccav_ratemap.ratemap_node import RateMapNode

    node = make(
        RateMapNode,
        ros_context,
        max_batch_reports=20,
        ingest_slice_reports=7,
        max_queued_reports=50,
    )
    try:
        crash = RateReport(
            av_id="av", bs_id=0, segment_id=-1, offset_m=math.nan, speed_mps=10.0, rate_mbps=60.0
        )
        crash.position.x = crash.position.y = 1e300  # once raised IndexError in the rate map
        node._on_report(crash)
        node._on_report(RateReport(av_id="x" * (MAX_NAME_BYTES + 1)))
        while node.busy:
            node._work()
        assert node._diagnostics.counts["rejected_out_of_bounds"] == 1
        assert node._diagnostics.counts["rejected_oversized_string"] == 1

        @FUZZ
        @given(st.lists(reports() | batches() | esms(), min_size=1, max_size=12), st.booleans())
        def fuzz(messages, drain_between) -> None:
            for message in messages:
                if isinstance(message, RateReport):
                    node._on_report(message)
                elif isinstance(message, RateReportArray):
                    node._on_batch(message)
                else:
                    node._on_esm(message)
                if drain_between:
                    node._work()
                received, accounted = rate_map_balance(node)
                assert received == accounted
            while node.busy:
                node._work()
            node._recompute()
            while node.busy:  # one step per gamma, then the maps are published
                node._work()
            assert node._work_timer.is_canceled()
            received, accounted = rate_map_balance(node)
            assert received == accounted and len(node._queue) == 0

        fuzz()
        counts = node._diagnostics.counts
        assert counts["reports_accepted"] > 0 and counts["rejected_malformed_batch"] > 0
        assert float(node._diagnostics.values["max_ingest_slice_ms"]) > 0
        assert int(node._diagnostics.values["cell_map_revision"]) > 0
    finally:
        node.destroy_node()


def wired(message: GammaCellMap) -> tuple[GammaCellMap, bytes]:
    """A cell map as the router's subscription hands it in: the message and its bytes."""
    return message, serialize_message(message)


def test_router_callbacks(ros_context) -> None:
    from ccav_router.router_node import RouterNode

    node = make(RouterNode, ros_context, max_top_layer_paths=200)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)

    def ask(request: GetRoute.Request) -> GetRoute.Response:
        """The route service's answer, its client named as the service names it."""
        service = node.route_service
        return service.on_get_route(request, GetRoute.Response(), service.route_client(request))

    def built() -> None:  # the builder's thread has built what was handed in, and swapped it in
        deadline = Deadline(30.0)
        while node._inputs.builder.busy:
            assert deadline.open(), "the router's snapshot builder did not finish"
            executor.spin_once(timeout_sec=0.01)

    try:
        node._inputs._on_cells(*wired(valid_cell_map()), 55.0)
        node._inputs._on_esm(
            esm_to_msg(np.asarray(SCENARIO.esm_speeds_mps), 1, GammaCellMap().header.stamp)
        )
        built()
        assert node._diagnostics.counts["rejected_cell_map"] == 0
        huge = ask(GetRoute.Request(algorithm="x" * 100_000, gamma_mbps=55.0))
        assert huge.status == GetRoute.Response.STATUS_UNKNOWN_ALGORITHM and len(huge.message) < 100
        bad_map = valid_cell_map()
        bad_map.cells[0].segments[0].segment_id = -5
        node._inputs._on_cells(*wired(bad_map), 55.0)

        @FUZZ
        @given(st.lists(route_requests() | cell_maps() | esms(), min_size=1, max_size=5))
        def fuzz(messages) -> None:
            for message in messages:
                if isinstance(message, GammaCellMap):
                    node._inputs._on_cells(*wired(message), 55.0)
                elif isinstance(message, EffectiveSpeedMap):
                    node._inputs._on_esm(message)
                else:
                    response = ask(message)
                    assert response.status != GetRoute.Response.STATUS_INTERNAL_ERROR, (
                        response.message
                    )
                    assert len(response.algorithm.encode()) <= MAX_NAME_BYTES
                    assert len(response.message) < 400
                    if len(message.algorithm.encode()) > MAX_NAME_BYTES:
                        assert response.status == GetRoute.Response.STATUS_UNKNOWN_ALGORITHM
            # a valid request still gets a route after whatever came before
            node._inputs._on_cells(*wired(valid_cell_map()), 55.0)
            built()
            ok = ask(GetRoute.Request(start_intersection=0, goal_intersection=0, gamma_mbps=55.0))
            assert ok.status == GetRoute.Response.STATUS_OK

        fuzz()
        counts = node._diagnostics.counts
        assert counts["rejected_cell_map"] > 0 and counts["rejected_oversized_string"] > 0
        assert (
            counts["rejected_update"] == 0
        )  # validation caught every map the routing core refuses
    finally:
        node.close()
        executor.remove_node(node)
        node.destroy_node()


def test_controller_allocator_and_fleet_callbacks(ros_context) -> None:
    from ccav_cell_controller.allocator_node import AllocatorNode
    from ccav_cell_controller.cell_controller_node import CellControllerNode
    from ccav_sim.fleet_node import FleetNode

    controller = make(CellControllerNode, ros_context, bs_id=0)
    allocator = make(AllocatorNode, ros_context)
    fleet = make(FleetNode, ros_context, exit_when_done=False)
    nodes = (controller, allocator, fleet)
    try:
        for node in nodes:  # a valid state first, so that the controller computes v* on its cell
            node._on_cells(valid_cell_map())
        assert controller._geometry is not None
        controller._on_allocation(
            ChannelAllocation(bs_ids=[0, 1], channels=[1e300, 1.0])
        )  # found by the soak
        assert controller._channels < 1e300
        bad_map = valid_cell_map()
        bad_map.cells[1].bs_id = 0
        allocator._on_cells(bad_map)
        fleet._on_cells(bad_map)

        @FUZZ
        @given(
            st.lists(
                cell_maps()
                | esms()
                | controls()
                | st.builds(
                    ChannelAllocation,
                    bs_ids=st.lists(st.integers(0, 1) | int32, max_size=3),
                    channels=st.lists(floats, max_size=3),
                )
                | st.builds(AvState, av_id=names, serving_bs_id=int32),
                min_size=1,
                max_size=6,
            )
        )
        def fuzz(messages) -> None:
            for message in messages:
                if isinstance(message, GammaCellMap):
                    for node in nodes:
                        node._on_cells(message)
                elif isinstance(message, EffectiveSpeedMap):
                    fleet._on_esm(message)
                elif isinstance(message, CellControl):
                    allocator._on_control(message, 0)
                    fleet._on_control(message, 0)
                elif isinstance(message, ChannelAllocation):
                    controller._on_allocation(message)
                else:
                    controller._on_av_state(message)
            controller._update()
            allocator._solve()
            assert math.isfinite(controller._channels) and controller._channels >= 0
            assert np.all(fleet.driven_speeds_mps() > 0)

        fuzz()
        for node in nodes:
            counts = node._diagnostics.counts
            assert sum(v for k, v in counts.items() if k.startswith("rejected_")) > 0, (
                node.get_name()
            )
    finally:
        for node in nodes:
            node.destroy_node()


def test_fleet_waits_for_the_rate_map_whatever_its_diagnostics_say(ros_context) -> None:
    """Security off (/diagnostics unsigned): malformed or huge values never start the trips early,
    another node's status is ignored, and only a rate map that judged the whole survey counts."""
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    def status(name: str, **values: str) -> DiagnosticArray:
        return DiagnosticArray(
            status=[
                DiagnosticStatus(
                    name=name, values=[KeyValue(key=k, value=v) for k, v in values.items()]
                )
            ]
        )

    fleet = in_process_fleet(ros_context)
    try:
        fleet.survey.reports = 500
        judged = {"queued_reports": "0", "reports_accepted": "500", "reports_judged": "500"}
        for message in (
            status("/ccav/ratemap", reports_received="1e999", **judged),
            status("/ccav/ratemap", reports_received="x" * 100_000, **judged),
            status("/ccav/ratemap", reports_received="499", **judged),
            status(
                "/ccav/ratemap",
                reports_received="500",
                queued_reports="3",
                reports_accepted="500",
                reports_judged="500",
            ),
            status(
                "/ccav/ratemap",
                reports_received="500",
                queued_reports="0",
                reports_accepted="500",
                reports_judged="400",
            ),
            status("/ccav/ratemap", reports_received="500"),
            status("/ccav/router", reports_received="500", **judged),
        ):
            fleet.convergence.on_diagnostics(message)
            assert not fleet.convergence.ratemap_has_judged(fleet.survey.reports)
        fleet.convergence.on_diagnostics(status("/ccav/ratemap", reports_received="500", **judged))
        assert fleet.convergence.ratemap_has_judged(fleet.survey.reports)
    finally:
        fleet.destroy_node()


def test_fleet_takes_only_the_rate_maps_signed_status(ros_context, tmp_path) -> None:
    """Security on (docs/security.md#signed-diagnostics): the rate map's status starts the trips
    only when the rate map signed it (ccav_core.trust.status_signature); an unsigned, forged
    (another role's key), tampered, replayed or expired status is ignored and counted."""
    import time

    from cryptography.hazmat.primitives.asymmetric.ed25519 import Ed25519PrivateKey
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

    from ccav_core.model.scenario import load_scenario
    from ccav_core.trust import identities, key_files, status_signature
    from ccav_sim.fleet_node import FleetNode

    n_bs = len(load_scenario(str(SMALL_SCENARIO)).bs_xy_m)
    keys = key_files.provision(tmp_path / "keys", identities.av_ids(4), range(n_bs))
    ratemap_key = key_files.load_signing_key(
        key_files.signing_key_path(keys, identities.RATEMAP_ROLE)
    )
    judged = [
        ("queued_reports", "0"),
        ("reports_accepted", "500"),
        ("reports_judged", "500"),
        ("reports_received", "500"),
    ]

    def signed(
        values, key=ratemap_key, sequence=None, expires_ns=None, name="/ccav/ratemap", role=None
    ) -> list[tuple[str, str]]:
        return status_signature.sign_status(
            "/diagnostics",
            name,
            0,
            "ok",
            "",
            values,
            role or identities.RATEMAP_ROLE,
            sequence or time.time_ns(),
            expires_ns or time.time_ns() + 60 * 10**9,
            key.sign,
        )

    def array(values) -> DiagnosticArray:
        return DiagnosticArray(
            status=[
                DiagnosticStatus(
                    name="/ccav/ratemap",
                    message="ok",
                    values=[KeyValue(key=k, value=v) for k, v in values],
                )
            ]
        )

    fleet = FleetNode(
        context=ros_context,
        namespace="/ccav",
        parameter_overrides=[
            Parameter("scenario", value=str(SMALL_SCENARIO)),
            Parameter("exit_when_done", value=False),
            Parameter("security", value="on"),
            Parameter("keys_dir", value=str(keys)),
        ],
    )
    try:
        fleet.survey.reports = 500
        genuine = signed(judged)
        tampered = [(k, "0" if k == "queued_reports" else v) for k, v in signed(
            [("queued_reports", "7"), *judged[1:]]
        )]  # fmt: skip
        for values, reason in (
            (judged, "unsigned"),
            (signed(judged, key=Ed25519PrivateKey.generate()), "forged"),
            (signed(judged, role=identities.FLEET_ROLE), "wrong_signer"),
            (tampered, "forged"),
            (signed(judged, expires_ns=time.time_ns() - 1), "expired"),
        ):
            fleet.convergence.on_diagnostics(array(values))
            assert not fleet.convergence.ratemap_has_judged(fleet.survey.reports), reason
            assert fleet._diagnostics.counts[f"rejected_{reason}_DiagnosticStatus"] >= 1, reason
        fleet.convergence.on_diagnostics(array(genuine))
        assert fleet.convergence.ratemap_has_judged(fleet.survey.reports)
        fleet.convergence.ratemap_status = {}
        fleet.convergence.on_diagnostics(array(genuine))  # the same signed status again: a replay
        assert not fleet.convergence.ratemap_has_judged(fleet.survey.reports)
        assert fleet._diagnostics.counts["rejected_replayed_DiagnosticStatus"] == 1
    finally:
        fleet.destroy_node()


def test_composed_controllers_serve_one_map_with_one_association(ros_context, monkeypatch) -> None:
    """The controllers of one process compute the association and Lemma 2's roads once per map
    message (a shared subscription hands them the same object), and each gets the geometry it
    would compute alone."""
    from ccav_cell_controller import cell_controller_node as module
    from ccav_core.cctc.traffic_geometry import cell_geometry

    calls = []
    real = module.serving_association
    monkeypatch.setattr(module, "serving_association", lambda *a: calls.append(1) or real(*a))
    controllers = [make(module.CellControllerNode, ros_context, bs_id=b) for b in (0, 1)]
    try:
        message = valid_cell_map()
        for controller in controllers:
            controller._on_cells(message)
        assert len(calls) == 1
        cells = controllers[0]._cell_stream.accept(valid_cell_map(), controllers[0]._bounds)
        for controller in controllers:
            alone = cell_geometry(
                SCENARIO.network, cells, controller.bs_id, controller.parameters.lane_width_m
            )
            assert controller._geometry == alone
        message = valid_cell_map(2)
        for controller in controllers:  # a new message: computed again, once
            controller._on_cells(message)
        assert len(calls) == 2
    finally:
        for controller in controllers:
            controller.destroy_node()
