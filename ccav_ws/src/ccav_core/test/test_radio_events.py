"""Scripted radio events: a BS's transmit power changing at a simulated time, parsed from the
scenario, applied by the radio model, the fleet's reports and P_c (model.radio, sim.fleet)."""

import dataclasses

import numpy as np
import pytest
from test_trip_fleet import route

from ccav_core.model.radio import RadioModel, RadioModelError, RadioSchedule, TxPowerEvent
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.model.scenario import load_scenario, load_scenario_text, self_contained_yaml
from ccav_core.model.scenario_errors import ScenarioError
from ccav_core.model.speed_profile import REMARK3_ACCELERATION_MPS2
from ccav_core.sim.fleet import Fleet
from ccav_core.sim.trip import best_coverage_probability, drive

GAMMA_MBPS, EPSILON = 55.0, 0.05


@pytest.fixture(scope="module")
def world():
    network = manhattan_grid(avenues=4, streets=5)
    return network, RadioModel(network, np.array([[250.0, 200.0], [500.0, 300.0]]))


def test_a_power_offset_scales_the_bs_signal_and_its_interference(world) -> None:
    network, radio = world
    xy = network.point_at(np.arange(network.n_segments), network.segment_length_m / 2)
    weaker = radio.with_tx_power_offsets_db([-10.0, 0.0])
    gain, changed = radio.large_scale_gain_db(xy), weaker.large_scale_gain_db(xy)
    np.testing.assert_allclose(changed[:, 0], gain[:, 0] - 10.0)
    np.testing.assert_array_equal(changed[:, 1], gain[:, 1])
    speed = np.full(len(xy), 10.0)
    assert np.all(weaker.rate_mbps(0, xy, speed) < radio.rate_mbps(0, xy, speed))
    # reuse 1: BS 1 suffers less interference from the weaker BS 0
    assert np.all(weaker.rate_mbps(1, xy, speed) > radio.rate_mbps(1, xy, speed))
    assert np.all(radio.tx_power_offset_db == 0.0)  # the nominal model is unchanged
    for bad in ([-10.0], [np.nan, 0.0]):
        with pytest.raises(RadioModelError, match="tx_power_offset_db"):
            radio.with_tx_power_offsets_db(bad)


def test_the_schedule_applies_events_from_their_time_on_after_its_origin(world) -> None:
    _, radio = world
    schedule = RadioSchedule(
        radio,
        [TxPowerEvent(50.0, 1, 3.0), TxPowerEvent(10.0, 0, -6.0), TxPowerEvent(50.0, 0, -4.0)],
    )
    assert [event.t_s for event in schedule.events] == [10.0, 50.0, 50.0]
    assert schedule.epoch(1e12) == 0  # no origin yet: the nominal model
    schedule.origin_s = 1000.0
    np.testing.assert_array_equal(
        schedule.epoch([999.0, 1009.9, 1010.0, 1049.0, 1050.0]), [0, 0, 1, 1, 3]
    )
    assert schedule.at(0.0) is radio
    np.testing.assert_array_equal(schedule.at(1010.0).tx_power_offset_db, [-6.0, 0.0])
    np.testing.assert_array_equal(schedule.at(2000.0).tx_power_offset_db, [-10.0, 3.0])
    with pytest.raises(RadioModelError, match="bs_id 2"):
        RadioSchedule(radio, [TxPowerEvent(0.0, 2, 1.0)])


def test_the_fleet_reports_and_judges_each_sample_under_the_model_of_its_time(world) -> None:
    network, radio = world
    off = TxPowerEvent(30.0, 0, -40.0), TxPowerEvent(30.0, 1, -40.0)  # both BSs fade at 30 s
    schedule = RadioSchedule(radio, off)
    schedule.origin_s = 100.0
    fleet = Fleet(network, radio, GAMMA_MBPS, EPSILON, 10.0, seed=3, schedule=schedule)
    speeds = np.full(network.n_segments, 10.0)
    segments = route(network, [0, 1, 2, 6])
    fleet.start_trip("av", 1, "two_layer", 0, 6, 60.0, segments, speeds, t_s=100.0)
    trace = drive(network, segments, speeds, 10.0, REMARK3_ACCELERATION_MPS2)
    after = trace.t_s + 100.0 >= 130.0
    assert after.any() and not after.all()
    faded = radio.with_tx_power_offsets_db([-40.0, -40.0])
    covered = (
        np.where(
            after,
            best_coverage_probability(faded, trace.xy_m, trace.speed_mps, GAMMA_MBPS),
            best_coverage_probability(radio, trace.xy_m, trace.speed_mps, GAMMA_MBPS),
        )
        >= 1.0 - EPSILON
    )
    expected = float(np.dot(covered, trace.dt_s) / trace.dt_s.sum())
    static = Fleet(network, radio, GAMMA_MBPS, EPSILON, 10.0, seed=3)
    static.start_trip("av", 1, "two_layer", 0, 6, 60.0, segments, speeds, t_s=100.0)
    assert expected < static.active["av"].covered_fraction  # the fade uncovers some samples
    assert fleet.active["av"].covered_fraction == pytest.approx(expected)
    rows, t_s, finished = [], 100.0, []
    while fleet.active:
        t_s += 7.0  # ticks that straddle the event
        out = fleet.step(t_s)
        rows.append(
            (
                out.report_t_s,
                out.report_bs_id,
                out.report_xy_m,
                out.report_speed_mps,
                out.report_rate_mbps,
            )
        )
        finished += out.finished
    stamps, bs, xy, speed, rate = (np.concatenate(column) for column in zip(*rows))

    def error(model):  # how far the reported rates lie from a model's mean rates
        return np.abs(np.log(rate / model.rate_mbps(bs, xy, speed)))

    late = stamps >= 130.0
    assert late.any() and not late.all()
    assert np.median(error(faded)[late]) < 0.1 < np.median(error(radio)[late])
    assert np.median(error(radio)[~late]) < 0.1 < np.median(error(faded)[~late])
    (record,) = finished
    assert record.covered_fraction == pytest.approx(expected)


def test_a_first_route_is_judged_through_the_same_events_as_the_driven_one(world) -> None:
    network, radio = world
    schedule = RadioSchedule(radio, [TxPowerEvent(20.0, 0, -40.0), TxPowerEvent(20.0, 1, -40.0)])
    schedule.origin_s = 0.0
    fleet = Fleet(network, radio, GAMMA_MBPS, EPSILON, 10.0, seed=3, schedule=schedule)
    speeds = np.full(network.n_segments, 10.0)
    first = route(network, [0, 1, 2, 3])
    fleet.start_trip("av", 1, "two_layer", 0, 3, 60.0, first, speeds, t_s=0.0)
    static = Fleet(network, radio, GAMMA_MBPS, EPSILON, 10.0, seed=3)
    static.start_trip("av", 1, "two_layer", 0, 3, 60.0, first, speeds, t_s=0.0)
    trip = fleet.active["av"]
    assert trip.first_covered_fraction < static.active["av"].first_covered_fraction
    fleet.step(5.0)  # on the first RS
    assert fleet.reroute("av", [first[0], *route(network, [1, 5, 6, 7, 3])], 5.0)
    prefix = drive(network, first[:1], speeds, 10.0, REMARK3_ACCELERATION_MPS2)
    n = len(prefix)  # the samples driven so far are unchanged by the re-route
    np.testing.assert_array_equal(trip.trace.xy_m[: n - 1], prefix.xy_m[: n - 1])
    assert trip.first_covered_fraction == fleet.covered_fraction(
        drive(network, first, speeds, 10.0, REMARK3_ACCELERATION_MPS2), 0.0
    )


SCENARIO = """
name: events
network: {kind: grid, avenues: 3, streets: 3}
base_stations: {count: 2}
esm: {kind: constant, speed_mps: 10.0}
"""


def test_scenario_events_parse_sorted_and_survive_the_self_contained_yaml() -> None:
    text = SCENARIO + (
        "events:\n  - {t_s: 90, bs: 1, tx_power_change_db: -12.5}\n"
        "  - {t_s: 30.0, bs: 0, tx_power_change_db: 3}\n"
    )
    scenario = load_scenario_text(text)
    assert scenario.events == (TxPowerEvent(30.0, 0, 3.0), TxPowerEvent(90.0, 1, -12.5))
    again = load_scenario_text(self_contained_yaml(scenario))
    assert again.events == scenario.events
    assert scenario.radio_schedule().events == scenario.events
    assert scenario.radio_schedule() is not scenario.radio_schedule()  # each its own origin
    assert load_scenario_text(SCENARIO).events == ()


@pytest.mark.parametrize(
    ("events", "message"),
    [
        ("{t_s: 1}", "events: must be a list"),
        ("[5]", r"events\[0\]: must be a mapping"),
        ("[{bs: 0, tx_power_change_db: -3}]", r"events\[0\].t_s: missing"),
        ("[{t_s: -1, bs: 0, tx_power_change_db: -3}]", r"events\[0\].t_s: must be a finite"),
        ("[{t_s: .nan, bs: 0, tx_power_change_db: -3}]", r"events\[0\].t_s: must be a finite"),
        ("[{t_s: 1, bs: 2, tx_power_change_db: -3}]", r"events\[0\].bs: must be a BS index < 2"),
        ("[{t_s: 1, bs: -1, tx_power_change_db: -3}]", r"events\[0\].bs: must be an integer"),
        ("[{t_s: 1, bs: 0.5, tx_power_change_db: -3}]", r"events\[0\].bs: must be an integer"),
        ("[{t_s: 1, bs: 0, tx_power_change_db: 0}]", "tx_power_change_db: must be non-zero"),
        ("[{t_s: 1, bs: 0, tx_power_change_db: 61}]", "tx_power_change_db: must be non-zero"),
        ("[{t_s: 1, bs: 0, tx_power_change_db: -61}]", "tx_power_change_db: must be a finite"),
        ("[{t_s: 1, bs: 0, tx_power_change_db: '3'}]", "tx_power_change_db: must be a finite"),
        ("[{t_s: 1, bs: 0, tx_power_change_db: -3, at: 2}]", r"events\[0\].at: unknown key"),
    ],
)
def test_bad_scenario_events_are_typed_errors_naming_the_key(events: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        load_scenario_text(SCENARIO + f"events: {events}\n")


def test_the_packaged_shrink_scenario_shrinks_a_cell_of_manhattan() -> None:
    shrink, manhattan = load_scenario("manhattan_shrink"), load_scenario("manhattan")
    assert shrink.events and all(event.change_db < 0 for event in shrink.events)
    same = {f.name for f in dataclasses.fields(shrink)} - {"name", "events", "source", "text"}
    for name in same - {"network", "bs_xy_m", "esm_speeds_mps", "bs_channels", "radio"}:
        assert getattr(shrink, name) == getattr(manhattan, name), name
    np.testing.assert_array_equal(shrink.bs_xy_m, manhattan.bs_xy_m)
    np.testing.assert_array_equal(shrink.esm_speeds_mps, manhattan.esm_speeds_mps)
