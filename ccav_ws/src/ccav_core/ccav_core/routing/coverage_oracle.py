"""The coverage oracle: the fastest route on which some BS covers every point, by definition.

A route (whole segments from a start RI to a goal RI, allowed moves only) is *fully covered*
when every bin of every segment it drives is covered by some BS at the speed the ESM gives that
segment (pointwise union coverage: P_c = 100 % by the radio model). Since routes drive whole
segments, that is the fastest route on the turn-expanded line graph restricted to the fully
covered segments: Dijkstra (networkx) with nodes = segments, an edge e -> f per allowed move
weighted by f's time (length / ESM speed), a start terminal before every segment leaving the
start RI and a goal terminal after every segment entering the goal RI. It reads only the road
network, the ESM and a covered mask (``ccav_core.cells.model_cells.model_covered_bins``): no
cell, core node or router code, so the CC router under the ``coverage`` cell rule is checked
against it (tests).
"""

from __future__ import annotations

import networkx as nx
import numpy as np
from numpy.typing import NDArray

from ccav_core.cells.bins import BinLayout


def covered_segments(layout: BinLayout, covered_bins: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Per segment, whether some BS covers each of its bins (``covered_bins``: (n_bins, K) or
    (n_bins,) of the union)."""
    union = covered_bins.any(axis=1) if covered_bins.ndim == 2 else covered_bins
    uncovered = np.add.reduceat((~union).astype(np.int64), layout.segment_bin_offsets[:-1])
    return uncovered == 0


def coverage_graph(
    layout: BinLayout, esm_speeds_mps: NDArray[np.float64], covered_bins: NDArray[np.bool_]
) -> nx.DiGraph:
    """The turn-expanded line graph of the fully covered, drivable segments, with start and
    goal terminals (``("start", ri)``, ``("goal", ri)``); edge attribute ``time_s``."""
    network = layout.network
    usable = covered_segments(layout, covered_bins) & (esm_speeds_mps > 0)
    with np.errstate(divide="ignore"):
        time_s = network.segment_length_m / esm_speeds_mps
    graph = nx.DiGraph()
    for s in np.flatnonzero(usable).tolist():
        graph.add_edge(("start", int(network.segment_from[s])), s, time_s=float(time_s[s]))
        graph.add_edge(s, ("goal", int(network.segment_to[s])), time_s=0.0)
    for e, f in zip(*(m.tolist() for m in network.allowed_moves())):
        if usable[e] and usable[f]:
            graph.add_edge(e, f, time_s=float(time_s[f]))
    return graph


def fully_covered_times(graph: nx.DiGraph, start: int) -> dict[int, float]:
    """Goal RI -> duration (s) of the fastest fully covered route from ``start`` (goals without
    one are absent; the start itself is not a goal)."""
    if ("start", start) not in graph:
        return {}
    reached = nx.single_source_dijkstra_path_length(graph, ("start", start), weight="time_s")
    return {
        node[1]: float(time)
        for node, time in reached.items()
        if isinstance(node, tuple) and node[0] == "goal" and node[1] != start
    }
