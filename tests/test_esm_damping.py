"""The ESM loop cannot oscillate (ccav_core.cctc.esm_damping), shown on the
closed loop cells -> v* -> ESM -> cells driven by two stolen keys, and its bound on a loop
that alternates for ever."""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
from conftest import SMALL_SCENARIO

from ccav_core.cctc.cell_kpi import controller_parameters
from ccav_core.cctc.esm_damping import EsmDamper, EsmDamping, EsmDampingError
from ccav_core.cctc.esm_loop import esm_proposal
from ccav_core.cells.estimator import RateMapEstimator
from ccav_core.cells.speed_classes import judged_class
from ccav_core.model.scenario import load_scenario
from ccav_core.sim.fleet import survey_traces
from ccav_core.sim.trip import measure

SCENARIO = load_scenario(str(SMALL_SCENARIO))
NET = SCENARIO.network
CCTC = controller_parameters(SCENARIO.radio.carrier_frequency_hz)
SOLVE_PERIOD_S = 5.0  # steady seconds between two turns of the loop
HONEST_ESM_MPS = 11.2  # the honest loop's ESM (every cell's v* about 11.2 m/s)
# the attack: the speed class that ESM is judged at (20 m/s)
ATTACKED_CLASS_MPS = SCENARIO.speed_classes_mps[
    int(judged_class(HONEST_ESM_MPS, SCENARIO.speed_classes_mps))
]


def test_a_fall_is_at_once_and_a_rise_waits_for_its_hold() -> None:
    damper = EsmDamper(2, EsmDamping(rise_hold_s=10.0, max_rise_hold_s=40.0))
    np.testing.assert_array_equal(damper.update([20.0, 20.0], 0.0), [20.0, 20.0])
    np.testing.assert_array_equal(damper.update([10.0, 30.0], 1.0), [10.0, 20.0])
    np.testing.assert_array_equal(damper.update([10.0, 25.0], 6.0), [10.0, 20.0])
    assert damper.next_rise_s() == 11.0
    # the rise comes at its hold, to the lowest proposal since the rise began
    np.testing.assert_array_equal(damper.update([10.0, 30.0], 11.0), [10.0, 25.0])
    # a fall within the hold after the rise: a reversal, the hold doubles
    np.testing.assert_array_equal(damper.update([10.0, 20.0], 12.0), [10.0, 20.0])
    assert damper.reversals == 1 and damper.hold_s[1] == 20.0
    np.testing.assert_array_equal(damper.update([10.0, 30.0], 13.0), [10.0, 20.0])
    np.testing.assert_array_equal(damper.update([10.0, 30.0], 32.9), [10.0, 20.0])
    np.testing.assert_array_equal(damper.update([10.0, 30.0], 33.0), [10.0, 30.0])
    # a rise that lasts its hold halves it again; a proposal back at the speed cancels a rise
    damper.update([10.0, 30.0], 53.0)
    assert damper.hold_s[1] == 10.0
    damper.update([15.0, 30.0], 54.0)
    damper.update([10.0, 30.0], 60.0)
    np.testing.assert_array_equal(damper.update([15.0, 30.0], 65.0), [10.0, 30.0])


@pytest.mark.parametrize(
    "bad",
    [{"rise_hold_s": -1.0}, {"rise_hold_s": math.inf}, {"max_rise_hold_s": 1.0}],
)
def test_bad_damping_settings_are_refused(bad) -> None:
    with pytest.raises(EsmDampingError):
        EsmDamping(**{"rise_hold_s": 10.0, "max_rise_hold_s": 3600.0, **bad})


@pytest.mark.parametrize("proposal", [[10.0], [10.0, math.nan], [10.0, 0.0], [10.0, -3.0]])
def test_bad_proposals_are_refused(proposal) -> None:
    with pytest.raises(EsmDampingError):
        EsmDamper(2).update(proposal, 0.0)


def test_a_loop_that_alternates_for_ever_reverses_logarithmically_often() -> None:
    """A proposal that alternates 11.2 <-> 30 m/s as soon as the ESM moves (the two-key loop's
    shape), one proposal a second for a day: at most log2(max/min) + 1 + T/max reversals."""
    damping = EsmDamping()
    damper = EsmDamper(1, damping)
    day_s = 86_400
    esm = damper.update([11.2], 0.0)
    changes = 0
    for now_s in range(1, day_s):
        proposal = 30.0 if esm[0] < 20.0 else 11.2
        damped = damper.update([proposal], float(now_s))
        changes += int(damped[0] != esm[0])
        esm = damped
    bound = (
        math.log2(damping.max_rise_hold_s / damping.rise_hold_s)
        + 1
        + day_s / damping.max_rise_hold_s
    )
    assert 0 < damper.reversals <= bound
    assert changes <= 2 * bound + 1  # undamped: a change every second, 86,399


# ------------------------------------------------------------------ the closed loop, in process
@cache
def surveyed() -> RateMapEstimator:
    """The demo's survey (10 passes at every speed class, one AV per trace, noisy reports), then
    two stolen keys reporting zero rates for every BS on every bin at the class the honest ESM
    is judged at."""
    estimator = RateMapEstimator(
        NET,
        SCENARIO.bs_xy_m,
        SCENARIO.bin_length_m,
        SCENARIO.speed_classes_mps,
        SCENARIO.gamma_levels_mbps,
        10,
    )
    radio, rng = SCENARIO.radio_model(), np.random.default_rng(1)
    for i, trace in enumerate(
        survey_traces(NET, SCENARIO.speed_classes_mps, 10, SCENARIO.bin_length_m)
    ):
        m = measure(radio, trace, rng, 2, 0.0)
        senders = [f"survey_{i}"] * len(m.bs_id)
        estimator.add_reports(
            m.bs_id, m.xy_m[:, 0], m.xy_m[:, 1], m.speed_mps, m.rate_mbps, senders=senders
        )
    layout, k_bs = estimator.layout, len(SCENARIO.bs_xy_m)
    bs = np.tile(np.arange(k_bs), layout.n_bins)
    xy = np.repeat(layout.bin_center_xy_m, k_bs, axis=0)
    for stolen in ("av_0003", "av_0004"):
        estimator.add_reports(
            bs,
            xy[:, 0],
            xy[:, 1],
            np.full(len(bs), ATTACKED_CLASS_MPS),
            np.zeros(len(bs)),
            np.repeat(layout.bin_segment, k_bs),
            np.repeat(0.5 * (layout.bin_start_m + layout.bin_end_m), k_bs),
            [stolen] * len(bs),
        )
    return estimator


@cache
def _proposal(esm_bytes: bytes) -> tuple[float, ...]:
    """One turn of the loop (ccav_core.cctc.esm_loop), cached: the loop is deterministic."""
    esm = np.frombuffer(esm_bytes)
    return tuple(esm_proposal(surveyed(), CCTC, SCENARIO.gamma_mbps, SCENARIO.epsilon, esm))


def proposal(esm: np.ndarray) -> np.ndarray:
    return np.array(_proposal(np.ascontiguousarray(esm, dtype=np.float64).tobytes()))


def run_loop(turns: int, damper: EsmDamper | None) -> list[np.ndarray]:
    esm = np.full(NET.n_segments, HONEST_ESM_MPS)
    history = [esm]
    for turn in range(1, turns + 1):
        proposed = proposal(esm)
        esm = proposed if damper is None else damper.update(proposed, turn * SOLVE_PERIOD_S)
        history.append(esm)
    return history


def esm_changes(history: list[np.ndarray]) -> int:
    return sum(int(not np.array_equal(a, b)) for a, b in zip(history, history[1:]))


def test_two_stolen_keys_make_the_undamped_loop_alternate() -> None:
    """The attack's effect without damping (docs/security.md: 11.2 <-> 30 m/s every ~10 s): the ESM
    changes on every turn."""
    history = run_loop(40, damper=None)
    assert esm_changes(history) == 40
    assert {float(h.max()) for h in history} >= {30.0, 11.2}


def test_two_stolen_keys_cannot_make_the_damped_loop_oscillate() -> None:
    """The same loop through EsmDamper (defaults; a turn every 5 s, 2 h): the ESM reverses at
    most log2(max/min) + 1 + T/max times per segment, and settles: the last hour holds at most
    one reversal."""
    damping = EsmDamping()
    damper = EsmDamper(NET.n_segments, damping)
    turns = int(7200 / SOLVE_PERIOD_S)
    history = run_loop(turns, damper)
    bound = (
        math.log2(damping.max_rise_hold_s / damping.rise_hold_s)
        + 1
        + 7200 / damping.max_rise_hold_s
    )
    changes = esm_changes(history)
    assert changes <= 2 * bound + 1  # undamped: 1,440
    last_hour = history[len(history) // 2 :]
    assert esm_changes(last_hour) <= 2
    assert min(float(h.min()) for h in history) > 0
