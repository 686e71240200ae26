"""ccav_msgs: every interface imports, carries its constants, and round-trips through CDR."""

import math

import pytest
from rclpy.serialization import deserialize_message, serialize_message

from ccav_msgs import action, msg, srv

MESSAGES = [
    "RateReport",
    "RateReportArray",
    "SegmentCoverage",
    "CoreNode",
    "GammaCell",
    "GammaCellMap",
    "EffectiveSpeedMap",
    "CctcParameters",
    "CellControl",
    "ChannelAllocation",
    "AvState",
    "TripResult",
    "Scenario",
    "SimClock",
    "RouteRequests",
    "RouteResponses",
]


@pytest.mark.parametrize("name", MESSAGES)
def test_default_message_round_trips(name: str) -> None:
    message_class = getattr(msg, name)
    original = message_class()
    assert deserialize_message(serialize_message(original), message_class) == original


def test_gamma_cell_map_round_trips_with_content() -> None:
    cell = msg.GammaCell(
        bs_id=3,
        gamma_mbps=55.0,
        epsilon=0.01,
        intersection_ids=[1, 2, 5],
        segments=[msg.SegmentCoverage(segment_id=7, start_m=0.0, end_m=120.5)],
        core_nodes=[
            msg.CoreNode(
                neighbour_cell_id=4, intersection_id=msg.CoreNode.NONE, segment_id=9, offset_m=60.0
            )
        ],
        covered_length_m=1234.5,
    )
    cell.bs_position.x, cell.bs_position.y = 100.0, -20.0
    original = msg.GammaCellMap(
        revision=12,
        gamma_mbps=55.0,
        epsilon=0.01,
        bin_length_m=10.0,
        esm_revision=3,
        reports_used=10_000,
        cells=[cell],
    )
    original.header.frame_id = "map"
    decoded = deserialize_message(serialize_message(original), msg.GammaCellMap)
    assert decoded == original
    assert list(decoded.cells[0].intersection_ids) == [1, 2, 5]
    assert decoded.cells[0].core_nodes[0].segment_id == 9


def test_rate_report_array_is_columnar() -> None:
    batch = msg.RateReportArray(
        av_ids=["a", "b"],
        bs_ids=[0, 1],
        x_m=[1.0, 2.0],
        y_m=[3.0, 4.0],
        segment_ids=[msg.RateReport.NO_SEGMENT, 5],
        offsets_m=[math.nan, 2.5],
        speeds_mps=[10.0, 20.0],
        rates_mbps=[60.0, 40.0],
        stamps_ns=[1, 2],
    )
    decoded = deserialize_message(serialize_message(batch), msg.RateReportArray)
    assert list(decoded.rates_mbps) == [60.0, 40.0]
    assert math.isnan(decoded.offsets_m[0]) and decoded.segment_ids[0] == -1


def test_get_route_request_and_response_round_trip() -> None:
    request = srv.GetRoute.Request(
        start_intersection=1,
        goal_intersection=srv.GetRoute.Request.NONE,
        gamma_mbps=55.0,
        algorithm="greedy_cc",
        allow_gamma_relaxation=True,
        seed=7,
        max_top_layer_paths=100,
    )
    request.goal_position.x = 250.0
    assert deserialize_message(serialize_message(request), srv.GetRoute.Request) == request
    response = srv.GetRoute.Response(
        status=srv.GetRoute.Response.STATUS_OK,
        message="ok",
        intersection_ids=[1, 2],
        segment_ids=[3],
        trip_duration_s=12.5,
        covered_fraction=1.0,
        cell_sequence=[4],
        gamma_used_mbps=55.0,
    )
    response.path.header.frame_id = "map"
    assert deserialize_message(serialize_message(response), srv.GetRoute.Response) == response


def test_status_codes_are_distinct_and_named() -> None:
    codes = {
        name: getattr(srv.GetRoute.Response, name)
        for name in dir(srv.GetRoute.Response)
        if name.startswith("STATUS_")
    }
    assert {
        "STATUS_OK",
        "STATUS_NO_ROUTE",
        "STATUS_UNKNOWN_START",
        "STATUS_UNKNOWN_GOAL",
        "STATUS_INVALID_GAMMA",
        "STATUS_GAMMA_UNAVAILABLE",
        "STATUS_UNKNOWN_ALGORITHM",
        "STATUS_NO_CELL_MAP",
        "STATUS_OFF_NETWORK",
        "STATUS_UNREACHABLE",
    } <= set(codes)
    assert len(set(codes.values())) == len(codes)
    from ccav_core.routing.facade import RouteStatus  # the router maps the core's statuses by value

    assert codes == {f"STATUS_{status.name}": status.value for status in RouteStatus}


def constants(message_class) -> dict[str, int]:
    names = (n for n in dir(message_class) if n.isupper() and n != "SLOT_TYPES")
    return {name: getattr(message_class, name) for name in names}


CLIENT_SIGNATURE_FIELDS = ("key_id", "sequence", "signature")


def test_route_requests_carry_one_client_signature() -> None:
    for request in (srv.GetRoute.Request, srv.GetRoutes.Request):
        fields = request.get_fields_and_field_types()
        assert tuple(fields)[-3:] == CLIENT_SIGNATURE_FIELDS
        assert [fields[f] for f in CLIENT_SIGNATURE_FIELDS] == [
            "string<64>",
            "uint64",
            "sequence<uint8, 64>",
        ]
    assert (
        srv.GetRoutes.Response.STATUS_UNAUTHENTICATED
        == srv.GetRoute.Response.STATUS_UNAUTHENTICATED
    )


def columns_of_fields(single, bound: int | None = None) -> dict[str, str]:
    """The columns a batch carries for the fields of ``single``: a primitive field is an array of
    it (of at most ``bound`` entries: the request columns'); a variable-length one its
    concatenation plus `<field>_offsets`; a Point its x and y; a nav_msgs/Path its points' x and y
    plus `path_offsets`. GetRoute's `pareto_front` is itself columns (GetRoutes carries the fronts
    beside the responses, `pareto_fronts`); its client signature is no column (a batch is signed
    whole: GetRoutes' own key_id, sequence, signature)."""
    columns = {}

    def column(kind: str) -> str:
        return f"sequence<{kind}, {bound}>" if bound else f"sequence<{kind}>"

    for name, kind in single.get_fields_and_field_types().items():
        if name in ("pareto_front", *CLIENT_SIGNATURE_FIELDS):
            continue
        if kind == "geometry_msgs/Point":
            columns |= {f"{name}_x": column("double"), f"{name}_y": column("double")}
        elif kind == "nav_msgs/Path":
            columns |= {f"{name}_{axis}": "sequence<double>" for axis in "xy"}
            columns[f"{name}_offsets"] = "sequence<uint32>"
        elif kind.startswith("sequence<"):
            columns |= {name: kind, f"{name}_offsets": "sequence<uint32>"}
        else:
            columns[name] = column(kind)
    return columns


def test_batch_columns_are_exactly_get_routes_fields_and_constants() -> None:
    """RouteRequests / RouteResponses are GetRoute's request / response as columns (same
    fields, same status codes): they stay equal. The request columns hold at most
    max_batch_routes' largest value (a bounded request type: docs/security.md)."""
    from ccav_ros.parameter_table import spec

    batch_bound = spec("router", "max_batch_routes").max
    for columns, single, bound in (
        (msg.RouteRequests, srv.GetRoute.Request, batch_bound),
        (msg.RouteResponses, srv.GetRoute.Response, None),
    ):
        fields = columns.get_fields_and_field_types()
        assert fields == columns_of_fields(single, bound)
        assert list(fields) == list(columns_of_fields(single, bound))  # in GetRoute's order
        assert constants(columns) == constants(single)


def test_batch_and_tracking_statuses_extend_get_routes() -> None:
    from ccav_core.routing.facade import RouteStatus
    from ccav_core.routing.tracking import Reason, TrackStatus

    batch = constants(srv.GetRoutes.Response)
    assert batch["STATUS_OK"] == RouteStatus.OK
    assert batch["STATUS_BATCH_TOO_LARGE"] not in {s.value for s in RouteStatus}
    assert batch["STATUS_INVALID_BATCH"] not in {s.value for s in RouteStatus}
    track = {k: v for k, v in constants(action.TrackRoute.Result).items() if k.startswith("STATUS")}
    # no position or front in a goal; a goal is no batch (DEFERRED); UNAUTHENTICATED is the
    # same code for a goal (TrackStatus: not signed by its AV) and a route client's request
    not_tracked = ("OFF_NETWORK", "INVALID_PARETO_ROUTES", "DEFERRED", "UNAUTHENTICATED")
    shared = {f"STATUS_{s.name}": s.value for s in RouteStatus if s.name not in not_tracked}
    shared.pop("STATUS_OK")  # a tracked route ends OK as ARRIVED, the same value
    extra = {f"STATUS_{s.name}": s.value for s in TrackStatus}
    assert track == shared | extra and len(set(track.values())) == len(track)
    every = {**batch, **track}  # one namespace: a code means one thing on every interface
    assert every.pop("STATUS_ARRIVED") == every["STATUS_OK"]  # the one alias
    assert all(batch[k] == track[k] for k in batch.keys() & track.keys())
    assert len(set(every.values())) == len(every), every
    reasons = constants(action.TrackRoute.Feedback)
    assert reasons == {f"REASON_{r.name}": r.value for r in Reason}


def test_batch_and_tracking_round_trip() -> None:
    request = srv.GetRoutes.Request(
        requests=msg.RouteRequests(
            start_intersection=[1], goal_intersection=[2], gamma_mbps=[55.0]
        ),
        omit_paths=True,
    )
    assert deserialize_message(serialize_message(request), srv.GetRoutes.Request) == request
    response = srv.GetRoutes.Response(
        status=0,
        message="1 requests answered",
        responses=msg.RouteResponses(status=[0], segment_ids=[3, 4], segment_ids_offsets=[0, 2]),
    )
    assert deserialize_message(serialize_message(response), srv.GetRoutes.Response) == response
    feedback = action.TrackRoute.Feedback(reason=1, segment_ids=[5, 6], intersection_ids=[1, 2, 3])
    decoded = deserialize_message(serialize_message(feedback), action.TrackRoute.Feedback)
    assert decoded == feedback


def test_route_columns_round_trip_through_cdr() -> None:
    """The router's columns (ccav_ros.route_batch) decode to the same RouteResults after CDR,
    paths included; columns of a wrong length are refused, not misread."""
    import numpy as np

    from ccav_core.cells.disc_cells import disc_cell_map
    from ccav_core.model.roadnet import manhattan_grid
    from ccav_core.routing.batch import InvalidBatch, SegmentShapes, columns_of, split
    from ccav_core.routing.facade import build_snapshot, route
    from ccav_ros.route_batch import as_field, columns_of_response, response_columns, view

    network = manhattan_grid(avenues=4, streets=5, block_length_m=200.0, block_width_m=100.0)
    cells = disc_cell_map(network, [(300.0, 200.0)], 400.0, gamma_mbps=55.0)
    snapshot = build_snapshot(network, np.full(network.n_segments, 10.0), [cells])
    n = network.n_intersections
    results = [route(snapshot, s, g, 55.0) for s in range(n) for g in (0, n // 2, n + 3)]
    assert {r.status.value for r in results} >= {0, 3}
    points, offsets = SegmentShapes.of(network).polylines(columns_of(results))
    message = srv.GetRoutes.Response(
        responses=response_columns(columns_of(results), (points, offsets))
    )
    decoded = deserialize_message(serialize_message(message), srv.GetRoutes.Response).responses
    assert [r.segment_ids for r in columns_of_response(decoded).results()] == [
        r.segment_ids for r in results
    ]
    assert [r.status for r in columns_of_response(decoded).results()] == [r.status for r in results]
    xy = np.column_stack([view(decoded.path_x), view(decoded.path_y)])
    for got, want in zip(split(xy, view(decoded.path_offsets)), split(points, offsets)):
        np.testing.assert_array_equal(got, want)
    decoded.trip_duration_s = as_field(view(decoded.trip_duration_s)[:-1], np.float64)
    with pytest.raises(InvalidBatch, match="trip_duration_s"):
        columns_of_response(decoded)


@pytest.mark.parametrize(
    "type_name, expected",
    [
        ("ccav_msgs/action/TrackRoute_FeedbackMessage", action.TrackRoute.Impl.FeedbackMessage),
        ("ccav_msgs/action/TrackRoute_Goal", action.TrackRoute.Goal),
        ("ccav_msgs/action/TrackRoute_Result", action.TrackRoute.Result),
        (
            "ccav_msgs/action/TrackRoute_SendGoal_Event",
            action.TrackRoute.Impl.SendGoalService.Event,
        ),
        (
            "ccav_msgs/action/TrackRoute_GetResult_Response",
            action.TrackRoute.Impl.GetResultService.Response,
        ),
        ("ccav_msgs/srv/GetRoute_Event", srv.GetRoute.Event),
        ("ccav_msgs/msg/GammaCellMap", msg.GammaCellMap),
    ],
)
def test_interface_class_resolves_action_and_service_parts(type_name, expected) -> None:
    """The recorder resolves every topic type it discovers, including the action's feedback
    topic (/ccav/track_route/_action/feedback) and service / action introspection events."""
    from ccav_ros.interfaces import interface_class

    resolved = interface_class(type_name)
    assert resolved is expected
    assert isinstance(deserialize_message(serialize_message(resolved()), resolved), expected)


@pytest.mark.parametrize(
    "type_name",
    ["ccav_msgs/action/TrackRoute_Nonsense", "ccav_msgs/action/NoSuch_Goal", "ccav_msgs/action"],
)
def test_interface_class_refuses_unknown_action_parts(type_name) -> None:
    from ccav_ros.interfaces import interface_class

    with pytest.raises((AttributeError, ValueError)):
        interface_class(type_name)
