"""The protocol every routing algorithm satisfies (the extension point; see ``registry``).

An algorithm is one object: its name (the request field), a label for tables, whether its
routes satisfy the communication constraint (CC: Remark 1's relaxation applies and P_c is 1 by
construction), whether it reads the cells at all, whether it is one of the four methods the
paper compares (section III-B), why it can answer no route, and ``solve`` on one cell map.
The facade validates the query, picks the cell map(s), handles start == goal and writes the
answer; ``solve`` only searches.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple, Protocol

if TYPE_CHECKING:
    from ccav_core.model.road_path import RoadPath
    from ccav_core.routing.facade import MapRouting, RoutingSnapshot


@dataclass(frozen=True)
class PlotStyle:
    """How every figure draws one algorithm: a matplotlib colour, line style and marker (an
    algorithm's optional ``plot_style``; ``registry.plot_style`` gives one to those without)."""

    colour: str
    line_style: str | tuple  # "-", "--", "-.", ":" or a dash tuple (offset, (on, off, ...))
    marker: str


class RouteQuery(NamedTuple):
    """One validated query: distinct RI ids, a seed and Step 1's bound (> 0)."""

    start: int
    goal: int
    seed: int  # drives randomised algorithms (taken modulo 2**64)
    max_top_layer_paths: int


class Solution(NamedTuple):
    """What ``solve`` found on one cell map."""

    path: RoadPath | None  # None: no route
    top_layer_paths: int = 0  # complete candidates evaluated: two_layer_paper's top-layer
    # paths, Shortest Time's complete routes timed as driven
    truncated: bool = False  # the enumeration bound cut Step 1 (Shortest Time: its search) short


class RoutingAlgorithm(Protocol):
    name: str
    label: str
    is_cc: bool  # routes stay inside the gamma-rate cells (paper, section III-A)
    uses_cells: bool  # False: the route depends on the road network and the ESM only
    in_paper_comparison: bool  # one of the four methods of section III-B
    no_route_reason: str  # the answer's reason when ``solve`` finds no route

    def solve(self, snapshot: RoutingSnapshot, prepared: MapRouting, query: RouteQuery) -> Solution:
        """A route from ``query.start`` to ``query.goal`` on ``prepared``'s cell map, or none."""
        ...
