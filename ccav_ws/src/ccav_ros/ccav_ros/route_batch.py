"""ccav_msgs/srv/GetRoutes columns <-> numpy (ccav_core.routing.batch), whole arrays each way.

rclpy serialises a primitive-array field held as an ``array.array`` of the right type code with
one copy; any other sequence is checked element by element in Python first. So the columns are
built with ``as_field`` and read with ``np.frombuffer`` (views, no copies).
"""

from __future__ import annotations

import array
from collections.abc import Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.routing.batch import STRETCH_DTYPE, InvalidBatch, RouteColumns
from ccav_core.routing.result import UncoveredStretch as Stretch
from ccav_msgs.msg import RouteRequests, RouteResponses, UncoveredStretch

_TYPECODES = {
    np.dtype(np.uint8): "B",
    np.dtype(np.int32): "i",
    np.dtype(np.uint32): "I",
    np.dtype(np.int64): "q",
    np.dtype(np.uint64): "Q",
    np.dtype(np.float64): "d",
}
_DTYPES = {code: dtype for dtype, code in _TYPECODES.items()}
REQUIRED_REQUEST_COLUMNS = ("start_intersection", "goal_intersection", "gamma_mbps")


def as_field(values: ArrayLike, dtype) -> array.array:
    """``values`` as the array.array a ccav_msgs primitive-array field of ``dtype`` holds."""
    dtype = np.dtype(dtype)
    field = array.array(_TYPECODES[dtype])
    field.frombytes(np.ascontiguousarray(values, dtype=dtype).tobytes())
    return field


def view(field: array.array) -> NDArray:
    """A numpy view of a primitive-array field (as received)."""
    return (
        np.frombuffer(field, dtype=_DTYPES[field.typecode])
        if len(field)
        else np.empty(0, _DTYPES[field.typecode])
    )


def request_columns(
    starts: ArrayLike,
    goals: ArrayLike,
    gammas_mbps: ArrayLike,
    algorithms: Sequence[str] = (),
    seeds: ArrayLike = (),
    allow_gamma_relaxation: Sequence[bool] = (),
    best_effort: Sequence[bool] = (),
    pareto_routes: ArrayLike = (),
    capacity_blind: Sequence[bool] = (),
) -> RouteRequests:
    """A batch of requests by RI ids (empty optional columns: GetRoute's defaults)."""
    return RouteRequests(
        start_intersection=as_field(starts, np.int64),
        goal_intersection=as_field(goals, np.int64),
        gamma_mbps=as_field(gammas_mbps, np.float64),
        algorithm=list(algorithms),
        seed=as_field(seeds, np.uint32),
        allow_gamma_relaxation=list(allow_gamma_relaxation),
        best_effort=list(best_effort),
        capacity_blind=list(capacity_blind),
        pareto_routes=as_field(pareto_routes, np.uint32),
    )


def stretch_messages(stretches: Iterable[Stretch]) -> list[UncoveredStretch]:
    """UncoveredStretch messages of a route's stretches."""
    return [
        UncoveredStretch(
            segment_id=int(s.segment_id),
            start_m=float(s.start_m),
            end_m=float(s.end_m),
            duration_s=float(s.duration_s),
        )
        for s in stretches
    ]


def request_sizes(requests: RouteRequests) -> dict[str, int]:
    """Every request column's length (for ccav_core.routing.batch.batch_size)."""
    return {
        name: len(getattr(requests, name)) for name in RouteRequests.get_fields_and_field_types()
    }


def response_columns(
    columns: RouteColumns, polylines: tuple[NDArray, NDArray] | None = None
) -> RouteResponses:
    """The answers as a RouteResponses; ``polylines`` ((k, 2) points, N + 1 offsets) fill the
    path columns (else they stay empty)."""
    message = RouteResponses()
    for name in RouteColumns.__dataclass_fields__:
        value = getattr(columns, name)
        if isinstance(value, list):
            setattr(message, name, value)
        elif value.dtype == STRETCH_DTYPE:
            message.uncovered_stretches = stretch_messages(Stretch(*r) for r in value.tolist())
        elif value.dtype == np.bool_:
            message.enumeration_truncated = value.tolist()
        else:
            setattr(message, name, as_field(value, value.dtype))
    if polylines is not None:
        points, offsets = polylines
        message.path_x = as_field(points[:, 0], np.float64)
        message.path_y = as_field(points[:, 1], np.float64)
        message.path_offsets = as_field(offsets, np.uint32)
    return message


def columns_of_response(message: RouteResponses) -> RouteColumns:
    """The answers of a received RouteResponses; raises InvalidBatch when they are inconsistent."""
    values = {}
    for name in RouteColumns.__dataclass_fields__:
        field = getattr(message, name)
        if isinstance(field, array.array):
            values[name] = view(field)
        elif name == "enumeration_truncated":
            values[name] = np.array(field, dtype=np.bool_)
        elif name == "uncovered_stretches":
            rows = [(s.segment_id, s.start_m, s.end_m, s.duration_s) for s in field]
            values[name] = np.array(rows, STRETCH_DTYPE).reshape(len(rows))
        else:
            values[name] = list(field)
    try:
        return RouteColumns(**values)
    except KeyError as error:  # a type code no column has
        raise InvalidBatch(f"unexpected column type: {error}") from None
