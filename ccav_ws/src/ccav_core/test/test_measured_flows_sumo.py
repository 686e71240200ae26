"""measured_flows against SUMO's own edge data, on a case whose truth SUMO reports.

One straight one-way road of five edges through one cell; the cell covers edges 1 and 3 and not
the 20 m edge 2 between them (a coverage hole, as the shadowed gamma-rate cells have: every AV
is sampled in it at least once at 1 s steps). SUMO drives a known flow (``vehsPerHour``) from
edge 0 to edge 4; its edgeData on edges 1 and 3 give the truth: ``entered`` on edge 1 is the
AVs that entered the cell, ``sampledSeconds`` the AV-seconds in it, ``speed`` the time-weighted
speed. The states measure_flows gets are SUMO's positions every step, map-matched as ``ccav
eval`` does (RoadNetwork.project). Each AV visits the cell once; crossing the hole is a short
gap of the visit, not a second entry. The road is what eq. (flow) assumes (every AV drives the
whole lane through the cell, L = 1), so eq. (flow) at the measured point must match too.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy as np
import pytest

libsumo = pytest.importorskip("libsumo")

from ccav_core.cctc.traffic_geometry import cell_geometry  # noqa: E402 (after the skip)
from ccav_core.cells.types import CellMap, GammaCell, SegmentCoverage  # noqa: E402
from ccav_core.model.roadnet import RoadNetwork  # noqa: E402
from ccav_core.sim.measured_flows import ControllerPoint, measure_flows  # noqa: E402
from ccav_core.sim.sumo_network import GENERATED_PREFIX, sumo_binary, sumo_network  # noqa: E402

EDGE_LENGTHS_M = (300.0, 290.0, 20.0, 290.0, 300.0)  # edge 2: the hole in the cell
CELL_EDGES = (1, 3)
SPEED_LIMIT_MPS = 13.89
LANE_WIDTH_M = 3.0
DEMAND_END_S = 600.0
HORIZON_S = 800.0  # the last AV has left the road by then
# Sampling at 1 s against SUMO's continuous accounting: an AV's first and last sample in each of
# the cell's two stretches are up to 1 s off its true entry and exit, of ~46 s in the cell; every
# AV drives alike (free flow, no dawdling), so the offsets do not average out (1.5-1.7 % here).
TOLERANCE = 0.025


def _road() -> RoadNetwork:
    x_m = np.concatenate([[0.0], np.cumsum(EDGE_LENGTHS_M)])
    n = len(EDGE_LENGTHS_M)
    xy = np.column_stack([x_m, np.zeros_like(x_m)])
    return RoadNetwork(
        intersection_xy_m=xy,
        segment_from=np.arange(n),
        segment_to=np.arange(1, n + 1),
        segment_length_m=np.array(EDGE_LENGTHS_M),
        segment_lanes=np.ones(n, dtype=np.int32),
        segment_speed_limit_mps=np.full(n, SPEED_LIMIT_MPS),
        segment_reverse=np.full(n, -1),
        shape_xy_m=np.stack([xy[:-1], xy[1:]], axis=1).reshape(-1, 2),
        shape_offsets=np.arange(0, 2 * n + 1, 2),
    )


def _cell_map(network: RoadNetwork) -> CellMap:
    covered = tuple(SegmentCoverage(s, 0.0, float(network.segment_length_m[s])) for s in CELL_EDGES)
    cell = GammaCell(0, (600.0, 50.0), 55.0, 0.05, frozenset(), covered, frozenset(CELL_EDGES), ())
    return CellMap(55.0, 0.05, (cell,), 1, 1)


def _drive(network: RoadNetwork, vehicles_per_hour: float, work: Path):
    """SUMO's run: the AVs' states every step (t, AV, x, y, speed) and its edgeData per edge."""
    net = sumo_network(network, None, work)
    last = f"{GENERATED_PREFIX}{network.n_segments - 1}"
    (work / "routes.xml").write_text(
        '<routes><vType id="av" sigma="0" speedFactor="1"/>'
        f'<flow id="f" type="av" from="{GENERATED_PREFIX}0" to="{last}" begin="0" '
        f'end="{DEMAND_END_S}" vehsPerHour="{vehicles_per_hour}" departSpeed="max"/></routes>'
    )
    edge_data = work / "edges.xml"
    (work / "meandata.xml").write_text(
        f'<additional><edgeData id="truth" file="{edge_data}" begin="0" end="{HORIZON_S}"/>'
        "</additional>"
    )
    libsumo.start(
        [
            sumo_binary("sumo"),
            *("-n", str(net.path), "-r", str(work / "routes.xml")),
            *("-a", str(work / "meandata.xml"), "--step-length", "1", "--no-step-log", "true"),
            *("--no-warnings", "true", "--seed", "1"),
        ]
    )
    rows = []
    try:
        while libsumo.simulation.getTime() < HORIZON_S:
            libsumo.simulationStep()
            t_s = libsumo.simulation.getTime()
            for av in libsumo.vehicle.getIDList():
                x, y = libsumo.vehicle.getPosition(av)
                rows.append((t_s, av, x, y, libsumo.vehicle.getSpeed(av)))
    finally:
        libsumo.close()
    edges = {
        e.get("id"): e
        for e in ElementTree.parse(edge_data).getroot().iter("edge")
        if not e.get("id").startswith(":")
    }
    return rows, edges, net.edge_map


@pytest.mark.parametrize("vehicles_per_hour", [600.0, 1500.0])
def test_measured_entries_occupancy_and_speed_match_sumo_edge_data(vehicles_per_hour, tmp_path):
    network, cell_map = _road(), _cell_map(_road())
    rows, edges, edge_map = _drive(network, vehicles_per_hour, tmp_path)
    t_s = np.array([r[0] for r in rows])
    avs = np.array([r[1] for r in rows])
    segments, offsets_m, _distance = network.project(np.array([r[2:4] for r in rows]))
    speed_mps = np.array([r[4] for r in rows])
    geometry = cell_geometry(network, cell_map, 0, LANE_WIDTH_M)
    assert geometry.lanes == 1  # one lane in, one out: the hole does not split the road
    assert geometry.road_area_m2 == pytest.approx(580.0 * LANE_WIDTH_M)
    point = ControllerPoint(SPEED_LIMIT_MPS, 20, geometry.lanes, geometry.road_area_m2, 1.0, 30.0)
    result = measure_flows(
        network,
        cell_map,
        t_s,
        avs,
        segments,
        offsets_m,
        speed_mps,
        {0: point},
        {0: 1.0},
        LANE_WIDTH_M,
    )
    cell, minutes = result.cells[0], result.window_s / 60.0
    truth = [edges[edge_map.edge_ids[s]] for s in CELL_EDGES]
    entered = int(truth[0].get("entered"))
    assert entered == len(set(avs.tolist())) > 0.9 * vehicles_per_hour * DEMAND_END_S / 3600
    assert all(int(e.get("entered")) == entered for e in truth)  # all cross the hole
    av_seconds = sum(float(e.get("sampledSeconds")) for e in truth)
    speed = sum(float(e.get("speed")) * float(e.get("sampledSeconds")) for e in truth) / av_seconds
    # measured: each AV enters once (its states in the hole are a short gap of one visit)
    assert cell.measured_av_per_min * minutes == pytest.approx(entered, abs=0.5)
    assert cell.mean_avs * result.window_s == pytest.approx(av_seconds, rel=TOLERANCE)
    assert cell.mean_speed_mps == pytest.approx(speed, rel=TOLERANCE)
    # eq. (flow) at the measured point is the measured flow here (its assumptions hold), with L
    # as the geometry counts it and as the visits do (the same here)
    assert cell.entry_lanes == 1
    assert cell.model_entry_lanes_av_per_min == cell.model_at_measured_av_per_min
    assert cell.driven_per_visit_m == pytest.approx(cell.lane_length_per_lane_m, rel=TOLERANCE)
    assert cell.model_at_measured_av_per_min == pytest.approx(
        cell.measured_av_per_min, rel=2 * TOLERANCE
    )
