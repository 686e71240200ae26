"""One query's cell-layered expansion built straight from the cells' arrays (no CellMap).

The routing experiment asks one query of every cell map it builds (one per ESM and sweep
point), so building the map's Python objects (``GammaCell``, ``SegmentCoverage``, ``CoreNode``)
and then the per-cell ``CellGraph`` objects and transition dictionaries of ``LayeredCells``
costs far more than the query. ``RunLayered`` builds the same expansion from a
``CellTable`` (``CellBuilder.cell_table``) with one call of ``cell_graph_arrays`` (the core of
``build_cell_graphs``), vectorised transitions and the expansion's global node ids, which are
``LayeredCells``'s expanded node ids. So its search graph is the one ``fastest_cc_route``
builds, edge for edge, and the route it returns is the same (tested), as is
``segment_cc_drivable`` (Greedy s.t. CC's input; ``cc_drivable_segments``).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from ccav_core.cells.builder import CellTable
from ccav_core.model.road_path import RoadPath
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.cell_graph import (
    CellGraphArrays,
    cc_drivable_segments,
    cell_graph_arrays,
    road_path_of_pieces,
    terminal_walk,
)


@dataclass(frozen=True, eq=False)
class RunLayered:
    """The cell-layered expansion of a CellTable's cells at an ESM, as arrays over the global
    node ids of ``CellGraphArrays`` (cell after cell)."""

    network: RoadNetwork
    graphs: CellGraphArrays

    @classmethod
    def of(
        cls, network: RoadNetwork, esm_speeds_mps: NDArray[np.float64], table: CellTable
    ) -> RunLayered:
        """The expansion of ``table``'s cells (cell c is BS c) at ``esm_speeds_mps``."""
        k = len(table.member_ris)
        ri_cell, ri_id = np.nonzero(table.member_ris)
        graphs = cell_graph_arrays(
            network,
            esm_speeds_mps,
            k,
            (ri_cell, ri_id),
            (table.bs, table.segment, table.start_m, table.end_m),
            table.core,
        )
        return cls(network, graphs)

    @property
    def n_nodes(self) -> int:
        return int(self.graphs.node_start[-1])

    @cached_property
    def transitions(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """(tail, head) node ids of every transition (``cell_transitions`` of every cell): core
        entries of cell A towards B and of B towards A at the same location, B != A."""
        g = self.graphs
        cell, node, neighbour = g.core_cell, g.core_node, g.core_neighbour
        k = g.n_cells
        # A location id per distinct (kind, id, offset) of the core entries' nodes.
        kind, ident, off = g.node_kind[node], g.node_id[node], g.node_off[node]
        order = np.lexsort((off, ident, kind))
        new = np.ones(len(order), dtype=bool)
        new[1:] = (
            (np.diff(kind[order]) != 0) | (np.diff(ident[order]) != 0) | (np.diff(off[order]) != 0)
        )
        location = np.empty(len(order), dtype=np.int64)
        location[order] = np.cumsum(new) - 1
        n_locations = int(location.max(initial=-1)) + 1
        valid = (neighbour >= 0) & (neighbour < k) & (neighbour != cell)
        key = (cell * k + neighbour) * n_locations + location
        wanted = (neighbour * k + cell) * n_locations + location
        by_key = np.argsort(key, kind="stable")
        sorted_key = key[by_key]
        match = np.searchsorted(sorted_key, wanted, side="right") - 1  # the last, as a dict
        found = valid & (match >= 0)
        found[found] = sorted_key[match[found]] == wanted[found]
        total = self.n_nodes
        pairs = np.unique(node[found] * total + node[by_key[match[found]]])
        return pairs // total, pairs % total

    @cached_property
    def segment_cc_drivable(self) -> NDArray[np.bool_]:
        """``LayeredCells.segment_cc_drivable`` of the same cells."""
        g = self.graphs
        tail, head = self.transitions
        at_point = g.node_kind[tail] == 1
        pieces = {"segment": g.seg, "tail": g.tail, "head": g.head}
        pieces |= {"start_m": g.start_m, "end_m": g.end_m}
        return cc_drivable_segments(
            self.network, pieces, g.node_kind == 1, tail[at_point], head[at_point]
        )

    def starts_in_cells(self, intersection_id: int) -> bool:
        """Whether some cell holds the RI's free state (``LayeredCells.cells_at``)."""
        g = self.graphs
        return bool(((g.node_kind == 0) & (g.node_id == intersection_id)).any())

    def ends_in_cells(self, intersection_id: int) -> bool:
        """Whether some cell holds a turn state of the RI (``LayeredCells.arrivals_at``)."""
        return bool((self.graphs.node_intersection == intersection_id).any())

    def fastest_route(self, start: int, goal: int) -> RoadPath | None:
        """``fastest_cc_route`` on these cells: one Dijkstra on the same graph (pieces,
        transitions, start terminals N + r and goal terminals N + n + r), None when no
        CC-feasible route exists."""
        if start == goal:
            return None
        g, n, total = self.graphs, self.network.n_intersections, self.n_nodes
        trans_tail, trans_head = self.transitions
        free = np.flatnonzero((g.node_kind == 0) & (g.node_id < n))
        ri = np.flatnonzero(g.node_kind == 0)
        tail = np.concatenate([g.tail, trans_tail, total + g.node_id[free], ri])
        head = np.concatenate([g.head, trans_head, free, total + n + g.node_intersection[ri]])
        time_s = np.concatenate([g.time_s, np.zeros(len(tail) - len(g.tail))])
        order = np.argsort(tail * (total + 2 * n) + head)  # by (tail, head), unique
        walk = terminal_walk(tail, head, time_s, order, total, n, start, goal)
        if walk is None:
            return None
        cell = np.searchsorted(g.node_start, walk, side="right") - 1
        stay_cells = cell[np.r_[True, cell[1:] != cell[:-1]]]
        inside = cell[1:] == cell[:-1]  # consecutive nodes of one cell: a piece
        piece = np.searchsorted(
            g.tail * total + g.head, walk[:-1][inside] * total + walk[1:][inside]
        )
        pieces = {
            "segment": g.seg[piece],
            "start_m": g.start_m[piece],
            "end_m": g.end_m[piece],
            "time_s": g.time_s[piece],
            "head_intersection": g.node_intersection[g.head[piece]],
        }
        return road_path_of_pieces(start, stay_cells.tolist(), pieces)
