"""The `scenario` parameter every CCAV node shares: a scenario YAML path, "" = the default."""
from __future__ import annotations

from rclpy.node import Node

from ccav_core.scenario import Scenario, load_scenario


def declare_scenario(node: Node) -> Scenario:
    """Declare `scenario` and load it (a bad file fails the node's start with its reason)."""
    path = node.declare_parameter("scenario", "").value
    scenario = load_scenario(path or None)
    node.get_logger().info(f"scenario {scenario.name!r} ({scenario.source}): "
                           f"{scenario.network.n_intersections} intersections, "
                           f"{scenario.network.n_segments} segments, {len(scenario.bs_xy_m)} BSs")
    return scenario
