"""Synthetic disc-shaped gamma-rate cells, for tests and benchmarks on networks too large for
the radio model (the documented synthetic layout; ground-truth cells come from
``cells.model_cells.cells_from_model``).

The covered part of a segment is its chord inside the BS's disc of ``radius_m``; segments on the
BS's own streets (their line passes within 1 m of the BS) use ``los_radius_m`` instead, a
street-canyon line-of-sight arm like the radio model's (segments are taken as straight lines
between their RIs, exact for grids). The cell is made contiguous as the paper's condition 2
requires: the RIs reached by a covered chord that are connected, through segments wholly
covered, to the one nearest the BS, those whole segments, and the chords reaching one of these
RIs. Core nodes follow ``cells.builder``: the RIs two cells share and the midpoints of the
overlaps of their chords that touch no RI.
"""

from __future__ import annotations

import math
from collections import defaultdict

import numpy as np
from numpy.typing import ArrayLike
from scipy.sparse import coo_array
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

from ccav_core.cells.types import (
    END_TOLERANCE_M,
    CellMap,
    CoreNode,
    GammaCell,
    IdSet,
    SegmentRuns,
)
from ccav_core.model.bs_placement import lattice_positions
from ccav_core.model.roadnet import RoadNetwork

# Radii / BS spacing of the default layout: NLOS discs that do not meet, line-of-sight arms along
# the BS's own streets that overlap the neighbours' (few core nodes per cell, like model cells).
DEFAULT_RADIUS_FACTOR = 0.45
DEFAULT_LOS_RADIUS_FACTOR = 0.7
LOS_LINE_TOLERANCE_M = 1.0  # a segment whose line passes this close to the BS is one of its streets
CHORD_BLOCK_BSS = 1024  # BSs whose candidate segments are examined at once (bounds the memory)


def disc_cell_map(
    network: RoadNetwork,
    bs_xy_m: ArrayLike,
    radius_m: ArrayLike,
    los_radius_m: ArrayLike | None = None,
    gamma_mbps: float = 55.0,
    epsilon: float = 0.05,
    revision: int = 0,
    esm_revision: int = 0,
) -> CellMap:
    """The CellMap of discs of ``radius_m`` (scalar or one per BS) around ``bs_xy_m``; segments
    whose line passes within 1 m of the BS (its own streets) are covered up to ``los_radius_m``
    (default: ``radius_m``), a street-canyon line-of-sight arm."""
    bs_xy = np.asarray(bs_xy_m, dtype=np.float64).reshape(-1, 2)
    k = len(bs_xy)
    radius = np.broadcast_to(np.asarray(radius_m, dtype=np.float64), (k,))
    los_radius = (
        radius
        if los_radius_m is None
        else np.broadcast_to(np.asarray(los_radius_m, dtype=np.float64), (k,))
    )
    pair_bs, pair_seg, t0, t1 = _chords(network, bs_xy, radius, los_radius)
    length = network.segment_length_m
    run_a = np.where(t0 <= 0.0, 0.0, t0 * length[pair_seg])
    run_b = np.where(t1 >= 1.0, length[pair_seg], t1 * length[pair_seg])
    keep, ri_bs, ri_id = _contiguous(network, bs_xy, pair_bs, pair_seg, t0, t1)
    pair_bs, pair_seg, run_a, run_b = pair_bs[keep], pair_seg[keep], run_a[keep], run_b[keep]
    cores = _core_nodes(network, ri_bs, ri_id, pair_bs, pair_seg, run_a, run_b)
    ri_split = np.searchsorted(ri_bs, np.arange(k + 1))
    run_order = np.lexsort((pair_seg, pair_bs))
    pair_bs, pair_seg, run_a, run_b = (
        pair_bs[run_order],
        pair_seg[run_order],
        run_a[run_order],
        run_b[run_order],
    )
    run_split = np.searchsorted(pair_bs, np.arange(k + 1))
    cells = []
    for b in range(k):
        lo, hi = run_split[b], run_split[b + 1]
        segs, a_m, b_m = pair_seg[lo:hi], run_a[lo:hi], run_b[lo:hi]
        cells.append(
            GammaCell(
                bs_id=b,
                bs_xy_m=(float(bs_xy[b, 0]), float(bs_xy[b, 1])),
                gamma_mbps=float(gamma_mbps),
                epsilon=float(epsilon),
                intersections=IdSet.of(ri_id[ri_split[b] : ri_split[b + 1]]),
                segments=SegmentRuns.from_columns(segs, a_m, b_m),
                full_segments=IdSet.of(segs[(a_m == 0.0) & (b_m == length[segs])]),
                core_nodes=tuple(cores[b]),
            )
        )
    return CellMap(
        float(gamma_mbps), float(epsilon), tuple(cells), int(revision), int(esm_revision)
    )


def _chords(
    network: RoadNetwork, bs_xy: np.ndarray, radius: np.ndarray, los_radius: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(BS, segment, t0, t1) of every segment crossing a BS's disc: the chord p0 + t delta,
    t in [t0, t1] (the LOS radius on the BS's own streets), by BS; CHORD_BLOCK_BSS BSs at a
    time, so the candidates held at once stay few at any number of BSs."""
    xy, seg_from, seg_to = network.intersection_xy_m, network.segment_from, network.segment_to
    p0, delta = xy[seg_from], xy[seg_to] - xy[seg_from]
    # Candidate (BS, segment) pairs: segment midpoints within radius + half the longest chord.
    chord = np.hypot(delta[:, 0], delta[:, 1])
    reach = np.maximum(radius, los_radius) + 0.5 * float(chord.max(initial=0.0)) + 1e-9
    tree = cKDTree(p0 + 0.5 * delta)
    blocks = [
        _block_chords(tree, p0, delta, bs_xy, radius, los_radius, reach, lo)
        for lo in range(0, len(bs_xy), CHORD_BLOCK_BSS)
    ]
    columns = zip(*blocks) if blocks else ([], [], [], [])
    return tuple(
        np.concatenate([*column, np.zeros(0, dtype)])
        for column, dtype in zip(columns, (np.int64, np.int64, np.float64, np.float64))
    )


def _block_chords(
    tree: cKDTree,
    p0: np.ndarray,
    delta: np.ndarray,
    bs_xy: np.ndarray,
    radius: np.ndarray,
    los_radius: np.ndarray,
    reach: np.ndarray,
    lo: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``_chords`` of the CHORD_BLOCK_BSS BSs from ``lo``."""
    hi = min(lo + CHORD_BLOCK_BSS, len(bs_xy))
    near = tree.query_ball_point(bs_xy[lo:hi], reach[lo:hi])
    pair_bs = np.repeat(np.arange(lo, hi), [len(s) for s in near])
    pair_seg = np.fromiter((s for ss in near for s in ss), np.int64, len(pair_bs))
    # Chord of each segment inside its disc: |p0 + t delta - bs| = r, t in [0, 1].
    rel = p0[pair_seg] - bs_xy[pair_bs]
    d = delta[pair_seg]
    qa = np.maximum((d * d).sum(axis=1), 1e-300)
    on_line = np.abs(d[:, 0] * rel[:, 1] - d[:, 1] * rel[:, 0]) <= LOS_LINE_TOLERANCE_M * np.sqrt(
        qa
    )
    r = np.where(on_line, los_radius[pair_bs], radius[pair_bs])
    qb = (d * rel).sum(axis=1)
    qc = (rel * rel).sum(axis=1) - r**2
    root = np.sqrt(np.maximum(qb * qb - qa * qc, 0.0))
    t0 = np.clip((-qb - root) / qa, 0.0, 1.0)
    t1 = np.clip((-qb + root) / qa, 0.0, 1.0)
    hit = (qb * qb - qa * qc > 0) & (t1 > t0)
    return pair_bs[hit], pair_seg[hit], t0[hit], t1[hit]


def _contiguous(
    network: RoadNetwork,
    bs_xy: np.ndarray,
    pair_bs: np.ndarray,
    pair_seg: np.ndarray,
    t0: np.ndarray,
    t1: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The paper's condition 2 (a contiguous cell): (which chords to keep, the BS and RI of every
    kept RI, by BS): the RIs connected through wholly covered segments to the RI nearest the BS,
    and the chords reaching one of them."""
    xy, seg_from, seg_to = network.intersection_xy_m, network.segment_from, network.segment_to
    # RIs reached by a run, and the component (via whole segments) of the one nearest the BS.
    ri_bs = np.concatenate([pair_bs[t0 <= 0.0], pair_bs[t1 >= 1.0]])
    ri_id = np.concatenate([seg_from[pair_seg[t0 <= 0.0]], seg_to[pair_seg[t1 >= 1.0]]])
    keys = np.unique(ri_bs * network.n_intersections + ri_id)
    ri_bs, ri_id = np.divmod(keys, network.n_intersections)
    full = (t0 <= 0.0) & (t1 >= 1.0)
    u = np.searchsorted(keys, pair_bs[full] * network.n_intersections + seg_from[pair_seg[full]])
    v = np.searchsorted(keys, pair_bs[full] * network.n_intersections + seg_to[pair_seg[full]])
    graph = coo_array((np.ones(len(u)), (u, v)), shape=(len(keys),) * 2)
    _, label = connected_components(graph, directed=False)
    distance = np.hypot(*(xy[ri_id] - bs_xy[ri_bs]).T)
    nearest = np.full(len(bs_xy), -1, dtype=np.int64)
    by_distance = np.lexsort((distance, ri_bs))
    first = np.ones(len(by_distance), dtype=bool)
    first[1:] = ri_bs[by_distance][1:] != ri_bs[by_distance][:-1]
    nearest[ri_bs[by_distance][first]] = by_distance[first]
    kept_ri = label == label[np.maximum(nearest[ri_bs], 0)]

    def kept(bs: np.ndarray, ri: np.ndarray) -> np.ndarray:
        """Whether RI ``ri`` is in the cell of ``bs``."""
        if not len(keys):
            return np.zeros(len(bs), dtype=bool)
        key = bs * network.n_intersections + ri
        pos = np.minimum(np.searchsorted(keys, key), len(keys) - 1)
        return (keys[pos] == key) & kept_ri[pos]

    keep = ((t0 <= 0.0) & kept(pair_bs, seg_from[pair_seg])) | (
        (t1 >= 1.0) & kept(pair_bs, seg_to[pair_seg])
    )
    return keep, ri_bs[kept_ri], ri_id[kept_ri]


def _core_nodes(
    network: RoadNetwork, ri_bs, ri_id, run_bs, run_seg, run_a, run_b
) -> dict[int, list[CoreNode]]:
    """Core nodes per BS: shared RIs, and midpoints of run overlaps touching no RI."""
    cores: dict[int, list[CoreNode]] = defaultdict(list)
    xy, seg_from, seg_to = network.intersection_xy_m, network.segment_from, network.segment_to
    for group in _groups(ri_id):
        ri = int(ri_id[group[0]])
        point = (float(xy[ri, 0]), float(xy[ri, 1]))
        for i in group:
            for j in group:
                if i != j:
                    cores[int(ri_bs[i])].append(CoreNode(int(ri_bs[j]), ri, None, None, point))
    length = network.segment_length_m
    for group in _groups(run_seg):
        for x, i in enumerate(group):
            for j in group[x + 1 :]:
                lo, hi = max(run_a[i], run_a[j]), min(run_b[i], run_b[j])
                s = int(run_seg[i])
                if hi - lo > 0 and lo > END_TOLERANCE_M and hi < length[s] - END_TOLERANCE_M:
                    middle = 0.5 * (lo + hi)  # on the straight line, as the chords are
                    at = middle / length[s]
                    px, py = (xy[seg_from[s]] + at * (xy[seg_to[s]] - xy[seg_from[s]])).tolist()
                    for a, b in ((i, j), (j, i)):
                        cores[int(run_bs[a])].append(
                            CoreNode(int(run_bs[b]), None, s, float(middle), (px, py))
                        )
    return cores


def _groups(values: np.ndarray) -> list[np.ndarray]:
    """Index groups of two or more equal values."""
    order = np.argsort(values, kind="stable")
    ordered = values[order]
    starts = (
        np.flatnonzero(np.concatenate([[True], ordered[1:] != ordered[:-1]]))
        if len(order)
        else order
    )
    ends = np.append(starts[1:], len(order))
    multi = ends - starts > 1
    return [order[a:b] for a, b in zip(starts[multi].tolist(), ends[multi].tolist())]


def uniform_disc_cells(
    network: RoadNetwork,
    n_bs: int,
    radius_factor: float = DEFAULT_RADIUS_FACTOR,
    los_radius_factor: float | None = DEFAULT_LOS_RADIUS_FACTOR,
    gamma_mbps: float = 55.0,
    epsilon: float = 0.05,
) -> CellMap:
    """Discs around ``n_bs`` BSs placed uniformly (``bs_placement.lattice_positions``, snapped to the
    nearest RI); radius and LOS arm radius (None: no arms) = factor x the BS spacing
    sqrt(area / n_bs)."""
    x0, y0, x1, y1 = network.bounding_box_m()
    bs_xy = network.intersection_xy_m[
        network.nearest_intersection(lattice_positions(n_bs, (x0, y0, x1, y1)))
    ]
    spacing = math.sqrt(max(x1 - x0, 1.0) * max(y1 - y0, 1.0) / n_bs)
    los = None if los_radius_factor is None else los_radius_factor * spacing
    return disc_cell_map(network, bs_xy, radius_factor * spacing, los, gamma_mbps, epsilon)
