"""A BS that a Lemma 2 solve gives 0 channels is not locked out (docs/traffic_control.md): its
controller still publishes v*, L and C (N = 0, no admission), and the allocator's next solve
includes it and gives it channels where roads cross it. The nodes run in process."""

from __future__ import annotations

import pytest
from conftest import SMALL_SCENARIO
from fuzz_strategies import valid_cell_map
from rclpy.parameter import Parameter

from ccav_msgs.msg import ChannelAllocation

pytestmark = pytest.mark.ros


class Recorder:
    """Stands in for a publisher: keeps what is published."""

    def __init__(self) -> None:
        self.messages: list = []

    def publish(self, message) -> None:
        self.messages.append(message)


def make(node_class, context, **parameters):
    overrides = [Parameter("scenario", value=str(SMALL_SCENARIO))] + [
        Parameter(k, value=v) for k, v in parameters.items()
    ]
    return node_class(context=context, parameter_overrides=overrides)


def test_a_controller_given_no_channels_gets_them_back(ros_context) -> None:
    from ccav_cell_controller.allocator_node import AllocatorNode
    from ccav_cell_controller.cell_controller_node import CellControllerNode

    controllers = [make(CellControllerNode, ros_context, bs_id=bs) for bs in (0, 1)]
    allocator = make(AllocatorNode, ros_context)
    try:
        allocator._allocation = Recorder()
        allocator._on_cells(valid_cell_map())
        zero_for_bs_1 = ChannelAllocation(
            revision=1, bs_ids=[0, 1], channels=[allocator.total_channels, 0.0]
        )
        for bs, controller in enumerate(controllers):
            controller._publisher = Recorder()
            controller._on_cells(valid_cell_map())
            controller._on_allocation(zero_for_bs_1)  # a solve that gave BS 1 nothing
            control = controller._publisher.messages[-1]
            assert control.lanes > 0 and control.road_area_m2 > 0 and control.optimal_speed_mps > 0
            allocator._on_control(control, bs)
        starved = controllers[1]._publisher.messages[-1]
        assert starved.allocated_channels == 0.0
        assert starved.max_controllable_avs == 0 and starved.admission_remaining == 0
        assert starved.cell_sum_flow_av_per_min == 0.0
        allocator._solve()
        (allocation,) = allocator._allocation.messages
        channels = dict(zip(allocation.bs_ids, allocation.channels))
        assert sorted(channels) == [0, 1], channels
        assert channels[1] > 0 and channels[0] > 0, channels
        controllers[1]._on_allocation(allocation)
        back = controllers[1]._publisher.messages[-1]
        assert back.allocated_channels == channels[1] and back.max_controllable_avs > 0
    finally:
        allocator.destroy_node()
        for controller in controllers:
            controller.destroy_node()
