"""Driving traces, P_c, measurements, the fleet's trip records and the metrics."""

import math

import numpy as np
import pytest

from ccav_core.experiments.metrics import TripOutcome, summarise
from ccav_core.model.radio import RadioModel
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.model.speed_profile import (
    REMARK3_ACCELERATION_MPS2,
    SpeedProfile,
    SpeedProfileError,
)
from ccav_core.sim.fleet import Fleet, survey_segments, survey_traces
from ccav_core.sim.trip import (
    best_coverage_probability,
    covered_fraction,
    drive,
    measure,
)


@pytest.fixture(scope="module")
def world():
    network = manhattan_grid(avenues=4, streets=5)
    radio = RadioModel(network, np.array([[250.0, 200.0], [500.0, 300.0]]))
    return network, radio


def route(network, nodes):
    return [
        int(np.flatnonzero((network.segment_from == a) & (network.segment_to == b))[0])
        for a, b in zip(nodes, nodes[1:])
    ]


def test_drive_samples_every_spacing_and_takes_length_over_speed(world) -> None:
    network, _ = world
    segments = route(network, [0, 1, 2, 6])
    speeds = np.full(network.n_segments, 10.0)
    speeds[segments[1]] = 20.0
    trace = drive(network, segments, speeds, spacing_m=10.0, acceleration_mps2=None)
    lengths = network.segment_length_m[segments]
    assert len(trace) == int(sum(np.ceil(lengths / 10.0)))
    assert trace.duration_s == pytest.approx(float(np.sum(lengths / speeds[segments])))
    assert np.all(np.diff(trace.t_s) > 0) and np.all(
        trace.offset_m < network.segment_length_m[trace.segment_id]
    )
    np.testing.assert_allclose(trace.xy_m, network.point_at(trace.segment_id, trace.offset_m))


def test_remark3_profile_slows_down_before_a_slower_segment(world) -> None:
    """Remark 3: the speed is continuous, never above a segment's cap, decelerates before the
    slower segment (crossing the boundary at its speed), accelerates after it at most at a, and
    the duration is the integral of dx / v(x)."""
    network, _ = world
    segments = route(network, [0, 1, 2, 6, 7])  # 250 m, 250 m, 100 m, 250 m
    caps = np.array([30.0, 10.0, 30.0, 20.0])
    speeds = np.full(network.n_segments, 99.0)
    speeds[segments] = caps
    a = REMARK3_ACCELERATION_MPS2
    lengths = network.segment_length_m[segments]
    profile = SpeedProfile.of(lengths, caps, a)
    # dense evaluation along the route: position x, segment k, offset inside it
    x = np.linspace(0.0, lengths.sum(), 200_001)
    ends = np.cumsum(lengths)
    k = np.minimum(np.searchsorted(ends, x, side="right"), len(lengths) - 1)
    offset = x - (ends[k] - lengths[k])
    v = profile.speed_mps(k, offset)
    assert (v <= caps[k] + 1e-9).all() and (v > 0).all()
    assert np.abs(np.diff(v**2)).max() <= 2 * a * np.diff(x).max() + 1e-9  # continuous, |a| bounded
    boundary = profile.speed_mps(np.arange(1, 4), np.zeros(3))
    np.testing.assert_allclose(boundary, [10.0, 10.0, 20.0])  # enters each slower cell slowed down
    np.testing.assert_allclose(profile.speed_mps([0, 3], [0.0, lengths[3]]), [30.0, 20.0])
    # before the 10 m/s segment: a ramp from 30 m/s of (30^2 - 10^2) / 2a = 200 m
    np.testing.assert_allclose(
        profile.speed_mps(0, [40.0, 150.0]), [30.0, np.sqrt(100 + 2 * a * 100.0)]
    )
    # the 100 m segment is too short to reach 30 m/s: it peaks where both ramps meet
    peak = profile.speed_mps(2, np.linspace(0, 100, 1001)).max()
    assert 20.0 < peak < 30.0 and peak == pytest.approx(np.sqrt((100 + 400 + 2 * a * 100) / 2))
    # duration = integral of dx / v(x) (trapezoid on the dense grid), and the trace's
    integral = float(np.sum(np.diff(x) * 0.5 * (1 / v[1:] + 1 / v[:-1])))
    assert profile.duration_s == pytest.approx(integral, rel=1e-6)
    trace = drive(network, segments, speeds, spacing_m=10.0, acceleration_mps2=a)
    assert trace.duration_s == pytest.approx(profile.duration_s, rel=1e-12)
    step = drive(network, segments, speeds, spacing_m=10.0, acceleration_mps2=None)
    assert trace.duration_s > step.duration_s == pytest.approx(float(np.sum(lengths / caps)))
    assert (trace.speed_mps <= step.speed_mps).all() and np.all(np.diff(trace.t_s) > 0)
    np.testing.assert_allclose(trace.t_s, profile.time_s(k_of(trace), trace.offset_m))
    np.testing.assert_allclose(trace.speed_mps, profile.speed_mps(k_of(trace), trace.offset_m))
    # each sample's dt is the exact time over its stretch: the time at its far end
    np.testing.assert_allclose(np.cumsum(trace.dt_s)[-1], profile.duration_s)
    # one speed everywhere: the profile is that speed (nothing to slow down for)
    flat = SpeedProfile.of(lengths, np.full(4, 20.0), a)
    assert flat.duration_s == pytest.approx(lengths.sum() / 20.0)
    for bad in (0.0, -1.0, float("inf"), float("nan")):
        with pytest.raises(SpeedProfileError, match="^acceleration_mps2:"):
            SpeedProfile.of(lengths, caps, bad)
    with pytest.raises(SpeedProfileError, match="^cap_mps:"):
        SpeedProfile.of(lengths, [30.0, 0.0, 30.0, 20.0], a)


def k_of(trace) -> np.ndarray:
    """Route position (index into ``segments``) of each sample of a route without repeats."""
    return np.concatenate([[0], np.cumsum(np.diff(trace.segment_id) != 0)])


def test_covered_fraction_is_the_time_share_with_some_bs_meeting_gamma(world) -> None:
    network, radio = world
    segments = route(network, [0, 1, 2, 3, 7, 11])
    for speed_mps in (10.0, 30.0):
        trace = drive(network, segments, np.full(network.n_segments, speed_mps), 10.0)
        covered = best_coverage_probability(radio, trace.xy_m, trace.speed_mps, 55.0) >= 0.95
        expected = float(np.sum(trace.dt_s[covered]) / trace.duration_s)
        assert covered_fraction(radio, trace, 55.0, 0.05) == pytest.approx(expected)
    slow = covered_fraction(
        radio, drive(network, segments, np.full(network.n_segments, 10.0), 10.0), 55.0, 0.05
    )
    fast = covered_fraction(
        radio, drive(network, segments, np.full(network.n_segments, 30.0), 10.0), 55.0, 0.05
    )
    assert fast <= slow  # channel aging: faster is never better covered
    assert (
        covered_fraction(radio, drive(network, [], np.ones(network.n_segments), 10.0), 55.0, 0.05)
        == 1.0
    )


def test_measurements_report_the_strongest_bss(world) -> None:
    network, radio = world
    trace = drive(network, route(network, [0, 1, 2]), np.full(network.n_segments, 10.0), 10.0)
    m = measure(radio, trace, np.random.default_rng(1), bs_per_sample=2)
    assert len(m.bs_id) == 2 * len(trace)
    gain = radio.large_scale_gain_db(trace.xy_m)
    assert set(m.bs_id[0::2]) <= set(np.argmax(gain, axis=1))  # first report: the strongest BS
    assert np.all(m.rate_mbps > 0)


def test_fleet_finishes_trips_with_reports_and_records(world) -> None:
    network, radio = world
    fleet = Fleet(network, radio, 55.0, 0.05, 10.0, seed=3)
    speeds = np.full(network.n_segments, 10.0)
    segments = route(network, [0, 1, 2, 6])
    speeds[segments[1]] = 30.0  # a faster cell in the middle: Remark 3's ramps in and out
    fleet.start_trip("av", 4, "two_layer", 0, 6, 45.0, segments, speeds, t_s=100.0)
    reports, finished = 0, []
    t_s = 100.0
    while fleet.active:
        t_s += 1.0
        out = fleet.step(t_s)
        reports += len(out.report_bs_id)
        assert all(100.0 <= stamp <= t_s for stamp in out.report_t_s)
        finished += out.finished
    trace = drive(network, segments, speeds, 10.0, REMARK3_ACCELERATION_MPS2)
    assert reports == 2 * len(trace)  # every sample reported exactly once
    (record,) = finished
    assert record.trip_duration_s == pytest.approx(trace.duration_s)
    assert record.covered_fraction == pytest.approx(covered_fraction(radio, trace, 55.0, 0.05))
    assert record.segment_ids == tuple(segments) and t_s - 100.0 >= trace.duration_s
    lengths = network.segment_length_m[segments]
    profile = SpeedProfile.of(lengths, speeds[segments], REMARK3_ACCELERATION_MPS2)
    assert record.trip_duration_s == pytest.approx(profile.duration_s)
    assert record.trip_duration_s > float(np.sum(lengths / speeds[segments]))  # ramps cost time


def test_survey_drives_every_road_once_per_pass_and_speed(world) -> None:
    network, _ = world
    traces = list(survey_traces(network, (10.0, 20.0), passes=2, spacing_m=10.0))
    assert len(traces) == 4
    driven = set(traces[0].segment_id.tolist())
    reverse = network.segment_reverse
    assert all(s in driven or reverse[s] in driven for s in range(network.n_segments))
    assert {float(t.speed_mps[0]) for t in traces} == {10.0, 20.0}


def test_survey_drives_each_direction_that_has_its_own_polyline() -> None:
    grid = manhattan_grid(avenues=11, streets=51)  # the paper's grid: one centre line per road
    assert len(survey_segments(grid)) == grid.n_segments // 2  # the survey costs what it did
    pytest.importorskip("sumolib")
    from ccav_core.model.scenario import load_scenario

    city = load_scenario("city").network  # SUMO: each direction drawn on its own side
    assert not city.coincides_with_reverse.any()
    assert sorted(survey_segments(city).tolist()) == list(range(city.n_segments))


def test_estimated_cells_agree_with_the_model_on_a_real_network_as_on_the_grid() -> None:
    """The survey's reports alone (GPS positions, map-matched) give the model's cells on the
    OSM-derived city, both directions of every two-way road included."""
    pytest.importorskip("sumolib")
    from ccav_core.cells.estimator import RateMapEstimator
    from ccav_core.cells.model_cells import cells_from_model
    from ccav_core.cells.types import covered_length_agreement
    from ccav_core.model.scenario import load_scenario

    scenario = load_scenario("city")
    network, radio, passes = scenario.network, scenario.radio_model(), 10
    estimator = RateMapEstimator(
        network,
        scenario.bs_xy_m,
        scenario.bin_length_m,
        scenario.speed_classes_mps,
        scenario.gamma_levels_mbps,
        min_samples=passes,
    )
    rng = np.random.default_rng(7)
    for trace in survey_traces(network, scenario.speed_classes_mps, passes, scenario.bin_length_m):
        m = measure(radio, trace, rng)
        estimator.add_reports(m.bs_id, m.xy_m[:, 0], m.xy_m[:, 1], m.speed_mps, m.rate_mbps)
    samples = estimator.sample_counts(scenario.esm_speeds_mps).sum(axis=1)
    assert (samples >= passes).all()  # every bin of every directed RS is known
    for gamma in (40.0, 55.0):
        estimated = estimator.cells(gamma, scenario.epsilon, scenario.esm_speeds_mps)
        model = cells_from_model(
            network,
            radio,
            scenario.bs_xy_m,
            scenario.esm_speeds_mps,
            gamma,
            scenario.epsilon,
            scenario.bin_length_m,
        )
        assert covered_length_agreement(network, estimated, model) >= 0.95


def test_summary_counts_trips_without_a_route_as_unsuccessful() -> None:
    outcomes = [
        TripOutcome("two_layer", True, 100.0, 1.0),
        TripOutcome("two_layer", True, 300.0, 1.0),
        TripOutcome("two_layer", False, math.nan, 0.0),
        TripOutcome("greedy", True, 50.0, 0.5),
    ]
    two_layer, greedy = summarise(outcomes)
    assert (two_layer.algorithm, two_layer.trips, two_layer.routes_found) == ("two_layer", 3, 2)
    assert two_layer.median_duration_s == 200.0 and two_layer.p90_duration_s == pytest.approx(280.0)
    assert two_layer.mean_covered_fraction == pytest.approx(2 / 3)
    assert two_layer.success_pct == pytest.approx(200 / 3)
    assert greedy.success_pct == 0.0 and greedy.mean_covered_fraction == 0.5


def test_covered_length_agreement_is_a_jaccard_index(world) -> None:
    from ccav_core.cells.types import CellMap, GammaCell, SegmentCoverage, covered_length_agreement

    network, _ = world

    def cells(*pieces):
        return CellMap(
            55.0,
            0.05,
            (
                GammaCell(
                    0,
                    (0.0, 0.0),
                    55.0,
                    0.05,
                    frozenset(),
                    tuple(SegmentCoverage(*p) for p in pieces),
                    frozenset(),
                    (),
                ),
            ),
            0,
            0,
        )

    a, b = cells((0, 0.0, 100.0)), cells((0, 50.0, 150.0), (1, 0.0, 50.0))
    assert covered_length_agreement(network, a, b) == pytest.approx(50.0 / 200.0)
    assert covered_length_agreement(network, a, a) == 1.0


def test_a_reroute_replaces_the_rest_of_the_route_and_keeps_the_first_routes_coverage(
    world,
) -> None:
    network, radio = world
    fleet = Fleet(network, radio, 55.0, 0.05, 10.0, seed=3)
    speeds = np.full(network.n_segments, 10.0)
    first = route(network, [0, 1, 2, 6])  # grid RIs: 0-1-2 along a street, then 2 -> 6
    other = route(network, [0, 1, 5, 6])
    fleet.start_trip("av", 4, "two_layer", 0, 6, 45.0, first, speeds, t_s=0.0)
    first_covered = fleet.active["av"].covered_fraction
    on_second_s = (network.segment_length_m[first[0]] + 15.0) / 10.0  # a sample on RS 1 -> 2
    assert not fleet.reroute("av", other, t_s=on_second_s)  # already on 1 -> 2: too late
    assert fleet.reroute("av", other, t_s=1.0)  # still on 0 -> 1: taken
    assert not fleet.reroute("ghost", other, t_s=1.0)
    t_s, finished = 1.0, []
    while fleet.active:
        t_s += 1.0
        finished += fleet.step(t_s).finished
    (record,) = finished
    driven = drive(network, other, speeds, 10.0)
    assert record.segment_ids == tuple(other) and record.reroutes == 1
    assert record.trip_duration_s == pytest.approx(driven.duration_s)
    assert record.covered_fraction == pytest.approx(covered_fraction(radio, driven, 55.0, 0.05))
    assert record.first_route_covered_fraction == pytest.approx(first_covered)
