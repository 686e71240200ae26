"""The `scenario` parameter every CCAV node shares: a scenario YAML path, "" = the default."""

from __future__ import annotations

from rclpy.node import Node

from ccav_core.model.scenario import Scenario, load_scenario
from ccav_ros.parameters import declare


def declare_scenario(node: Node) -> Scenario:
    """Declare `scenario` and load it (a bad file fails the node's start with its reason)."""
    path = declare(node, "scenario")
    scenario = load_scenario(path or None)
    node.get_logger().info(
        f"scenario {scenario.name!r} ({scenario.source}): "
        f"{scenario.network.n_intersections} intersections, "
        f"{scenario.network.n_segments} segments, {len(scenario.bs_xy_m)} BSs"
    )
    return scenario


def declare_gamma(node: Node, scenario: Scenario) -> float:
    """Declare the read-only `gamma_mbps` (its description, per node, in the parameter table),
    one of the scenario's gamma levels (the rate map publishes cell maps for those only)."""
    levels = list(scenario.gamma_levels_mbps)
    return declare(
        node,
        "gamma_mbps",
        default=scenario.gamma_mbps,
        check=lambda gamma: (
            None if gamma in levels else f"not one of the scenario's gamma levels {levels}"
        ),
    )
