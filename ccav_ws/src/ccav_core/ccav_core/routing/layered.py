"""The cell-layered expansion of a cell map (``LayeredCells``), in which a CC-feasible route is
a walk (``cell_graph``'s module docstring): a CellGraph per cell, the transitions between
cells, and what queries look up in them (``QueryIndex``: turn state -> (cell, local node), the
pieces packed for ``walk_pieces``; ``SegmentCells``: segment -> the cells with a run on it).
``build_layered_cells`` builds it, or updates a previous one at the cost of the changed cells
(``Chunked``, ``changed_items``); ``fastest_cc_route`` is one Dijkstra on it, the CCR optimum.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.cells.types import END_TOLERANCE_M, CellMap
from ccav_core.chunked import Chunked, changed_items
from ccav_core.model.arrays import check_speeds, frozen
from ccav_core.model.road_path import RoadPath
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.best_effort import UncoveredRoad
from ccav_core.routing.cell_graph import (
    CellGraph,
    CellGraphError,
    Leg,
    build_cell_graphs,
    cell_transitions,
)
from ccav_core.routing.cell_graph_kernels import reached_from, walk_pieces

COMPACT_SHARE = 0.125  # a patch over more than this share of the cells is merged into the base


def _piece_columns(graphs: Sequence[CellGraph], with_nodes: bool = False) -> dict[str, NDArray]:
    """The pieces of ``graphs``, graph after graph (``offset[i]``: graph i's first): segment,
    offsets, time, the RI at the head (-1 for a point); ``with_nodes``: also tail and head as
    expanded node ids (graphs numbered one after another)."""
    names = [("segment", np.int64), ("start_m", np.float64), ("end_m", np.float64)]
    names += [("time_s", np.float64)] + ([("tail", np.int64), ("head", np.int64)] * with_nodes)
    columns = {
        name: _concatenate([getattr(g, "piece_" + name) for g in graphs], dtype)
        for name, dtype in names
    }
    columns["head_intersection"] = _concatenate(
        [g.node_intersection[g.piece_head] for g in graphs], np.int64
    )
    sizes = [len(g.piece_tail) for g in graphs]
    columns["offset"] = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    if with_nodes:
        nodes = np.concatenate([[0], np.cumsum([g.n_nodes for g in graphs])]).astype(np.int64)
        shift = np.repeat(nodes[:-1], sizes)
        columns["tail"] += shift
        columns["head"] += shift
    return columns


def _state_entries(graphs: Sequence[CellGraph], cells: NDArray[np.int64]):
    """(turn state, cell, local node) of every RI node of ``graphs`` (cell ids ``cells``),
    sorted by (state, cell)."""
    sizes = np.array([g.n_nodes for g in graphs], np.int64)  # int64 also when empty
    cell = np.repeat(cells, sizes)
    state = _concatenate([g.node_state for g in graphs], np.int64)
    local = np.arange(len(state)) - np.repeat(np.cumsum(sizes) - sizes, sizes)
    keep = state >= 0
    order = np.lexsort((cell[keep], state[keep]))
    return state[keep][order], cell[keep][order], local[keep][order]


@dataclass(frozen=True, eq=False)
class QueryIndex:
    """What queries look up in every cell: turn state -> (cell, local node), and the pieces.
    A *base* covers the cells as built at the last full build; cells rebuilt since
    (``patched``) are looked up in a small *patch* instead, so an update costs only its cells
    (the patch is merged into a new base once it covers COMPACT_SHARE of the cells)."""

    patched: NDArray[np.bool_]  # (k,)
    piece_start: NDArray[np.int64]  # (k,) cell c's first piece in its table (base or patch)
    base_pieces: PieceTable
    patch_pieces: PieceTable
    base_ptr: NDArray[np.int64]  # CSR over turn states of the base entries ...
    base_cell: NDArray[np.int64]
    base_local: NDArray[np.int64]
    patch_state: NDArray[np.int64]  # patch entries sorted by (state, cell)
    patch_cell: NDArray[np.int64]
    patch_local: NDArray[np.int64]

    @classmethod
    def full(cls, graphs: Sequence[CellGraph], n_states: int) -> QueryIndex:
        k = len(graphs)
        pieces = PieceTable.of(graphs)
        state, cell, local = _state_entries(graphs, np.arange(k))
        none = np.zeros(0, np.int64)
        index = cls(
            np.zeros(k, bool),
            pieces.offset[:-1],
            pieces,
            PieceTable.of([]),
            np.searchsorted(state, np.arange(n_states + 1)),
            cell,
            local,
            none,
            none,
            none,
        )
        index.walk(0, none, none, none)  # compile (or load from numba's cache) before a query
        return index

    def patch(self, graphs: Sequence[CellGraph], rebuilt: Sequence[int], n_states: int):
        """The index after ``rebuilt`` cells got new graphs."""
        patched = self.patched.copy()
        patched[list(rebuilt)] = True
        cells = np.flatnonzero(patched)
        if len(cells) > COMPACT_SHARE * len(graphs):
            return QueryIndex.full(graphs, n_states)
        chosen = [graphs[c] for c in cells.tolist()]
        pieces = PieceTable.of(chosen)
        piece_start = self.piece_start.copy()
        piece_start[cells] = pieces.offset[:-1]
        state, cell, local = _state_entries(chosen, cells)
        return QueryIndex(
            patched,
            piece_start,
            self.base_pieces,
            pieces,
            self.base_ptr,
            self.base_cell,
            self.base_local,
            state,
            cell,
            local,
        )

    @property
    def max_cells_per_state(self) -> int:
        """An upper bound on the cells holding one turn state."""
        return int(np.diff(self.base_ptr).max(initial=0)) + int(self.patched.sum())

    def at_state(self, state: int) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """(cells, local nodes) of a turn state in every cell holding it, by cell id."""
        lo, hi = self.base_ptr[state], self.base_ptr[state + 1]
        cells, local = self.base_cell[lo:hi], self.base_local[lo:hi]
        if not len(self.patch_state):
            return cells, local
        keep = ~self.patched[cells]
        lo = np.searchsorted(self.patch_state, state)
        hi = np.searchsorted(self.patch_state, state, side="right")
        cells = np.concatenate([cells[keep], self.patch_cell[lo:hi]])
        local = np.concatenate([local[keep], self.patch_local[lo:hi]])
        order = np.argsort(cells, kind="stable")
        return cells[order], local[order]

    def walk(
        self, start: int, cells: NDArray[np.int64], sizes: NDArray[np.int64], local: NDArray
    ) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]:
        """(RIs passed from ``start``, segments traversed, each piece's time and length) of the
        pieces ``local``,
        the first ``sizes[0]`` of them in cell ``cells[0]``, and so on (``walk_pieces``)."""
        base, patch = self.base_pieces, self.patch_pieces
        return walk_pieces(
            start,
            cells,
            sizes,
            local,
            self.piece_start,
            self.patched,
            base.ids,
            base.numbers,
            patch.ids,
            patch.numbers,
        )


@dataclass(frozen=True, eq=False)
class PieceTable:
    """The pieces of several cell graphs, graph after graph (``offset[i]``: graph i's first),
    packed for ``walk_pieces``: ``ids`` (segment, RI at the head or -1), ``numbers`` (start_m,
    end_m, time_s)."""

    ids: NDArray[np.int64]  # (P, 2)
    numbers: NDArray[np.float64]  # (P, 3)
    offset: NDArray[np.int64]  # (graphs + 1,)

    @classmethod
    def of(cls, graphs: Sequence[CellGraph]) -> PieceTable:
        columns = _piece_columns(graphs)
        return cls.of_columns(columns, columns["offset"])

    @classmethod
    def of_columns(cls, columns: Mapping[str, NDArray], offset: NDArray | None = None):
        """From piece columns (segment, start_m, end_m, time_s, head_intersection); one graph
        unless ``offset`` says where each begins."""
        return cls(
            np.column_stack([columns["segment"], columns["head_intersection"]]).astype(np.int64),
            np.column_stack([columns["start_m"], columns["end_m"], columns["time_s"]]).astype(
                np.float64
            ),
            np.array([0, len(columns["segment"])]) if offset is None else offset,
        )


@dataclass(frozen=True)
class LayeredUpdate:
    """How a LayeredCells differs from the one it was updated from (serial ``parent``): the
    cells with new graphs, and those with new transitions (these and their neighbours)."""

    parent: int
    rebuilt: tuple[int, ...]
    affected: tuple[int, ...]


_SERIALS = itertools.count()


@dataclass(frozen=True, eq=False)
class LayeredCells:
    """The cell-layered expansion of one cell map: a CellGraph per cell and the transitions
    out of each cell (``cell_transitions``); ``update`` when built incrementally."""

    network: RoadNetwork
    esm_speeds_mps: NDArray[np.float64]
    cell_map: CellMap
    graphs: Chunked[CellGraph]
    transitions: Chunked[NDArray[np.int64]]
    update: LayeredUpdate | None = None
    serial: int = field(default_factory=lambda: next(_SERIALS))

    def __setstate__(self, state: dict) -> None:
        """Unpickled (the CLI's snapshot cache) with a serial of this process, so that it is
        never taken for another expansion's parent."""
        self.__dict__.update(state, serial=next(_SERIALS))

    @property
    def gamma_mbps(self) -> float:
        return self.cell_map.gamma_mbps

    @cached_property
    def segment_cells(self) -> SegmentCells:
        """Segment -> the cells with a covered run on it (a superset after updates)."""
        return SegmentCells.full(self.graphs)

    @cached_property
    def query_index(self) -> QueryIndex:
        """RI states -> (cell, local node) and the piece table of ``describe`` (built on
        construction by ``build_layered_cells``; patched, not rebuilt, by an update)."""
        return QueryIndex.full(self.graphs, self.network.turn_states.n_states)

    def cells_at(self, intersection_id: int) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """(cells, local nodes) of the cells containing an RI, by cell id, at the RI's free
        state (state id = RI id): where a trip starts."""
        return self.query_index.at_state(intersection_id)

    def arrivals_at(self, intersection_id: int) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """(cells, local nodes) of every turn state of an RI in every cell containing it: where
        a trip may end (one cell may appear several times)."""
        states_ptr, by_ri = self.network.turn_states.by_intersection
        first, last = states_ptr[intersection_id], states_ptr[intersection_id + 1]
        if last - first == 1:  # the free state only (always so without move restrictions)
            return self.cells_at(intersection_id)
        found = [self.query_index.at_state(q) for q in by_ri[first:last].tolist()]
        return np.concatenate([c for c, _ in found]), np.concatenate([u for _, u in found])

    @cached_property
    def node_offset(self) -> NDArray[np.int64]:
        """Expanded node id of (cell c, local u) = node_offset[c] + u."""
        return np.concatenate([[0], np.cumsum([g.n_nodes for g in self.graphs], dtype=np.int64)])

    def expanded_edges(self) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
        """(tail, head, travel time) of the expansion over expanded node ids, plus terminals:
        RI r has a start terminal N + r (-> its free state in every cell, cost 0) and a goal
        terminal N + n + r (<- each of its states in every cell), N = node_offset[-1], n =
        number of RIs."""
        columns = self.expanded_columns(with_pieces=False)
        return columns["tail"], columns["head"], columns["time_s"]

    def expanded_columns(self, with_pieces: bool = True) -> dict[str, NDArray]:
        """``expanded_edges`` as columns tail, head, time_s, plus (``with_pieces``) segment,
        start_m and end_m of each piece (-1 and NaN for transitions and terminal edges)."""
        offset, n = self.node_offset, self.network.n_intersections
        total = int(offset[-1])
        tails, heads, weights, segments, starts, ends = [], [], [], [], [], []
        for c, (g, t) in enumerate(zip(self.graphs, self.transitions)):
            free_local = np.flatnonzero((g.node_state >= 0) & (g.node_state < n))
            ri_local = np.flatnonzero(g.node_intersection >= 0)
            tails += [offset[c] + g.piece_tail, offset[c] + t[:, 0]]
            heads += [offset[c] + g.piece_head, offset[t[:, 1]] + t[:, 2]]
            tails += [total + g.node_state[free_local], offset[c] + ri_local]
            heads += [offset[c] + free_local, total + n + g.node_intersection[ri_local]]
            others = len(t) + len(free_local) + len(ri_local)
            weights += [g.piece_time_s, np.zeros(others)]
            if with_pieces:
                segments += [g.piece_segment, np.full(others, -1)]
                starts += [g.piece_start_m, np.full(others, np.nan)]
                ends += [g.piece_end_m, np.full(others, np.nan)]
        columns = {
            "tail": _concatenate(tails, np.int64),
            "head": _concatenate(heads, np.int64),
            "time_s": _concatenate(weights, np.float64),
        }
        if with_pieces:
            columns["segment"] = _concatenate(segments, np.int64)
            columns["start_m"] = _concatenate(starts, np.float64)
            columns["end_m"] = _concatenate(ends, np.float64)
        return columns

    def path_of_expanded(self, start: int, expanded: NDArray[np.int64]) -> RoadPath:
        """The RoadPath from RI ``start`` of a walk given by its expanded node ids (terminals
        excluded)."""
        offset = self.node_offset
        cell = np.searchsorted(offset, expanded, side="right") - 1
        local = expanded - offset[cell]
        legs: list[Leg] = []
        cuts = np.flatnonzero(np.diff(cell)) + 1  # a transition between consecutive stays
        for stay in np.split(np.arange(len(expanded)), cuts):
            c = int(cell[stay[0]])
            legs.append((c, self.graphs[c].pieces_along(local[stay])))
        return self.describe(start, legs)

    def describe(self, start: int, legs: Sequence[Leg]) -> RoadPath:
        """The RoadPath of a walk in the expansion from RI ``start``, given as legs inside
        successive cells (consecutive legs meet at a transition)."""
        cells = [c for c, _ in legs]
        sizes = [len(p) for _, p in legs]
        local = np.concatenate([np.zeros(0, np.int64), *(np.asarray(p, np.int64) for _, p in legs)])
        walked = self.query_index.walk(
            int(start), np.array(cells, np.int64), np.array(sizes, np.int64), local
        )
        return _road_path(cells, *walked)

    @cached_property
    def uncovered(self) -> UncoveredRoad:
        """The road outside every cell of the map (best-effort routing's costs)."""
        return UncoveredRoad(self.network, self.esm_speeds_mps, self.cell_map)

    @cached_property
    def segment_covered_fraction(self) -> NDArray[np.float64]:
        """(m,) share of each segment's length inside some cell (union of the covered runs)."""
        length = self.network.segment_length_m
        return frozen(np.clip(1.0 - self.uncovered.uncovered_length_m / length, 0.0, 1.0))

    @cached_property
    def gap_cells(self) -> frozenset[int]:
        """Cells with a core point outside their runs (a handover across an uncovered gap,
        ``handover_tolerance_m`` > 0)."""
        return frozenset(c for c, g in enumerate(self.graphs) if g.gap_points)

    @property
    def has_handover_gaps(self) -> bool:
        """True when CC routes may leave the cells at a handover across a gap."""
        return bool(self.gap_cells)

    @cached_property
    def segment_cc_drivable(self) -> NDArray[np.bool_]:
        """(m,) True where a whole segment can be driven CC-feasibly: a chain of its pieces,
        possibly changing cells at core nodes on it, from its start RI to its end RI."""
        offset, pieces = self.node_offset, _piece_columns(self.graphs, with_nodes=True)
        transitions = [np.zeros((0, 2), np.int64)]
        for c, (g, t) in enumerate(zip(self.graphs, self.transitions)):
            t = t[g.node_segment[t[:, 0]] >= 0]
            transitions.append(np.column_stack([offset[c] + t[:, 0], offset[t[:, 1]] + t[:, 2]]))
        transitions = np.concatenate(transitions)
        node_segment = _concatenate([g.node_segment for g in self.graphs], np.int64)
        return cc_drivable_segments(
            self.network, pieces, node_segment >= 0, transitions[:, 0], transitions[:, 1]
        )


def road_path_of_pieces(
    start: int, cells: Sequence[int], pieces: Mapping[str, NDArray]
) -> RoadPath:
    """The RoadPath of a walk from RI ``start`` over ``pieces`` (columns segment, start_m,
    end_m, time_s, head_intersection, in driving order) through ``cells`` in turn, as
    ``LayeredCells.describe`` makes it (the same walk, over these pieces as one table)."""
    table = PieceTable.of_columns(pieces)
    n = len(table.ids)
    one = np.zeros(1, np.int64)
    walked = walk_pieces(
        int(start), one, np.array([n]), np.arange(n), one, np.zeros(1, np.bool_),
        table.ids, table.numbers, table.ids, table.numbers,
    )  # fmt: skip
    return _road_path(cells, *walked)


def _road_path(
    cells: Sequence[int],
    intersections: NDArray[np.int64],
    segments: NDArray[np.int64],
    time_s: NDArray[np.float64],
    length_m: NDArray[np.float64],
) -> RoadPath:
    """A RoadPath from ``walk_pieces``'s output and the cells of the walk's legs."""
    return RoadPath(
        intersection_ids=tuple(intersections.tolist()),
        segment_ids=tuple(segments.tolist()),
        trip_duration_s=float(time_s.sum()),
        length_m=float(length_m.sum()),
        cell_sequence=tuple(c for i, c in enumerate(cells) if i == 0 or c != cells[i - 1]),
    )


def cc_drivable_segments(
    network: RoadNetwork,
    pieces: Mapping[str, NDArray],
    node_is_point: NDArray[np.bool_],
    transition_tail: NDArray[np.int64],
    transition_head: NDArray[np.int64],
) -> NDArray[np.bool_]:
    """``LayeredCells.segment_cc_drivable`` over expanded node ids: ``pieces`` (segment, tail,
    head, start_m, end_m), whether each node is a point, and the transitions at points."""
    seg, tail, head = pieces["segment"], pieces["tail"], pieces["head"]
    starts = pieces["start_m"] <= END_TOLERANCE_M
    ends = pieces["end_m"] >= network.segment_length_m[seg] - END_TOLERANCE_M
    # Sub-expansion with one copy of each node per segment: a point lies on one segment (it is
    # its own copy, as are the transitions between points); an RI node gets a copy per segment.
    n_nodes = len(node_is_point)
    node, node_seg = np.concatenate([tail, head]), np.concatenate([seg, seg])
    at_ri = ~node_is_point[node]
    copies, copy_of = np.unique(node_seg[at_ri] * n_nodes + node[at_ri], return_inverse=True)
    vertex = node.copy()
    vertex[at_ri] = n_nodes + copy_of
    piece_tail, piece_head = vertex[: len(seg)], vertex[len(seg) :]
    reached = reached_from(
        n_nodes + len(copies),
        np.concatenate([piece_tail, transition_tail]),
        np.concatenate([piece_head, transition_head]),
        piece_tail[starts],
    )
    drivable = np.zeros(network.n_segments, dtype=bool)
    drivable[seg[ends & reached[piece_head]]] = True
    drivable.flags.writeable = False
    return drivable


def build_layered_cells(
    network: RoadNetwork,
    esm_speeds_mps: ArrayLike,
    cell_map: CellMap,
    previous: LayeredCells | None = None,
) -> LayeredCells:
    """The expansion of ``cell_map`` at ``esm_speeds_mps``. With ``previous`` (same network,
    same number of cells), only cells whose GammaCell changed or whose segments' ESM speeds
    changed are rebuilt, and only their transitions and their neighbours' are recomputed; the
    cost is that of those cells (``changed_items``, ``Chunked``), not of the cell count."""
    same_esm = previous is not None and esm_speeds_mps is previous.esm_speeds_mps
    esm = (
        previous.esm_speeds_mps
        if same_esm
        else check_speeds(esm_speeds_mps, network.n_segments, CellGraphError)
    )
    cells = cell_map.cells
    incremental = (
        previous is not None and previous.network is network and len(previous.graphs) == len(cells)
    )
    # Cells equal to the previous map's (the same objects, mostly) were checked then.
    new_cells = (
        changed_items(tuple(previous.cell_map.cells), tuple(cells))
        if incremental
        else range(len(cells))
    )
    if any(cells[i].cell_id != i for i in new_cells):
        raise CellGraphError("cell_map: cells[i].cell_id must equal i")
    if not incremental:
        graphs = Chunked(build_cell_graphs(network, esm, cells))
        lookups: dict[int, dict] = {}
        transitions = Chunked(cell_transitions(graphs, c, lookups) for c in range(len(cells)))
        return _indexed(LayeredCells(network, esm, cell_map, graphs, transitions))
    rebuilt = set(new_cells)
    changed_speed = None if same_esm else previous.esm_speeds_mps != esm
    if changed_speed is not None and changed_speed.any():
        rebuilt.update(previous.segment_cells.cells_of(np.flatnonzero(changed_speed)).tolist())
    rebuilt = sorted(rebuilt)
    graphs = previous.graphs.replaced(
        dict(zip(rebuilt, build_cell_graphs(network, esm, [cells[c] for c in rebuilt])))
    )
    affected = set(rebuilt)
    for c in rebuilt:
        affected.update(previous.graphs[c].core_entry_neighbour.tolist())
        affected.update(graphs[c].core_entry_neighbour.tolist())
    affected = tuple(sorted(a for a in affected if 0 <= a < len(cells)))
    lookups: dict[int, dict] = {}
    transitions = previous.transitions.replaced(
        {c: cell_transitions(graphs, c, lookups) for c in affected}
    )
    update = LayeredUpdate(previous.serial, tuple(rebuilt), affected)
    return _indexed(LayeredCells(network, esm, cell_map, graphs, transitions, update), previous)


def _indexed(layered: LayeredCells, previous: LayeredCells | None = None) -> LayeredCells:
    """Build the query-time indexes and ``segment_cells`` now rather than on first use:
    patched from those of ``previous`` (when ``layered`` is its update), else over every cell."""
    n_states = layered.network.turn_states.n_states
    if previous is not None:
        rebuilt = layered.update.rebuilt
        index = previous.query_index.patch(layered.graphs, rebuilt, n_states)
        layered.__dict__["query_index"] = index  # fills the cached_property
        layered.__dict__["segment_cells"] = previous.segment_cells.added(layered.graphs, rebuilt)
        layered.__dict__["gap_cells"] = previous.gap_cells.difference(rebuilt).union(
            c for c in rebuilt if layered.graphs[c].gap_points
        )
    _ = layered.query_index, layered.segment_cells, layered.gap_cells
    return layered


@dataclass(frozen=True, eq=False)
class SegmentCells:
    """The cells with a covered run on each segment (those a change of its ESM speed rebuilds):
    a base sorted by segment, from the graphs at the last full build, and the run segments of
    the cells rebuilt since. A superset of the current runs (rebuilding a cell whose runs moved
    off a segment changes nothing), so an update costs its cells, not the cell count."""

    base_segment: NDArray[np.int64]
    base_cell: NDArray[np.int64]
    patch_segment: NDArray[np.int64]
    patch_cell: NDArray[np.int64]

    @classmethod
    def full(cls, graphs: Sequence[CellGraph]) -> SegmentCells:
        runs = [g.run_segments for g in graphs]
        segment = _concatenate(runs, np.int64)
        cell = np.repeat(np.arange(len(runs)), [len(r) for r in runs])
        order = np.argsort(segment, kind="stable")
        none = np.zeros(0, np.int64)
        return cls(segment[order], cell[order], none, none)

    def added(self, graphs: Sequence[CellGraph], rebuilt: Sequence[int]) -> SegmentCells:
        """The index after ``rebuilt`` cells got new graphs (merged into a new base once the
        patch exceeds COMPACT_SHARE of it)."""
        runs = [graphs[c].run_segments for c in rebuilt]
        segment = _concatenate([self.patch_segment, *runs], np.int64)
        if len(segment) > COMPACT_SHARE * len(self.base_segment):
            return SegmentCells.full(graphs)
        cell = np.concatenate([self.patch_cell, np.repeat(rebuilt, [len(r) for r in runs])])
        return SegmentCells(self.base_segment, self.base_cell, segment, cell.astype(np.int64))

    def cells_of(self, segments: NDArray[np.int64]) -> NDArray[np.int64]:
        """Sorted ids of the cells with a run on any of ``segments``."""
        lo = np.searchsorted(self.base_segment, segments)
        count = np.searchsorted(self.base_segment, segments, side="right") - lo
        at = np.repeat(lo - np.cumsum(count) + count, count) + np.arange(count.sum())
        patch = self.patch_cell[np.isin(self.patch_segment, segments)]
        return np.unique(np.concatenate([self.base_cell[at], patch]))


def _concatenate(arrays: list[NDArray], dtype: type) -> NDArray:
    """np.concatenate that also takes an empty list."""
    return np.concatenate([np.zeros(0, dtype), *arrays]).astype(dtype, copy=False)


def terminal_walk(
    tail: NDArray[np.int64],
    head: NDArray[np.int64],
    time_s: NDArray[np.float64],
    order: NDArray[np.int64],
    total: int,
    n: int,
    start: int,
    goal: int,
) -> NDArray[np.int64] | None:
    """The expanded nodes of the fastest walk from RI ``start``'s start terminal (``total +
    start``) to ``goal``'s goal terminal (``total + n + goal``), terminals excluded, over the
    edges (tail, head, time_s) taken in ``order`` (by tail, then head); None when there is none."""
    size = total + 2 * n
    return csr_terminal_walk(
        time_s[order],
        head[order],
        np.searchsorted(tail[order], np.arange(size + 1)),
        total,
        n,
        start,
        goal,
    )


def csr_terminal_walk(
    time_s: NDArray[np.float64],
    indices: NDArray[np.int64],
    indptr: NDArray[np.int64],
    total: int,
    n: int,
    start: int,
    goal: int,
) -> NDArray[np.int64] | None:
    """``terminal_walk`` over its edges already as CSR arrays (rows by tail, each by head)."""
    from scipy.sparse import csr_array
    from scipy.sparse.csgraph import dijkstra

    size = total + 2 * n
    graph = csr_array(
        (time_s, indices, indptr), shape=(size, size)
    )  # explicit zeros (transitions, terminals) are zero-cost edges for csgraph
    time_to, pred = dijkstra(graph, indices=total + start, return_predecessors=True)
    if not np.isfinite(time_to[total + n + goal]):
        return None
    nodes = [int(pred[total + n + goal])]
    while pred[nodes[-1]] != total + start:
        nodes.append(int(pred[nodes[-1]]))
    return np.asarray(nodes[::-1], dtype=np.int64)


def fastest_cc_route(layered: LayeredCells, start: int, goal: int) -> RoadPath | None:
    """The fastest CC-feasible route between two RIs by one Dijkstra on the expansion
    (``expanded_edges``: start terminal of ``start`` to goal terminal of ``goal``), None when
    there is none. It is the CCR optimum by definition (the oracle's graph), so it answers one
    query as the two-layer scheme does, without its all-pairs Step 2 tables."""
    if start == goal:
        return None
    tail, head, time_s = layered.expanded_edges()
    offset, n = layered.node_offset, layered.network.n_intersections
    total = int(offset[-1])
    expanded = terminal_walk(tail, head, time_s, np.lexsort((head, tail)), total, n, start, goal)
    if expanded is None:
        return None
    return layered.path_of_expanded(start, expanded)
