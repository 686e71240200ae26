"""scripts/capacity_overruns.py: the split of the "as planned" overruns by cause, on records."""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "scripts"))

from capacity_overruns import AS_PLANNED_CAUSES, PresentAv, as_planned_cause, n_during

(N_DROPPED, NO_HOLD, UNCHECKED_REROUTE, ASSOCIATION, OFF_HOLD, OTHERS_RETIMED, OWN_WINDOW) = (
    AS_PLANNED_CAUSES
)
CLEAN = PresentAv(
    n_at_admission=3, held=True, rerouted_unchecked=False, map_agrees=True, hold_agrees=True
)


def with_(**changes) -> PresentAv:
    return PresentAv(**{**CLEAN.__dict__, **changes})


def test_four_avs_admitted_under_n_4_are_n_dropped_once_n_is_3():
    present = [CLEAN, CLEAN, CLEAN, with_(n_at_admission=4)]
    assert as_planned_cause(present, n_now=3, booked_then=3) == N_DROPPED
    # under the N of their admission they were too many already: not a drop
    assert as_planned_cause([*present, CLEAN], n_now=3, booked_then=3) != N_DROPPED


def test_each_unchecked_booking_is_named_before_the_windows():
    assert as_planned_cause([CLEAN] * 3 + [with_(held=False)], 3, 3) == NO_HOLD
    assert as_planned_cause([CLEAN] * 3 + [with_(rerouted_unchecked=True)], 3, 3) == (
        UNCHECKED_REROUTE
    )
    assert as_planned_cause([CLEAN] * 3 + [with_(map_agrees=False)], 3, 3) == ASSOCIATION
    assert as_planned_cause([CLEAN] * 3 + [with_(hold_agrees=False)], 3, 3) == OFF_HOLD


def test_the_others_booked_at_the_last_admission_decide_between_retiming_and_own_window():
    present = [CLEAN] * 4
    assert as_planned_cause(present, 3, booked_then=2) == OTHERS_RETIMED
    assert as_planned_cause(present, 3, booked_then=3) == OWN_WINDOW
    assert as_planned_cause(present, 3, booked_then=None) == OWN_WINDOW


def test_n_during_a_batch_is_the_highest_in_force_at_any_time_of_it():
    history = [(0, 5), (100, 4), (200, 3), (300, 2)]
    assert n_during(history, (150, 250), default=9) == 4  # 4 at the start, then 3
    assert n_during(history, (350, 400), default=9) == 2
    assert n_during(history, None, default=9) == 9
    assert n_during([], (0, 10), default=9) == 9
