"""SUMO co-simulation core: edge mapping, route conversion and rejection, lock-step driving."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import sumolib

from ccav_core.cctc.association import serving_association
from ccav_core.cells.model_cells import cells_from_model
from ccav_core.model.radio import RadioModel
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.model.scenario import load_scenario
from ccav_core.sim.sumo_cosim import SumoFleet
from ccav_core.sim.sumo_network import (
    EdgeMap,
    RouteRejected,
    SumoNetworkError,
    sumo_network,
)
from ccav_core.sim.sumo_settings import SumoSettings
from ccav_core.sim.trip import covered_fraction

GAMMA_MBPS, EPSILON = 100.0, 0.05  # partly covered routes on the small grid


@pytest.fixture(scope="module")
def grid():
    return manhattan_grid(4, 3, 250.0, 100.0)


@pytest.fixture(scope="module")
def grid_net(grid, tmp_path_factory):
    return sumo_network(grid, None, tmp_path_factory.mktemp("sumo_net"))


def _segment(network, a: int, b: int) -> int:
    return int(np.flatnonzero((network.segment_from == a) & (network.segment_to == b))[0])


def test_grid_edges_map_one_to_one_onto_segments_with_their_ends(grid, grid_net):
    net = sumolib.net.readNet(str(grid_net.path), withInternal=True)
    assert len(grid_net.edge_map.edge_ids) == grid.n_segments
    for i, edge_id in enumerate(grid_net.edge_map.edge_ids):
        edge = net.getEdge(edge_id)
        assert grid_net.edge_map.segment(edge_id) == i
        assert edge.getFromNode().getID() == f"ri{grid.segment_from[i]}"
        assert edge.getToNode().getID() == f"ri{grid.segment_to[i]}"
        assert len(edge.getLanes()) == grid.segment_lanes[i]
        assert edge.getSpeed() == pytest.approx(grid.segment_speed_limit_mps[i])
    internal = next(e.getID() for e in net.getEdges(withInternal=True) if e.getID().startswith(":"))
    assert grid_net.edge_map.segment(internal) == -1


def test_every_grid_move_u_turns_included_is_a_sumo_connection(grid, grid_net):
    moves = {
        (grid_net.edge_map.edge_ids[s], grid_net.edge_map.edge_ids[t])
        for s in range(grid.n_segments)
        for t in np.flatnonzero(grid.segment_from == grid.segment_to[s])
    }
    assert moves <= grid_net.connections
    assert len(moves) == len(grid_net.connections)


def test_city_edges_are_the_files_edge_ids_and_its_moves_its_connections():
    scenario = load_scenario("city")
    sumo_net = sumo_network(scenario.network, scenario.network_file, Path("/nonexistent"))
    assert sumo_net.path == scenario.network_file
    assert sumo_net.edge_map.edge_ids == scenario.network.segment_names
    network = scenario.network
    moves = {
        (network.segment_names[a], network.segment_names[b])
        for a, b in zip(network.move_from_segment, network.move_to_segment)
    }
    assert moves == sumo_net.connections


def test_route_conversion_and_rejection(grid, grid_net):
    route = [_segment(grid, 0, 1), _segment(grid, 1, 2), _segment(grid, 2, 6)]
    assert grid_net.check_route(route) == [f"rs{s}" for s in route]
    with pytest.raises(RouteRejected, match="no SUMO connection"):
        grid_net.check_route([route[0], route[2]])
    for bad in ([], [grid.n_segments], [-1]):
        with pytest.raises(RouteRejected):
            grid_net.check_route(bad)


def test_generated_networks_with_turn_rules_are_refused(tmp_path):
    city = load_scenario("city").network
    with pytest.raises(SumoNetworkError, match="only grids"):
        sumo_network(city, None, tmp_path)  # an embedded SUMO network without its file
    restricted = dataclasses.replace(
        manhattan_grid(3, 3),
        segment_names=(),
        move_from_segment=np.array([0]),
        move_to_segment=np.array([1]),
    )
    with pytest.raises(SumoNetworkError, match="turn restrictions"):
        sumo_network(restricted, None, tmp_path)


def _fleet(grid, tmp_path, **settings):
    radio = RadioModel(grid, [[250.0, 100.0], [500.0, 0.0]], seed=1)
    options = dict(background_period_s=10.0, warmup_s=20.0, work_dir=tmp_path)
    options.update(settings)
    return SumoFleet(
        grid, None, radio, GAMMA_MBPS, EPSILON, seed=3, settings=SumoSettings(**options)
    )


def _drive(fleet, trips, t0_s=1000.0, limit_steps=600):
    """Start `trips` (av_id, segments, speeds) and step until all are done; outputs per step."""
    for k, (av_id, route, speeds) in enumerate(trips):
        fleet.start_trip(av_id, k, "test", 0, 0, 1.0, route, speeds, t0_s)
    outputs, t_s = [], t0_s
    while fleet.active and len(outputs) < limit_steps:
        t_s += fleet.settings.step_length_s
        outputs.append(fleet.step(t_s))
    return outputs


def test_trips_drive_the_given_route_in_sumo_with_results_from_their_trajectories(grid, tmp_path):
    fleet = _fleet(grid, tmp_path)
    route = [_segment(grid, a, b) for a, b in ((0, 1), (1, 5), (5, 6), (6, 7), (7, 11))]
    speeds = np.full(grid.n_segments, 30.0)
    speeds[route[1]] = 8.0  # the ESM's speed on one segment: the AV's maximum speed there
    try:
        outputs = _drive(fleet, [("a", route, speeds), ("b", route[::-1][:1], speeds)])
        with pytest.raises(RouteRejected):
            fleet.start_trip("c", 9, "test", 0, 0, 1.0, [route[0], route[2]], speeds, 5000.0)
    finally:
        fleet.close()
    assert fleet.rejected_routes == 1 and fleet.changed_routes == 0
    records = {r.av_id: r for out in outputs for r in out.finished}
    assert set(records) == {"a", "b"}
    record, trajectory = records["a"], fleet.trajectories["a"]
    assert record.segment_ids == tuple(route)
    assert record.length_m == pytest.approx(grid.segment_length_m[route].sum())
    trace = trajectory.trace(1.0)
    assert record.trip_duration_s == pytest.approx(trace.duration_s)
    assert record.covered_fraction == covered_fraction(fleet.radio, trace, GAMMA_MBPS, EPSILON)
    assert 0.0 < record.covered_fraction < 1.0  # this route leaves coverage somewhere
    # driven by SUMO: segments in the route's order, speeds within each segment's maximum
    driven = [s for s in trajectory.segment_id if s >= 0]
    assert [s for i, s in enumerate(driven) if i == 0 or driven[i - 1] != s] == route
    on_slow = np.array(trajectory.segment_id) == route[1]
    assert np.array(trajectory.speed_mps)[on_slow].max() <= 8.0 + 1e-9
    assert max(trajectory.speed_mps) > 8.0
    # reports: every sample of the trajectory, at its SUMO position and speed, two BSs each
    reported = np.concatenate([out.report_xy_m for out in outputs])
    times = np.concatenate([out.report_t_s for out in outputs])
    owners = [av for out in outputs for av in out.report_av_ids]
    mine = np.array([av == "a" for av in owners])
    assert np.array_equal(reported[mine][::2], np.array(trajectory.xy_m))
    assert np.array_equal(times[mine][::2], np.array(trajectory.t_s))
    # AV states: where SUMO has them
    states = [s for out in outputs for s in out.states if s.av_id == "a"]
    assert [s.xy_m for s in states] == trajectory.xy_m[: len(states)]


def test_same_seed_same_trips_and_sumo_refusals_are_counted(grid, tmp_path):
    route = [_segment(grid, 0, 1), _segment(grid, 1, 2)]
    speeds = np.full(grid.n_segments, 20.0)
    results = []
    for _run in range(2):
        fleet = _fleet(grid, tmp_path)
        try:
            outputs = _drive(fleet, [("a", route, speeds)])
        finally:
            fleet.close()
        results.append(([r for out in outputs for r in out.finished], fleet.trajectories["a"].xy_m))
    assert results[0] == results[1]
    fleet = _fleet(grid, tmp_path, background_period_s=0.0)
    # a route the connection check lets through but SUMO itself refuses: an edge SUMO lacks
    edge_ids = list(fleet.net.edge_map.edge_ids)
    edge_ids[route[1]] = "no_such_edge"
    fleet.net = dataclasses.replace(
        fleet.net,
        edge_map=EdgeMap(tuple(edge_ids)),
        connections=fleet.net.connections | {(edge_ids[route[0]], "no_such_edge")},
    )
    try:
        fleet.start_trip("x", 0, "test", 0, 0, 1.0, route, speeds, 1000.0)
        fleet.step(1001.0)
        rejections = fleet.take_rejections()
    finally:
        fleet.close()
    assert [r.av_id for r, _reason in rejections] == ["x"]
    assert "SUMO refused" in rejections[0][1] and fleet.rejected_routes == 1
    assert not fleet.active


def test_admission_holds_an_av_until_its_first_cell_has_room(grid, tmp_path):
    route = [_segment(grid, 0, 1)]
    speeds = np.full(grid.n_segments, 20.0)
    fleet = _fleet(grid, tmp_path, background_period_s=0.0)
    radio = fleet.radio
    cells = cells_from_model(grid, radio, radio.bs_xy_m, speeds, 55.0, EPSILON)  # covers route
    fleet.set_association(serving_association(grid, cells))  # who serves where: the cells'
    try:
        bs = fleet.serving_bs(route[0], 0.0)
        assert bs >= 0
        fleet.set_admission_limit(bs, 0)  # N = 0: this BS controls no AV, it holds nobody
        assert fleet.admission_limit[bs] == np.inf
        fleet.set_admission_limit(bs, 1)
        fleet.start_trip("a", 0, "test", 0, 0, 1.0, route, speeds, 1000.0)
        fleet.start_trip("b", 1, "test", 0, 0, 1.0, route, speeds, 1000.0)
        t_s, departures = 1000.0, {}
        while fleet.active and t_s < 1400.0:
            t_s += 1.0
            fleet.step(t_s)
            for av_id, trip in fleet.active.items():
                if trip.depart_s is not None:
                    departures.setdefault(av_id, t_s)
    finally:
        fleet.close()
    assert not fleet.active and fleet.admission_waits > 0
    a_arrival = fleet.trajectories["a"].t_s[-1]
    assert fleet.trajectories["b"].depart_s > a_arrival  # b waited until a left the cell


def test_a_reroute_replaces_the_rest_of_the_route_in_sumo(grid, tmp_path):
    fleet = _fleet(grid, tmp_path)
    first = [_segment(grid, a, b) for a, b in ((0, 1), (1, 5), (5, 6), (6, 7), (7, 11))]
    other = [_segment(grid, a, b) for a, b in ((0, 1), (1, 2), (2, 6), (6, 7), (7, 11))]
    speeds = np.full(grid.n_segments, 10.0)
    finished, taken, t_s = [], False, 1000.0
    try:
        fleet.start_trip("a", 0, "test", 0, 11, 1.0, first, speeds, t_s)
        assert not fleet.reroute("a", other, t_s)  # not driving yet
        while fleet.active and t_s < 1600.0:
            t_s += fleet.settings.step_length_s
            finished += fleet.step(t_s).finished
            trip = fleet.active.get("a")
            if not taken and trip is not None and trip.segment_id == first[0]:
                assert not fleet.reroute("a", other[1:], t_s)  # must start on the current RS
                taken = fleet.reroute("a", other, t_s)
    finally:
        fleet.close()
    assert taken and fleet.refused_reroutes == 0 and fleet.changed_routes == 0
    (record,) = finished
    assert record.segment_ids == tuple(other) and record.reroutes == 1
    driven = [s for s in fleet.trajectories["a"].segment_id if s >= 0]
    assert [s for i, s in enumerate(driven) if i == 0 or driven[i - 1] != s] == other
    assert record.length_m == pytest.approx(grid.segment_length_m[other].sum())
