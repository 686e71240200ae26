"""ccav_cell_controller: the traffic controller of one BS (parameter bs_id)."""
from __future__ import annotations

from rclpy.node import Node

from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.runtime import main_for


class CellControllerNode(Node):
    """Publishes the cell's control message (Lemma 1) for the BS given by `bs_id`."""

    def __init__(self, **node_options) -> None:
        super().__init__("cell_controller", **node_options)
        self.bs_id = self.declare_parameter("bs_id", -1).value
        self._diagnostics = DiagnosticCounters(self, hardware_id=f"bs_{self.bs_id}")


main = main_for(CellControllerNode)
