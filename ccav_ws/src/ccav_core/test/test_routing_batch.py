"""Route batches as columns: RouteResults survive the columnar form unchanged, request columns of
the wrong length and inconsistent offsets are refused with a reason, polylines follow the
segment shapes."""

import math

import numpy as np
import pytest

from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.model.roadnet import RoadNetwork, manhattan_grid
from ccav_core.routing.batch import (
    InvalidBatch,
    RouteColumns,
    SegmentShapes,
    batch_size,
    columns_of,
    merged,
    offsets_of,
    split,
)
from ccav_core.routing.facade import RouteResult, RouteStatus, build_snapshot, route


@pytest.fixture(scope="module")
def snapshot():
    network = manhattan_grid(avenues=5, streets=6, block_length_m=200.0, block_width_m=100.0)
    maps = [disc_cell_map(network, [(400.0, 150.0), (400.0, 450.0)], 260.0, gamma_mbps=55.0)]
    return build_snapshot(network, np.full(network.n_segments, 12.0), maps, esm_revision=3)


def results_of(snapshot):
    """Answers of every status the core gives (OK, zero-length, no route, bad ids and gamma)."""
    n = snapshot.network.n_intersections
    covered = sorted(set().union(*(c.intersections for c in snapshot.maps[0].cell_map.cells)))
    queries = [(s, g, 55.0, "") for s in covered for g in covered[::3]]
    queries += [(s, g, 55.0, "") for s in range(0, n, 3) for g in range(1, n, 4)]
    queries += [(2, 2, 55.0, ""), (-1, 0, 55.0, ""), (0, n, 55.0, ""), (0, 1, math.nan, "")]
    queries += [(0, 1, 90.0, ""), (0, 1, 55.0, "teleport"), (0, n - 1, 55.0, "shortest_time")]
    return [route(snapshot, *q) for q in queries]


def test_results_survive_the_columns(snapshot) -> None:
    results = results_of(snapshot)
    assert {r.status for r in results} >= {RouteStatus.OK, RouteStatus.UNKNOWN_START}
    columns = columns_of(results)
    assert len(columns) == len(results)
    back = columns.results()
    for original, decoded in zip(results, back):
        for name in original.__dataclass_fields__:
            a, b = getattr(original, name), getattr(decoded, name)
            assert a == b or (math.isnan(a) and math.isnan(b)), name
    assert columns_of([]).results() == []


def test_request_columns_must_share_one_length() -> None:
    required = ("start", "goal", "gamma")
    assert batch_size({"start": 4, "goal": 4, "gamma": 4, "seed": 0, "algo": 4}, required) == 4
    with pytest.raises(InvalidBatch, match=r"gamma \(3\)"):
        batch_size({"start": 4, "goal": 4, "gamma": 3}, required)
    with pytest.raises(InvalidBatch, match=r"seed \(2\).*neither 4 entries nor none"):
        batch_size({"start": 4, "goal": 4, "gamma": 4, "seed": 2}, required)
    assert batch_size({"start": 0, "goal": 0, "gamma": 0}, required) == 0


def test_inconsistent_columns_are_refused(snapshot) -> None:
    good = columns_of([r for r in results_of(snapshot) if r.cell_sequence][:5])
    fields = {name: getattr(good, name) for name in good.__dataclass_fields__}
    broken = [
        ("status", good.status[:-1], "message: 5 entries, expected 4"),
        ("segment_ids_offsets", good.segment_ids_offsets[:-1], "segment_ids_offsets: 5 entries"),
        ("segment_ids_offsets", good.segment_ids_offsets[::-1].copy(), "segment_ids_offsets"),
        ("cell_sequence", good.cell_sequence[:-1], "cell_sequence_offsets: not non-decreasing"),
        ("esm_revision", good.esm_revision[:2], "esm_revision: 2 entries, expected 5"),
    ]
    for name, value, reason in broken:
        with pytest.raises(InvalidBatch, match=reason):
            RouteColumns(**(fields | {name: value}))


def test_offsets_and_split() -> None:
    offsets = offsets_of([2, 0, 3])
    assert offsets.dtype == np.uint32 and offsets.tolist() == [0, 2, 2, 5]
    assert [s.tolist() for s in split(np.arange(5), offsets)] == [[0, 1], [], [2, 3, 4]]
    with pytest.raises(InvalidBatch, match="uint32"):
        offsets_of([2**31, 2**31])


def polyline(network, result) -> np.ndarray:
    """The route's first RI, then each segment's shape after its first point."""
    if not result.intersection_ids:
        return np.empty((0, 2))
    points = [network.intersection_xy_m[result.intersection_ids[0]]]
    for segment in result.segment_ids:
        points.extend(network.segment_shape(segment)[1:])
    return np.array(points)


def test_polylines_follow_the_segment_shapes(snapshot) -> None:
    """One gather for a batch gives each route's polyline (bent shapes, zero-length routes and
    answers without a route included)."""
    network = snapshot.network
    results = results_of(snapshot) + [route(snapshot, 0, 23, 40.0, "shortest_time")]
    points, offsets = SegmentShapes.of(network).polylines(columns_of(results))
    lines = split(points, offsets)
    assert len(lines) == len(results) and len(lines[-1]) > 3
    for result, line in zip(results, lines):
        np.testing.assert_array_equal(line, polyline(network, result))
    bent = RoadNetwork(  # 0 -> 1 straight, 1 -> 2 around a corner
        intersection_xy_m=[[0, 0], [10, 0], [20, 10]],
        segment_from=[0, 1],
        segment_to=[1, 2],
        segment_length_m=[10.0, 20.0],
        segment_lanes=[1, 1],
        segment_speed_limit_mps=[10.0, 10.0],
        segment_reverse=[-1, -1],
        shape_xy_m=[[0, 0], [10, 0], [10, 0], [20, 0], [20, 10]],
        shape_offsets=[0, 2, 5],
    )
    shapes = SegmentShapes.of(bent)
    result = RouteResult(RouteStatus.OK, "", "shortest_time", (0, 1, 2), (0, 1))
    (line,) = split(*shapes.polylines(columns_of([result])))
    assert len(line) > len(result.segment_ids) + 1  # the bend's points are in
    np.testing.assert_array_equal(line, polyline(bent, result))
    empty_points, empty_offsets = shapes.polylines(columns_of([]))
    assert empty_points.shape == (0, 2) and empty_offsets.tolist() == [0]


def test_parts_merge_into_one_batch_in_order(snapshot) -> None:
    results = results_of(snapshot)
    order = np.random.default_rng(2).permutation(len(results))
    parts = [(p, columns_of([results[i] for i in p])) for p in np.array_split(order, 3)]
    whole = merged(parts, len(results))
    expected = columns_of(results)
    for name in expected.__dataclass_fields__:
        a, b = getattr(whole, name), getattr(expected, name)
        if isinstance(a, list):
            assert a == b, name
        else:  # records (uncovered stretches) compare field by field, NaN-free
            assert np.array_equal(a, b, equal_nan=a.dtype.names is None), name
    with pytest.raises(InvalidBatch, match="not each of"):
        merged([(order[:-1], columns_of([results[i] for i in order[:-1]]))], len(results))
    assert len(merged([], 0)) == 0
