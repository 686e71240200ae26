"""Published revisions never go back when their publisher restarts (docs/robustness.md): the
allocator's ESM and channel allocation, the rate map's cell maps (ccav_core.revision). The
nodes run in process; a restart is a second node of the same kind after the first is gone."""

from __future__ import annotations

import math

import pytest
from conftest import Recorder, small_grid_node
from fuzz_strategies import SCENARIO, valid_cell_map

from ccav_core.revision import revision_floor
from ccav_msgs.msg import RateReport

pytestmark = pytest.mark.ros


def test_revision_floor_is_milliseconds_of_wall_time() -> None:
    assert revision_floor(1_766_000_000.1234) == 1_766_000_000_123
    assert revision_floor(0.0) == 0
    for bad in (-1.0, math.nan):
        with pytest.raises(ValueError):
            revision_floor(bad)


def allocator_run(context) -> tuple[int, int]:
    """One allocator's life: a cell map and BS 0's control in, (ESM, allocation) revisions out."""
    from ccav_cell_controller.allocator_node import AllocatorNode
    from ccav_cell_controller.cell_controller_node import CellControllerNode

    controller = small_grid_node(CellControllerNode, context, bs_id=0)
    allocator = small_grid_node(AllocatorNode, context)
    try:
        controller._publisher = Recorder()
        allocator._esm, allocator._allocation = Recorder(), Recorder()
        controller._on_cells(valid_cell_map())
        controller._update()
        (control,) = controller._publisher.messages
        assert control.optimal_speed_mps > 0
        allocator._on_cells(valid_cell_map())
        allocator._on_control(control, 0)
        allocator._solve()
        (esm,), (allocation,) = allocator._esm.messages, allocator._allocation.messages
        return esm.revision, allocation.revision
    finally:
        allocator.destroy_node()
        controller.destroy_node()


def test_a_restarted_allocator_publishes_higher_revisions(ros_context) -> None:
    first = allocator_run(ros_context)
    restarted = allocator_run(ros_context)
    assert restarted[0] > first[0] and restarted[1] > first[1], (first, restarted)


def ratemap_run(context, **parameters) -> int:
    """One rate map's life: one valid report in, the revision of the maps it published out."""
    from ccav_ratemap.ratemap_node import RateMapNode

    node = small_grid_node(RateMapNode, context, **parameters)
    try:
        node._cell_publishers = {g: Recorder() for g in node._cell_publishers}
        node._markers = Recorder()
        report = RateReport(
            av_id="av_0", bs_id=0, segment_id=0, offset_m=1.0, speed_mps=10.0, rate_mbps=60.0
        )
        report.position.x, report.position.y = SCENARIO.network.point_at(0, 1.0).tolist()
        node._on_report(report)
        while node.busy:
            node._work()
        assert node._diagnostics.counts["reports_accepted"] == 1
        node._recompute()
        while node.busy:
            node._work()
        revisions = {m.revision for p in node._cell_publishers.values() for m in p.messages}
        (revision,) = revisions
        return revision
    finally:
        node.destroy_node()


def test_a_restarted_rate_map_publishes_higher_revisions(ros_context, tmp_path) -> None:
    first = ratemap_run(ros_context)
    assert ratemap_run(ros_context) > first  # no checkpoint
    checkpoint = str(tmp_path / "ratemap.ckpt")
    with_checkpoint = ratemap_run(ros_context, checkpoint_path=checkpoint)
    assert ratemap_run(ros_context, checkpoint_path=checkpoint) > with_checkpoint
