"""The two-layered routing scheme as the paper states it (mode ``two_layer_paper``; section
III-A, Steps 1-3), on the cached Step 2 tables of ``two_layer``.

Step 1 enumerates, by BFS on G_BS, the simple top-layer paths from a source cell to a
destination cell (cells containing the start / goal RI; with several, all pairs). Step 2 is the
intra-cell Dijkstra between core nodes (``IntraCellTables``, cached since it does not depend on
the query). Step 3 is the DP T_opt^{i,j} = min_n (T_n^{i,j-1} + T_{n,m}^{i,j}) along each path, then
the minimum over paths. Enumeration is exponential, so it stops after generating
``max_paths`` top-layer paths (partial ones included) and says so. A simple top-layer path
enters every cell once: an optimum entering some cell twice is out of reach (a limit of the
paper's Remark 2), so this mode can be slower than ``two_layer``, never faster. With turn rules
the tables are those of the turn-expanded cell graphs (``two_layer``), the core nodes K shared
by two cells include one per turn state of a shared RI, and Step 3 ends in the best of the
goal RI's turn states: every route uses allowed moves only.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ccav_core.model.road_path import RoadPath
from ccav_core.routing.algorithm import PlotStyle, RouteQuery, Solution
from ccav_core.routing.cell_graph import Leg
from ccav_core.routing.two_layer import TwoLayerIndex, path_from_core, path_in_cell, path_to_core

if TYPE_CHECKING:
    from ccav_core.routing.facade import MapRouting, RoutingSnapshot


@dataclass(frozen=True)
class PaperResult:
    """The best route over the enumerated top-layer paths (None when none has one)."""

    path: RoadPath | None
    top_layer_paths: int  # complete source-to-destination paths evaluated by Step 3
    truncated: bool  # Step 1 stopped at max_paths with paths left to explore


def enumerate_top_layer_paths(
    adjacency: dict[int, list[int]], sources: list[int], targets: list[int], max_paths: int
) -> tuple[list[tuple[int, ...]], bool]:
    """Step 1, inter-cell routing: BFS over the simple paths of G_BS from the source cells;
    a path reaching a destination cell is complete (and is extended further only towards the
    other destination cells). At most ``max_paths`` paths are generated; returns the complete
    paths and whether the bound cut the search short."""
    target_set = set(targets)
    queue = deque((c,) for c in sources)
    generated, complete = len(queue), []
    while queue:
        path = queue.popleft()
        if path[-1] in target_set:
            complete.append(path)
            if len(target_set) == 1:
                continue
        for nxt in adjacency.get(path[-1], ()):
            if nxt not in path:
                if generated >= max_paths:
                    return complete, True
                queue.append(path + (nxt,))
                generated += 1
    return complete, False


def paper_route(index: TwoLayerIndex, start: int, goal: int, max_paths: int) -> PaperResult:
    """Steps 1-3 for one query."""
    s_cells, s_local = index.layered.cells_at(start)
    g_cells, g_local = index.layered.arrivals_at(goal)
    source = dict(zip(s_cells.tolist(), s_local.tolist()))
    target: dict[int, list[int]] = {}  # cell -> the goal RI's turn states in it
    for cell, local in zip(g_cells.tolist(), g_local.tolist()):
        target.setdefault(cell, []).append(local)
    adjacency: dict[int, list[int]] = {}
    for a, b in index.cell_pairs:
        adjacency.setdefault(a, []).append(b)
    paths, truncated = enumerate_top_layer_paths(
        adjacency, list(source), list(target), max(int(max_paths), 1)
    )
    best_s, best_legs = np.inf, None
    for path in paths:
        time_s, legs = _dynamic_programming(index, path, source[path[0]], target[path[-1]])
        if time_s < best_s:
            best_s, best_legs = time_s, legs
    road_path = None if best_legs is None else index.layered.describe(start, best_legs)
    return PaperResult(road_path, len(paths), truncated)


def _dynamic_programming(
    index: TwoLayerIndex, path: tuple[int, ...], start: int, goals: list[int]
) -> tuple[float, list[Leg] | None]:
    """Step 3 along one top-layer path to any of the goal nodes (the goal RI's turn states in
    the last cell): the fastest time and its legs (inf, None if none)."""
    tables = index.tables
    if len(path) == 1:
        time_s, pieces = min(
            (path_in_cell(tables[path[0]], start, goal) for goal in goals), key=lambda r: r[0]
        )
        return time_s, None if pieces is None else [(path[0], pieces)]
    exits, entries = index.cell_pairs[path[0], path[1]]  # K^{i,1}: rows in C_1, rows in C_2
    best = tables[path[0]].to_core_s[exits, start]  # T_opt^{i,1}: source -> each core of K^{i,1}
    choices = []
    for j in range(1, len(path) - 1):
        next_exits, next_entries = index.cell_pairs[path[j], path[j + 1]]
        # T_opt^{i,j}[m] = min_n (T_opt^{i,j-1}[n] + T_{n,m}^{i,j})
        candidates = best[:, None] + tables[path[j]].core_table_s[np.ix_(entries, next_exits)]
        choice = np.argmin(candidates, axis=0)
        best = candidates[choice, np.arange(len(next_exits))]
        choices.append(choice)
        exits, entries = next_exits, next_entries
    last = best[:, None] + tables[path[-1]].from_core_s[np.ix_(entries, goals)]
    n, g = (int(i) for i in np.unravel_index(np.argmin(last), last.shape))
    if not np.isfinite(last[n, g]):
        return np.inf, None
    goal = goals[g]
    # Back through the choices: the core (row index into K^{i,j}) used at every boundary.
    picks = [n]
    for choice in reversed(choices):
        picks.append(int(choice[picks[-1]]))
    picks.reverse()
    legs: list[Leg] = []
    for j, cell in enumerate(path):
        table = tables[cell]
        if j == 0:
            exit_rows = index.cell_pairs[path[0], path[1]][0]
            legs.append((cell, path_to_core(table, start, int(exit_rows[picks[0]]))))
            continue
        entry_row = int(index.cell_pairs[path[j - 1], cell][1][picks[j - 1]])
        if j == len(path) - 1:
            legs.append((cell, path_from_core(table, entry_row, goal)))
        else:
            exit_row = int(index.cell_pairs[cell, path[j + 1]][0][picks[j]])
            legs.append((cell, path_from_core(table, entry_row, int(table.cores[exit_row]))))
    return float(last[n, g]), legs


class TwoLayerPaper:
    """Registry entry ``two_layer_paper``: Steps 1-3 as the paper states them, Step 1 bounded."""

    name = "two_layer_paper"
    label = "Two Layer (paper mode)"
    plot_style = PlotStyle("#17becf", "--", "s")  # cyan, dashed
    is_cc = True
    uses_cells = True
    in_paper_comparison = False
    no_route_reason = "no CC-feasible route over the enumerated top-layer paths"

    def solve(self, snapshot: RoutingSnapshot, prepared: MapRouting, query: RouteQuery) -> Solution:
        result = paper_route(prepared.index, query.start, query.goal, query.max_top_layer_paths)
        return Solution(result.path, result.top_layer_paths, result.truncated)


TWO_LAYER_PAPER = TwoLayerPaper()
