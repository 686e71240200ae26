"""What a CC-feasible route is (paper, section III-A), shared by every router mode.

*Locations* are RI turn states (an int: ``RoadNetwork.turn_states``; state r < n is RI r's
free state, so without move restrictions the location is the RI id) and core nodes inside
segments, "points" ((segment_id, offset_m); a point lies on one directed segment, so it needs no
state). The graph G_cell^m of a gamma-rate cell (``CellGraph``) has a node per turn state of
every RI of the cell and per core node of the cell; its edges, *pieces*, are the drivable parts
of segments in the cell: every covered run of a segment (``GammaCell.segments``; a segment of
``full_segments`` is the run [0, length]) is cut at the locations on it (at its end RIs when the
run reaches them and the RI is in the cell, the cell's core nodes inside the run), and
consecutive locations are joined in the segment's direction with weight = piece length / ESM
speed. A piece ending at an RI ends in the state its segment arrives in; a piece starting at an
RI leaves from every state of that RI that allows its segment (the turn-expanded, edge-based
formulation, so every walk uses allowed moves only). A split segment is thus drivable in cell A
from its covered end up to the core node at the overlap midpoint and in cell B from there on.
Segments with ESM speed 0 are not drivable; of parallel pieces between two nodes the fastest is
kept.

*Transitions* are zero-cost moves between cells A and B at a location that A lists as a core
node towards B and B towards A; a core RI is a core location in each of its turn states, so a
handover at an RI keeps the direction the vehicle arrived from (and with it the moves it may
make next). A route is CC-feasible when it is a walk in the cell-layered expansion
(``LayeredCells``): nodes are (location, cell) pairs, pieces inside each layer, transitions
between layers. Routes start at an RI's free state and end in any state of the goal RI; the
start (goal) may lie in any cell containing it.
"""

from __future__ import annotations

import ctypes
import itertools
import operator
import platform
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property, partial
from typing import Generic, TypeVar

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra

from ccav_core.cells.types import END_TOLERANCE_M, CellMap, GammaCell
from ccav_core.errors import CcavError
from ccav_core.model.arrays import check_speeds, frozen
from ccav_core.model.cell_rule import MAX_HANDOVER_TOLERANCE_M
from ccav_core.model.road_path import RoadPath
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.best_effort import UncoveredRoad

Location = int | tuple[int, float]  # an RI turn state, or (segment_id, offset_m) of a point
Leg = tuple[int, Sequence[int]]  # (cell, its local piece ids in driving order); may be empty


# A core point in a handover gap lies at most half the tolerance from each of its two runs.
HANDOVER_REACH_M = 0.5 * MAX_HANDOVER_TOLERANCE_M + END_TOLERANCE_M


class CellGraphError(CcavError):
    """A cell map or ESM the routing graphs cannot be built from."""


@dataclass(frozen=True, eq=False)
class CellGraph:
    """G_cell^m of cell ``cell_id`` with local node ids 0..n_nodes-1 (RI turn states by id, then
    points by segment and offset). Pieces are sorted by (tail, head), one per node pair."""

    cell_id: int
    node_intersection: NDArray[np.int64]  # RI id, -1 for a point
    node_state: NDArray[np.int64]  # turn state id, -1 for a point
    node_segment: NDArray[np.int64]  # -1 for an RI
    node_offset_m: NDArray[np.float64]  # NaN for an RI
    piece_tail: NDArray[np.int64]
    piece_head: NDArray[np.int64]
    piece_segment: NDArray[np.int64]
    piece_start_m: NDArray[np.float64]
    piece_end_m: NDArray[np.float64]
    piece_time_s: NDArray[np.float64]
    core_entry_node: NDArray[np.int64]  # one per CoreNode of the cell: its local node ...
    core_entry_neighbour: NDArray[np.int64]  # ... and the neighbour cell it is shared with
    run_segments: NDArray[np.int64]  # segments with a covered run (their ESM matters)
    gap_points: int = 0  # core points outside the cell's runs (handovers across a gap)

    @property
    def n_nodes(self) -> int:
        return len(self.node_intersection)

    @cached_property
    def core_nodes(self) -> NDArray[np.int64]:
        """Local ids of the core nodes, sorted."""
        return np.unique(self.core_entry_node)

    @cached_property
    def csr(self) -> csr_array:
        """Travel-time adjacency (n_nodes x n_nodes) for scipy.sparse.csgraph."""
        indptr = np.searchsorted(self.piece_tail, np.arange(self.n_nodes + 1))
        return csr_array((self.piece_time_s, self.piece_head, indptr), shape=(self.n_nodes,) * 2)

    @cached_property
    def _piece_keys(self) -> NDArray[np.int64]:
        return self.piece_tail * self.n_nodes + self.piece_head

    def piece_index(self, tail: ArrayLike, head: ArrayLike) -> NDArray[np.int64]:
        """Index of the piece tail -> head for each pair (they must be pieces)."""
        keys = np.asarray(tail, dtype=np.int64) * self.n_nodes + np.asarray(head, dtype=np.int64)
        index = np.searchsorted(self._piece_keys, keys)
        if keys.size and (
            (index >= len(self._piece_keys)).any() or (self._piece_keys[index] != keys).any()
        ):
            raise CellGraphError(f"cell {self.cell_id}: not a piece of the cell graph")
        return index

    def pieces_along(self, nodes: Sequence[int]) -> list[int]:
        """Piece ids of a walk given by its local nodes."""
        nodes = np.asarray(nodes, dtype=np.int64)
        return self.piece_index(nodes[:-1], nodes[1:]).tolist()

    def location(self, node: int) -> Location:
        state = int(self.node_state[node])
        return (
            state if state >= 0 else (int(self.node_segment[node]), float(self.node_offset_m[node]))
        )

    @cached_property
    def core_lookup(self) -> dict[tuple[int, Location], int]:
        """(neighbour cell, location) -> local node, over the cell's core nodes."""
        return {
            (int(b), self.location(int(u))): int(u)
            for u, b in zip(self.core_entry_node.tolist(), self.core_entry_neighbour.tolist())
        }


def build_cell_graphs(
    network: RoadNetwork, esm_speeds_mps: NDArray[np.float64], cells: Sequence[GammaCell]
) -> tuple[CellGraph, ...]:
    """G_cell^m of each cell (see the module docstring), built for all ``cells`` at once."""
    length = network.segment_length_m
    k = len(cells)
    # Flatten the cells' Python objects.
    ri_cell = np.repeat(np.arange(k), [len(c.intersections) for c in cells])
    ri_id = np.fromiter(
        itertools.chain.from_iterable(c.intersections for c in cells), np.int64, len(ri_cell)
    )
    runs = [[(s.segment_id, s.start_m, s.end_m) for s in c.segments] for c in cells]
    for c, cell in enumerate(cells):
        listed = {s for s, _, _ in runs[c]}
        runs[c] += [(s, 0.0, float(length[s])) for s in cell.full_segments - listed]
        runs[c].sort()  # cell_graph_arrays takes runs by (cell, segment, start_m)
    run_cell = np.repeat(np.arange(k), [len(r) for r in runs])
    run_table = np.array([r for rs in runs for r in rs], dtype=np.float64).reshape(-1, 3)
    run_seg = run_table[:, 0].astype(np.int64)
    run_a, run_b = run_table[:, 1], run_table[:, 2]
    core_cell = np.repeat(np.arange(k), [len(c.core_nodes) for c in cells])
    core_table = np.array(
        [
            (
                q.neighbour_cell_id,
                -1 if q.intersection_id is None else q.intersection_id,
                -1 if q.segment_id is None else q.segment_id,
                np.nan if q.offset_m is None else q.offset_m,
            )
            for c in cells
            for q in c.core_nodes
        ],
        dtype=np.float64,
    ).reshape(-1, 4)
    core_neighbour, core_ri, core_seg = (core_table[:, i].astype(np.int64) for i in range(3))
    core_off = core_table[:, 3]
    flat = cell_graph_arrays(
        network,
        esm_speeds_mps,
        k,
        (ri_cell, ri_id),
        (run_cell, run_seg, run_a, run_b),
        (core_cell, core_neighbour, core_ri, core_seg, core_off),
    )
    return flat.graphs([int(c.cell_id) for c in cells])


@dataclass(frozen=True, eq=False)
class CellGraphArrays:
    """The graphs G_cell^m of k cells as one set of arrays (``cell_graph_arrays``): global node
    ids number the nodes cell after cell (each cell's as its CellGraph numbers them), so the
    global id of (cell c, local u) is ``node_start[c] + u``, the expanded node id of
    ``LayeredCells``. Pieces are sorted by (tail, head); core entries are in the cells' order."""

    network: RoadNetwork
    node_start: NDArray[np.int64]  # (k + 1,)
    node_kind: NDArray[np.int64]  # 0: a turn state, 1: a point
    node_id: NDArray[np.int64]  # turn state, or segment of a point
    node_off: NDArray[np.float64]  # offset of a point, 0 for a turn state
    node_gap: NDArray[np.bool_]  # a point outside its cell's runs (a handover across a gap)
    tail: NDArray[np.int64]
    head: NDArray[np.int64]
    seg: NDArray[np.int64]
    start_m: NDArray[np.float64]
    end_m: NDArray[np.float64]
    time_s: NDArray[np.float64]
    core_cell: NDArray[np.int64]
    core_node: NDArray[np.int64]  # global node of each core entry
    core_neighbour: NDArray[np.int64]
    run_cell: NDArray[np.int64]
    run_seg: NDArray[np.int64]

    @property
    def n_cells(self) -> int:
        return len(self.node_start) - 1

    @cached_property
    def node_intersection(self) -> NDArray[np.int64]:
        """RI of each node, -1 for a point."""
        states = self.network.turn_states.state_intersection
        return np.where(
            self.node_kind == 0, states[np.where(self.node_kind == 0, self.node_id, 0)], -1
        )

    def graphs(self, cell_ids: Sequence[int]) -> tuple[CellGraph, ...]:
        """The CellGraph of each cell (cell c has cell id ``cell_ids[c]``)."""
        k, node_start = self.n_cells, self.node_start
        piece_start = np.searchsorted(self.tail, node_start)
        core_start = np.searchsorted(self.core_cell, np.arange(k + 1))
        run_start = np.searchsorted(self.run_cell, np.arange(k + 1))
        is_ri_all = self.node_kind == 0
        graphs = []
        for c in range(k):
            nodes = slice(node_start[c], node_start[c + 1])
            pieces = slice(piece_start[c], piece_start[c + 1])
            cores = slice(core_start[c], core_start[c + 1])
            base = node_start[c]
            is_ri, node_id = is_ri_all[nodes], self.node_id[nodes]
            graphs.append(
                CellGraph(
                    cell_id=int(cell_ids[c]),
                    node_intersection=frozen(self.node_intersection[nodes]),
                    node_state=frozen(np.where(is_ri, node_id, -1)),
                    node_segment=frozen(np.where(is_ri, -1, node_id)),
                    node_offset_m=frozen(np.where(is_ri, np.nan, self.node_off[nodes])),
                    piece_tail=frozen(self.tail[pieces] - base),
                    piece_head=frozen(self.head[pieces] - base),
                    piece_segment=frozen(self.seg[pieces]),
                    piece_start_m=frozen(self.start_m[pieces]),
                    piece_end_m=frozen(self.end_m[pieces]),
                    piece_time_s=frozen(self.time_s[pieces]),
                    core_entry_node=frozen(self.core_node[cores] - base),
                    core_entry_neighbour=frozen(self.core_neighbour[cores]),
                    run_segments=frozen(np.unique(self.run_seg[run_start[c] : run_start[c + 1]])),
                    gap_points=int(np.count_nonzero(self.node_gap[nodes])),
                )
            )
        return tuple(graphs)


def cell_graph_arrays(
    network: RoadNetwork,
    esm_speeds_mps: NDArray[np.float64],
    k: int,
    intersections: tuple[NDArray[np.int64], NDArray[np.int64]],
    runs: tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]],
    core: tuple[NDArray[np.int64], ...],
) -> CellGraphArrays:
    """G_cell^m of k cells given as arrays (see the module docstring): ``intersections`` (cell,
    RI) rows; ``runs`` (cell, segment, start_m, end_m) of the covered runs (a full segment is
    its run [0, length]), sorted by (cell, segment, start_m) as a ``CellTable``'s are; ``core``
    (cell, neighbour cell, RI or -1, segment or -1, offset_m or NaN) of the core nodes, sorted
    by cell. One compiled call (``_graph_arrays``)."""
    run_cell, run_seg, run_a, run_b = runs
    check_cell_ids(network, intersections[1], run_seg, core[2], core[3])
    states = network.turn_states
    ptr, by_ri = states.by_intersection
    # Contiguous copies: numba compiles one specialisation per array layout, so a strided
    # column (or an empty one, which is contiguous) would make callers compile another.
    ints = partial(np.ascontiguousarray, dtype=np.int64)
    floats = partial(np.ascontiguousarray, dtype=np.float64)
    arrays = _graph_arrays(
        k,
        *map(ints, intersections),
        ints(run_cell),
        ints(run_seg),
        floats(run_a),
        floats(run_b),
        *map(ints, core[:4]),
        floats(core[4]),
        floats(esm_speeds_mps),
        network.segment_length_m,
        network.segment_from,
        states.segment_arrival_state,
        states.departure_ptr,
        states.departure_state,
        ptr,
        by_ri,
        states.n_states,
    )
    return CellGraphArrays(network, *arrays, run_cell, run_seg)


def check_cell_ids(
    network: RoadNetwork,
    ri_id: NDArray[np.int64],
    run_seg: NDArray[np.int64],
    core_ri: NDArray[np.int64],
    core_seg: NDArray[np.int64],
) -> None:
    """Raise CellGraphError unless the cells' RIs, runs' segments and core nodes (an RI, or a
    segment when the RI is -1) are ids of the road network."""
    n, m = network.n_intersections, network.n_segments
    if (
        ((run_seg < 0) | (run_seg >= m)).any()
        or ((ri_id < 0) | (ri_id >= n)).any()
        or (core_ri >= n).any()
        or (core_seg >= m).any()
        or ((core_ri < 0) & (core_seg < 0)).any()
    ):
        raise CellGraphError("cell map: RI or segment ids outside the road network")


def cell_transitions(graphs: Sequence[CellGraph], cell: int) -> NDArray[np.int64]:
    """Transitions out of ``cell``, (T, 3) rows (local node, neighbour cell, neighbour's local
    node): core nodes the neighbour lists towards ``cell`` at the same location."""
    graph = graphs[cell]
    rows = set()
    for u, b in zip(graph.core_entry_node.tolist(), graph.core_entry_neighbour.tolist()):
        if 0 <= b < len(graphs) and b != cell:
            v = graphs[b].core_lookup.get((cell, graph.location(u)))
            if v is not None:
                rows.add((u, b, v))
    return frozen(np.array(sorted(rows), dtype=np.int64).reshape(-1, 3))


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
        the first ``sizes[0]`` of them in cell ``cells[0]``, and so on (``_walk``)."""
        base, patch = self.base_pieces, self.patch_pieces
        return _walk(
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


@njit(cache=True, nogil=True)
def _walk(
    start,
    cells,
    sizes,
    local,
    piece_start,
    patched,
    base_ids,
    base_numbers,
    patch_ids,
    patch_numbers,
):
    """The RIs passed and the segments traversed by a sequence of pieces (a traversal split
    between cells is one: the same segment, the next piece starting where the last ended),
    and each piece's time and length (summed by the caller, with numpy's summation like every
    other route's); piece rows as in ``PieceTable``."""
    count = len(local)
    intersections = np.empty(count + 1, np.int64)
    segments = np.empty(count, np.int64)
    time_s, length_m = np.empty(count), np.empty(count)
    intersections[0], n_ris, n_segments = start, 1, 0
    last_segment, last_end_m, p = -1, 0.0, 0
    for leg in range(len(cells)):
        c = cells[leg]
        ids, numbers = (patch_ids, patch_numbers) if patched[c] else (base_ids, base_numbers)
        for _ in range(sizes[leg]):
            row = piece_start[c] + local[p]
            segment, head = ids[row, 0], ids[row, 1]
            start_m, end_m = numbers[row, 0], numbers[row, 1]
            if segment != last_segment or abs(start_m - last_end_m) > END_TOLERANCE_M:
                segments[n_segments] = segment
                n_segments += 1
            last_segment, last_end_m = segment, end_m
            if head >= 0:
                intersections[n_ris] = head
                n_ris += 1
            time_s[p], length_m[p] = numbers[row, 2], end_m - start_m
            p += 1
    return intersections[:n_ris], segments[:n_segments], time_s, length_m


@dataclass(frozen=True, eq=False)
class PieceTable:
    """The pieces of several cell graphs, graph after graph (``offset[i]``: graph i's first),
    packed for ``_walk``: ``ids`` (segment, RI at the head or -1), ``numbers`` (start_m,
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
        columns = self.expanded_columns()
        return columns["tail"], columns["head"], columns["time_s"]

    def expanded_columns(self) -> dict[str, NDArray]:
        """``expanded_edges`` as columns tail, head, time_s, plus segment, start_m and end_m
        of each piece (-1 and NaN for transitions and terminal edges)."""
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
            weights += [g.piece_time_s, np.zeros(len(t) + len(free_local) + len(ri_local))]
            segments += [g.piece_segment, np.full(len(t) + len(free_local) + len(ri_local), -1)]
            starts += [g.piece_start_m, np.full(len(t) + len(free_local) + len(ri_local), np.nan)]
            ends += [g.piece_end_m, np.full(len(t) + len(free_local) + len(ri_local), np.nan)]
        return {
            "tail": _concatenate(tails, np.int64),
            "head": _concatenate(heads, np.int64),
            "time_s": _concatenate(weights, np.float64),
            "segment": _concatenate(segments, np.int64),
            "start_m": _concatenate(starts, np.float64),
            "end_m": _concatenate(ends, np.float64),
        }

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
    walked = _walk(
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
    """A RoadPath from ``_walk``'s output and the cells of the walk's legs."""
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
    reached = _reached_from(
        n_nodes + len(copies),
        np.concatenate([piece_tail, transition_tail]),
        np.concatenate([piece_head, transition_head]),
        piece_tail[starts],
    )
    drivable = np.zeros(network.n_segments, dtype=bool)
    drivable[seg[ends & reached[piece_head]]] = True
    drivable.flags.writeable = False
    return drivable


@njit(cache=True, nogil=True)
def _reached_from(
    size: int, tail: NDArray[np.int64], head: NDArray[np.int64], sources: NDArray[np.int64]
) -> NDArray[np.bool_]:
    """(size,) whether each node of the directed graph tail[i] -> head[i] is reachable from
    some source (sources included): a depth-first search on its CSR (compiled: one small graph
    per cell map)."""
    start = np.zeros(size + 1, np.int64)
    for t in tail:
        start[t + 1] += 1
    start = np.cumsum(start)
    fill = start[:-1].copy()
    adjacent = np.empty(len(tail), np.int64)
    for e in range(len(tail)):
        adjacent[fill[tail[e]]] = head[e]
        fill[tail[e]] += 1
    reached = np.zeros(size, np.bool_)
    stack = np.empty(size + len(sources), np.int64)
    top = 0
    for s in sources:
        if not reached[s]:
            reached[s] = True
            stack[top] = s
            top += 1
    while top:
        top -= 1
        u = stack[top]
        for e in range(start[u], start[u + 1]):
            v = adjacent[e]
            if not reached[v]:
                reached[v] = True
                stack[top] = v
                top += 1
    return reached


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
        transitions = Chunked(cell_transitions(graphs, c) for c in range(len(cells)))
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
    transitions = previous.transitions.replaced({c: cell_transitions(graphs, c) for c in affected})
    update = LayeredUpdate(previous.serial, tuple(rebuilt), affected)
    return _indexed(LayeredCells(network, esm, cell_map, graphs, transitions, update), previous)


T = TypeVar("T")
CHUNK_BITS = 8  # Chunked: 2**CHUNK_BITS items per chunk


class Chunked(Sequence[T], Generic[T]):
    """An immutable sequence stored as a tuple of chunks of 2**CHUNK_BITS items. ``replaced``
    copies only the chunks it changes and shares the others, so updating a few of 10^4-10^5
    per-cell objects costs those chunks: a tuple copy would write every item's reference
    count (a cache miss per cell object)."""

    __slots__ = ("_chunks", "_length")

    def __init__(self, items: Iterable[T] = ()):
        items = tuple(items)
        size = 1 << CHUNK_BITS
        self._chunks = tuple(items[i : i + size] for i in range(0, len(items), size))
        self._length = len(items)

    def __len__(self) -> int:
        return self._length

    def __getitem__(self, index):
        if isinstance(index, slice):
            return tuple(self)[index]
        index = operator.index(index)
        if index < 0:
            index += self._length
        if not 0 <= index < self._length:
            raise IndexError("Chunked index out of range")
        return self._chunks[index >> CHUNK_BITS][index & ((1 << CHUNK_BITS) - 1)]

    def __iter__(self) -> Iterator[T]:
        return itertools.chain.from_iterable(self._chunks)

    def __repr__(self) -> str:
        return f"Chunked(<{self._length} items>)"

    def replaced(self, items: Mapping[int, T]) -> Chunked[T]:
        """A copy with ``items[i]`` at position i (0 <= i < len), sharing untouched chunks."""
        chunks = list(self._chunks)
        edited: dict[int, list] = {}
        for index, item in items.items():
            if not 0 <= index < self._length:
                raise IndexError("Chunked index out of range")
            chunk = index >> CHUNK_BITS
            if chunk not in edited:
                edited[chunk] = list(chunks[chunk])
            edited[chunk][index & ((1 << CHUNK_BITS) - 1)] = item
        for chunk, values in edited.items():
            chunks[chunk] = tuple(values)
        copy = Chunked.__new__(Chunked)
        copy._chunks, copy._length = tuple(chunks), self._length
        return copy


def _tuple_addresses(items: tuple) -> NDArray[np.uintp]:
    """The items' addresses (CPython's ``id``), read from the tuple's own item array: no item
    is touched (iterating writes each item's reference count)."""
    array = (ctypes.c_size_t * len(items)).from_address(id(items) + tuple.__basicsize__)
    return np.ctypeslib.as_array(array) if len(items) else np.zeros(0, np.uintp)


def _reads_tuple_addresses() -> bool:
    """Whether ``_tuple_addresses`` reads this interpreter's tuples right (CPython layout)."""
    if platform.python_implementation() != "CPython":
        return False
    probe = tuple(object() for _ in range(3))
    return _tuple_addresses(probe).tolist() == [id(item) for item in probe]


_TUPLE_ADDRESSES = _reads_tuple_addresses()


def changed_items(old: tuple, new: tuple) -> list[int]:
    """Positions where two tuples of equal length hold unequal items. Candidates are the
    positions holding different objects, found by comparing the tuples' item addresses in
    bulk (on CPython; elsewhere every position); only those items are compared by value."""
    if old is new:
        return []
    if _TUPLE_ADDRESSES:
        candidates = np.flatnonzero(_tuple_addresses(old) != _tuple_addresses(new)).tolist()
    else:
        candidates = range(len(new))
    return [i for i in candidates if old[i] is not new[i] and old[i] != new[i]]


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


@njit(cache=True, nogil=True)
def _state_node(keys: NDArray[np.int64], key_node: NDArray[np.int64], key: int) -> int:
    """The node of (cell, state) ``key`` (``_graph_arrays``' sorted keys), -1 when none."""
    j = np.searchsorted(keys, key)
    return key_node[j] if j < len(keys) and keys[j] == key else -1


@njit(cache=True, nogil=True)
def _stable_order(primary: NDArray[np.int64], secondary: NDArray[np.float64]) -> NDArray[np.int64]:
    """``np.lexsort((secondary, primary))``: by primary, then secondary, then position."""
    order = np.argsort(secondary, kind="mergesort")
    return order[np.argsort(primary[order], kind="mergesort")]


@njit(cache=True, nogil=True)
def _insertion_sort(order, primary, secondary, lo, hi):  # fmt: skip
    """Sort ``order[lo:hi]`` stably by (primary, secondary) of its items (short ranges)."""
    for i in range(lo + 1, hi):
        item = order[i]
        j = i - 1
        while j >= lo and (
            primary[order[j]] > primary[item]
            or (primary[order[j]] == primary[item] and secondary[order[j]] > secondary[item])
        ):
            order[j + 1] = order[j]
            j -= 1
        order[j + 1] = item


@njit(cache=True, nogil=True)
def _graph_arrays(
    k, ri_cell, ri_id, run_cell, run_seg, run_a, run_b, core_cell, core_neighbour, core_ri,
    core_seg, core_off, esm_speeds_mps, length_m, segment_from, arrival_state, departure_ptr,
    departure_state, state_ptr, by_ri, n_states,
):  # fmt: skip
    """``cell_graph_arrays`` as one compiled call: nodes in (cell, kind, id, offset) order,
    pieces sorted by (tail, head), the fastest of parallel ones kept."""
    # Nodes: the turn states of each cell's RIs and core RIs, then its core points by
    # (segment, offset), unique. The (cell, state) pairs that exist are the sorted keys
    # cell * n_states + state (memory grows with them, not with cells x states).
    n_keys, n_core = 0, 0
    for i in range(len(ri_id)):
        n_keys += state_ptr[ri_id[i] + 1] - state_ptr[ri_id[i]]
    for i in range(len(core_ri)):
        if core_ri[i] < 0:
            n_core += 1
        else:
            n_core += state_ptr[core_ri[i] + 1] - state_ptr[core_ri[i]]
    keys = np.empty(n_keys + n_core, dtype=np.int64)
    n_keys = 0
    for i in range(len(ri_id)):
        for p in range(state_ptr[ri_id[i]], state_ptr[ri_id[i] + 1]):
            keys[n_keys] = ri_cell[i] * n_states + by_ri[p]
            n_keys += 1
    for i in range(len(core_ri)):
        if core_ri[i] >= 0:
            for p in range(state_ptr[core_ri[i]], state_ptr[core_ri[i] + 1]):
                keys[n_keys] = core_cell[i] * n_states + by_ri[p]
                n_keys += 1
    keys = np.unique(keys[:n_keys])
    key_node = np.empty(len(keys), dtype=np.int64)  # node of each (cell, state) key
    points = np.flatnonzero(core_ri < 0)
    point_order = points[_stable_order(core_cell[points] * len(length_m) + core_seg[points],
                                       core_off[points])]  # fmt: skip
    n_nodes_max = len(keys) + len(points)
    node_cell = np.empty(n_nodes_max, dtype=np.int64)
    node_kind = np.empty(n_nodes_max, dtype=np.int64)
    node_id = np.empty(n_nodes_max, dtype=np.int64)
    node_off = np.zeros(n_nodes_max, dtype=np.float64)
    point_node = np.empty(len(core_ri), dtype=np.int64)  # node of each core point
    node_start = np.empty(k + 1, dtype=np.int64)
    n_nodes, q, j = 0, 0, 0
    for c in range(k):
        node_start[c] = n_nodes
        while j < len(keys) and keys[j] // n_states == c:
            node_cell[n_nodes], node_kind[n_nodes], node_id[n_nodes] = c, 0, keys[j] % n_states
            key_node[j] = n_nodes
            n_nodes += 1
            j += 1
        while q < len(point_order) and core_cell[point_order[q]] == c:
            i = point_order[q]
            if not (
                n_nodes > node_start[c]
                and node_kind[n_nodes - 1] == 1
                and node_id[n_nodes - 1] == core_seg[i]
                and node_off[n_nodes - 1] == core_off[i]
            ):
                node_cell[n_nodes], node_kind[n_nodes], node_id[n_nodes] = c, 1, core_seg[i]
                node_off[n_nodes] = core_off[i]
                n_nodes += 1
            point_node[i] = n_nodes - 1
            q += 1
    node_start[k] = n_nodes
    node_cell, node_kind = node_cell[:n_nodes], node_kind[:n_nodes]
    node_id, node_off = node_id[:n_nodes], node_off[:n_nodes]
    # Core entries (a core RI once per turn state, in place), in the cells' order.
    out_core_cell = np.empty(n_core, dtype=np.int64)
    out_core_node = np.empty(n_core, dtype=np.int64)
    out_core_neighbour = np.empty(n_core, dtype=np.int64)
    e = 0
    for i in range(len(core_ri)):
        if core_ri[i] < 0:
            out_core_cell[e], out_core_node[e] = core_cell[i], point_node[i]
            out_core_neighbour[e] = core_neighbour[i]
            e += 1
        else:
            for p in range(state_ptr[core_ri[i]], state_ptr[core_ri[i] + 1]):
                out_core_cell[e] = core_cell[i]
                out_core_node[e] = _state_node(keys, key_node, core_cell[i] * n_states + by_ri[p])
                out_core_neighbour[e] = core_neighbour[i]
                e += 1
    # Locations on each run: the RI ends it reaches and the points inside it, by offset.
    n_runs = len(run_seg)
    point_run = np.full(n_nodes, -1, dtype=np.int64)
    node_gap = np.zeros(n_nodes, dtype=np.bool_)
    run_points = np.zeros(n_runs + 1, dtype=np.int64)
    for u in range(n_nodes):
        if node_kind[u] != 1:
            continue
        lo, hi = 0, n_runs  # the last run at or before (cell, segment, offset + tolerance)
        while lo < hi:
            middle = (lo + hi) // 2
            before = run_cell[middle] < node_cell[u] or (
                run_cell[middle] == node_cell[u]
                and (
                    run_seg[middle] < node_id[u]
                    or (
                        run_seg[middle] == node_id[u]
                        and run_a[middle] - END_TOLERANCE_M <= node_off[u]
                    )
                )
            )
            if before:
                lo = middle + 1
            else:
                hi = middle
        r = lo - 1
        if not (
            r >= 0
            and run_cell[r] == node_cell[u]
            and run_seg[r] == node_id[u]
            and node_off[u] <= run_b[r] + END_TOLERANCE_M
        ):
            # In a handover gap (``handover_tolerance_m``): the nearest run of its cell on
            # its segment, within half the largest tolerance.
            r, reach = -1, HANDOVER_REACH_M
            for near in (lo - 1, lo):
                if (
                    0 <= near < n_runs
                    and run_cell[near] == node_cell[u]
                    and run_seg[near] == node_id[u]
                ):
                    gap = max(run_a[near] - node_off[u], node_off[u] - run_b[near])
                    if gap <= reach:
                        r, reach = near, gap
            node_gap[u] = r >= 0
        if r >= 0:
            point_run[u] = r
            run_points[r + 1] += 1
    run_points = np.cumsum(run_points)
    n_at_max = 2 * n_runs + run_points[n_runs]
    at_off = np.empty(n_at_max, dtype=np.float64)
    at_node = np.empty(n_at_max, dtype=np.int64)
    at_kind = np.empty(n_at_max, dtype=np.int64)  # 0 start, 1 point, 2 end: the tie order
    at_run = np.empty(n_at_max, dtype=np.int64)
    at_start = np.empty(n_runs + 1, dtype=np.int64)
    fill = run_points.copy()  # point entries are written run by run below
    point_at = np.empty(run_points[n_runs], dtype=np.int64)
    for u in range(n_nodes):
        if point_run[u] >= 0:
            point_at[fill[point_run[u]]] = u
            fill[point_run[u]] += 1
    n_at = 0
    for r in range(n_runs):
        at_start[r] = n_at
        s = run_seg[r]
        node = _state_node(keys, key_node, run_cell[r] * n_states + segment_from[s])
        if run_a[r] <= END_TOLERANCE_M and node >= 0:
            at_off[n_at], at_node[n_at], at_kind[n_at], at_run[n_at] = 0.0, node, 0, r
            n_at += 1
        for j in range(run_points[r], run_points[r + 1]):
            u = point_at[j]
            at_off[n_at], at_node[n_at], at_kind[n_at], at_run[n_at] = node_off[u], u, 1, r
            n_at += 1
        node = _state_node(keys, key_node, run_cell[r] * n_states + arrival_state[s])
        if run_b[r] >= length_m[s] - END_TOLERANCE_M and node >= 0:
            at_off[n_at], at_node[n_at], at_kind[n_at], at_run[n_at] = length_m[s], node, 2, r
            n_at += 1
    at_start[n_runs] = n_at
    order = np.arange(n_at)
    tie = at_kind * n_nodes + at_node  # ties: starts, points (by node), ends
    for r in range(n_runs):
        _insertion_sort(order, at_off, tie, at_start[r], at_start[r + 1])
    at_off, at_node, at_run = at_off[order], at_node[order], at_run[order]
    # Pieces between consecutive locations of a run, then their copies leaving an RI from its
    # other turn states allowing the segment.
    n_max = n_at
    for j in range(n_at - 1):
        if node_kind[at_node[j]] == 0:
            s = run_seg[at_run[j]]
            n_max += departure_ptr[s + 1] - departure_ptr[s]
    tail = np.empty(n_max, dtype=np.int64)
    head = np.empty(n_max, dtype=np.int64)
    seg_of = np.empty(n_max, dtype=np.int64)
    start_m = np.empty(n_max, dtype=np.float64)
    end_m = np.empty(n_max, dtype=np.float64)
    time_s = np.empty(n_max, dtype=np.float64)
    n_pieces = 0
    for j in range(n_at - 1):
        if at_run[j + 1] != at_run[j] or at_node[j + 1] == at_node[j]:
            continue
        s = run_seg[at_run[j]]
        speed = esm_speeds_mps[s]
        if not speed > 0:
            continue
        tail[n_pieces], head[n_pieces], seg_of[n_pieces] = at_node[j], at_node[j + 1], s
        start_m[n_pieces], end_m[n_pieces] = at_off[j], at_off[j + 1]
        time_s[n_pieces] = (at_off[j + 1] - at_off[j]) / speed
        n_pieces += 1
    n_own = n_pieces
    for q in range(n_own):
        if node_kind[tail[q]] != 0:
            continue
        s = seg_of[q]
        for p in range(departure_ptr[s], departure_ptr[s + 1]):
            if departure_state[p] == segment_from[s]:
                continue
            key = node_cell[tail[q]] * n_states + departure_state[p]
            tail[n_pieces] = _state_node(keys, key_node, key)
            head[n_pieces], seg_of[n_pieces] = head[q], s
            start_m[n_pieces], end_m[n_pieces], time_s[n_pieces] = start_m[q], end_m[q], time_s[q]
            n_pieces += 1
    # The fastest piece per node pair, sorted by (tail, head): by tail (a stable counting
    # sort; a tail is -1 where a state is in no cell), then by (head, time) within a tail.
    by_tail = np.zeros(n_nodes + 2, dtype=np.int64)
    for q in range(n_pieces):
        by_tail[tail[q] + 2] += 1
    by_tail = np.cumsum(by_tail)
    order = np.empty(n_pieces, dtype=np.int64)
    fill = by_tail.copy()
    for q in range(n_pieces):
        order[fill[tail[q] + 1]] = q
        fill[tail[q] + 1] += 1
    for t in range(n_nodes + 1):
        _insertion_sort(order, head, time_s, by_tail[t], by_tail[t + 1])
    keep = np.empty(n_pieces, dtype=np.int64)
    n_keep = 0
    for j in range(n_pieces):
        q = order[j]
        if j == 0 or tail[q] != tail[order[j - 1]] or head[q] != head[order[j - 1]]:
            keep[n_keep] = q
            n_keep += 1
    keep = keep[:n_keep]
    return (
        node_start,
        node_kind,
        node_id,
        node_off,
        node_gap,
        tail[keep],
        head[keep],
        seg_of[keep],
        start_m[keep],
        end_m[keep],
        time_s[keep],
        out_core_cell,
        out_core_node,
        out_core_neighbour,
    )
