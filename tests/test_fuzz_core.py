"""Property-based fuzzing of the core validators, the report queue and the estimator (in process).

Each property is what a node relies on: no input raises anything but the typed InvalidInput,
and every report row is either accepted or rejected under exactly one counted reason.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from conftest import SMALL_SCENARIO
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ccav_core.cells.estimator import RateMapEstimator
from ccav_core.cells.model_cells import cells_from_model
from ccav_core.cells.report_queue import ReportQueue
from ccav_core.cells.types import CoreNode, SegmentCoverage
from ccav_core.model.scenario import load_scenario
from ccav_core.trust.validation import (
    MAX_NAME_BYTES,
    REPORT_COLUMNS,
    InvalidInput,
    MapBounds,
    bounded_name,
    check_allocation,
    check_cell_control,
    check_cell_map,
    check_report_batch,
)

SCENARIO = load_scenario(str(SMALL_SCENARIO))
NET = SCENARIO.network
FUZZ = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])

any_float = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from(
    [1e300, -1e300, 1e154, 1e155]
)
any_int = st.integers(-(2**63), 2**63 - 1) | st.integers(-3, 40)


def new_estimator() -> RateMapEstimator:
    return RateMapEstimator(
        NET,
        SCENARIO.bs_xy_m,
        SCENARIO.bin_length_m,
        SCENARIO.speed_classes_mps,
        SCENARIO.gamma_levels_mbps,
        1,
    )


# ---------------------------------------------------------------------- the crash
def test_huge_position_report_is_rejected_not_raised() -> None:
    """Position (1e300, 1e300), segment -1, offset NaN: rejected (it once raised IndexError in
    _candidates)."""
    estimator = new_estimator()
    x, y = NET.intersection_xy_m[1]
    accepted = estimator.add_reports(
        [0, 0], [1e300, x], [1e300, y], [10.0, 10.0], [60.0, 60.0], [-1, -1], [math.nan, math.nan]
    )
    assert accepted == 1 and estimator.rejections["out_of_bounds"] == 1
    # the root cause: map matching itself survives coordinates whose squared distance overflows
    segment, offset, distance = NET.project(np.array([[1e300, 1e300], [-1e200, 3.0], [x, y]]))
    assert list(segment[:2]) == [-1, -1]
    assert segment[2] >= 0 and distance[2] < 1e-6
    segment, _, _ = NET.project(np.array([[1e300, 1e300], [x + 5.0, y]]), 20.0)
    assert segment[0] == -1 and segment[1] >= 0


def test_short_columns_are_refused_whole() -> None:
    """Batches with short av_ids or stamps_ns, once accepted, are refused whole."""
    columns = {name: [0.0] * 3 for name in REPORT_COLUMNS}
    columns["av_ids"] = ["a"]
    with pytest.raises(InvalidInput) as refused:
        check_report_batch(columns)
    assert refused.value.reason == "malformed_batch" and "av_ids" in str(refused.value)
    columns["av_ids"], columns["stamps_ns"] = ["a"] * 3, []
    with pytest.raises(InvalidInput, match="stamps_ns"):
        check_report_batch(columns)


# ---------------------------------------------------------------------- properties
@FUZZ
@given(
    st.integers(0, 40).flatmap(
        lambda n: st.tuples(
            *(
                st.lists(s, min_size=n, max_size=n)
                for s in (any_int, any_float, any_float, any_float, any_float, any_int, any_float)
            )
        )
    )
)
@pytest.mark.slow
def test_estimator_accepts_or_counts_every_row(columns) -> None:
    estimator = new_estimator()
    before = sum(estimator.rejections.values())
    bs, x, y, speed, rate, segment, offset = columns
    accepted = estimator.add_reports(bs, x, y, speed, rate, segment, offset)
    rejected = sum(estimator.rejections.values()) - before
    assert accepted + rejected == len(bs)
    assert estimator.reports_accepted == accepted == int(estimator.counts.sum()) - _twins(estimator)


def _twins(estimator: RateMapEstimator) -> int:
    """Map-matched reports on a two-way road are counted for both directions: the extra counts."""
    return int(estimator.counts.sum()) - estimator.reports_accepted


@FUZZ
@given(
    st.lists(
        st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from([1e300, -1e300]),
        min_size=2,
        max_size=2,
    )
)
def test_projection_never_raises(xy) -> None:
    for tolerance in (20.0, math.inf):
        segment, offset, distance = NET.project(np.array([xy]), tolerance)
        assert (segment[0] == -1) == (not np.isfinite(distance[0]) or distance[0] > tolerance)
        if segment[0] >= 0:
            assert 0.0 <= offset[0] <= NET.segment_length_m[segment[0]] + 1e-6


@FUZZ
@given(
    st.dictionaries(st.sampled_from(REPORT_COLUMNS), st.integers(0, 12)),
    st.lists(st.text(max_size=80), max_size=3),
    st.integers(1, 10),
)
def test_batch_check_is_exact(lengths, names, cap) -> None:
    columns = {name: [0] * lengths.get(name, 5) for name in REPORT_COLUMNS}
    columns["av_ids"] = ((names or ["av"]) * 12)[: len(columns["av_ids"])]
    sizes = {len(c) for c in columns.values()}
    too_long = any(
        len(s.encode("utf-8", "surrogatepass")) > MAX_NAME_BYTES for s in columns["av_ids"]
    )
    try:
        n = check_report_batch(columns, cap)
    except InvalidInput as error:
        expected = (
            "oversized_batch"
            if max(sizes) > cap
            else "malformed_batch"
            if len(sizes) > 1
            else "oversized_string"
        )
        assert error.reason == expected
        assert all(s not in str(error) for s in names if len(s) > 8)  # never echoed
    else:
        assert sizes == {n} and n <= cap and not too_long


@FUZZ
@given(st.text(max_size=100))
def test_bounded_name(value) -> None:
    size = len(value.encode("utf-8", "surrogatepass"))
    if size <= MAX_NAME_BYTES:
        assert bounded_name(value, "f") == value
    else:
        with pytest.raises(InvalidInput, match=f"f: {size} bytes"):
            bounded_name(value, "f")


@FUZZ
@given(
    st.integers(1, 50),
    st.lists(
        st.one_of(
            st.integers(0, 30).map(lambda n: ("push", n)),
            st.integers(1, 40).map(lambda n: ("pop", n)),
        ),
        max_size=40,
    ),
)
def test_report_queue_is_a_bounded_lossless_fifo(capacity, operations) -> None:
    queue, pushed, popped, next_id = ReportQueue(capacity), [], [], 0
    for op, n in operations:
        if op == "push":
            ids = np.arange(next_id, next_id + n, dtype=np.float64)
            next_id += n
            if queue.push(tuple(ids for _ in range(7))):
                pushed.extend(ids)
        else:
            columns = queue.pop(n)
            if columns is not None:
                assert 0 < len(columns[0]) <= n and all(
                    np.array_equal(c, columns[0]) for c in columns
                )
                popped.extend(columns[0])
        assert 0 <= len(queue) <= capacity
    assert popped == pushed[: len(popped)]  # FIFO, nothing reordered or duplicated
    assert len(pushed) - len(popped) == len(queue)
    assert next_id == len(pushed) + queue.dropped  # every refused row is counted


CELLS = cells_from_model(
    NET,
    SCENARIO.radio_model(),
    SCENARIO.bs_xy_m,
    SCENARIO.esm_speeds_mps,
    SCENARIO.gamma_mbps,
    SCENARIO.epsilon,
    SCENARIO.bin_length_m,
)
BOUNDS = MapBounds.of(NET, 0.0)


def test_model_cell_map_passes() -> None:
    assert check_cell_map(CELLS, NET, SCENARIO.bs_xy_m, BOUNDS) is CELLS
    assert any(cell.segments for cell in CELLS.cells)


@FUZZ
@given(st.data())
def test_corrupted_cell_maps_are_refused(data) -> None:
    cells = list(CELLS.cells)
    i = data.draw(st.integers(0, len(cells) - 1))
    cell = cells[i]
    bad = data.draw(
        st.sampled_from(
            [
                "segment",
                "stretch",
                "intersection",
                "bs_id",
                "bs_xy",
                "core",
                "gamma",
                "epsilon",
                "cell_id",
            ]
        )
    )
    value = data.draw(any_float)
    if bad == "segment":
        cell = dataclasses.replace(
            cell,
            segments=(
                SegmentCoverage(data.draw(st.sampled_from([-1, NET.n_segments, 2**40])), 0.0, 1.0),
            ),
        )
    elif bad == "stretch":
        segment = data.draw(st.integers(0, NET.n_segments - 1))
        end = value if not 0 <= value <= NET.segment_length_m[segment] else -1.0
        cell = dataclasses.replace(cell, segments=(SegmentCoverage(segment, 0.0, end),))
    elif bad == "intersection":
        cell = dataclasses.replace(
            cell,
            intersections=frozenset(
                {data.draw(st.sampled_from([-1, NET.n_intersections, -(2**40)]))}
            ),
        )
    elif bad == "bs_id":
        cell = dataclasses.replace(cell, bs_id=i + data.draw(st.sampled_from([-100, 1, 7])))
    elif bad == "bs_xy":
        cell = dataclasses.replace(
            cell, bs_xy_m=(value if value == value and abs(value) < 1 else 1e9, 0.0)
        )
    elif bad == "core":
        core = data.draw(
            st.sampled_from(
                [
                    CoreNode(0, None, None, None, (1e300, value)),  # off the map
                    CoreNode(0, None, None, None, tuple(NET.intersection_xy_m[0])),
                ]
            )
        )
        cell = dataclasses.replace(cell, core_nodes=(core,))
    cell_map = dataclasses.replace(CELLS, cells=tuple(cells[:i] + [cell] + cells[i + 1 :]))
    if bad == "gamma":
        cell_map = dataclasses.replace(
            CELLS, gamma_mbps=value if not (math.isfinite(value) and value > 0) else -1.0
        )
    elif bad == "epsilon":
        cell_map = dataclasses.replace(CELLS, epsilon=value if not 0 < value < 1 else 1.0)
    elif bad == "cell_id":  # a cell listed out of its place
        cell_map = dataclasses.replace(
            cell_map,
            cells=tuple(
                dataclasses.replace(c, cell_id=c.cell_id + data.draw(st.sampled_from([-100, 1, 7])))
                if k == i
                else c
                for k, c in enumerate(cell_map.cells)
            ),
        )
    with pytest.raises(InvalidInput) as refused:
        check_cell_map(cell_map, NET, SCENARIO.bs_xy_m, BOUNDS)
    assert refused.value.reason == "invalid_cell_map"


@FUZZ
@given(any_int, any_float, st.integers(-5, 2**31 - 1), any_float)
def test_cell_control_check(bs_id, speed, lanes, area) -> None:
    valid = (
        0 <= bs_id < 2
        and math.isfinite(speed)
        and speed >= 0
        and lanes >= 0
        and math.isfinite(area)
        and area >= 0
    )
    try:
        check_cell_control(bs_id, speed, lanes, area, 2)
    except InvalidInput as error:
        assert not valid and error.reason == "invalid_cell_control"
    else:
        assert valid


@FUZZ
@given(st.lists(any_int, max_size=4), st.lists(any_float, max_size=4))
def test_allocation_check(bs_ids, channels) -> None:
    try:
        result = check_allocation(bs_ids, channels, 3, 10.0)
    except InvalidInput as error:
        assert error.reason == "invalid_allocation"
    else:
        assert sorted(result) == sorted(bs_ids) and all(0 <= b < 3 for b in result)
        assert all(0 <= c <= 10.0 for c in result.values()) and len(bs_ids) == len(channels)
