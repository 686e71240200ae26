"""The speed-class rules: a segment is judged at the slowest class at or above its ESM speed, a
report counted at the fastest class at or below its speed, so the estimated cells never hold a
bin the radio model leaves uncovered at the speed the ESM gives; and the reports driven at an
ESM speed between classes still take lost coverage out of the cells."""

import numpy as np
from test_gamma_cells import cell_bins

from ccav_core.cells.bins import BinLayout
from ccav_core.cells.estimator import RateMapEstimator
from ccav_core.cells.model_cells import model_covered_bins
from ccav_core.cells.speed_classes import judged_class, report_class
from ccav_core.model.scenario import load_scenario

CLASSES_MPS = (5.0, 10.0, 15.0)
GAMMA_MBPS = 55.0
V_STAR_MPS = 11.24  # the controllers' v* on DRT, between the classes 10 and 15


def test_judged_class_is_the_slowest_class_at_or_above():
    speeds = [0.0, 4.99, 5.0, 5.01, 10.0, V_STAR_MPS, 14.99, 15.0, 15.01, 1e9]
    assert judged_class(speeds, CLASSES_MPS).tolist() == [0, 0, 0, 1, 1, 2, 2, 2, 3, 3]


def test_report_class_is_the_fastest_class_at_or_below():
    speeds = [0.0, 4.99, 5.0, 5.01, 10.0, V_STAR_MPS, 14.99, 15.0, 15.01, 1e9]
    assert report_class(speeds, CLASSES_MPS).tolist() == [0, 0, 0, 0, 1, 1, 1, 2, 2, 2]


def model_reports(scenario, layout: BinLayout, classes_mps, min_samples: int):
    """``min_samples`` reports per bin centre, BS and class, driven at the class speed, whose
    rate exceeds gamma exactly where the radio model covers the bin at that speed: an estimate
    with no sampling noise, so the class rule alone decides what the cells hold."""
    radio, n_segments = scenario.radio_model(), scenario.network.n_segments
    columns = []
    for speed in classes_mps:
        covered = model_covered_bins(
            layout, radio, np.full(n_segments, speed), GAMMA_MBPS, scenario.epsilon
        )
        bins, bs = np.nonzero(np.ones_like(covered))
        rate = np.where(covered[bins, bs], 2 * GAMMA_MBPS, 0.0)
        columns.append((bs, bins, np.full(len(bins), speed), rate))
    bs, bins, speed, rate = (np.repeat(np.concatenate(c), min_samples) for c in zip(*columns))
    return bs, bins, speed, rate


def test_estimated_cells_at_a_speed_between_classes_hold_no_bin_uncovered_there():
    scenario = load_scenario("city")
    assert scenario.speed_classes_mps == CLASSES_MPS
    network, radio = scenario.network, scenario.radio_model()
    estimator = RateMapEstimator(
        network,
        scenario.bs_xy_m,
        scenario.bin_length_m,
        CLASSES_MPS,
        scenario.gamma_levels_mbps,
        min_samples=2,
    )
    layout = estimator.layout
    bs, bins, speed, rate = model_reports(scenario, layout, CLASSES_MPS, 2)
    centre = layout.bin_center_xy_m[bins]
    segment = layout.bin_segment[bins]
    offset = 0.5 * (layout.bin_start_m[bins] + layout.bin_end_m[bins])
    accepted = estimator.add_reports(bs, *centre.T, speed, rate, segment, offset)
    assert accepted == len(bs)

    esm = np.full(network.n_segments, V_STAR_MPS)
    at_v_star = model_covered_bins(layout, radio, esm, GAMMA_MBPS, scenario.epsilon)
    below, above = (
        model_covered_bins(layout, radio, np.full(network.n_segments, v), GAMMA_MBPS, 0.05)
        for v in (10.0, 15.0)
    )
    # the class below claims bins uncovered at v* (what judging at the nearest class, 10 m/s,
    # would hold); the class above only bins covered at v*, but not all of them
    assert (below & ~at_v_star).any() and not (above & ~at_v_star).any()
    assert (at_v_star & ~above).any()

    cells = estimator.cells(GAMMA_MBPS, scenario.epsilon, esm)
    assert cells.cells
    for cell in cells.cells:
        held = sorted(cell_bins(layout, cell))
        assert at_v_star[held, cell.bs_id].all()
    # judged at the class above: exactly its coverage
    np.testing.assert_array_equal(estimator.covered_bins(GAMMA_MBPS, scenario.epsilon, esm), above)
    assert estimator.segments_above_classes(esm) == 0


def test_a_segment_faster_than_every_class_is_not_covered_and_counted():
    scenario = load_scenario("city")
    estimator = RateMapEstimator(
        scenario.network, scenario.bs_xy_m, scenario.bin_length_m, CLASSES_MPS, min_samples=1
    )
    layout = estimator.layout
    bs, bins, speed, rate = model_reports(scenario, layout, CLASSES_MPS, 1)
    centre = layout.bin_center_xy_m[bins]
    offset = 0.5 * (layout.bin_start_m[bins] + layout.bin_end_m[bins])
    estimator.add_reports(bs, *centre.T, speed, rate, layout.bin_segment[bins], offset)
    esm = np.full(scenario.network.n_segments, 15.0)
    fast = np.arange(0, scenario.network.n_segments, 2)
    covered_at_fastest = estimator.covered_bins(GAMMA_MBPS, scenario.epsilon, esm)
    assert covered_at_fastest[np.isin(layout.bin_segment, fast)].any()
    esm[fast] = 15.5
    assert estimator.segments_above_classes(esm) == len(fast)
    covered = estimator.covered_bins(GAMMA_MBPS, scenario.epsilon, esm)
    on_fast = np.isin(layout.bin_segment, fast)
    assert not covered[on_fast].any()
    np.testing.assert_array_equal(covered[~on_fast], covered_at_fastest[~on_fast])
    assert (estimator.sample_counts(esm)[on_fast] == 0).all()


def test_reports_driven_at_an_esm_between_classes_erase_coverage_they_lose():
    """The survey's reports cover a bin at both classes around v*; AVs driving at v* (counted at
    the class below) then report rates under gamma: the bin leaves the cells at v*, although the
    class it is judged at still holds only the survey's covered reports."""
    scenario = load_scenario("city")
    estimator = RateMapEstimator(
        scenario.network, scenario.bs_xy_m, scenario.bin_length_m, CLASSES_MPS, min_samples=2
    )
    layout = estimator.layout
    bs, bins, speed, rate = model_reports(scenario, layout, CLASSES_MPS, 2)
    centre = layout.bin_center_xy_m[bins]
    offset = 0.5 * (layout.bin_start_m[bins] + layout.bin_end_m[bins])
    estimator.add_reports(bs, *centre.T, speed, rate, layout.bin_segment[bins], offset)
    esm = np.full(scenario.network.n_segments, V_STAR_MPS)
    before = estimator.covered_bins(GAMMA_MBPS, scenario.epsilon, esm)
    lost_bin, lost_bs = (int(i[0]) for i in np.nonzero(before))

    def drive_at_v_star(rate_mbps: float) -> None:
        x, y = layout.bin_center_xy_m[lost_bin]
        middle = 0.5 * (layout.bin_start_m[lost_bin] + layout.bin_end_m[lost_bin])
        segment = layout.bin_segment[lost_bin]
        estimator.add_reports([lost_bs], [x], [y], [V_STAR_MPS], [rate_mbps], [segment], [middle])

    drive_at_v_star(2 * GAMMA_MBPS)  # still covered at v*: the bin stays
    np.testing.assert_array_equal(estimator.covered_bins(GAMMA_MBPS, scenario.epsilon, esm), before)
    drive_at_v_star(0.0)  # coverage lost at v*: 3 of 4 reports at the class below meet gamma
    after = estimator.covered_bins(GAMMA_MBPS, scenario.epsilon, esm)
    assert not after[lost_bin, lost_bs]
    assert (after ^ before).sum() == 1
    at_judged_class = np.full(scenario.network.n_segments, CLASSES_MPS[2])
    assert estimator.covered_bins(GAMMA_MBPS, scenario.epsilon, at_judged_class)[lost_bin, lost_bs]
