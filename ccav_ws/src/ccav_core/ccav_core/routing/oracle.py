"""The CCR oracle: Dijkstra (networkx) on the cell-layered expansion of ``LayeredCells``.

Nodes are (location, cell) pairs (location: an RI turn state or (segment_id, offset_m)), so the
expansion is turn-expanded (edge-based): a piece leaves an RI only from the states whose
arrival allows its segment. Edges are the cells' pieces and the zero-cost transitions at shared
core nodes; each RI r also has terminals ("start", r) -> (free state r, cell) for every cell
holding r and (every state of r, cell) -> ("goal", r). The fastest terminal-to-terminal path
is the turn-aware CCR optimum by definition; every other mode is checked against it.
"""

from __future__ import annotations

import networkx as nx
import numpy as np

from ccav_core.model.road_path import RoadPath
from ccav_core.routing.cell_graph import Leg
from ccav_core.routing.layered import LayeredCells


def oracle_graph(layered: LayeredCells) -> nx.DiGraph:
    """The expansion as a networkx DiGraph (edge attribute ``time_s``)."""
    tail, head, weight = layered.expanded_edges()
    labels = _labels(layered)
    graph = nx.DiGraph()
    graph.add_weighted_edges_from(
        zip(
            map(labels.__getitem__, tail.tolist()),
            map(labels.__getitem__, head.tolist()),
            weight.tolist(),
        ),
        weight="time_s",
    )
    return graph


def _labels(layered: LayeredCells) -> list:
    """Node labels by expanded id: (location, cell) pairs, then start and goal terminals."""
    labels = [(g.location(u), g.cell_id) for g in layered.graphs for u in range(g.n_nodes)]
    n = layered.network.n_intersections
    return labels + [("start", r) for r in range(n)] + [("goal", r) for r in range(n)]


def oracle_route(
    graph: nx.DiGraph, layered: LayeredCells, start: int, goal: int
) -> RoadPath | None:
    """The fastest CC-feasible route by Dijkstra on the expansion (None when none exists)."""
    if start == goal or ("start", start) not in graph or ("goal", goal) not in graph:
        return None
    try:
        path = nx.dijkstra_path(graph, ("start", start), ("goal", goal), weight="time_s")
    except nx.NetworkXNoPath:
        return None
    walks: list[tuple[int, list[int]]] = []  # (cell, local nodes) of each stay in a cell
    for location, cell in path[1:-1]:
        node = _local(layered, cell, location)
        if walks and walks[-1][0] == cell:
            walks[-1][1].append(node)
        else:
            walks.append((cell, [node]))
    legs: list[Leg] = [(cell, layered.graphs[cell].pieces_along(nodes)) for cell, nodes in walks]
    return layered.describe(start, legs)


def _local(layered: LayeredCells, cell: int, location) -> int:
    graph = layered.graphs[cell]
    if isinstance(location, int):
        return int(np.flatnonzero(graph.node_state == location)[0])
    segment, offset = location
    return int(np.flatnonzero((graph.node_segment == segment) & (graph.node_offset_m == offset))[0])
