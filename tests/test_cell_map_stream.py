"""Per-cell revisions on the live map path: the publisher keeps an unchanged cell's revision,
the receiver (ccav_ros.conversions.CellMapStream) reuses its cell object and converts and
validates only the changed ones, and a garbled cell among them is refused whole."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message

from ccav_core.cells.cdr_index import cell_index_from_cdr
from ccav_core.cells.disc_cells import uniform_disc_cells
from ccav_core.cells.types import CellMap
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.trust.validation import InvalidInput, MapBounds, check_cell_map
from ccav_msgs.msg import GammaCellMap
from ccav_ros.conversions import (
    CellMapStream,
    InvalidCellMap,
    cell_map_from_msg,
    cell_map_to_msg,
    cell_revisions,
    message_column,
)

NET = manhattan_grid(avenues=12, streets=20)
FIRST = uniform_disc_cells(NET, 12, gamma_mbps=55.0)
BS_XY_M = np.array([c.bs_xy_m for c in FIRST.cells])
BOUNDS = MapBounds.of(NET, 50.0)
CHANGED = 5  # the cell the second map changes


def wire(message: GammaCellMap) -> GammaCellMap:
    """The message as a subscriber gets it: fresh objects from its serialization."""
    return deserialize_message(serialize_message(message), GammaCellMap)


def message(cell_map: CellMap, revisions=None) -> GammaCellMap:
    return wire(cell_map_to_msg(cell_map, GammaCellMap().header.stamp, 10.0, 0, revisions))


def shrunk(cell_map: CellMap, bs_id: int, revision: int) -> CellMap:
    """``cell_map`` at ``revision`` with the last covered run of cell ``bs_id`` gone."""
    cell = cell_map.cells[bs_id]
    lost = cell.segments[-1].segment_id
    smaller = dataclasses.replace(
        cell, segments=cell.segments[:-1], full_segments=cell.full_segments - {lost}
    )
    cells = tuple(smaller if c.bs_id == bs_id else c for c in cell_map.cells)
    return dataclasses.replace(cell_map, cells=cells, revision=revision)


@pytest.fixture
def stream() -> CellMapStream:
    """A stream that accepted FIRST (revision 1) whole."""
    stream = CellMapStream(NET, BS_XY_M)
    stream.accept(message(dataclasses.replace(FIRST, revision=1)), BOUNDS)
    assert stream.converted == len(FIRST.cells)
    return stream


def second_map() -> tuple[CellMap, tuple[int, ...]]:
    first = dataclasses.replace(FIRST, revision=1)
    second = shrunk(first, CHANGED, revision=2)
    return second, cell_revisions(first, (1,) * len(first.cells), second)


def test_publisher_keeps_the_revision_of_every_unchanged_cell() -> None:
    second, revisions = second_map()
    assert revisions == tuple(2 if i == CHANGED else 1 for i in range(len(second.cells)))
    assert cell_revisions(None, (), second) == (2,) * len(second.cells)  # no previous map
    assert cell_map_to_msg(second, GammaCellMap().header.stamp, 10.0, 0).cells[0].revision == 2


def test_unchanged_cells_are_reused_and_the_changed_one_converted(stream) -> None:
    before = stream.cell_map
    second, revisions = second_map()
    wired = message(second, revisions)
    accepted = stream.accept(wired, BOUNDS)
    assert stream.converted == 1
    assert all(
        accepted.cells[i] is before.cells[i] for i in range(len(before.cells)) if i != CHANGED
    )
    assert accepted.cells[CHANGED] != before.cells[CHANGED]
    assert accepted == cell_map_from_msg(wired, NET.segment_length_m)  # as a full conversion
    assert check_cell_map(accepted, NET, BS_XY_M, BOUNDS) is accepted


def test_a_garbled_changed_cell_is_refused_and_the_stream_kept(stream) -> None:
    before = stream.cell_map
    second, revisions = second_map()
    unknown_segment = message(second, revisions)
    unknown_segment.cells[CHANGED].segments[0].segment_id = NET.n_segments
    with pytest.raises(InvalidCellMap):
        stream.accept(unknown_segment, BOUNDS)
    off_segment = message(second, revisions)
    off_segment.cells[CHANGED].segments[0].end_m = 1e9
    with pytest.raises(InvalidInput) as refused:
        stream.accept(off_segment, BOUNDS)
    assert refused.value.reason == "invalid_cell_map"
    moved = message(second, [*revisions[:2], 2, *revisions[3:]])  # cell 2 marked as changed
    moved.cells[2].bs_position.x += 500.0
    with pytest.raises(InvalidInput, match="not at the BS's position"):
        stream.accept(moved, BOUNDS)
    assert stream.cell_map is before
    assert stream.accept(message(second, revisions), BOUNDS).cells[CHANGED] == second.cells[CHANGED]


def test_revisions_that_do_not_fit_are_refused_or_converted(stream) -> None:
    second, revisions = second_map()
    future = message(second, [3, *revisions[1:]])  # a cell changed after its map
    with pytest.raises(InvalidCellMap, match="after the map's revision"):
        stream.accept(future, BOUNDS)
    swapped = message(second, revisions)
    swapped.cells[0].bs_id, swapped.cells[1].bs_id = 1, 0  # same revisions, wrong BSs
    with pytest.raises(InvalidInput, match="not at the BS's position"):
        stream.accept(swapped, BOUNDS)
    renumbered = message(second, revisions)
    renumbered.cells[0].cell_id, renumbered.cells[1].cell_id = 1, 0  # same revisions
    with pytest.raises(InvalidInput, match="listed by cell id"):
        stream.accept(renumbered, BOUNDS)
    unknown = message(second, [0] * len(revisions))  # revision 0: unknown, always converted
    stream.accept(unknown, BOUNDS)
    assert stream.converted == len(revisions)


def test_a_map_that_does_not_continue_the_stream_is_converted_whole(stream) -> None:
    second, revisions = second_map()
    restarted = dataclasses.replace(second, revision=1)  # a rate map restarted from revision 0
    stream.accept(message(restarted, (1,) * len(revisions)), BOUNDS)
    assert (
        stream.converted == len(revisions)
        and stream.cell_map.cells[CHANGED] == second.cells[CHANGED]
    )
    stream.accept(message(shrunk(restarted, 0, 2), (2,) + (1,) * (len(revisions) - 1)), BOUNDS)
    assert stream.converted == 1
    third = shrunk(restarted, 0, 3)
    stream.accept(message(third, (2,) + (1,) * (len(revisions) - 1)), MapBounds.of(NET, 40.0))
    assert stream.converted == len(revisions)  # other bounds: every cell checked again


def test_message_columns_are_the_fields_of_every_cell() -> None:
    second, revisions = second_map()
    cells = message(second, revisions).cells
    assert message_column(cells, "revision", np.uint64).tolist() == list(revisions)
    assert message_column(cells, "bs_id", np.int64).tolist() == [c.bs_id for c in cells]
    assert message_column([], "revision", np.uint64).size == 0
    with pytest.raises(TypeError, match="no field 'revisions'"):
        message_column(cells, "revisions", np.uint64)


def test_revisions_read_from_the_bytes_are_those_of_the_decoded_cells(stream) -> None:
    before = stream.cell_map
    second, revisions = second_map()
    sent = cell_map_to_msg(second, GammaCellMap().header.stamp, 10.0, 0, revisions)
    sent.header.frame_id = "a longer frame id"  # shifts every later field's alignment
    raw = serialize_message(sent)
    index = cell_index_from_cdr(raw, len(sent.cells))
    assert index.revisions.tolist() == list(revisions) and index.map_revision == 2
    assert index.cell_ids.tolist() == list(range(len(sent.cells)))
    assert index.bs_ids.tolist() == [c.bs_id for c in sent.cells]
    wired = deserialize_message(raw, GammaCellMap)
    for bad in (raw[: len(raw) // 2], serialize_message(message(FIRST)), b"\x00\x07" + raw[2:]):
        with pytest.raises(InvalidCellMap, match="cell map bytes"):
            stream.accept(wired, BOUNDS, bad)
        assert stream.cell_map is before
    accepted = stream.accept(wired, BOUNDS, raw)
    assert stream.converted == 1 and accepted.cells[CHANGED] == second.cells[CHANGED]
    assert all(
        accepted.cells[i] is before.cells[i] for i in range(len(before.cells)) if i != CHANGED
    )


def test_security_off_a_repeated_revision_keeps_the_earlier_content(stream) -> None:
    """The stated assumption: a cell's revision names its content on its stream (with security
    on, only the rate map signs maps)."""
    before = stream.cell_map
    forged = shrunk(dataclasses.replace(FIRST, revision=2), CHANGED, revision=2)
    stream.accept(message(forged, (1,) * len(forged.cells)), BOUNDS)
    assert stream.converted == 0 and stream.cell_map.cells[CHANGED] is before.cells[CHANGED]


def report_batch(scenario, segments: np.ndarray, bs_ids: np.ndarray, rate_mbps: float):
    """Ten reports (from ten AVs) at the centre of every bin of ``segments``, each from its BS."""
    from ccav_msgs.msg import RateReportArray

    network, bin_m = scenario.network, scenario.bin_length_m
    bins = np.maximum(np.ceil(network.segment_length_m[segments] / bin_m).astype(np.int64), 1)
    seg, bs = np.repeat(segments, bins), np.repeat(bs_ids, bins)
    first = np.repeat(np.cumsum(bins) - bins, bins)
    offset = np.minimum((np.arange(len(seg)) - first + 0.5) * bin_m, network.segment_length_m[seg])
    seg, bs, offset = (np.repeat(a, 10) for a in (seg, bs, offset))
    xy = network.point_at(seg, offset)
    return RateReportArray(
        av_ids=[f"av_{i % 10}" for i in range(len(seg))],
        bs_ids=bs.tolist(),
        x_m=xy[:, 0].tolist(),
        y_m=xy[:, 1].tolist(),
        segment_ids=seg.tolist(),
        offsets_m=offset.tolist(),
        speeds_mps=[10.0] * len(seg),
        rates_mbps=[rate_mbps] * len(seg),
        stamps_ns=[1] * len(seg),
    )


@pytest.mark.ros
def test_rate_map_keeps_the_revision_of_its_unchanged_cells(ros_context, tmp_path) -> None:
    from conftest import SMALL_SCENARIO
    from rclpy.parameter import Parameter

    from ccav_core.model.scenario import load_scenario
    from ccav_ratemap.ratemap_node import RateMapNode

    # One cell per BS (the paper's rule), so that cell i is BS i's before and after the change.
    paper = tmp_path / "small_grid_paper.yaml"
    paper.write_text(SMALL_SCENARIO.read_text() + "\ncell_rule: paper\n")
    scenario = load_scenario(str(paper))
    network = scenario.network
    node = RateMapNode(
        context=ros_context,
        parameter_overrides=[Parameter("scenario", value=str(paper))],
    )
    sent: list[GammaCellMap] = []
    node._cell_publishers[scenario.gamma_mbps].publish = sent.append

    def publish(batch) -> None:
        node._on_batch(batch)
        while node.busy:
            node._work()
        node._recompute()
        while node.busy:
            node._work()

    try:
        every = np.arange(network.n_segments)
        middle = network.point_at(every, network.segment_length_m / 2)
        nearest = np.argmin(
            np.linalg.norm(middle[:, None, :] - scenario.bs_xy_m[None, :, :], axis=2), axis=1
        )
        publish(report_batch(scenario, every, nearest, 10 * scenario.gamma_mbps))
        first = sent[0].revision  # from the rate map's wall-clock floor (ccav_core.revision)
        assert len(sent) == 1 and [c.revision for c in sent[0].cells] == [first, first]
        cell = cell_map_from_msg(sent[0], network.segment_length_m).cells[1]
        own = np.array(sorted(cell.full_segments))
        far = own[np.argmax(np.linalg.norm(middle[own] - scenario.bs_xy_m[0], axis=1))]
        road = np.array([far, network.segment_reverse[far]])  # cell 1's road farthest from BS 0
        publish(report_batch(scenario, road, np.ones(2, np.int64), 1.0))
        assert len(sent) == 2 and sent[1].revision == first + 1
        assert [c.revision for c in sent[1].cells] == [first, first + 1]
        assert sent[1].cells[0] is sent[0].cells[0]  # the unchanged cell's message reused
        assert len(sent[1].cells[1].segments) < len(sent[0].cells[1].segments)
        stream = CellMapStream(network, scenario.bs_xy_m)
        bounds = MapBounds.of(network, 50.0)
        stream.accept(wire(sent[0]), bounds)
        stream.accept(wire(sent[1]), bounds)
        assert stream.converted == 1
    finally:
        node.destroy_node()
