"""gamma-rate cells from covered bins (paper, section II-B).

A BS's bins are *covered* for gamma when P(rate > gamma) >= 1 - epsilon, judged at the speed the
effective speed map (ESM) gives each segment. Cells are connected components of the bin
adjacency graph of one BS's covered bins:

- nodes: bins, RIs and one node for the BS's location;
- consecutive bins of a segment are adjacent when both are covered;
- a segment's first (last) bin is adjacent to its start (end) RI when the bin is covered, so an
  RI belongs to a region exactly when one of the end bins touching it does (the bin's closed
  interval contains the RI) and joins all covered end bins around it;
- the BS node is adjacent to each covered *anchor* bin: the bins under the BS's nearest road
  point (every segment within 1 m of the nearest distance, both directions, all segments at an RI).

Connectivity is undirected (weak): a one-way segment connects its RIs either way. Which
components are cells is the *cell rule* (``CellRule``):

- ``coverage`` (the default): every component is a cell, so a BS may have several cells (or
  none) and every covered metre lies in some cell;
- ``paper``: the paper's condition 2, the one component holding the BS node (empty when no
  anchor bin is covered): exactly one cell per BS, cell id = BS id. With it a larger covered
  set never shrinks a cell, so gamma1 < gamma2 gives nested cells.

With either rule a larger covered set never shrinks the union of the cells. The components are
found on the bin graph contracted to its *covered runs* (maximal runs of a BS's covered bins
within a segment, ``CoveredRuns``): a run is connected inside, so it is the unit of membership,
and only the runs touching an RI or holding an anchor bin have edges. Cells are numbered by
(BS, first bin of their first run). The routing experiment builds cells from runs tabulated
per speed class (``build_from_runs``); ``build`` finds the runs of a mask first. Both go
through the same code.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.types import (
    END_TOLERANCE_M,
    CellMap,
    CoreNode,
    GammaCell,
    IdSet,
    RateMapError,
    SegmentRuns,
)
from ccav_core.kernels import kernel
from ccav_core.model.arrays import frozen
from ccav_core.model.cell_rule import DEFAULT_CELL_RULE, CellRule, cell_rule, handover_tolerance

ANCHOR_TOLERANCE_M = 1.0


@dataclass(frozen=True)
class CoveredRuns:
    """Maximal runs of covered bins within segments, per BS: run i is bins ``first[i]`` to
    ``last[i]`` of BS ``bs[i]``, sorted by (BS, first bin)."""

    bs: NDArray[np.int64]
    first: NDArray[np.int64]
    last: NDArray[np.int64]


@dataclass(frozen=True)
class CellTable:
    """Every cell of a mask as arrays (``CellBuilder.cell_table``), what a CellMap's objects
    hold: the BS of each cell (``cell_bs``, cell c = CellMap.cells[c]); the member runs (cell,
    BS, segment, start and end offsets, whether the run spans the segment), sorted by (cell,
    first bin); the member RIs as (cell, RI) pairs sorted by (cell, RI); the core nodes as
    columns (cell, neighbour cell, RI or -1, segment, offset_m), sorted by cell
    (``CellBuilder._core_nodes``; their positions: ``CellBuilder.core_xy``)."""

    cell_bs: NDArray[np.int64]
    cell: NDArray[np.int64]
    bs: NDArray[np.int64]
    segment: NDArray[np.int64]
    start_m: NDArray[np.float64]
    end_m: NDArray[np.float64]
    full: NDArray[np.bool_]
    ri_cell: NDArray[np.int64]
    ri_id: NDArray[np.int64]
    core: tuple[NDArray, ...]

    @property
    def n_cells(self) -> int:
        return len(self.cell_bs)


@dataclass(frozen=True)
class Membership:
    """Cells of covered runs (``CellBuilder.membership``): the BS of each cell, the cell of each
    run (-1: in none) and the member RIs as (cell, RI) pairs sorted by (cell, RI)."""

    cell_bs: NDArray[np.int64]
    run_cell: NDArray[np.int64]
    ri_cell: NDArray[np.int64]
    ri_id: NDArray[np.int64]


class CellBuilder:
    """Builds the CellMap of the BSs at ``bs_xy_m`` from a per-bin covered mask under a cell
    ``rule``; the one place cells are constructed, shared by the model and the report
    estimator."""

    def __init__(
        self,
        layout: BinLayout,
        bs_xy_m: ArrayLike,
        rule: str | CellRule = DEFAULT_CELL_RULE,
        handover_tolerance_m: float = 0.0,
    ) -> None:
        self.rule = cell_rule(rule, RateMapError)
        self.handover_tolerance_m = handover_tolerance(
            handover_tolerance_m, self.rule, RateMapError
        )
        bs_xy = np.array(bs_xy_m, dtype=np.float64)
        if (
            bs_xy.ndim != 2
            or bs_xy.shape[1] != 2
            or len(bs_xy) == 0
            or not np.isfinite(bs_xy).all()
        ):
            raise RateMapError("bs_xy_m: must be a finite (K, 2) array with K >= 1")
        self.layout = layout
        self.bs_xy_m = frozen(bs_xy)
        self.anchors = self._anchor_bins()
        self._first_bin = np.zeros(layout.n_bins, dtype=bool)  # a segment's first bin
        self._first_bin[layout.segment_bin_offsets[:-1]] = True
        self._anchor_columns = (  # (BS, anchor bin) of every anchor, sorted by BS
            np.repeat(np.arange(self.n_bs), [len(a) for a in self.anchors]).astype(np.int64),
            np.concatenate(self.anchors).astype(np.int64),
        )

    @property
    def n_bs(self) -> int:
        return len(self.bs_xy_m)

    def _anchor_bins(self) -> tuple[NDArray[np.int64], ...]:
        """Per BS, the bins under its nearest road point (segments within ANCHOR_TOLERANCE_M of
        the nearest distance, both directions of coincident pairs)."""
        net = self.layout.network
        _, _, nearest = net.project(self.bs_xy_m)
        anchors = []
        for xy, distance in zip(self.bs_xy_m, nearest):
            seg, off, _ = net.segments_near(xy, distance + ANCHOR_TOLERANCE_M)
            twin = net.coincides_with_reverse[
                seg
            ]  # segments_near returns one of each coincident pair
            all_seg = np.concatenate([seg, net.segment_reverse[seg[twin]]])
            all_off = np.concatenate([off, net.segment_length_m[seg[twin]] - off[twin]])
            anchors.append(frozen(np.unique(self.layout.bin_index(all_seg, all_off))))
        return tuple(anchors)

    def covered_runs(self, covered: ArrayLike) -> CoveredRuns:
        """The covered runs of a mask (n_bins, K)."""
        mask = np.asarray(covered, dtype=bool)
        if mask.shape != (self.layout.n_bins, self.n_bs):
            raise RateMapError(f"covered: must have shape ({self.layout.n_bins}, {self.n_bs})")
        return CoveredRuns(*self._runs(mask.T))

    def membership(self, runs: CoveredRuns) -> Membership:
        """The cells of covered runs: connected components of the bin graph contracted to its
        covered runs (a run is a path of adjacent covered bins). Nodes are the runs, a copy of
        an RI per BS whose runs touch it and the BS nodes; a run touching its segment's start
        (end) RI is adjacent to that RI's copy, a run holding an anchor bin of its BS to the BS
        node. ``coverage``: every component holding a run is a cell, numbered by its first run,
        except *redundant* ones (``_redundant_cells``): removing them changes neither the
        covered road nor the CC-feasible routes; ``paper``: the component of each
        BS node is BS b's cell b."""
        rows, cols = self._run_edges(runs)
        n_runs, n_ri = len(runs.bs), self.layout.network.n_intersections
        bs_base = n_runs + self.n_bs * n_ri  # _run_graph_edges' node ids
        # A component's label is its smallest node: its first run (runs come first).
        labels = _component_labels(bs_base + self.n_bs, rows, cols)
        if self.rule is CellRule.PAPER:
            # The RI copies with edges, by (BS, RI): BS b's cell b holds those of its component.
            copy_bs, copy_ri = np.divmod(np.unique(cols[cols < bs_base]) - n_runs, n_ri)
            bs_label = labels[bs_base:]
            run_cell = np.where(labels[:n_runs] == bs_label[runs.bs], runs.bs, -1)
            member = labels[n_runs + copy_bs * n_ri + copy_ri] == bs_label[copy_bs]
            cell_bs = np.arange(self.n_bs, dtype=np.int64)
            ri_cell, ri_id = copy_bs[member], copy_ri[member]
        else:
            cell_bs, run_cell, ri_cell, ri_id = _coverage_cells(
                labels, rows, cols, runs.bs.astype(np.int64), runs.first.astype(np.int64),
                runs.last.astype(np.int64), self.layout.n_bins, n_ri, self.n_bs,
            )  # fmt: skip
        as_ids = partial(np.asarray, dtype=np.int64)
        return Membership(as_ids(cell_bs), as_ids(run_cell), as_ids(ri_cell), as_ids(ri_id))

    def linked_runs(self, runs: CoveredRuns) -> NDArray[np.bool_]:
        """Whether each run can lie in a cell whatever the other runs are: every run under the
        ``coverage`` rule; under ``paper``, a run with an edge in ``membership``'s run graph (it
        touches an RI of its segment or holds an anchor bin of its BS)."""
        if self.rule is CellRule.COVERAGE:
            return np.ones(len(runs.bs), dtype=bool)
        linked = np.zeros(len(runs.bs), dtype=bool)
        linked[self._run_edges(runs)[0]] = True
        return linked

    def _run_edges(self, runs: CoveredRuns) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """The edges (run, RI copy or BS node) of ``membership``'s run graph."""
        layout, net = self.layout, self.layout.network
        anchor_bs, anchor_bins = self._anchor_columns
        return _run_graph_edges(
            runs.bs.astype(np.int64),
            runs.first.astype(np.int64),
            runs.last.astype(np.int64),
            layout.bin_segment,
            layout.segment_bin_offsets,
            net.segment_from,
            net.segment_to,
            anchor_bs,
            anchor_bins,
            layout.n_bins,
            self.n_bs,
            net.n_intersections,
        )

    def build(
        self,
        covered: ArrayLike,
        gamma_mbps: float,
        epsilon: float,
        revision: int = 0,
        esm_revision: int = 0,
    ) -> CellMap:
        """The CellMap for a covered mask (n_bins, K) (see the module docstring)."""
        return self.build_from_runs(
            self.covered_runs(covered), gamma_mbps, epsilon, revision, esm_revision
        )

    def build_from_runs(
        self,
        runs: CoveredRuns,
        gamma_mbps: float,
        epsilon: float,
        revision: int = 0,
        esm_revision: int = 0,
    ) -> CellMap:
        """The CellMap for the covered runs of a mask (``covered_runs``; the experiment selects
        them per ESM from tables per speed class): the objects of ``cell_table``."""
        table = self.cell_table(runs)
        segment, full, core = table.segment, table.full, table.core
        cells_at = np.arange(table.n_cells + 1)
        run_split = np.searchsorted(table.cell, cells_at)
        ri_split = np.searchsorted(table.ri_cell, cells_at)
        core_split = np.searchsorted(core[0], cells_at)
        core_rows = list(
            zip(*(column.tolist() for column in core[1:]), *self.core_xy(core).T.tolist())
        )
        cells = []
        for c, b in enumerate(table.cell_bs.tolist()):
            lo, hi = run_split[c], run_split[c + 1]
            cells.append(
                GammaCell(
                    bs_id=b,
                    bs_xy_m=(float(self.bs_xy_m[b, 0]), float(self.bs_xy_m[b, 1])),
                    gamma_mbps=float(gamma_mbps),
                    epsilon=float(epsilon),
                    intersections=IdSet.of(table.ri_id[ri_split[c] : ri_split[c + 1]]),
                    segments=SegmentRuns.from_columns(
                        segment[lo:hi], table.start_m[lo:hi], table.end_m[lo:hi]
                    ),
                    full_segments=IdSet.of(segment[lo:hi][full[lo:hi]]),
                    core_nodes=tuple(
                        CoreNode(
                            neighbour,
                            None if ri < 0 else ri,
                            None if ri >= 0 else seg,
                            None if ri >= 0 else offset,
                            (x, y),
                        )
                        for neighbour, ri, seg, offset, x, y in core_rows[
                            core_split[c] : core_split[c + 1]
                        ]
                    ),
                    cell_id=c,
                )
            )
        return CellMap(
            float(gamma_mbps), float(epsilon), tuple(cells), int(revision), int(esm_revision)
        )

    def cell_table(self, runs: CoveredRuns) -> CellTable:
        """The cells of covered runs as arrays (``CellTable``): a cell's runs are the covered
        runs in its component (``membership``); runs are maximal, so they are also its maximal
        runs of member bins."""
        member = self.membership(runs)
        keep = np.flatnonzero(member.run_cell >= 0)
        keep = keep[np.argsort(member.run_cell[keep], kind="stable")]  # (cell, first bin)
        cell = member.run_cell[keep]
        bs, first, last = runs.bs[keep], runs.first[keep], runs.last[keep]
        offsets, segment = self.layout.segment_bin_offsets, self.layout.bin_segment[first]
        # G_cell^m edges: segments whose bins are all in the cell (paper, section III).
        full = (first == offsets[segment]) & (last == offsets[segment + 1] - 1)
        core = self._core_nodes(cell, first, last, member)
        start_m, end_m = self.layout.bin_start_m[first], self.layout.bin_end_m[last]
        return CellTable(
            member.cell_bs, cell, bs.astype(np.int64), segment, start_m, end_m, full,
            member.ri_cell, member.ri_id, core,
        )  # fmt: skip

    def _runs(self, member: NDArray[np.bool_]):
        """Maximal runs of member bins (rows, n_bins) within segments: (row, first bin, last
        bin), row-major. Works on the member bins only (a run breaks at a gap, a new row or a
        segment's first bin, which follows the previous segment's last bin)."""
        rows, bins = np.nonzero(member)
        starts = np.ones(len(bins), dtype=bool)
        starts[1:] = (rows[1:] != rows[:-1]) | (bins[1:] != bins[:-1] + 1)
        starts |= self._first_bin[bins]
        ends = np.ones_like(starts)
        ends[:-1] = starts[1:]
        return rows[starts], bins[starts], bins[ends]

    def _core_nodes(
        self,
        cell: NDArray[np.int64],
        first: NDArray[np.int64],
        last: NDArray[np.int64],
        member: Membership,
    ) -> tuple[NDArray, ...]:
        """Core nodes of every pair of connected cells (paper, section II-B: sharing an RI or a
        bin; under the ``coverage`` rule also two runs on one segment that touch end to end,
        where coverage continues from one cell into the other, or end at most the handover
        tolerance apart), listed once per cell holding them: columns (cell, neighbour, RI or
        -1, segment, offset_m; positions by ``core_xy``), sorted by cell, neighbour, the shared
        RIs (by id) before the points inside segments (by bin): the midpoint of each shared bin
        run touching no RI, the boundary of two touching runs, the middle of the gap between
        two runs within the tolerance. The member runs (``cell``, ``first``, ``last``) are
        sorted by cell and first bin; two cells' shared bins are the overlaps of their runs on a
        segment, each a maximal shared run (a cell's runs on one segment are separated by
        uncovered bins)."""
        layout = self.layout
        return _core_node_columns(
            cell.astype(np.int64),
            first.astype(np.int64),
            last.astype(np.int64),
            len(member.cell_bs),
            member.ri_cell,
            member.ri_id,
            self.handover_tolerance_m if self.rule is CellRule.COVERAGE else -1.0,
            layout.bin_segment,
            layout.segment_bin_offsets,
            layout.bin_start_m,
            layout.bin_end_m,
        )

    def core_xy(self, core: tuple[NDArray, ...]) -> NDArray[np.float64]:
        """(C, 2) map positions of core nodes (``_core_nodes`` columns): the RI's, or the
        point's at its offset along its segment."""
        net, ri, seg, offset = self.layout.network, core[2], core[3], core[4]
        xy = net.intersection_xy_m[np.maximum(ri, 0)].reshape(-1, 2)
        at_point = ri < 0
        xy[at_point] = net.point_at(seg[at_point], offset[at_point]).reshape(-1, 2)
        return xy


@kernel
def _core_node_columns(cell, first, last, n_cells, ri_cell, ri_id, gap_m, bin_segment,
                       segment_bin_offsets, bin_start_m, bin_end_m):  # fmt: skip
    """``CellBuilder._core_nodes`` compiled (one call per ESM and sweep point): the (a, b, RI)
    of every RI in cells a < b, the (a, b, first bin, last bin) of every overlap (with
    ``gap_m`` >= 0, also every two runs that end at most ``gap_m`` apart) of two cells' runs
    on a segment touching no RI, then each listed for a and for b, sorted by (cell, neighbour,
    kind, RI or first bin); no two entries tie."""
    n_runs = len(cell)
    pair_a, pair_b, pair_ri = [0], [0], [0]  # typed lists (first items dropped)
    # By (RI, cell): ri_cell is sorted within an RI.
    by_ri = _counting_order(ri_id, ri_id.max() + 1 if len(ri_id) else 0, False)
    lo_pair = 0
    for x in range(len(by_ri) + 1):
        if x < len(by_ri) and ri_id[by_ri[x]] == ri_id[by_ri[lo_pair]]:
            continue
        for i in range(lo_pair, x):
            for j in range(i + 1, x):
                pair_a.append(ri_cell[by_ri[i]])
                pair_b.append(ri_cell[by_ri[j]])
                pair_ri.append(ri_id[by_ri[i]])
        lo_pair = x
    n_ri_pairs = len(pair_a) - 1
    # Runs by segment (a counting sort), then every two runs of different cells on one segment.
    n_segments = len(segment_bin_offsets) - 1
    by_segment = np.zeros(n_segments + 1, dtype=np.int64)
    for r in range(n_runs):
        by_segment[bin_segment[first[r]] + 1] += 1
    by_segment = np.cumsum(by_segment)
    fill = by_segment.copy()
    runs_of = np.empty(n_runs, dtype=np.int64)
    for r in range(n_runs):
        runs_of[fill[bin_segment[first[r]]]] = r
        fill[bin_segment[first[r]]] += 1
    point_lo, point_hi = [0], [0]
    for segment in range(n_segments):
        for x in range(by_segment[segment], by_segment[segment + 1]):
            for y in range(x + 1, by_segment[segment + 1]):
                i, j = runs_of[x], runs_of[y]
                lo, hi = max(first[i], first[j]), min(last[i], last[j])
                if cell[i] == cell[j] or (
                    lo > hi and not bin_start_m[lo] - bin_end_m[hi] <= gap_m + END_TOLERANCE_M
                ):
                    continue
                if lo > segment_bin_offsets[segment] and hi < segment_bin_offsets[segment + 1] - 1:
                    pair_a.append(min(cell[i], cell[j]))
                    pair_b.append(max(cell[i], cell[j]))
                    point_lo.append(lo)
                    point_hi.append(hi)
    n_pairs = len(pair_a) - 1
    position_range = max(len(bin_segment), ri_id.max() + 1 if len(ri_id) else 0)
    key = np.empty(2 * n_pairs, dtype=np.int64)
    for p in range(n_pairs):
        kind = 0 if p < n_ri_pairs else 1
        position = pair_ri[p + 1] if p < n_ri_pairs else point_lo[p - n_ri_pairs + 1]
        a, b = pair_a[p + 1], pair_b[p + 1]
        key[p] = ((a * n_cells + b) * 2 + kind) * position_range + position
        key[n_pairs + p] = ((b * n_cells + a) * 2 + kind) * position_range + position
    order = np.argsort(key)  # keys are unique
    out_cell = np.empty(2 * n_pairs, dtype=np.int64)
    neighbour = np.empty(2 * n_pairs, dtype=np.int64)
    ri = np.full(2 * n_pairs, -1, dtype=np.int64)
    seg = np.full(2 * n_pairs, -1, dtype=np.int64)
    offset = np.full(2 * n_pairs, np.nan)
    for e in range(2 * n_pairs):
        p = order[e] % n_pairs if n_pairs else 0
        a, b = pair_a[p + 1], pair_b[p + 1]
        out_cell[e], neighbour[e] = (a, b) if order[e] < n_pairs else (b, a)
        if p < n_ri_pairs:
            ri[e] = pair_ri[p + 1]
        else:
            lo, hi = point_lo[p - n_ri_pairs + 1], point_hi[p - n_ri_pairs + 1]
            seg[e] = bin_segment[lo]
            # The overlap's midpoint; for runs apart (hi < lo), the middle of the gap between.
            offset[e] = 0.5 * (bin_start_m[lo] + bin_end_m[hi])
    return out_cell, neighbour, ri, seg, offset


@kernel
def _coverage_cells(labels, rows, cols, bs, first, last, n_bins, n_ri, k_bs):  # fmt: skip
    """``membership`` under the ``coverage`` rule from the run graph's component ``labels``
    (each node's smallest node, a run for every component holding one) and its edges (compiled:
    one run graph per ESM and sweep point): the components holding runs numbered by their first
    run, the redundant ones (``_redundant_cells``) dropped and the rest renumbered in order; the
    cell's BS, the cell of each run (-1: in none) and the (cell, RI) pairs of the RI copies with
    edges, sorted."""
    n_runs = len(bs)
    bs_base = n_runs + k_bs * n_ri
    component = np.full(n_runs, -1, dtype=np.int64)  # of each root run
    roots = np.empty(n_runs, dtype=np.int64)
    n_components = 0
    for r in range(n_runs):
        if labels[r] == r:
            component[r] = n_components
            roots[n_components] = r
            n_components += 1
    run_component = np.empty(n_runs, dtype=np.int64)
    for r in range(n_runs):
        run_component[r] = component[labels[r]]
    anchored = np.zeros(n_components, dtype=np.bool_)
    has_edge = np.zeros(k_bs * n_ri, dtype=np.bool_)  # RI copies (BS * n + RI) with edges
    for e in range(len(rows)):
        if cols[e] >= bs_base:
            anchored[run_component[rows[e]]] = True
        else:
            has_edge[cols[e] - n_runs] = True
    redundant = _redundant_cells(run_component, first, last, n_bins, n_components, anchored)
    number = np.cumsum(~redundant) - 1  # the kept cells renumbered in order
    cell_bs = bs[roots[:n_components][~redundant]]
    run_cell = np.empty(n_runs, dtype=np.int64)
    for r in range(n_runs):
        c = run_component[r]
        run_cell[r] = -1 if redundant[c] else number[c]
    ri_key = np.empty(k_bs * n_ri, dtype=np.int64)  # cell * n + RI of each kept copy
    n_kept = 0
    for copy in range(k_bs * n_ri):
        if has_edge[copy]:
            c = run_component[labels[n_runs + copy]]
            if not redundant[c]:
                ri_key[n_kept] = number[c] * n_ri + copy % n_ri
                n_kept += 1
    ri_key = np.sort(ri_key[:n_kept])  # a cell has one BS, so one copy per (cell, RI)
    return cell_bs, run_cell, ri_key // n_ri, ri_key % n_ri


@kernel
def _redundant_cells(run_cell, first, last, n_bins, n_cells, anchored):  # fmt: skip
    """Cells (``coverage`` rule) removed greedily, smallest first (fewest bins; equal: the
    higher id), while every bin of the cell is still covered by another remaining cell; cells
    holding an anchor bin of their BS stay. Cells are unions of maximal runs of their BS's
    coverage, so any two cells covering adjacent bins (or the two end bins at an RI) connect
    there: removing a cell whose bins stay covered changes neither the covered road nor the
    set of CC-feasible routes."""
    n_runs = len(run_cell)
    size = np.zeros(n_cells, dtype=np.int64)
    cover = np.zeros(n_bins, dtype=np.int64)  # remaining cells covering each bin
    run_start = np.zeros(n_cells + 1, dtype=np.int64)
    for r in range(n_runs):
        size[run_cell[r]] += last[r] - first[r] + 1
        run_start[run_cell[r] + 1] += 1
        for b in range(first[r], last[r] + 1):
            cover[b] += 1
    run_start = np.cumsum(run_start)
    runs_of = _counting_order(run_cell, n_cells, False)  # by cell, then run
    redundant = np.zeros(n_cells, dtype=np.bool_)
    for c in _counting_order(size, n_bins + 1, True):  # by size, then the higher id first
        if anchored[c]:
            continue
        covered_elsewhere = True
        for x in range(run_start[c], run_start[c + 1]):
            r = runs_of[x]
            for b in range(first[r], last[r] + 1):
                if cover[b] < 2:
                    covered_elsewhere = False
                    break
            if not covered_elsewhere:
                break
        if covered_elsewhere:
            redundant[c] = True
            for x in range(run_start[c], run_start[c + 1]):
                r = runs_of[x]
                for b in range(first[r], last[r] + 1):
                    cover[b] -= 1
    return redundant


@kernel
def _counting_order(key, n_keys, reverse_ties):  # fmt: skip
    """The indices sorted by ``key`` (ints in [0, n_keys)), ties by index, descending with
    ``reverse_ties``: a counting sort."""
    start = np.zeros(n_keys + 1, dtype=np.int64)
    for i in range(len(key)):
        start[key[i] + 1] += 1
    start = np.cumsum(start)
    order = np.empty(len(key), dtype=np.int64)
    for x in range(len(key)):
        i = len(key) - 1 - x if reverse_ties else x
        order[start[key[i]]] = i
        start[key[i]] += 1
    return order


@kernel
def _run_graph_edges(
    bs: NDArray[np.int64],
    first: NDArray[np.int64],
    last: NDArray[np.int64],
    bin_segment: NDArray[np.int64],
    segment_bin_offsets: NDArray[np.int64],
    segment_from: NDArray[np.int64],
    segment_to: NDArray[np.int64],
    anchor_bs: NDArray[np.int64],
    anchor_bins: NDArray[np.int64],
    n_bins: int,
    k_bs: int,
    n_ri: int,
) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """The run graph's edges (compiled: one graph per ESM and sweep point): run - its
    segment's start / end RI's copy of its BS (node R + BS * n + RI) when the run touches that
    end; the run holding an anchor bin of its BS - the BS node (R + K * n + BS). Runs sorted by
    (BS, first bin), none overlapping another of its BS."""
    n_runs = len(bs)
    ri_base, bs_base = n_runs, n_runs + k_bs * n_ri
    rows = np.empty(2 * n_runs + len(anchor_bs), dtype=np.int64)
    cols = np.empty_like(rows)
    n_edges = 0
    for r in range(n_runs):
        segment = bin_segment[first[r]]
        if first[r] == segment_bin_offsets[segment]:
            rows[n_edges], cols[n_edges] = r, ri_base + bs[r] * n_ri + segment_from[segment]
            n_edges += 1
        if last[r] == segment_bin_offsets[segment + 1] - 1:
            rows[n_edges], cols[n_edges] = r, ri_base + bs[r] * n_ri + segment_to[segment]
            n_edges += 1
    for a in range(len(anchor_bs)):
        key = anchor_bs[a] * n_bins + anchor_bins[a]
        lo, hi = 0, n_runs  # the last run with (BS, first bin) <= the anchor's
        while lo < hi:
            middle = (lo + hi) // 2
            if bs[middle] * n_bins + first[middle] <= key:
                lo = middle + 1
            else:
                hi = middle
        holder = lo - 1
        if holder >= 0 and bs[holder] == anchor_bs[a] and last[holder] >= anchor_bins[a]:
            rows[n_edges], cols[n_edges] = holder, bs_base + anchor_bs[a]
            n_edges += 1
    return rows[:n_edges], cols[:n_edges]


@kernel
def _component_labels(size: int, rows: NDArray[np.int64], cols: NDArray[np.int64]) -> NDArray:
    """A label per node of the undirected graph on ``size`` nodes with edges rows[i]-cols[i],
    equal exactly within a connected component (its smallest node): union-find with path
    halving (compiled: the run graphs are small and many, one per ESM and sweep point)."""
    parent = np.arange(size)
    for e in range(len(rows)):
        a, b = rows[e], cols[e]
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        while parent[b] != b:
            parent[b] = parent[parent[b]]
            b = parent[b]
        if a != b:
            parent[max(a, b)] = min(a, b)
    for i in range(size):  # ascending: each node's parent is final by then (parent <= node)
        parent[i] = parent[parent[i]]
    return parent
