"""Tests of the radio model: WINNER II C2 path loss, LOS rule, shadowing, aging, fluctuation."""

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.special import j0

from ccav_core.cells.model_cells import cells_from_model
from ccav_core.model.bs_placement import lattice_channels, lattice_positions
from ccav_core.model.channel_plan import ChannelPlanError
from ccav_core.model.radio import RadioModel, RadioModelError, RadioParameters
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.model.scenario import load_scenario, load_scenario_text

SCENARIO = load_scenario()
RADIO = SCENARIO.radio_model()  # channel reuse 3 (the packaged default)
ONE_CHANNEL = RADIO.with_channels(np.zeros(21, dtype=np.int64))  # reuse 1
GRID = SCENARIO.network


def road_points(count: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    segment = rng.integers(0, GRID.n_segments, count)
    return GRID.point_at(segment, rng.uniform(0, 1, count) * GRID.segment_length_m[segment])


def test_parameter_validation_names_the_field():
    for field, value in (
        ("bandwidth_hz", 0.0),
        ("antennas", 12.5),
        ("users_per_bs", 200),
        ("bs_height_m", 1.0),
        ("measurement_noise_std", -0.1),
        ("carrier_frequency_hz", float("nan")),
    ):
        with pytest.raises(RadioModelError, match=f"^{field}:"):
            RadioParameters(**{field: value})
    with pytest.raises(RadioModelError, match="^bs_xy_m:"):
        RadioModel(GRID, np.zeros((0, 2)))
    with pytest.raises(RadioModelError, match="^bs_index:"):
        RADIO.rate_mbps(21, [0.0, 0.0], 10.0)
    with pytest.raises(RadioModelError, match="^speed_mps:"):
        RADIO.rate_mbps(0, [0.0, 0.0], -1.0)
    with pytest.raises(RadioModelError, match="^gamma_mbps:"):
        RADIO.coverage_probability(0, [0.0, 0.0], 10.0, 0.0)


def test_winner2_c2_path_loss():
    net = manhattan_grid(11, 11)  # 2500 m x 1000 m
    radio = RadioModel(net, [[0.0, 0.0]], RadioParameters(shadowing_scale=0.0))
    f = 2.0  # GHz
    h_bs, h_ms = 24.0, 0.5  # h - 1 m
    breakpoint_m = 4 * h_bs * h_ms * 2e9 / 299_792_458.0
    along = np.array([[100.0, 0.0], [2000.0, 0.0]])  # on the BS's street: LOS, both sides of d'_BP
    blocked = np.array([[750.0, 300.0]])  # neither on its avenue nor on its street: NLOS
    d = np.hypot(np.hypot(*np.vstack([along, blocked]).T), 23.5)
    loss, sigma = radio.path_loss_db(np.vstack([along, blocked]))
    assert d[0] < breakpoint_m < d[1]
    lg = np.log10
    expected = [
        26 * lg(d[0]) + 39 + 20 * lg(f / 5),
        40 * lg(d[1]) + 13.47 - 14 * lg(h_bs) - 14 * lg(h_ms) + 6 * lg(f / 5),
        (44.9 - 6.55 * lg(25)) * lg(d[2]) + 34.46 + 5.83 * lg(25) + 23 * lg(f / 5),
    ]
    np.testing.assert_allclose(loss[:, 0], expected)
    assert sigma[:, 0].tolist() == [4.0, 6.0, 8.0]
    # the two LOS branches meet at the breakpoint (WINNER II continuity)
    at_bp = np.sqrt(breakpoint_m**2 - 23.5**2)
    near, far = radio.path_loss_db([[at_bp - 1e-6, 0.0], [at_bp + 1e-6, 0.0]])[0][:, 0]
    assert near == pytest.approx(far, abs=0.01)
    np.testing.assert_allclose(radio.large_scale_gain_db(along)[:, 0], -loss[:2, 0])


def test_los_street_canyon_rule():
    bs = SCENARIO.bs_xy_m[10]  # an RI: (1250, 2500)
    x, y = bs
    points = np.array(
        [
            [x, y + 700.0],
            [x - 230.0, y],
            [x + 250.0, y + 100.0],
            [x + 125.0, y + 50.0],
            [x + 3.0, y + 1200.0],
            [x + 20.0, y + 5.0],
        ]
    )
    los = RADIO.los(points)[:, 10]
    # on its avenue, on its street, another RI, inside a block, on its avenue (3 m off), in the
    # intersection box of its street 20 m along
    assert los.tolist() == [True, True, False, False, True, True]
    assert RADIO.los(points).shape == (6, 21)


def test_shadowing_is_fixed_per_location_and_seed():
    xy = road_points(4000)
    first = RADIO.large_scale_gain_db(xy)
    np.testing.assert_array_equal(first, RADIO.large_scale_gain_db(xy))
    np.testing.assert_array_equal(first[7], RADIO.large_scale_gain_db(xy[7]))
    same_seed = RadioModel(GRID, SCENARIO.bs_xy_m, SCENARIO.radio, seed=SCENARIO.seed)
    np.testing.assert_array_equal(first, same_seed.large_scale_gain_db(xy))
    other_seed = RadioModel(GRID, SCENARIO.bs_xy_m, SCENARIO.radio, seed=SCENARIO.seed + 1)
    assert not np.allclose(first, other_seed.large_scale_gain_db(xy))


def test_shadowing_statistics():
    unit = RADIO._unit_shadowing
    rng = np.random.default_rng(1)
    xy = rng.uniform((0, 0), (2500, 5000), size=(20000, 2))
    z = unit(xy)
    assert abs(z.mean()) < 0.1 and 0.85 < z.std() < 1.1
    near = unit(xy + [5.0, 0.0])
    far = unit(xy + [400.0, 0.0])
    assert np.corrcoef(z[:, 0], near[:, 0])[0, 1] > 0.9
    assert abs(np.corrcoef(z[:, 0], far[:, 0])[0, 1]) < 0.1
    decorrelated = unit(xy + [SCENARIO.radio.shadowing_decorrelation_m, 0.0])
    assert 0.2 < np.corrcoef(z[:, 0], decorrelated[:, 0])[0, 1] < 0.55  # ~ 1/e


def test_csi_correlation_is_clarke():
    speed = np.array([0.0, 10.0, 20.0, 30.0, 100.0])
    x = 2 * np.pi * speed * 2e9 / 299_792_458.0 * 1e-3
    expected = np.where(x < 2.404825557695773, j0(x), 0.0)
    np.testing.assert_allclose(RADIO.csi_correlation(speed), expected)
    assert RADIO.csi_correlation(100.0) == 0.0


@settings(max_examples=40, deadline=None)
@given(index=st.integers(0, 999), bs=st.integers(0, 20), v1=st.floats(0, 60), v2=st.floats(0, 60))
def test_rate_falls_with_speed(index, bs, v1, v2):
    xy = road_points(1000)[index]
    slow, fast = sorted((v1, v2))
    assert RADIO.rate_mbps(bs, xy, fast) <= RADIO.rate_mbps(bs, xy, slow)


def test_rate_shapes_and_doppler():
    xy = road_points(50)
    rates = RADIO.rate_mbps(
        np.arange(21)[None, :], xy[:, None, :], np.array([[10.0], [30.0]])[:, :, None]
    )
    assert rates.shape == (2, 50, 21)
    assert (rates[1] < rates[0]).all() and (rates >= 0).all()
    one = RADIO.rate_mbps(3, xy[4], 10.0)
    assert np.ndim(one) == 0 and one == pytest.approx(rates[0, 4, 3])
    # close to its BS an AV gets far more than at the far side of the area
    bs = SCENARIO.bs_xy_m[0]
    assert RADIO.rate_mbps(0, bs + [0.0, 30.0], 10.0) > 3 * RADIO.rate_mbps(
        0, [2500.0, 5000.0], 10.0
    )


def test_interference_counts():
    xy = SCENARIO.bs_xy_m[0] + [0.0, 300.0]
    alone = RadioModel(GRID, SCENARIO.bs_xy_m[:1], SCENARIO.radio, seed=SCENARIO.seed)
    crowded = RadioModel(GRID, SCENARIO.bs_xy_m[:2], SCENARIO.radio, seed=SCENARIO.seed)
    assert crowded.rate_mbps(0, xy, 10.0) < alone.rate_mbps(0, xy, 10.0)


def test_sampler_matches_coverage_probability():
    rng = np.random.default_rng(2)
    xy = road_points(400, seed=3)
    bs = rng.integers(0, 21, 400)
    speed = rng.choice([10.0, 20.0, 30.0], 400)
    mean = RADIO.rate_mbps(bs, xy, speed)
    gamma = mean * rng.uniform(0.85, 1.1, 400)  # thresholds where P is neither 0 nor 1
    draws = 4000
    # broadcasting the BS index over draws evaluates the (deterministic) large-scale part once
    samples = RADIO.sample_rate_mbps(np.broadcast_to(bs, (draws, 400)), xy, speed, rng)
    assert samples.shape == (draws, 400)
    frequency = (samples > gamma).mean(axis=0)
    probability = RADIO.coverage_probability(bs, xy, speed, gamma)
    assert 0.05 < probability.mean() < 0.95
    tolerance = 5 * np.sqrt(probability * (1 - probability) / draws) + 1e-3
    assert (np.abs(frequency - probability) <= tolerance).all()
    np.testing.assert_allclose(samples.mean(axis=0), mean, rtol=0.02)  # the sampler's mean is R_b


def test_a_given_gain_gives_the_same_samples_as_the_model_s_own():
    """measure() passes the gains it ranked the BSs by: the samples must not change."""
    xy = road_points(50)[:, None, :]
    bs = np.arange(3)[None, :].repeat(50, axis=0)
    own = RADIO.sample_rate_mbps(bs, xy, 15.0, np.random.default_rng(4))
    given = RADIO.sample_rate_mbps(
        bs, xy, 15.0, np.random.default_rng(4), RADIO.large_scale_gain_db(xy)
    )
    np.testing.assert_array_equal(given, own)


def test_noiseless_model_is_a_step():
    quiet = RadioModel(
        GRID,
        SCENARIO.bs_xy_m,
        replace(SCENARIO.radio, hardening_scale=0.0, measurement_noise_std=0.0),
        SCENARIO.seed,
    )
    xy = road_points(100)
    rate = quiet.rate_mbps(2, xy, 20.0)
    np.testing.assert_array_equal(
        quiet.sample_rate_mbps(2, xy, 20.0, np.random.default_rng(0)), rate
    )
    gamma = np.median(rate)
    np.testing.assert_array_equal(
        quiet.coverage_probability(2, xy, 20.0, gamma), (rate > gamma).astype(float)
    )


def test_default_calibration_coverage_fractions():
    """The 55 Mbit/s cells cover a substantial but incomplete part of the roads (module docstring)."""
    total = GRID.segment_length_m.sum()
    fractions = []
    for speed in (10.0, 20.0, 30.0):
        cells = cells_from_model(
            GRID,
            RADIO,
            SCENARIO.bs_xy_m,
            np.full(GRID.n_segments, speed),
            55.0,
            SCENARIO.epsilon,
            SCENARIO.bin_length_m,
            cell_rule="paper",  # the documented fractions are of the paper's cells
        )
        covered = {}
        for cell in cells.cells:
            for cover in cell.segments:
                covered.setdefault(cover.segment_id, []).append((cover.start_m, cover.end_m))
        length = 0.0
        for runs in covered.values():
            end = -1.0
            for start, stop in sorted(runs):
                length += max(0.0, stop - max(start, end))
                end = max(end, stop)
        fractions.append(length / total)
    assert 0.9 <= fractions[0] < 1.0  # reuse 3: most, not all, of the roads
    assert fractions[0] > fractions[1] > fractions[2] > 0.5
    np.testing.assert_allclose(fractions, [0.960, 0.925, 0.788], atol=0.005)  # as documented


def _paper_sinr(
    radio: RadioModel, bs: int, xy: np.ndarray, speed: float, interferers
) -> np.ndarray:
    """The module docstring's ZF SINR with aged CSI, with interference from ``interferers``."""
    p = radio.parameters
    beta = 10.0 ** (radio.large_scale_gain_db(xy) / 10.0)
    tx_w = 10.0 ** ((p.tx_power_dbm - 30.0) / 10.0)
    noise_w = 10.0 ** ((-174.0 + 10 * np.log10(p.bandwidth_hz) + p.noise_figure_db - 30) / 10)
    rho2 = j0(2 * np.pi * speed * p.carrier_frequency_hz / 299_792_458.0 * p.csi_delay_s) ** 2
    m, k = p.antennas, p.users_per_bs
    interference = beta[..., list(interferers)].sum(axis=-1) if interferers else 0.0
    return (
        (m - k)
        * rho2
        * tx_w
        * beta[..., bs]
        / (k * ((1 - rho2) * tx_w * beta[..., bs] + tx_w * interference + noise_w))
    )


def _rate_from_sinr(radio: RadioModel, sinr: np.ndarray) -> np.ndarray:
    return radio.parameters.bandwidth_hz * np.log2(1 + sinr) / 1e6


def test_sinr_counts_only_co_channel_bss():
    """SINR_b's interference is the sum over the other BSs on b's channel (paper formula)."""
    xy = road_points(200, seed=5)
    plan = np.arange(21) % 4  # 4 channels: BS 1 shares with 5, 9, 13, 17
    radio = RADIO.with_channels(plan)
    assert radio.n_channels == 4 and RADIO.n_channels == 3 and ONE_CHANNEL.n_channels == 1
    co_channel = [j for j in range(21) if j != 1 and plan[j] == plan[1]]
    np.testing.assert_allclose(
        radio.rate_mbps(1, xy, 20.0),
        _rate_from_sinr(radio, _paper_sinr(radio, 1, xy, 20.0, co_channel)),
        rtol=1e-10,
    )
    # every BS on its own channel: no interference at all, only noise and aging
    alone = RADIO.with_channels(np.arange(21) * 3 + 7)  # ids need not be contiguous
    np.testing.assert_allclose(
        alone.rate_mbps(1, xy, 20.0),
        _rate_from_sinr(alone, _paper_sinr(alone, 1, xy, 20.0, [])),
        rtol=1e-10,
    )
    # and a single-BS model (same shadowing field for BS 0) gives the same rates
    single = RadioModel(GRID, SCENARIO.bs_xy_m[:1], SCENARIO.radio, seed=SCENARIO.seed)
    np.testing.assert_allclose(
        alone.rate_mbps(0, xy, 10.0), single.rate_mbps(0, xy, 10.0), rtol=1e-12
    )


def test_reuse_1_is_the_all_bs_interference_model_bit_for_bit():
    """One channel for every BS reproduces the model without channel plans exactly."""
    rng = np.random.default_rng(6)
    xy = road_points(300, seed=6)
    bs = rng.integers(0, 21, 300)
    speed = rng.choice([10.0, 20.0, 30.0], 300)
    p = RADIO.parameters
    gain = 10.0 ** (RADIO.large_scale_gain_db(xy) / 10.0)
    own = gain[np.arange(300), bs]
    others = gain.sum(axis=-1) - own  # every other BS interferes (the model before plans)
    tx_w = 10.0 ** ((p.tx_power_dbm - 30.0) / 10.0)
    noise_w = 10.0 ** ((-174.0 + 10.0 * np.log10(p.bandwidth_hz) + p.noise_figure_db - 30.0) / 10.0)
    rho2 = RADIO.csi_correlation(speed) ** 2
    m, k = p.antennas, p.users_per_bs
    sinr = (m - k) * rho2 * tx_w * own / (k * ((1.0 - rho2) * tx_w * own + tx_w * others + noise_w))
    expected = p.bandwidth_hz * np.log2(1.0 + sinr) / 1e6
    for radio in (
        ONE_CHANNEL,
        RadioModel(GRID, SCENARIO.bs_xy_m, SCENARIO.radio, SCENARIO.seed),
        RADIO.with_channels(np.full(21, 5)),
    ):
        np.testing.assert_array_equal(radio.rate_mbps(bs, xy, speed), expected)
    assert "channel_reuse: 3" in SCENARIO.text  # the packaged default, set back to 1 here
    on_one_channel = load_scenario_text(
        SCENARIO.text.replace("channel_reuse: 3", "channel_reuse: 1"), base_dir=None
    ).radio_model()
    np.testing.assert_array_equal(on_one_channel.rate_mbps(bs, xy, speed), expected)


@pytest.mark.parametrize("reuse", [3, 7])
def test_reuse_k_lowers_interference_to_the_co_channel_bss(reuse):
    """Reuse k: only the BSs of the serving BS's lattice channel interfere, so rates rise
    everywhere (strictly where another BS leaves the channel) and coverage grows."""
    plan = lattice_channels(21, GRID.bounding_box_m(), reuse)
    assert sorted(set(plan.tolist())) == list(range(reuse))
    radio = RADIO.with_channels(plan)
    xy = road_points(500, seed=7)
    bs = np.arange(500) % 21
    one, k = ONE_CHANNEL.rate_mbps(bs, xy, 20.0), radio.rate_mbps(bs, xy, 20.0)
    assert (k > one).all()
    gain = 10.0 ** (ONE_CHANNEL.large_scale_gain_db(xy) / 10.0)
    removed = np.array(
        [gain[i, plan != plan[b]].sum() for i, b in enumerate(bs)]
    )  # interference power that reuse k takes away
    assert (removed > 0).all()
    sinr_k = np.array(
        [
            _paper_sinr(
                radio, b, xy[i], 20.0, [j for j in range(21) if j != b and plan[j] == plan[b]]
            )
            for i, b in enumerate(bs)
        ]
    )
    np.testing.assert_allclose(k, _rate_from_sinr(radio, sinr_k), rtol=1e-10)
    assert (
        radio.coverage_probability(bs, xy, 20.0, 55.0)
        >= ONE_CHANNEL.coverage_probability(bs, xy, 20.0, 55.0)
    ).all()


def test_lattice_reuse_keeps_co_channel_bss_apart():
    box = GRID.bounding_box_m()
    xy = lattice_positions(21, box)  # 3 columns x 7 rows
    d = np.hypot(*(xy[:, None] - xy[None]).transpose(2, 0, 1))
    np.fill_diagonal(d, np.inf)
    neighbour = d.min()
    col, row = np.arange(21) % 3, np.arange(21) // 3
    steps = np.abs(col[:, None] - col[None]) + np.abs(row[:, None] - row[None])
    for reuse in (3, 7):
        plan = lattice_channels(21, box, reuse)
        same = plan[:, None] == plan[None]
        assert not (same & (steps == 1)).any()  # no two lattice neighbours share a channel
        co = np.where(same, d, np.inf).min()
        assert co > 1.5 * neighbour
        # no other shift of the (c + s r) mod k pattern keeps co-channel BSs farther apart
        for shift in range(reuse):
            other = (col + shift * row) % reuse
            assert np.where(other[:, None] == other[None], d, np.inf).min() <= co
    np.testing.assert_array_equal(lattice_channels(21, box, 1), np.zeros(21))
    np.testing.assert_array_equal(lattice_channels(5, box, 7), np.arange(5))  # fewer BSs than k


def test_bad_channel_plans_raise_typed_errors():
    for plan, match in (
        ([0, 1], "^channels: must be 21"),
        (np.full(21, -1), "^channels: ids must be >= 0"),
        (np.full(21, 0.5), "^channels: must be 21 integer"),
        (np.full(21, np.nan), "^channels: must be integer"),
        (np.ones(21, dtype=bool), "^channels: must be integer"),
    ):
        with pytest.raises(RadioModelError, match=match):
            RADIO.with_channels(plan)
        with pytest.raises(RadioModelError, match=match):
            RadioModel(GRID, SCENARIO.bs_xy_m, SCENARIO.radio, channels=plan)
    for reuse in (0, 2.0, True):
        with pytest.raises(ChannelPlanError, match="^channel_reuse:"):
            lattice_channels(21, GRID.bounding_box_m(), reuse)
    assert RADIO.n_channels == 3  # a refused plan leaves the model unchanged
