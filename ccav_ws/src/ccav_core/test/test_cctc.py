"""Tests of the single-cell CCTC model: the KPI N_Gamma^v(B), eq. (flow)/(Fm), Lemma 1, Remark 3."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ccav_core.cctc.cell_kpi import (
    COMFORTABLE_ACCELERATION_MPS2,
    CctcParameters,
    CellGeometry,
    InvalidCctcParameters,
    boundary_speed_profile_mps,
    cell_admission,
    cell_sum_flow_av_per_min,
    doppler_frequency_hz,
    lemma1_operating_point,
    lemma1_optimal_speed_mps,
    max_avs_closed_form,
    max_avs_per_channel,
    max_controllable_avs,
    maximise_cell_flow,
    pilot_interval_s,
    required_pilot_interval_s,
)

C_MPS = 299_792_458.0
# The paper's numerical setting at f_c = 1 GHz, alpha = 2, lambda_m T_m = 50 Hz * 5 ms = 0.25.
PAPER = CctcParameters(
    carrier_frequency_hz=1e9,
    alpha=2.0,
    t_pilot_s=0.5e-3,
    t_slot_s=0.1e-3,
    message_rate_hz=50.0,
    t_message_s=5e-3,
    mimo_users=10,
    lane_width_m=3.0,
)
RED = CellGeometry(lanes=2, road_area_m2=12_000.0)
# v* = c (1 - 0.25) / (2 * 1e9 * 0.5e-3 * 10) = 0.75 * 299792458 / 1e7 = 22.48443435 m/s
V_STAR_MPS = 22.48443435

SLOW = settings(max_examples=40, deadline=None)

parameters = st.builds(
    CctcParameters,
    carrier_frequency_hz=st.floats(1e8, 1e11),
    alpha=st.floats(1.01, 20.0),
    t_pilot_s=st.floats(1e-5, 2e-3),
    t_slot_s=st.floats(1e-5, 1e-3),
    message_rate_hz=st.just(50.0),
    t_message_s=st.floats(0.01, 0.95).map(lambda q: q / 50.0),
    mimo_users=st.integers(1, 16),
    lane_width_m=st.just(3.0),
)


def brute_force_gl(speed_mps: float, params: CctcParameters, horizon_s: float) -> int:
    """The largest N with eq. (gL) by direct evaluation of its left-hand side (test oracle)."""
    t_v = C_MPS / (params.alpha * params.carrier_frequency_hz * speed_mps)
    best = 0
    for n in range(1, 10_000):
        slots = (
            math.ceil(n * (horizon_s / t_v) * params.t_pilot_s / params.t_slot_s) * params.t_slot_s
        )
        messages = (
            math.ceil(n / params.mimo_users)
            * params.message_rate_hz
            * horizon_s
            * params.t_message_s
        )
        if slots + messages > horizon_s:
            return best
        best = n
    raise AssertionError("no bound found")


def test_doppler_and_pilot_interval_by_hand() -> None:
    # f_D = 30 * 1e9 / 299792458 = 100.0692 Hz; T_v = 1 / (2 * 100.0692) = 4.99654 ms
    assert doppler_frequency_hz(30.0, 1e9) == pytest.approx(100.069228, rel=1e-7)
    assert pilot_interval_s(30.0, PAPER) == pytest.approx(4.99654e-3, rel=1e-5)
    # rounded down to whole 0.1 ms slots: 49 slots
    assert pilot_interval_s(30.0, PAPER, whole_slots=True) == pytest.approx(4.9e-3, rel=1e-12)
    assert pilot_interval_s(0.0, PAPER) == math.inf


def test_required_pilot_interval_by_hand() -> None:
    # eq. (gL22): T_v >= N T_pilot / (1 - ceil(N/L) q): N = 10 -> 5 ms / 0.75, N = 11 -> 5.5 ms / 0.5
    assert required_pilot_interval_s(10, PAPER) == pytest.approx(6.666667e-3, rel=1e-6)
    assert required_pilot_interval_s(11, PAPER) == pytest.approx(11e-3, rel=1e-12)
    # 4 groups leave no pilot time (only v = 0 fits); 5 groups never fit
    assert required_pilot_interval_s(40, PAPER) == math.inf
    assert math.isnan(required_pilot_interval_s(41, PAPER))


def test_kpi_at_paper_parameters_by_hand() -> None:
    assert lemma1_optimal_speed_mps(PAPER) == pytest.approx(V_STAR_MPS, rel=1e-9)
    # at v*, T_pilot / T_v = 0.075 = (1 - q) / L, so exactly L AVs fit (a floating-point edge)
    assert max_avs_per_channel(V_STAR_MPS, PAPER) == 10
    assert max_avs_closed_form(V_STAR_MPS, PAPER) == 10
    # at v*/2, p = 0.0375: k = 1 -> min(10, floor(0.75/p) = 20) = 10, k = 2 -> min(20, floor(0.5/p)
    # = 13) = 13, k = 3 -> min(30, floor(0.25/p) = 6) = 6: N = 13
    assert max_avs_per_channel(V_STAR_MPS / 2, PAPER) == 13
    assert max_avs_closed_form(V_STAR_MPS / 2, PAPER) == 13
    # v -> 0: only the messages bound N: 4 groups of 10
    assert max_avs_per_channel(0.0, PAPER) == 40
    assert max_avs_per_channel(1e6, PAPER) == 0


def test_closed_form_between_its_branches() -> None:
    # T_pilot / T_v = 0.06 (v = 0.06 c / (alpha f_c T_pilot) = 17.9875 m/s): eq. (gL2)'s N = iL
    # branch read literally gives floor(1 / (0.06 + 0.025)) = 11, but 11 AVs need 2 groups:
    # 0.66 + 0.5 > 1. k = 1: min(10, floor(0.75 / 0.06) = 12) = 10; k = 2: floor(0.5 / 0.06) = 8.
    speed_mps = 0.06 * C_MPS / (2 * 1e9 * 0.5e-3)
    assert max_avs_closed_form(speed_mps, PAPER) == max_avs_per_channel(speed_mps, PAPER) == 10


def test_linearity_in_channels() -> None:
    assert max_controllable_avs(V_STAR_MPS, PAPER, 3.0) == 30
    assert max_controllable_avs(V_STAR_MPS, PAPER, 2.5) == 25
    assert max_controllable_avs(V_STAR_MPS, PAPER, 0.35) == 3  # floor(3.5)
    assert max_controllable_avs(V_STAR_MPS, PAPER, 0.0) == 0


def test_cell_sum_flow_by_hand() -> None:
    # eq. (flow): 60 * 2 lanes * 3 m * 10 AVs * 22.48443435 m/s / 12000 m^2 = 6.745330305 AV/min
    assert cell_sum_flow_av_per_min(10, V_STAR_MPS, RED, PAPER) == pytest.approx(
        6.745330305, rel=1e-9
    )
    point = lemma1_operating_point(PAPER, RED, channels=1.0)
    assert (point.avs_per_channel, point.controllable_avs) == (10, 10)
    assert point.flow_av_per_min == pytest.approx(6.745330305, rel=1e-9)
    # eq. (Fm): spacing max(D, C / (W N)) = max(500, 400) m -> 60 * 2 * 22.4844 / 500 = 5.39626
    headway = dataclasses.replace(PAPER, min_headway_m=500.0)
    assert cell_sum_flow_av_per_min(10, V_STAR_MPS, RED, headway) == pytest.approx(
        5.396264, rel=1e-6
    )
    assert cell_sum_flow_av_per_min(0, V_STAR_MPS, RED, headway) == 0.0


def test_finite_horizon_by_hand() -> None:
    # T = 10 ms at v* (T_v = 6.667 ms): N = 10 needs ceil(10 * 1.5 * 0.5 / 0.1) = 75 slots = 7.5 ms
    # of pilots + 1 group * 50 Hz * 10 ms * 5 ms = 2.5 ms of messages = T exactly; N = 11 needs
    # 8.3 ms + 5 ms > T.
    assert max_avs_per_channel(V_STAR_MPS, PAPER, horizon_s=10e-3) == 10


@pytest.mark.parametrize("speed_mps", [1.3, 5.3, 11.1, 17.7, 23.9, 29.9, 44.0, 80.0, 300.0])
@pytest.mark.parametrize("horizon_s", [0.05, 0.3, 2.0])
def test_eq_gl_against_direct_evaluation(speed_mps: float, horizon_s: float) -> None:
    expected = brute_force_gl(speed_mps, PAPER, horizon_s)
    assert max_avs_per_channel(speed_mps, PAPER, horizon_s=horizon_s) == expected


@SLOW
@given(params=parameters, speed_mps=st.floats(0.1, 200.0))
def test_closed_form_gl2_solves_gl22(params: CctcParameters, speed_mps: float) -> None:
    n = max_avs_per_channel(speed_mps, params)
    assert max_avs_closed_form(speed_mps, params) == n
    # n satisfies eq. (gL22), n + 1 does not
    p = params.t_pilot_s / pilot_interval_s(speed_mps, params)
    q = params.message_load

    def lhs(m: int) -> float:
        return m * p + math.ceil(m / params.mimo_users) * q

    assert n == 0 or lhs(n) <= 1 + 1e-9
    assert lhs(n + 1) > 1 - 1e-9


@SLOW
@given(params=parameters, horizon_s=st.floats(0.01, 5.0), speed_mps=st.floats(0.1, 200.0))
def test_finite_horizon_never_exceeds_small_slot_form(
    params: CctcParameters, horizon_s: float, speed_mps: float
) -> None:
    small_slot = max_avs_per_channel(speed_mps, params)
    assert max_avs_per_channel(speed_mps, params, horizon_s=horizon_s) <= small_slot


def test_long_horizon_converges_to_small_slot_form() -> None:
    speeds = np.array([3.1, 9.7, 15.2, 27.3, 41.0])
    long = max_avs_per_channel(speeds, PAPER, horizon_s=1e4)
    assert np.array_equal(long, max_avs_per_channel(speeds, PAPER))
    # T = 5 ms at 3.1 m/s (T_v = 48.35 ms): eq. (gL22) fits 24 AVs (0.2482 + 3 * 0.25 <= 1), but
    # eq. (gL) needs ceil(24 * (5 / 48.35) * 0.5 / 0.1) = 13 slots = 1.3 ms + 3.75 ms > 5 ms; 23 fit.
    short = max_avs_per_channel(speeds, PAPER, horizon_s=5e-3)
    assert short[0] == 23 and long[0] == 24
    assert np.all(short <= long)


@SLOW
@given(
    params=parameters,
    speeds=st.lists(st.floats(0.0, 300.0), min_size=2, max_size=20),
    whole_slots=st.booleans(),
)
def test_kpi_decreases_with_speed(
    params: CctcParameters, speeds: list[float], whole_slots: bool
) -> None:
    ordered = np.sort(np.array(speeds))
    n = max_avs_per_channel(ordered, params, whole_slots=whole_slots)
    assert np.all(np.diff(n) <= 0)


@SLOW
@given(params=parameters)
def test_closed_form_v_star_is_the_numeric_optimum(params: CctcParameters) -> None:
    numeric = maximise_cell_flow(params, RED)
    closed = lemma1_operating_point(params, RED)
    assert numeric.speed_mps == pytest.approx(lemma1_optimal_speed_mps(params), rel=1e-9)
    assert numeric.flow_av_per_min == pytest.approx(closed.flow_av_per_min, rel=1e-9)
    assert numeric.avs_per_channel == closed.avs_per_channel == params.mimo_users


@SLOW
@given(
    params=parameters,
    speed_limit_mps=st.floats(0.5, 100.0),
    min_headway_m=st.sampled_from([0.0, 20.0, 300.0]),
    whole_slots=st.booleans(),
    channels=st.sampled_from([1.0, 2.5, 3.0]),
)
def test_numeric_optimum_beats_a_dense_grid_and_the_closed_form(
    params: CctcParameters,
    speed_limit_mps: float,
    min_headway_m: float,
    whole_slots: bool,
    channels: float,
) -> None:
    params = dataclasses.replace(
        params, speed_limit_mps=speed_limit_mps, min_headway_m=min_headway_m
    )
    geometry = CellGeometry(lanes=3, road_area_m2=6_000.0)
    best = maximise_cell_flow(params, geometry, channels, whole_slots=whole_slots)
    assert best.speed_mps <= speed_limit_mps

    def flow(speeds_mps: np.ndarray) -> np.ndarray:
        avs = max_controllable_avs(speeds_mps, params, channels, whole_slots=whole_slots)
        return np.asarray(cell_sum_flow_av_per_min(avs, speeds_mps, geometry, params))

    assert flow(np.array(best.speed_mps)) == pytest.approx(best.flow_av_per_min, rel=1e-12)
    grid = np.linspace(1e-3, speed_limit_mps, 3000)
    assert flow(grid).max() <= best.flow_av_per_min * (1 + 1e-9)
    closed_speed = np.array(lemma1_optimal_speed_mps(params))
    assert flow(closed_speed) <= best.flow_av_per_min * (1 + 1e-9)


def test_numeric_optimum_where_the_closed_form_fails() -> None:
    # Speed limit 14 m/s < v*: at 14 m/s N = 10 (F = 0.03 * 10 * 14 = 4.2 AV/min), but two groups at
    # N = 11..20 reach N v = (1 - 2q) c / (alpha f_c T_pilot) = 149.896 m/s: F = 4.49689 AV/min,
    # slowest tie N = 20 at 7.4948 m/s.
    limited = dataclasses.replace(PAPER, speed_limit_mps=14.0)
    assert lemma1_operating_point(limited, RED).flow_av_per_min == pytest.approx(4.2, rel=1e-9)
    best = maximise_cell_flow(limited, RED)
    assert best.flow_av_per_min == pytest.approx(4.4968869, rel=1e-7)
    assert (best.avs_per_channel, best.speed_mps) == (20, pytest.approx(7.4948114, rel=1e-7))

    # Headway: C / (W D) = 3000 / (3 * 200) = 5 AVs at most, so F = 60 * 2 v / 200 grows with v
    # until N < 5: v = 0.75 * 299.792458 / 5 = 44.9689 m/s, F = 26.981 vs 13.491 at v*.
    small = CellGeometry(lanes=2, road_area_m2=3_000.0)
    headway = dataclasses.replace(PAPER, min_headway_m=200.0)
    assert lemma1_operating_point(headway, small).flow_av_per_min == pytest.approx(
        13.49066, rel=1e-6
    )
    best = maximise_cell_flow(headway, small)
    assert best.speed_mps == pytest.approx(44.968869, rel=1e-7)
    assert best.flow_av_per_min == pytest.approx(26.98132, rel=1e-6)

    # Whole slots: T_v(v*) = 6.667 ms rounds down to 6.6 ms, so only 9 AVs fit at v*; N = 9 needs
    # T_v >= 9 * 0.5 / 0.75 = 6 ms = 60 slots, reached up to v = c / (2e9 * 6e-3) = 24.9827 m/s,
    # F = 0.03 * 9 * 24.9827 = 6.74533 AV/min, the unrounded optimum again.
    best = maximise_cell_flow(PAPER, RED, whole_slots=True)
    assert (best.avs_per_channel, best.speed_mps) == (9, pytest.approx(24.9827048, rel=1e-8))
    assert best.flow_av_per_min == pytest.approx(6.745330305, rel=1e-9)
    assert max_avs_per_channel(V_STAR_MPS, PAPER, whole_slots=True) == 9


def test_no_controllable_av_raises() -> None:
    with pytest.raises(InvalidCctcParameters, match="horizon_s"):
        maximise_cell_flow(PAPER, RED, horizon_s=1e-5)
    # L = 1, q = 0.5: one AV per channel at any speed, so half a channel controls none
    single = dataclasses.replace(PAPER, mimo_users=1, t_message_s=0.01)
    assert max_avs_per_channel(np.array([0.1, 10.0, 100.0]), single).tolist() == [1, 1, 1]
    with pytest.raises(InvalidCctcParameters, match="channels"):
        maximise_cell_flow(single, RED, channels=0.5)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("carrier_frequency_hz", 0.0),
        ("carrier_frequency_hz", math.nan),
        ("alpha", 1.0),
        ("alpha", 0.5),
        ("t_pilot_s", 0.0),
        ("t_slot_s", -1e-4),
        ("message_rate_hz", 0.0),
        ("t_message_s", 0.0),
        ("t_message_s", 0.02),  # lambda_m T_m = 50 * 0.02 = 1
        ("mimo_users", 0),
        ("mimo_users", 2.5),
        ("mimo_users", True),
        ("lane_width_m", 0.0),
        ("min_headway_m", -1.0),
        ("speed_limit_mps", 0.0),
    ],
)
def test_invalid_parameters_raise(field: str, value: object) -> None:
    expected = (
        "message_rate_hz \\* t_message_s" if (field, value) == ("t_message_s", 0.02) else field
    )
    with pytest.raises(InvalidCctcParameters, match=expected):
        dataclasses.replace(PAPER, **{field: value})
    assert issubclass(InvalidCctcParameters, ValueError)


def test_invalid_arguments_raise() -> None:
    with pytest.raises(InvalidCctcParameters, match="speed_mps"):
        max_avs_per_channel(-1.0, PAPER)
    with pytest.raises(InvalidCctcParameters, match="speed_mps"):
        max_avs_closed_form(0.0, PAPER)
    with pytest.raises(InvalidCctcParameters, match="channels"):
        max_controllable_avs(10.0, PAPER, -1.0)
    with pytest.raises(InvalidCctcParameters, match="horizon_s"):
        max_avs_per_channel(10.0, PAPER, horizon_s=0.0)
    with pytest.raises(InvalidCctcParameters, match="n_avs"):
        required_pilot_interval_s(0, PAPER)
    with pytest.raises(InvalidCctcParameters, match="lanes"):
        CellGeometry(lanes=0, road_area_m2=1.0)
    with pytest.raises(InvalidCctcParameters, match="road_area_m2"):
        CellGeometry(lanes=1, road_area_m2=0.0)
    with pytest.raises(InvalidCctcParameters, match="max_deceleration_mps2"):
        boundary_speed_profile_mps(0.0, 20.0, 10.0, max_deceleration_mps2=0.0)


def test_boundary_speed_profile_by_hand() -> None:
    # 22 -> 10 m/s at 1.5 m/s^2 takes (22^2 - 10^2) / (2 * 1.5) = 128 m, all before the boundary;
    # halfway, v = sqrt(10^2 + 2 * 1.5 * 64) = sqrt(292) = 17.088 m/s.
    offsets = np.array([-200.0, -128.0, -64.0, 0.0, 50.0])
    slowing = boundary_speed_profile_mps(offsets, 22.0, 10.0)
    assert slowing == pytest.approx([22.0, 22.0, math.sqrt(292.0), 10.0, 10.0])
    # speeding up 10 -> 22 m/s happens after the boundary, mirrored
    speeding = boundary_speed_profile_mps(-offsets[::-1], 10.0, 22.0)
    assert speeding == pytest.approx([10.0, 10.0, math.sqrt(292.0), 22.0, 22.0])
    assert COMFORTABLE_ACCELERATION_MPS2 == 1.5


@settings(max_examples=60, deadline=None)
@given(
    before=st.floats(0.0, 40.0),
    after=st.floats(0.0, 40.0),
    accel=st.floats(0.3, 4.0),
    decel=st.floats(0.3, 4.0),
)
def test_boundary_profile_respects_rates_and_each_cells_speed(
    before: float, after: float, accel: float, decel: float
) -> None:
    offsets = np.linspace(-3000.0, 3000.0, 6001)  # (40 m/s)^2 / (2 * 0.3 m/s^2) = 2667 m
    speeds = boundary_speed_profile_mps(
        offsets, before, after, max_acceleration_mps2=accel, max_deceleration_mps2=decel
    )
    assert np.all(speeds[offsets < 0] <= before + 1e-9)
    assert np.all(speeds[offsets >= 0] <= after + 1e-9)
    assert speeds[0] == pytest.approx(before) and speeds[-1] == pytest.approx(after)
    # d(v^2)/ds = 2 a: bounded by the acceleration, and by the deceleration when slowing
    dv2 = np.diff(speeds**2) / np.diff(offsets)
    assert np.all(dv2 <= 2 * accel + 1e-6) and np.all(dv2 >= -2 * decel - 1e-6)


def test_cell_admission() -> None:
    n = max_controllable_avs(V_STAR_MPS, PAPER, 2.0)  # 20
    state = cell_admission(n, 17)
    assert (state.capacity_avs, state.remaining_avs, state.accepting) == (20, 3, True)
    full = cell_admission(n, 23)
    assert (full.remaining_avs, full.accepting) == (0, False)
    with pytest.raises(InvalidCctcParameters, match="active_avs"):
        cell_admission(20, -1)
