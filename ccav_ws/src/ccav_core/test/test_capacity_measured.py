"""Capacity as driven (ccav_core.capacity.measured) on constructed samples: stays per AV and BS,
peak and p99 of AVs / N, cell-seconds above N, trips held at their origin; and a scenario's
demand section (ccav_core.model.demand) parsed and refused like every other key."""

import math

import numpy as np
import pytest

from ccav_core.capacity.measured import format_capacity, measure_capacity, measured_stays
from ccav_core.capacity.stays import Stay
from ccav_core.cctc.association import Association, ServedRun
from ccav_core.model.demand import Region
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.model.scenario import load_scenario, load_scenario_text
from ccav_core.model.scenario_errors import ScenarioError

# segment 0 served by BS 0 on [0, 100], BS 1 on (100, 200]
ASSOCIATION = Association((ServedRun(0, 0.0, 100.0, 0), ServedRun(0, 100.0, 200.0, 1)))


def samples(rows):
    t, av, offset = zip(*rows)
    return np.array(t, float), list(av), np.zeros(len(t), np.int64), np.array(offset, float)


def test_samples_make_one_stay_per_visit_ending_one_step_after_the_last():
    t, av, segment, offset = samples(
        [(0, "a", 10), (1, "a", 50), (2, "a", 150), (3, "a", 190), (0, "b", 20), (1, "b", 30)]
    )
    stays = measured_stays(ASSOCIATION, t, av, segment, offset)
    assert sorted(stays, key=lambda s: (s[0], s[1].entry_s)) == [
        ("a", Stay(0, 0.0, 2.0)),
        ("a", Stay(1, 2.0, 4.0)),
        ("b", Stay(0, 0.0, 2.0)),
    ]
    # a gap longer than max_gap_s splits a visit (the AV left and came back unseen)
    t, av, segment, offset = samples([(0, "a", 10), (1, "a", 20), (20, "a", 30), (21, "a", 40)])
    assert len(measured_stays(ASSOCIATION, t, av, segment, offset, max_gap_s=5.0)) == 2


def test_peak_p99_and_seconds_above_n_against_each_bs_capacity():
    stays = [("a", Stay(0, 0.0, 10.0)), ("b", Stay(0, 5.0, 15.0)), ("c", Stay(1, 0.0, 30.0))]
    measured = measure_capacity(stays, {0: 1, 1: 2}, [0.0, 30.0, 10.0])
    assert measured.peak_ratio == 2.0 and measured.peak_bs == 0
    assert measured.seconds_above_n == pytest.approx(5.0)  # BS 0 holds 2 > 1 over [5, 10)
    # time-weighted ratios: BS 0 at 1 for 10 s and 2 for 5 s, BS 1 at 0.5 for 30 s
    assert measured.p99_ratio == 2.0
    assert measured.held_trips == 2 and measured.median_wait_s == 20.0
    assert format_capacity(measured) == (
        "capacity: peak occupancy/N 2.00 (BS 0), p99 2.00, cell-seconds above N 5, "
        "held at origin 2 trips (median wait 20 s)"
    )
    within = measure_capacity(stays, {0: 2, 1: 2}, [])
    assert within.peak_ratio == 1.0 and within.seconds_above_n == 0.0
    assert math.isnan(within.median_wait_s) and within.held_trips == 0
    assert measure_capacity(stays, {0: 0}, []).peak_ratio == math.inf  # AVs under N = 0


def test_the_rush_scenario_concentrates_its_demand_and_bad_demand_is_refused():
    rush = load_scenario("rush")
    demand = rush.demand
    assert demand.algorithms == ("two_layer",) and demand.trips_per_algorithm == 60
    assert demand.fleet_parameters()["max_concurrent_trips"] == 60
    south = demand.origins.intersections(rush.network, range(rush.network.n_intersections))
    y = rush.network.intersection_xy_m[south, 1]
    assert south and y.max() <= 900.0
    assert load_scenario("manhattan").demand is None
    base = "name: t\nnetwork: {kind: grid, avenues: 3, streets: 3}\nbase_stations: {count: 1}\n"
    for bad, key in (
        ("demand: {trips: 3}", "demand.trips"),
        ("demand: {algorithms: []}", "demand.algorithms"),
        ("demand: {origins: {center_m: [1.0], radius_m: 5.0}}", "demand.origins.center_m"),
        ("demand: {goals: {center_m: [1.0, 2.0], radius_m: 0.0}}", "demand.goals.radius_m"),
        ("demand: {max_concurrent_trips: 0}", "demand.max_concurrent_trips"),
    ):
        with pytest.raises(ScenarioError, match=key.replace(".", r"\.")):
            load_scenario_text(base + bad)


def test_a_region_keeps_the_candidates_within_its_radius():
    network = manhattan_grid(avenues=3, streets=3, block_length_m=100.0, block_width_m=100.0)
    corner = Region((0.0, 0.0), 100.0)
    inside = corner.intersections(network, range(network.n_intersections))
    assert sorted(map(tuple, network.intersection_xy_m[inside].tolist())) == [
        (0.0, 0.0),
        (0.0, 100.0),
        (100.0, 0.0),
    ]
    assert corner.intersections(network, []) == []
