"""The routing algorithms, enumerated in one place.

``ALGORITHMS`` maps each name to its ``RoutingAlgorithm`` (``routing.algorithm``): the built-in
ones in a fixed order (the paper's tables), then those that other installed packages declare
under the entry-point group ``ccav.routing_algorithms`` (the analogue of Nav2's route planner
plugins). The facade, the router node, the CLI, the fleet, the experiment and the tests all
enumerate it; adding an algorithm is one module holding one such object.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from importlib.metadata import entry_points
from types import MappingProxyType

from ccav_core.errors import CcavError
from ccav_core.routing.algorithm import PlotStyle, RoutingAlgorithm
from ccav_core.routing.baselines import GREEDY, GREEDY_CC, SHORTEST_TIME
from ccav_core.routing.two_layer import TWO_LAYER
from ccav_core.routing.two_layer_paper import TWO_LAYER_PAPER

ENTRY_POINT_GROUP = "ccav.routing_algorithms"
BUILTIN: tuple[RoutingAlgorithm, ...] = (
    TWO_LAYER,
    TWO_LAYER_PAPER,
    SHORTEST_TIME,
    GREEDY,
    GREEDY_CC,
)
DEFAULT_ALGORITHM = TWO_LAYER.name
_FIELDS = {
    "name": str,
    "label": str,
    "is_cc": bool,
    "uses_cells": bool,
    "in_paper_comparison": bool,
    "no_route_reason": str,
}


class RegistryError(CcavError):
    """An algorithm that does not satisfy the protocol, or a name registered twice."""


def build_registry(algorithms: Iterable[object]) -> Mapping[str, RoutingAlgorithm]:
    """A read-only name -> algorithm table, in the given order; RegistryError on a bad entry."""
    table: dict[str, RoutingAlgorithm] = {}
    for algorithm in algorithms:
        for field, kind in _FIELDS.items():
            if not isinstance(getattr(algorithm, field, None), kind):
                raise RegistryError(
                    f"routing algorithm {algorithm!r}: {field} must be a {kind.__name__}"
                )
        if not callable(getattr(algorithm, "solve", None)):
            raise RegistryError(f"routing algorithm {algorithm!r}: solve must be callable")
        if not algorithm.name:  # type: ignore[attr-defined]
            raise RegistryError(f"routing algorithm {algorithm!r}: name must not be empty")
        if algorithm.name in table:  # type: ignore[attr-defined]
            raise RegistryError(f"routing algorithm {algorithm.name!r} is registered twice")  # type: ignore[attr-defined]
        table[algorithm.name] = algorithm  # type: ignore[attr-defined, assignment]
    return MappingProxyType(table)


def description(algorithm: RoutingAlgorithm) -> str:
    """What ``ccav algorithms`` says about an algorithm: its optional ``description``, else the
    first paragraph of its class docstring without a leading "Registry entry ``name``:" (one
    line, no reStructuredText quotes)."""
    text = getattr(algorithm, "description", "") or (type(algorithm).__doc__ or "")
    first = " ".join(text.strip().split("\n\n")[0].split())
    return re.sub(r"^Registry entry ``[^`]*``:\s*", "", first).replace("``", "")


FALLBACK_STYLES = (  # for an algorithm without its own plot_style, by its registry position
    PlotStyle("#2ca02c", "-", "P"),
    PlotStyle("#ff7f0e", "--", "X"),
    PlotStyle("#8c564b", "-.", "*"),
    PlotStyle("#e377c2", ":", "h"),
    PlotStyle("#7f7f7f", (0, (4, 1, 1, 1, 1, 1)), "p"),
)


def plot_styles(table: Mapping[str, RoutingAlgorithm]) -> Mapping[str, PlotStyle]:
    """Name -> the PlotStyle every figure draws that algorithm with: its own ``plot_style``, else
    the next of FALLBACK_STYLES (in registry order, so the same in every figure of a run)."""
    styles: dict[str, PlotStyle] = {}
    fallback = 0
    for name, algorithm in table.items():
        style = getattr(algorithm, "plot_style", None)
        if not isinstance(style, PlotStyle):
            style, fallback = FALLBACK_STYLES[fallback % len(FALLBACK_STYLES)], fallback + 1
        styles[name] = style
    return MappingProxyType(styles)


ALGORITHMS = build_registry([*BUILTIN, *(e.load() for e in entry_points(group=ENTRY_POINT_GROUP))])
PLOT_STYLES = plot_styles(ALGORITHMS)
PAPER_COMPARISON = tuple(name for name, a in ALGORITHMS.items() if a.in_paper_comparison)
