"""gamma-rate cells from covered bins (paper, section II-B).

A BS's bins are *covered* for gamma when P(rate > gamma) >= 1 - epsilon, judged at the speed the effective speed
map (ESM) gives each segment. The gamma-rate cell is the contiguous covered region holding the
BS (the paper's condition 2), found as a connected component of the bin adjacency graph:

- nodes: bins, RIs and one node for the BS's location;
- consecutive bins of a segment are adjacent when both are covered;
- a segment's first (last) bin is adjacent to its start (end) RI when the bin is covered, so an
  RI belongs to a region exactly when one of the end bins touching it does (the bin's closed
  interval contains the RI) and joins all covered end bins around it;
- the BS node is adjacent to each covered *anchor* bin: the bins under the BS's nearest road
  point (every segment within 1 m of the nearest distance, both directions, all segments at an RI).

Connectivity is undirected (weak): a one-way segment connects its RIs either way. The cell is the
component of the BS node; it is empty when no anchor bin is covered. With these rules a larger
covered set never shrinks a cell, so gamma1 < gamma2 gives nested cells.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.types import (
    CellMap,
    CoreNode,
    GammaCell,
    RateMapError,
    SegmentCoverage,
)
from ccav_core.model.arrays import frozen

ANCHOR_TOLERANCE_M = 1.0


class CellBuilder:
    """Builds the CellMap of the BSs at ``bs_xy_m`` from a per-bin covered mask; the one place
    cells are constructed, shared by the model and the report estimator."""

    def __init__(self, layout: BinLayout, bs_xy_m: ArrayLike) -> None:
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

    @property
    def n_bs(self) -> int:
        return len(self.bs_xy_m)

    @property
    def n_nodes(self) -> int:
        """Nodes per BS copy of the bin graph: bins, RIs, the BS node (last)."""
        return self.layout.n_bins + self.layout.network.n_intersections + 1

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

    def membership(self, covered: ArrayLike) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
        """Bins (K, n_bins) and RIs (K, n) in each BS's cell, for ``covered`` (n_bins, K)."""
        layout, k_bs, n_nodes = self.layout, self.n_bs, self.n_nodes
        mask = np.asarray(covered, dtype=bool)
        if mask.shape != (layout.n_bins, k_bs):
            raise RateMapError(f"covered: must have shape ({layout.n_bins}, {k_bs})")
        pairs, bin_ri = layout.adjacency["bin_pairs"], layout.adjacency["bin_ri"]
        e1, b1 = np.nonzero(mask[pairs[:, 0]] & mask[pairs[:, 1]])
        e2, b2 = np.nonzero(mask[bin_ri[:, 0]])
        anchor_bins = np.concatenate(self.anchors)
        anchor_bs = np.repeat(np.arange(k_bs), [len(a) for a in self.anchors])
        keep = mask[anchor_bins, anchor_bs]
        anchor_bins, anchor_bs = anchor_bins[keep], anchor_bs[keep]
        rows = np.concatenate(
            [
                pairs[e1, 0] + b1 * n_nodes,
                bin_ri[e2, 0] + b2 * n_nodes,
                anchor_bins + anchor_bs * n_nodes,
            ]
        )
        cols = np.concatenate(
            [
                pairs[e1, 1] + b1 * n_nodes,
                bin_ri[e2, 1] + b2 * n_nodes,
                (anchor_bs + 1) * n_nodes - 1,
            ]
        )
        # Components on the nodes that have an edge, plus the BS nodes (the others are alone).
        bs_nodes = (np.arange(k_bs) + 1) * n_nodes - 1
        used, compact = np.unique(np.concatenate([rows, cols, bs_nodes]), return_inverse=True)
        size = len(used)
        graph = coo_matrix(
            (np.ones(len(rows), dtype=np.int8), (compact[: len(rows)], compact[len(rows) : -k_bs])),
            shape=(size, size),
        ).tocsr()
        _, labels = connected_components(graph, directed=False)
        copy = used // n_nodes
        inside = np.zeros(k_bs * n_nodes, dtype=bool)
        inside[used] = labels == labels[compact[-k_bs:]][copy]
        inside = inside.reshape(k_bs, n_nodes)
        return inside[:, : layout.n_bins], inside[:, layout.n_bins : -1]

    def build(
        self,
        covered: ArrayLike,
        gamma_mbps: float,
        epsilon: float,
        revision: int = 0,
        esm_revision: int = 0,
    ) -> CellMap:
        """The CellMap for a covered mask (n_bins, K) (see the module docstring)."""
        layout = self.layout
        member_bins, member_ris = self.membership(covered)
        offsets = layout.segment_bin_offsets
        bins_per_segment = np.diff(offsets)
        # G_cell^m edges: segments whose bins are all in the cell (paper, section III).
        full = (
            np.add.reduceat(member_bins, offsets[:-1], axis=1, dtype=np.int64) == bins_per_segment
        )
        run_bs, run_first, run_last = self._runs(member_bins)
        shared_bins = member_bins.astype(np.float32) @ member_bins.T.astype(np.float32)
        shared_ris = member_ris.astype(np.float32) @ member_ris.T.astype(np.float32)
        # Connected cells share an RI or a bin (paper, section II-B); their core nodes (III-A).
        core: dict[int, list[CoreNode]] = {b: [] for b in range(self.n_bs)}
        for a, b in zip(*np.nonzero(np.triu((shared_bins > 0) | (shared_ris > 0), k=1))):
            for node in self._core_nodes(
                member_bins[a] & member_bins[b], member_ris[a] & member_ris[b]
            ):
                core[a].append(CoreNode(int(b), *node))
                core[b].append(CoreNode(int(a), *node))
        run_split = np.searchsorted(run_bs, np.arange(self.n_bs + 1))
        start_m, end_m, run_segment = layout.bin_start_m, layout.bin_end_m, layout.bin_segment
        cells = []
        for b in range(self.n_bs):
            lo, hi = run_split[b], run_split[b + 1]
            segments = tuple(
                SegmentCoverage(int(s), float(x0), float(x1))
                for s, x0, x1 in zip(
                    run_segment[run_first[lo:hi]].tolist(),
                    start_m[run_first[lo:hi]].tolist(),
                    end_m[run_last[lo:hi]].tolist(),
                )
            )
            cells.append(
                GammaCell(
                    bs_id=b,
                    bs_xy_m=(float(self.bs_xy_m[b, 0]), float(self.bs_xy_m[b, 1])),
                    gamma_mbps=float(gamma_mbps),
                    epsilon=float(epsilon),
                    intersections=frozenset(np.flatnonzero(member_ris[b]).tolist()),
                    segments=segments,
                    full_segments=frozenset(np.flatnonzero(full[b]).tolist()),
                    core_nodes=tuple(core[b]),
                )
            )
        return CellMap(
            float(gamma_mbps), float(epsilon), tuple(cells), int(revision), int(esm_revision)
        )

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

    def _core_nodes(self, common_bins: NDArray[np.bool_], common_ris: NDArray[np.bool_]):
        """(intersection_id, segment_id, offset_m, xy_m) of the core nodes of one cell pair."""
        layout, net = self.layout, self.layout.network
        nodes = [
            (int(r), None, None, (float(x), float(y)))
            for r, (x, y) in zip(
                np.flatnonzero(common_ris).tolist(), net.intersection_xy_m[common_ris].tolist()
            )
        ]
        _, first, last = self._runs(common_bins[None, :])
        offsets, segment = layout.segment_bin_offsets, layout.bin_segment[first]
        inner = (first > offsets[segment]) & (last < offsets[segment + 1] - 1)  # touches no RI
        first, last, segment = first[inner], last[inner], segment[inner]
        middle = 0.5 * (layout.bin_start_m[first] + layout.bin_end_m[last])
        xy = net.point_at(segment, middle)
        nodes += [
            (None, int(s), float(o), (float(x), float(y)))
            for s, o, (x, y) in zip(segment.tolist(), middle.tolist(), xy.tolist())
        ]
        return nodes
