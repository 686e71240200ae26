"""Shared fixtures for the routing tests: hand-made cells and an independent CC-feasibility
walker that reads only the raw CellMap (not ccav_core.routing.cell_graph)."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from ccav_core.cells.disc_cells import disc_cell_map
from ccav_core.cells.types import CellMap, CoreNode, GammaCell, SegmentCoverage
from ccav_core.model.roadnet import RoadNetwork, manhattan_grid

TOL_M = 1e-6


def draw_disc_case(draw, network: RoadNetwork, max_bs: int, max_queries: int) -> tuple:
    """(network, random disc cells, an ESM from {10, 20, 30} m/s, random (start, goal) queries)
    for hypothesis strategies (split segments arise where discs overlap between RIs)."""
    x0, y0, x1, y1 = network.bounding_box_m()
    n_bs = draw(st.integers(1, max_bs))
    bs_xy = [(draw(st.floats(x0, x1)), draw(st.floats(y0, y1))) for _ in range(n_bs)]
    radius = [draw(st.floats(40.0, 220.0)) for _ in range(n_bs)]
    speeds = st.sampled_from([10.0, 20.0, 30.0])
    n = network.n_segments
    esm = np.array(draw(st.lists(speeds, min_size=n, max_size=n)))
    ids = st.integers(0, network.n_intersections - 1)
    queries = draw(st.lists(st.tuples(ids, ids), min_size=1, max_size=max_queries))
    return network, disc_cell_map(network, bs_xy, radius), esm, queries


def segment_between(network: RoadNetwork, u: int, v: int) -> int:
    """The RS u -> v."""
    return int(np.flatnonzero((network.segment_from == u) & (network.segment_to == v))[0])


def make_cell(
    network: RoadNetwork, bs_id: int, intersections, full_pairs=(), partial=(), cores=()
) -> GammaCell:
    """A GammaCell from RI ids, whole RSs given as (u, v) pairs, partial runs (u, v, start_m,
    end_m) and core nodes (neighbour, ri) or (neighbour, (u, v), offset_m)."""
    full = [segment_between(network, u, v) for u, v in full_pairs]
    runs = [SegmentCoverage(s, 0.0, float(network.segment_length_m[s])) for s in full]
    runs += [SegmentCoverage(segment_between(network, u, v), a, b) for u, v, a, b in partial]
    core_nodes = []
    for core in cores:
        if isinstance(core[1], tuple):
            seg = segment_between(network, *core[1])
            xy = tuple(network.point_at(seg, core[2]).tolist())
            core_nodes.append(CoreNode(core[0], None, seg, float(core[2]), xy))
        else:
            xy = tuple(network.intersection_xy_m[core[1]].tolist())
            core_nodes.append(CoreNode(core[0], core[1], None, None, xy))
    xy = (
        tuple(network.intersection_xy_m[min(intersections)].tolist())
        if intersections
        else (0.0, 0.0)
    )
    return GammaCell(
        bs_id,
        xy,
        55.0,
        0.05,
        frozenset(intersections),
        tuple(runs),
        frozenset(full),
        tuple(core_nodes),
    )


def cell_map(*cells: GammaCell, gamma_mbps: float = 55.0) -> CellMap:
    return CellMap(gamma_mbps, 0.05, tuple(cells), 0, 0)


# Two streets of four RIs, 100 m blocks: RIs 0-3 at y = 0, 4-7 at y = 100.
STRIP = manhattan_grid(avenues=4, streets=2, block_length_m=100.0, block_width_m=100.0)


def split_segment_cells(network: RoadNetwork) -> CellMap:
    """A covers RIs 0, 1 and RS 1 -> 2 up to 60 m (2 -> 1 from 40 m); B covers RIs 2, 3 and
    the rest from 40 m (from 0 m to 60 m); the overlaps hold core nodes at 50 m."""
    a = make_cell(
        network,
        0,
        {0, 1},
        [(0, 1), (1, 0)],
        [(1, 2, 0.0, 60.0), (2, 1, 40.0, 100.0)],
        [(1, (1, 2), 50.0), (1, (2, 1), 50.0)],
    )
    b = make_cell(
        network,
        1,
        {2, 3},
        [(2, 3), (3, 2)],
        [(1, 2, 40.0, 100.0), (2, 1, 0.0, 60.0)],
        [(0, (1, 2), 50.0), (0, (2, 1), 50.0)],
    )
    return cell_map(a, b)


def reentry_cells(network: RoadNetwork) -> CellMap:
    """A holds RIs 0, 1, 2, 3, 5, 6 but not the street RS 1 <-> 2 (its way from 1 to 2 is the
    detour 1 -> 5 -> 6 -> 2); B is just RIs 1, 2 and that RS. The fastest route 0 -> 3 is A,
    B, A: it enters A twice."""
    a_pairs = [(0, 1), (1, 0), (1, 5), (5, 1), (5, 6), (6, 5), (6, 2), (2, 6), (2, 3), (3, 2)]
    a = make_cell(network, 0, {0, 1, 2, 3, 5, 6}, a_pairs, cores=[(1, 1), (1, 2)])
    b = make_cell(network, 1, {1, 2}, [(1, 2), (2, 1)], cores=[(0, 1), (0, 2)])
    return cell_map(a, b)


def walk_is_cc_feasible(network: RoadNetwork, cells: CellMap, intersections, segments) -> bool:
    """Whether a route (RIs, whole RSs) is a sequence of sub-paths each inside one cell, joined
    at core nodes the two cells share; computed from the raw CellMap only."""
    by_id = {c.cell_id: c for c in cells.cells}

    def runs(cell: GammaCell, seg: int):
        full = [(0.0, float(network.segment_length_m[seg]))] if seg in cell.full_segments else []
        return full + [(r.start_m, r.end_m) for r in cell.segments if r.segment_id == seg]

    def shared(a: int, b: int, match) -> bool:
        return any(match(q) for q in by_id[a].core_nodes if q.neighbour_cell_id == b) and any(
            match(q) for q in by_id[b].core_nodes if q.neighbour_cell_id == a
        )

    def close_at_ri(state: set[int], ri: int) -> set[int]:
        state = {c for c in state if ri in by_id[c].intersections}
        grown = True
        while grown:
            extra = {
                b
                for a in state
                for b in by_id
                if b not in state
                and ri in by_id[b].intersections
                and shared(a, b, lambda q: q.intersection_id == ri)
            }
            grown = bool(extra)
            state |= extra
        return state

    state = close_at_ri(set(by_id), intersections[0])
    for seg in segments:
        length = float(network.segment_length_m[seg])
        reach = {
            c: max(b for a, b in runs(by_id[c], seg) if a <= TOL_M)
            for c in state
            if any(a <= TOL_M for a, _ in runs(by_id[c], seg))
        }
        grown = True
        while grown:
            grown = False
            for a, end in list(reach.items()):
                for q in by_id[a].core_nodes:
                    b = q.neighbour_cell_id
                    if (
                        q.segment_id == seg
                        and q.offset_m <= end + TOL_M
                        and b in by_id
                        and shared(
                            a,
                            b,
                            lambda k, q=q, seg=seg: (
                                k.segment_id == seg and abs(k.offset_m - q.offset_m) <= TOL_M
                            ),
                        )
                    ):
                        for x0, x1 in runs(by_id[b], seg):
                            if x0 - TOL_M <= q.offset_m <= x1 + TOL_M and x1 > reach.get(b, -1.0):
                                reach[b], grown = x1, True
        to = int(network.segment_to[seg])
        state = close_at_ri({c for c, end in reach.items() if end >= length - TOL_M}, to)
        if not state:
            return False
    return True


def test_walker_accepts_split_segment_route():
    strip = STRIP
    cells = split_segment_cells(strip)
    segs = [
        segment_between(strip, 0, 1),
        segment_between(strip, 1, 2),
        segment_between(strip, 2, 3),
    ]
    assert walk_is_cc_feasible(strip, cells, [0, 1, 2, 3], segs)


def test_walker_rejects_touching_runs_without_core_node():
    strip = STRIP
    a = make_cell(strip, 0, {0, 1}, [(0, 1)], [(1, 2, 0.0, 50.0)])
    b = make_cell(strip, 1, {2, 3}, [(2, 3)], [(1, 2, 50.0, 100.0)])
    segs = [segment_between(strip, 0, 1), segment_between(strip, 1, 2)]
    assert not walk_is_cc_feasible(strip, cell_map(a, b), [0, 1, 2], segs)
