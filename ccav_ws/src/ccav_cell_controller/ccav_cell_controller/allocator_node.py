"""ccav_cell_controller allocator: channel allocation across cells (Lemma 2)."""
from __future__ import annotations

from rclpy.node import Node

from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.runtime import main_for


class AllocatorNode(Node):
    """Gathers the cells' states and publishes /ccav/channel_allocation."""

    def __init__(self, **node_options) -> None:
        super().__init__("allocator", **node_options)
        self._diagnostics = DiagnosticCounters(self)


main = main_for(AllocatorNode)
