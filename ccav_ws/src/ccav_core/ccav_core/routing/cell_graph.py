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
(``layered.LayeredCells``): nodes are (location, cell) pairs, pieces inside each layer, transitions
between layers. Routes start at an RI's free state and end in any state of the goal RI; the
start (goal) may lie in any cell containing it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, partial
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.cells.types import GammaCell
from ccav_core.errors import CcavError
from ccav_core.model.arrays import frozen
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.cell_graph_kernels import graph_arrays

if TYPE_CHECKING:
    from scipy.sparse import csr_array

Location = int | tuple[int, float]  # an RI turn state, or (segment_id, offset_m) of a point
Leg = tuple[int, Sequence[int]]  # (cell, its local piece ids in driving order); may be empty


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

    @property
    def csr(self) -> csr_array:
        """Travel-time adjacency (n_nodes x n_nodes) for scipy.sparse.csgraph, made on each use
        (kept for every cell of a city, scipy's objects would cost more than the pieces)."""
        from scipy.sparse import csr_array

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

    @property
    def core_lookup(self) -> dict[tuple[int, Location], int]:
        """(neighbour cell, location) -> local node, over the cell's core nodes (made on each
        use: ``cell_transitions`` keeps them while it needs them)."""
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
    # Flatten the cells' columns.
    ri_cell = np.repeat(np.arange(k), [len(c.intersections) for c in cells])
    ri_id = np.concatenate([c.intersections.ids for c in cells] + [np.zeros(0, np.int64)])
    n_listed = [len(c.segments) for c in cells]
    listed_seg = np.concatenate([c.segments.segment_id for c in cells] + [np.zeros(0, np.int64)])
    listed_a = np.concatenate([c.segments.start_m for c in cells] + [np.zeros(0)])
    listed_b = np.concatenate([c.segments.end_m for c in cells] + [np.zeros(0)])
    full = [np.setdiff1d(c.full_segments.ids, c.segments.segment_id) for c in cells]
    full_seg = np.concatenate(full + [np.zeros(0, np.int64)])
    run_cell = np.concatenate(
        [np.repeat(np.arange(k), n_listed), np.repeat(np.arange(k), [len(f) for f in full])]
    )
    run_seg = np.concatenate([listed_seg, full_seg])  # a full segment's run is [0, length]
    run_a = np.concatenate([listed_a, np.zeros(len(full_seg))])
    run_b = np.concatenate([listed_b, length[full_seg]])
    order = np.lexsort((run_b, run_a, run_seg, run_cell))  # cell_graph_arrays' order
    run_cell, run_seg, run_a, run_b = run_cell[order], run_seg[order], run_a[order], run_b[order]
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
    by cell. One compiled call (``graph_arrays``)."""
    run_cell, run_seg, run_a, run_b = runs
    check_cell_ids(network, intersections[1], run_seg, core[2], core[3])
    states = network.turn_states
    ptr, by_ri = states.by_intersection
    # Contiguous copies: numba compiles one specialisation per array layout, so a strided
    # column (or an empty one, which is contiguous) would make callers compile another.
    ints = partial(np.ascontiguousarray, dtype=np.int64)
    floats = partial(np.ascontiguousarray, dtype=np.float64)
    arrays = graph_arrays(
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


def cell_transitions(
    graphs: Sequence[CellGraph], cell: int, lookups: dict[int, dict] | None = None
) -> NDArray[np.int64]:
    """Transitions out of ``cell``, (T, 3) rows (local node, neighbour cell, neighbour's local
    node): core nodes the neighbour lists towards ``cell`` at the same location. ``lookups``
    holds the neighbours' ``core_lookup``s as they are made (one for the cells of a build)."""
    graph = graphs[cell]
    lookups = {} if lookups is None else lookups
    rows = set()
    for u, b in zip(graph.core_entry_node.tolist(), graph.core_entry_neighbour.tolist()):
        if 0 <= b < len(graphs) and b != cell:
            if b not in lookups:
                lookups[b] = graphs[b].core_lookup
            v = lookups[b].get((cell, graph.location(u)))
            if v is not None:
                rows.add((u, b, v))
    return frozen(np.array(sorted(rows), dtype=np.int64).reshape(-1, 3))
