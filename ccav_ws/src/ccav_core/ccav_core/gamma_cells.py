"""gamma-rate cells (paper, section II-B) and their graphs G_cell^m, G_BS (section III-A).

Road segments are cut into bins of at most ``bin_length_m`` (equal bins per segment; the two
directions of a two-way road are separate segments with their own bins). A BS's bins are
*covered* for gamma when P(rate > gamma) >= 1 - epsilon, judged at the speed the effective speed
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

Reports that name their segment are binned there; reports without one are map-matched to the
nearest segment and, when its reverse shares the same centre line (the grid generator's two-way
roads), counted for both directions, since reports carry no heading and the radio model depends on
position and speed only. SUMO networks draw each direction on its own side, so there the nearest
segment is the driving direction.

Outputs: a segment is an edge of G_cell^m (``full_segments``) when all its bins are in the cell;
``segments`` lists every covered run of bins of the cell (a segment can hold two runs, one from
each end). Two cells are connected when they share an RI or a bin; their core nodes are the shared
RIs and the midpoints of shared bin runs that touch no RI (runs strictly inside a segment, where
the segment is split between the two cells).

The estimator keeps, per speed class, per bin, per BS, G + 1 uint32 counters (G = number of gamma
levels): counts[..., k] = reports whose rate exceeds exactly the k lowest levels, so
P(rate > gamma_g) = sum_{k > g} counts[..., k] / sum_k counts[..., k]; bins with fewer than
``min_samples`` reports at the class are unknown, hence not covered. (uint32 counters wrap after
4.29e9 reports per bin, BS, class and level.)
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import networkx as nx
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .errors import CcavError
from .radio import RadioModel
from .roadnet import RoadNetwork
from .sender_votes import SenderVotes
from .validation import MapBounds

ANCHOR_TOLERANCE_M = 1.0
OVERLAP_TOLERANCE_M = 1e-6  # segment stretches of two cells overlap when longer than this


class RateMapError(CcavError):
    """Invalid gamma-cell or estimator input; the message names the field."""


# ---------------------------------------------------------------------- cell types
@dataclass(frozen=True)
class SegmentCoverage:
    """The part [start_m, end_m] of segment ``segment_id`` inside a cell."""

    segment_id: int
    start_m: float
    end_m: float


@dataclass(frozen=True)
class CoreNode:
    """A node shared with a connected neighbour cell: a common RI (``intersection_id``) or the
    midpoint of a common segment overlap containing no RI (``segment_id``, ``offset_m``)."""

    neighbour_bs_id: int
    intersection_id: int | None
    segment_id: int | None
    offset_m: float | None
    xy_m: tuple[float, float]


@dataclass(frozen=True)
class GammaCell:
    """The gamma-rate cell of BS ``bs_id``: RIs inside, covered runs of segments (sorted by
    segment, then start), the edges of G_cell^m (``full_segments``) and the core nodes shared with
    connected cells. Empty (no segments) when the road at the BS itself is not covered."""

    bs_id: int
    bs_xy_m: tuple[float, float]
    gamma_mbps: float
    epsilon: float
    intersections: frozenset[int]
    segments: tuple[SegmentCoverage, ...]
    full_segments: frozenset[int]
    core_nodes: tuple[CoreNode, ...]

    @property
    def covered_length_m(self) -> float:
        return float(sum(s.end_m - s.start_m for s in self.segments))

    @property
    def is_empty(self) -> bool:
        return not self.segments


@dataclass(frozen=True)
class CellMap:
    """All gamma-rate cells for one gamma (cells[i].bs_id == i)."""

    gamma_mbps: float
    epsilon: float
    cells: tuple[GammaCell, ...]
    revision: int
    esm_revision: int


def bs_graph(cell_map: CellMap) -> nx.Graph:
    """G_BS: one node per BS, an edge between cells sharing an RI or a positive-length stretch of
    a segment (paper, section III-A); edge attribute ``core_nodes`` holds the lower id's core
    nodes towards the other cell."""
    graph = nx.Graph()
    graph.add_nodes_from(cell.bs_id for cell in cell_map.cells)
    pairs: set[tuple[int, int]] = set()
    by_ri: dict[int, list[int]] = {}
    by_segment: dict[int, list[tuple[float, float, int]]] = {}
    for cell in cell_map.cells:
        for ri in cell.intersections:
            by_ri.setdefault(ri, []).append(cell.bs_id)
        for cover in cell.segments:
            by_segment.setdefault(cover.segment_id, []).append((cover.start_m, cover.end_m, cell.bs_id))
    for ids in by_ri.values():
        pairs.update((a, b) for a in ids for b in ids if a < b)
    for runs in by_segment.values():
        pairs.update((a, b) for s0, e0, a in runs for s1, e1, b in runs
                     if a < b and min(e0, e1) - max(s0, s1) > OVERLAP_TOLERANCE_M)
    for a, b in sorted(pairs):
        graph.add_edge(a, b, core_nodes=tuple(c for c in cell_map.cells[a].core_nodes
                                              if c.neighbour_bs_id == b))
    return graph


def covered_length_agreement(network: RoadNetwork, a: CellMap, b: CellMap) -> float:
    """Jaccard index of the road length covered by any cell of `a` and of `b` (1 m resolution)."""
    def covered(cell_map: CellMap) -> NDArray[np.bool_]:
        marks = np.zeros((network.n_segments, int(np.ceil(network.segment_length_m.max()))), dtype=bool)
        for cell in cell_map.cells:
            for c in cell.segments:
                marks[c.segment_id, int(c.start_m):int(np.ceil(c.end_m))] = True
        return marks

    first, second = covered(a), covered(b)
    union = np.logical_or(first, second).sum()
    return float(np.logical_and(first, second).sum() / union) if union else 1.0


# ---------------------------------------------------------------------- bins
@dataclass(frozen=True, eq=False)
class BinLayout:
    """Bins of every segment: segment i holds bins ``segment_bin_offsets[i]`` to
    ``segment_bin_offsets[i + 1] - 1``, ceil(length / bin_length_m) equal bins (read-only
    arrays, computed on first use)."""

    network: RoadNetwork
    bin_length_m: float

    def __post_init__(self) -> None:
        if not (np.isfinite(self.bin_length_m) and self.bin_length_m > 0):
            raise RateMapError("bin_length_m: must be > 0")

    @cached_property
    def segment_bin_offsets(self) -> NDArray[np.int64]:
        counts = np.maximum(1, np.ceil(self.network.segment_length_m / self.bin_length_m - 1e-9))
        return _frozen(np.concatenate([[0], np.cumsum(counts)]).astype(np.int64))

    @property
    def n_bins(self) -> int:
        return int(self.segment_bin_offsets[-1])

    @cached_property
    def bin_segment(self) -> NDArray[np.int64]:
        return _frozen(np.repeat(np.arange(self.network.n_segments), np.diff(self.segment_bin_offsets)))

    @cached_property
    def _bin_size_m(self) -> NDArray[np.float64]:
        return self.network.segment_length_m / np.diff(self.segment_bin_offsets)

    @cached_property
    def _local_index(self) -> NDArray[np.int64]:
        return np.arange(self.n_bins) - self.segment_bin_offsets[self.bin_segment]

    @cached_property
    def bin_start_m(self) -> NDArray[np.float64]:
        return _frozen(self._local_index * self._bin_size_m[self.bin_segment])

    @cached_property
    def bin_end_m(self) -> NDArray[np.float64]:
        """Exactly the next bin's start within a segment, and exactly the segment's length at its
        last bin (so a whole segment's run ends at its length, whatever the rounding)."""
        end = (self._local_index + 1) * self._bin_size_m[self.bin_segment]
        last = self.segment_bin_offsets[1:] - 1
        end[last] = self.network.segment_length_m
        return _frozen(end)

    @cached_property
    def bin_center_xy_m(self) -> NDArray[np.float64]:
        return _frozen(self.network.point_at(self.bin_segment, 0.5 * (self.bin_start_m + self.bin_end_m)))

    def bin_index(self, segment_id: ArrayLike, offset_m: ArrayLike) -> NDArray[np.int64]:
        """Bin holding each (segment, offset) (offsets clipped to the segment)."""
        segment = np.asarray(segment_id, dtype=np.int64)
        first = self.segment_bin_offsets[segment]
        count = self.segment_bin_offsets[segment + 1] - first
        local = np.floor(np.asarray(offset_m, dtype=np.float64) / self._bin_size_m[segment])
        return first + np.clip(local, 0, count - 1).astype(np.int64)

    @cached_property
    def adjacency(self) -> dict[str, NDArray[np.int64]]:
        """Candidate edges of the bin graph (RI r is node n_bins + r): ``bin_pairs`` (E, 2) of
        consecutive bins, ``bin_ri`` (2m, 2) of segment end bins and their RIs."""
        offsets, net = self.segment_bin_offsets, self.network
        last = offsets[1:] - 1
        left = np.delete(np.arange(self.n_bins), last)
        bin_ri = np.concatenate([np.column_stack([offsets[:-1], self.n_bins + net.segment_from]),
                                 np.column_stack([last, self.n_bins + net.segment_to])])
        return {"bin_pairs": _frozen(np.column_stack([left, left + 1])), "bin_ri": _frozen(bin_ri)}


class CellBuilder:
    """Builds the CellMap of the BSs at ``bs_xy_m`` from a per-bin covered mask; the one place
    cells are constructed, shared by the model and the report estimator."""

    def __init__(self, layout: BinLayout, bs_xy_m: ArrayLike) -> None:
        bs_xy = np.array(bs_xy_m, dtype=np.float64)
        if bs_xy.ndim != 2 or bs_xy.shape[1] != 2 or len(bs_xy) == 0 or not np.isfinite(bs_xy).all():
            raise RateMapError("bs_xy_m: must be a finite (K, 2) array with K >= 1")
        self.layout = layout
        self.bs_xy_m = _frozen(bs_xy)
        self.anchors = self._anchor_bins()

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
            twin = net.coincides_with_reverse[seg]  # segments_near returns one of each coincident pair
            all_seg = np.concatenate([seg, net.segment_reverse[seg[twin]]])
            all_off = np.concatenate([off, net.segment_length_m[seg[twin]] - off[twin]])
            anchors.append(_frozen(np.unique(self.layout.bin_index(all_seg, all_off))))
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
        rows = np.concatenate([pairs[e1, 0] + b1 * n_nodes, bin_ri[e2, 0] + b2 * n_nodes,
                               anchor_bins + anchor_bs * n_nodes])
        cols = np.concatenate([pairs[e1, 1] + b1 * n_nodes, bin_ri[e2, 1] + b2 * n_nodes,
                               (anchor_bs + 1) * n_nodes - 1])
        size = k_bs * n_nodes
        graph = coo_matrix((np.ones(len(rows), dtype=np.int8), (rows, cols)), shape=(size, size)).tocsr()
        _, labels = connected_components(graph, directed=False)
        labels = labels.reshape(k_bs, n_nodes)
        inside = labels == labels[:, -1:]
        return inside[:, :layout.n_bins], inside[:, layout.n_bins:-1]

    def build(self, covered: ArrayLike, gamma_mbps: float, epsilon: float,
              revision: int = 0, esm_revision: int = 0) -> CellMap:
        """The CellMap for a covered mask (n_bins, K) (see the module docstring)."""
        layout = self.layout
        member_bins, member_ris = self.membership(covered)
        offsets = layout.segment_bin_offsets
        bins_per_segment = np.diff(offsets)
        # G_cell^m edges: segments whose bins are all in the cell (paper, section III).
        full = np.add.reduceat(member_bins, offsets[:-1], axis=1, dtype=np.int64) == bins_per_segment
        run_bs, run_first, run_last = self._runs(member_bins)
        shared_bins = member_bins.astype(np.float32) @ member_bins.T.astype(np.float32)
        shared_ris = member_ris.astype(np.float32) @ member_ris.T.astype(np.float32)
        # Connected cells share an RI or a bin (paper, section II-B); their core nodes (III-A).
        core: dict[int, list[CoreNode]] = {b: [] for b in range(self.n_bs)}
        for a, b in zip(*np.nonzero(np.triu((shared_bins > 0) | (shared_ris > 0), k=1))):
            for node in self._core_nodes(member_bins[a] & member_bins[b], member_ris[a] & member_ris[b]):
                core[a].append(CoreNode(int(b), *node))
                core[b].append(CoreNode(int(a), *node))
        run_split = np.searchsorted(run_bs, np.arange(self.n_bs + 1))
        start_m, end_m, run_segment = layout.bin_start_m, layout.bin_end_m, layout.bin_segment
        cells = []
        for b in range(self.n_bs):
            lo, hi = run_split[b], run_split[b + 1]
            segments = tuple(SegmentCoverage(int(s), float(x0), float(x1)) for s, x0, x1 in zip(
                run_segment[run_first[lo:hi]].tolist(), start_m[run_first[lo:hi]].tolist(),
                end_m[run_last[lo:hi]].tolist()))
            cells.append(GammaCell(
                bs_id=b, bs_xy_m=(float(self.bs_xy_m[b, 0]), float(self.bs_xy_m[b, 1])),
                gamma_mbps=float(gamma_mbps), epsilon=float(epsilon),
                intersections=frozenset(np.flatnonzero(member_ris[b]).tolist()),
                segments=segments, full_segments=frozenset(np.flatnonzero(full[b]).tolist()),
                core_nodes=tuple(core[b])))
        return CellMap(float(gamma_mbps), float(epsilon), tuple(cells), int(revision), int(esm_revision))

    def _runs(self, member: NDArray[np.bool_]):
        """Maximal runs of member bins (rows, n_bins) within segments: (row, first bin, last
        bin), row-major."""
        offsets = self.layout.segment_bin_offsets
        first_bin = np.zeros(self.layout.n_bins, dtype=bool)
        first_bin[offsets[:-1]] = True
        last_bin = np.zeros_like(first_bin)
        last_bin[offsets[1:] - 1] = True
        before = np.zeros_like(member)
        before[..., 1:] = member[..., :-1]
        after = np.zeros_like(member)
        after[..., :-1] = member[..., 1:]
        starts = np.nonzero(member & ~(before & ~first_bin))
        ends = np.nonzero(member & ~(after & ~last_bin))
        return starts[0], starts[1], ends[1]

    def _core_nodes(self, common_bins: NDArray[np.bool_], common_ris: NDArray[np.bool_]):
        """(intersection_id, segment_id, offset_m, xy_m) of the core nodes of one cell pair."""
        layout, net = self.layout, self.layout.network
        nodes = [(int(r), None, None, (float(x), float(y)))
                 for r, (x, y) in zip(np.flatnonzero(common_ris).tolist(),
                                      net.intersection_xy_m[common_ris].tolist())]
        _, first, last = self._runs(common_bins[None, :])
        offsets, segment = layout.segment_bin_offsets, layout.bin_segment[first]
        inner = (first > offsets[segment]) & (last < offsets[segment + 1] - 1)  # touches no RI
        first, last, segment = first[inner], last[inner], segment[inner]
        middle = 0.5 * (layout.bin_start_m[first] + layout.bin_end_m[last])
        xy = net.point_at(segment, middle)
        nodes += [(None, int(s), float(o), (float(x), float(y)))
                  for s, o, (x, y) in zip(segment.tolist(), middle.tolist(), xy.tolist())]
        return nodes


# ---------------------------------------------------------------------- ground truth
def model_covered_bins(layout: BinLayout, radio: RadioModel, esm_speeds_mps: ArrayLike,
                       gamma_mbps: float, epsilon: float) -> NDArray[np.bool_]:
    """(n_bins, K): P(rate > gamma) >= 1 - epsilon at bin centres, at each segment's ESM speed."""
    _check_gamma_epsilon(gamma_mbps, epsilon)
    speed = _check_esm(esm_speeds_mps, layout.network.n_segments)
    probability = radio.coverage_probability(np.arange(radio.n_bs)[None, :],
                                             layout.bin_center_xy_m[:, None, :],
                                             speed[layout.bin_segment][:, None], gamma_mbps)
    return probability >= 1.0 - epsilon


def cells_from_model(network: RoadNetwork, radio: RadioModel, bs_xy_m: ArrayLike,
                     esm_speeds_mps: ArrayLike, gamma_mbps: float, epsilon: float,
                     bin_length_m: float = 10.0, revision: int = 0, esm_revision: int = 0) -> CellMap:
    """Ground-truth cells from the radio model's coverage probability at bin centres."""
    same_bs = np.array_equal(np.asarray(bs_xy_m, dtype=np.float64), radio.bs_xy_m)
    if radio.network is not network or not same_bs:
        raise RateMapError("radio: must model the same network and BSs (bs_xy_m)")
    layout = BinLayout(network, bin_length_m)
    covered = model_covered_bins(layout, radio, esm_speeds_mps, gamma_mbps, epsilon)
    return CellBuilder(layout, bs_xy_m).build(covered, gamma_mbps, epsilon, revision, esm_revision)


# ---------------------------------------------------------------------- estimator
class RateMapEstimator:
    """Estimates gamma-rate cells from AV rate reports alone (paper, section II-B).

    State: ``counts`` uint32 (S, n_bins, K, G + 1) for S speed classes and G gamma levels (see
    the module docstring), i.e. 4 S K (G + 1) bytes per bin (1008 B, 36.8 MB in all for the
    default scenario). Reports are binned at the nearest speed class; the ESM speed of a segment
    selects the class its bins are judged at.

    Robustness to lying senders (issue 9; ccav_core.sender_votes): reports that name their
    senders give each sender one vote per (speed class, bin, BS) and spend its token bucket
    (`sender_rate_per_s`, `sender_burst`); a bin's estimate leaves out its `trim_senders`
    lowest votes. Breakdown points, for k = trim_senders: up to k liars on a bin cannot uncover
    a bin whose honest votes alone (untrimmed) give P >= 1 - epsilon; a bin whose n honest
    votes all lie below gamma stays uncovered against fewer than (1 - epsilon) (n - k) / epsilon
    liars (171 for n = 10, k = 1, epsilon = 0.05); a bin no honest sender reported needs
    min_samples liars. Reports without senders (trusted bulk input) are counted as they come.
    """

    REJECTION_REASONS = ("malformed_batch", "invalid_bs", "invalid_value", "out_of_bounds",
                         "invalid_segment", "invalid_offset", "off_network")

    def __init__(self, network: RoadNetwork, bs_xy_m: ArrayLike, bin_length_m: float = 10.0,
                 speed_classes_mps: ArrayLike = (10.0, 20.0, 30.0),
                 gamma_levels_mbps: ArrayLike = (40.0, 55.0, 70.0), min_samples: int = 10,
                 match_tolerance_m: float = 20.0, trim_senders: int = 0,
                 sender_rate_per_s: float = np.inf, sender_burst: float = np.inf) -> None:
        speeds = np.sort(np.asarray(speed_classes_mps, dtype=np.float64).ravel())
        gammas = np.sort(np.asarray(gamma_levels_mbps, dtype=np.float64).ravel())
        if len(speeds) == 0 or not (np.isfinite(speeds) & (speeds >= 0)).all() \
                or (np.diff(speeds) <= 0).any():
            raise RateMapError("speed_classes_mps: must be distinct finite speeds >= 0")
        if len(gammas) == 0 or not (np.isfinite(gammas) & (gammas > 0)).all() \
                or (np.diff(gammas) <= 0).any():
            raise RateMapError("gamma_levels_mbps: must be distinct finite rates > 0")
        if int(min_samples) != min_samples or min_samples < 1:
            raise RateMapError("min_samples: must be an integer >= 1")
        if not match_tolerance_m > 0:
            raise RateMapError("match_tolerance_m: must be > 0")
        if int(trim_senders) != trim_senders or trim_senders < 0:
            raise RateMapError("trim_senders: must be an integer >= 0")
        self.layout = BinLayout(network, bin_length_m)
        self._builder = CellBuilder(self.layout, bs_xy_m)
        self.speed_classes_mps = _frozen(speeds)
        self.gamma_levels_mbps = _frozen(gammas)
        self.min_samples = int(min_samples)
        self.match_tolerance_m = float(match_tolerance_m)
        self._bounds = MapBounds.of(network, self.match_tolerance_m)
        self.counts = np.zeros((len(speeds), self.layout.n_bins, self._builder.n_bs, len(gammas) + 1),
                               dtype=np.uint32)
        self.trim_senders = int(trim_senders)
        try:
            self.votes = SenderVotes(self.counts[..., 0].size, sender_rate_per_s, sender_burst)
        except ValueError as error:
            raise RateMapError(str(error)) from None
        self.rejections: Counter[str] = Counter({reason: 0 for reason in self.REJECTION_REASONS})
        self.reports_accepted = 0
        self.revision = 0  # increases with every batch that adds data

    @property
    def network(self) -> RoadNetwork:
        return self.layout.network

    @property
    def bs_xy_m(self) -> NDArray[np.float64]:
        return self._builder.bs_xy_m

    @property
    def memory_bytes(self) -> int:
        """Bytes of estimator state (the counters)."""
        return int(self.counts.nbytes)

    @property
    def bytes_per_bin(self) -> int:
        return int(self.counts[:, 0].nbytes) if self.layout.n_bins else 0

    def speed_class(self, speed_mps: ArrayLike) -> NDArray[np.int64]:
        """Index of the nearest speed class."""
        middles = 0.5 * (self.speed_classes_mps[1:] + self.speed_classes_mps[:-1])
        return np.searchsorted(middles, np.asarray(speed_mps, dtype=np.float64))

    def add_reports(self, bs_index: ArrayLike, x_m: ArrayLike, y_m: ArrayLike, speed_mps: ArrayLike,
                    rate_mbps: ArrayLike, segment_id: ArrayLike | None = None,
                    offset_m: ArrayLike | None = None, senders: Sequence[str] | None = None,
                    now_s: float = 0.0) -> int:
        """Ingest a batch (1-D arrays of equal length); returns the number accepted.

        ``senders`` (one id per row) turns on the per-sender limits (class docstring), with the
        token buckets refilled up to ``now_s``.

        Rows with ``segment_id`` >= 0 and a finite ``offset_m`` are binned directly; the others
        (segment -1 / NaN offset, or no arrays given) are map-matched from (x_m, y_m) and credited
        also to a coincident reverse segment (reports carry no heading). Bad rows are counted
        in ``rejections`` by reason, never raised.
        """
        try:
            columns = [np.asarray(c, dtype=np.float64).ravel()
                       for c in (bs_index, x_m, y_m, speed_mps, rate_mbps)]
            n = len(columns[0])
            segment = (np.full(n, -1.0) if segment_id is None
                       else np.asarray(segment_id, dtype=np.float64).ravel())
            offset = (np.full(n, np.nan) if offset_m is None
                      else np.asarray(offset_m, dtype=np.float64).ravel())
        except (TypeError, ValueError):
            self.rejections["malformed_batch"] += _batch_length(bs_index)
            return 0
        if any(len(c) != n for c in (*columns, segment, offset)):
            self.rejections["malformed_batch"] += max(len(c) for c in (*columns, segment, offset))
            return 0
        if senders is not None and len(senders) != n:
            self.rejections["malformed_batch"] += max(n, len(senders))
            return 0
        bs, x, y, speed, rate = columns
        net, k_bs = self.network, self._builder.n_bs
        ok = np.ones(n, dtype=bool)
        for reason, bad in (
                ("invalid_bs", ~((bs >= 0) & (bs < k_bs) & (bs == np.floor(bs)))),
                ("invalid_value", ~(np.isfinite(speed) & (speed >= 0) & np.isfinite(rate) & (rate >= 0))),
                ("invalid_segment", ~((segment == np.floor(segment)) & (segment >= -1)
                                      & (segment < net.n_segments)) & ~np.isnan(segment))):
            self._reject(reason, bad, ok)
        direct = ok & (segment >= 0) & np.isfinite(offset)
        seg = np.where(direct, segment, 0).astype(np.int64)
        length = net.segment_length_m[seg]
        tolerance = self.match_tolerance_m
        inside = (offset >= -tolerance) & (offset <= length + tolerance)
        self._reject("invalid_offset", direct & ~inside, ok)
        direct &= ok
        self._reject("out_of_bounds", ~direct & ~self._bounds.contains(x, y), ok)  # before any geometry
        matched = np.flatnonzero(ok & ~direct)
        if len(matched):
            m_seg, m_off, _ = net.project(np.column_stack([x[matched], y[matched]]), tolerance)
            off_network = np.zeros(n, dtype=bool)
            off_network[matched[m_seg < 0]] = True
            self._reject("off_network", off_network, ok)
            seg[matched] = m_seg.clip(0)
            offset = offset.copy()  # never write into the caller's array
            offset[matched] = m_off
        rows = np.flatnonzero(ok)
        if senders is not None:
            sender = self.votes.indices(senders)
            within = self.votes.within_rate(sender[rows], now_s)
            self._reject_senders("rate_limited", int((~within).sum()))
            rows = rows[within]
        twin = rows[~direct[rows] & net.coincides_with_reverse[seg[rows]]]
        all_rows = np.concatenate([rows, twin])
        all_seg = np.concatenate([seg[rows], net.segment_reverse[seg[twin]]])
        all_off = np.concatenate([offset[rows], net.segment_length_m[seg[twin]] - offset[twin]])
        bins = self.layout.bin_index(all_seg, all_off)
        level = np.searchsorted(self.gamma_levels_mbps, rate[all_rows], side="left")  # levels below rate
        shape = self.counts.shape
        flat = ((self.speed_class(speed[all_rows]) * shape[1] + bins) * shape[2]
                + bs[all_rows].astype(np.int64)) * shape[3] + level
        if senders is not None:  # one vote per sender per (speed class, bin, BS)
            first = self.votes.first_votes(sender[all_rows], flat // shape[3])
            flat, voted = flat[first], np.unique(all_rows[first])
            self._reject_senders("duplicate_vote", len(rows) - len(voted))
            rows = voted
        np.add.at(self.counts.reshape(-1), flat, 1)
        self.reports_accepted += len(rows)
        self.revision += bool(len(rows))
        return len(rows)

    def _reject_senders(self, reason: str, count: int) -> None:
        """Sender-limit rejections (rate_limited, duplicate_vote): counted once they occur."""
        if count:
            self.rejections[reason] += count

    def _reject(self, reason: str, bad: NDArray[np.bool_], ok: NDArray[np.bool_]) -> None:
        """Count the still-accepted rows that are ``bad`` under ``reason`` and drop them from ``ok``."""
        bad = bad & ok
        self.rejections[reason] += int(bad.sum())
        ok &= ~bad

    def _esm_counts(self, esm_speeds_mps: ArrayLike) -> NDArray[np.uint32]:
        """(n_bins, K, G + 1) counters at each bin's ESM speed class."""
        speed = _check_esm(esm_speeds_mps, self.network.n_segments)
        speed_class = self.speed_class(speed)[self.layout.bin_segment]
        return self.counts[speed_class, np.arange(self.layout.n_bins)]

    def sample_counts(self, esm_speeds_mps: ArrayLike) -> NDArray[np.int64]:
        """(n_bins, K) reports behind each bin's estimate at its ESM speed class."""
        return _sum_levels(self._esm_counts(esm_speeds_mps), 0)

    def coverage_estimate(self, gamma_mbps: float, esm_speeds_mps: ArrayLike) -> NDArray[np.float64]:
        """(n_bins, K) estimated P(rate > gamma); NaN where a bin is unknown (< min_samples)."""
        level = self._level(gamma_mbps)
        counts = self._esm_counts(esm_speeds_mps)
        total, above = _sum_levels(counts, 0), _sum_levels(counts, level + 1)
        kept = total
        if self.trim_senders:  # leave out the k lowest votes: k = trim_senders, lowest levels first
            left_out = np.minimum(total, self.trim_senders)
            kept, above = total - left_out, above - np.maximum(left_out - (total - above), 0)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where((total >= self.min_samples) & (kept > 0), above / kept, np.nan)

    def covered_bins(self, gamma_mbps: float, epsilon: float,
                     esm_speeds_mps: ArrayLike) -> NDArray[np.bool_]:
        """(n_bins, K) covered mask the cells are built from (unknown bins are not covered)."""
        _check_gamma_epsilon(gamma_mbps, epsilon)
        with np.errstate(invalid="ignore"):
            return self.coverage_estimate(gamma_mbps, esm_speeds_mps) >= 1.0 - epsilon

    def cells(self, gamma_mbps: float, epsilon: float, esm_speeds_mps: ArrayLike,
              esm_revision: int = 0) -> CellMap:
        """Estimated gamma-rate cells; ``revision`` is the estimator's data revision."""
        covered = self.covered_bins(gamma_mbps, epsilon, esm_speeds_mps)
        return self._builder.build(covered, gamma_mbps, epsilon, self.revision, esm_revision)

    def _level(self, gamma_mbps: float) -> int:
        match = np.flatnonzero(np.isclose(self.gamma_levels_mbps, gamma_mbps, rtol=0, atol=1e-9))
        if len(match) != 1:
            raise RateMapError(f"gamma_mbps: {gamma_mbps} is not one of the gamma levels "
                               f"{self.gamma_levels_mbps.tolist()}")
        return int(match[0])

    # ------------------------------------------------------------------ checkpoints
    def state(self) -> dict[str, NDArray]:
        """The whole estimator state as arrays (for ccav_core.checkpoint), with the configuration
        it belongs to (speed classes, gamma levels, BSs, bins), which `restore` checks."""
        return {"counts": self.counts, "reports_accepted": np.int64(self.reports_accepted),
                "revision": np.int64(self.revision),
                "rejection_reasons": np.array(list(self.rejections), dtype=np.str_),
                "rejection_counts": np.array(list(self.rejections.values()), dtype=np.int64),
                "speed_classes_mps": self.speed_classes_mps, "gamma_levels_mbps": self.gamma_levels_mbps,
                "bs_xy_m": self.bs_xy_m, "bin_segment": self.layout.bin_segment,
                **{f"votes_{name}": value for name, value in self.votes.state().items()}}

    def restore(self, state: dict[str, NDArray]) -> None:
        """Replace the state by one `state()` returned, all or nothing; `RateMapError` (and no
        change) when it is incomplete or belongs to another configuration."""
        mine = self.state()
        if set(state) != set(mine):
            raise RateMapError(f"state: fields {sorted(set(state) ^ set(mine))} missing or unknown")
        for name in ("speed_classes_mps", "gamma_levels_mbps", "bs_xy_m", "bin_segment"):
            if not np.array_equal(state[name], mine[name]):
                raise RateMapError(f"state: {name} differs from this estimator's (another scenario)")
        counts = state["counts"]
        reasons, rejected = state["rejection_reasons"], state["rejection_counts"]
        if counts.shape != self.counts.shape or counts.dtype != self.counts.dtype \
                or reasons.shape != rejected.shape or (rejected < 0).any() \
                or int(state["reports_accepted"]) < 0 or int(state["revision"]) < 0:
            raise RateMapError("state: counters of the wrong shape, type or sign")
        try:  # the sender votes last: they raise before changing anything
            self.votes.restore({name.removeprefix("votes_"): value for name, value in state.items()
                                if name.startswith("votes_")})
        except ValueError as error:
            raise RateMapError(f"state: {error}") from None
        self.counts = counts.copy()
        self.reports_accepted = int(state["reports_accepted"])
        self.revision = int(state["revision"])
        self.rejections = Counter({reason: 0 for reason in self.REJECTION_REASONS})
        self.rejections.update(dict(zip(reasons.tolist(), rejected.tolist(), strict=True)))


# ---------------------------------------------------------------------- helpers
def _check_gamma_epsilon(gamma_mbps: float, epsilon: float) -> None:
    if not (np.isfinite(gamma_mbps) and gamma_mbps > 0):
        raise RateMapError("gamma_mbps: must be finite and > 0")
    if not 0 < epsilon < 1:
        raise RateMapError("epsilon: must lie in (0, 1)")


def _check_esm(esm_speeds_mps: ArrayLike, n_segments: int) -> NDArray[np.float64]:
    speed = np.asarray(esm_speeds_mps, dtype=np.float64)
    if speed.shape != (n_segments,) or not (np.isfinite(speed) & (speed >= 0)).all():
        raise RateMapError(f"esm_speeds_mps: must be {n_segments} finite speeds >= 0 (one per segment)")
    return speed


def _sum_levels(counts: NDArray[np.uint32], first: int) -> NDArray[np.int64]:
    """sum_{k >= first} counts[..., k], level by level (numpy reductions over a short last axis
    are several times slower)."""
    total = np.zeros(counts.shape[:-1], dtype=np.int64)
    for k in range(first, counts.shape[-1]):
        total += counts[..., k]
    return total


def _batch_length(column: object) -> int:
    try:
        return len(column)  # type: ignore[arg-type]
    except TypeError:
        return 1


def _frozen(array: NDArray) -> NDArray:
    array.flags.writeable = False
    return array
