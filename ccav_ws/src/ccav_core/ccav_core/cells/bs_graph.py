"""G_BS (paper, section III-A): cells that connect (one node per cell; under the paper's cell
rule one cell per BS, so one node per BS as in the paper)."""

from __future__ import annotations

import networkx as nx

from ccav_core.cells.types import CellMap

OVERLAP_TOLERANCE_M = 1e-6  # segment stretches of two cells overlap when longer than this


def bs_graph(cell_map: CellMap, touching: bool = True) -> nx.Graph:
    """G_BS: one node per cell (its cell id), an edge between cells sharing an RI or a
    positive-length stretch of a segment (paper, section III-A) or, with ``touching`` (the
    ``coverage`` cell rule), whose runs meet end to end inside a segment; edge attribute
    ``core_nodes`` holds the lower id's core nodes towards the other cell."""
    graph = nx.Graph()
    graph.add_nodes_from(cell.cell_id for cell in cell_map.cells)
    pairs: set[tuple[int, int]] = set()
    by_ri: dict[int, list[int]] = {}
    by_segment: dict[int, list[tuple[float, float, int]]] = {}
    for cell in cell_map.cells:
        for ri in cell.intersections:
            by_ri.setdefault(ri, []).append(cell.cell_id)
        for cover in cell.segments:
            by_segment.setdefault(cover.segment_id, []).append(
                (cover.start_m, cover.end_m, cell.cell_id)
            )
    for ids in by_ri.values():
        pairs.update((a, b) for a in ids for b in ids if a < b)
    for runs in by_segment.values():
        pairs.update(
            (a, b)
            for s0, e0, a in runs
            for s1, e1, b in runs
            if a < b
            and (
                min(e0, e1) - max(s0, s1) > OVERLAP_TOLERANCE_M
                or (touching and abs(min(e0, e1) - max(s0, s1)) <= OVERLAP_TOLERANCE_M)
            )
        )
    for a, b in sorted(pairs):
        graph.add_edge(
            a,
            b,
            core_nodes=tuple(c for c in cell_map.cells[a].core_nodes if c.neighbour_cell_id == b),
        )
    return graph
