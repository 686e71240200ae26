"""The fleet's route retries: which answers are transient, the bounded backoff."""

import pytest

from ccav_core.routing.result import RouteStatus
from ccav_core.sim.route_retry import TRANSIENT_STATUSES, RouteRetryPolicy, is_transient


def test_only_a_missing_map_a_deferral_or_a_missing_answer_is_transient() -> None:
    assert {
        RouteStatus.NO_CELL_MAP,
        RouteStatus.GAMMA_UNAVAILABLE,
        RouteStatus.DEFERRED,
    } == TRANSIENT_STATUSES
    assert is_transient(None)  # no answer: the router unavailable or restarting
    final = set(RouteStatus) - TRANSIENT_STATUSES
    assert RouteStatus.NO_ROUTE in final and RouteStatus.NO_CAPACITY in final
    assert not any(is_transient(status) for status in final)


def test_the_backoff_doubles_up_to_its_cap() -> None:
    policy = RouteRetryPolicy(max_retries=6, initial_delay_s=0.5, max_delay_s=3.0)
    assert [policy.delay_s(n) for n in range(1, 7)] == [0.5, 1.0, 2.0, 3.0, 3.0, 3.0]
    assert policy.delay_s(10_000) == 3.0  # no overflow far beyond the cap
    with pytest.raises(ValueError):
        policy.delay_s(0)


def test_a_trip_is_retried_until_its_bound_then_its_answer_is_final() -> None:
    policy = RouteRetryPolicy(max_retries=3, initial_delay_s=1.0, max_delay_s=8.0)
    waits = [policy.next_delay_s(RouteStatus.NO_CELL_MAP, done) for done in range(4)]
    assert waits == [1.0, 2.0, 4.0, None]
    assert policy.next_delay_s(None, 0) == 1.0
    assert policy.next_delay_s(RouteStatus.GAMMA_UNAVAILABLE, 2) == 4.0
    assert policy.next_delay_s(RouteStatus.NO_ROUTE, 0) is None
    assert policy.next_delay_s(RouteStatus.OK, 0) is None
    assert RouteRetryPolicy(max_retries=0).next_delay_s(None, 0) is None


def test_a_deferred_trip_is_asked_again_past_the_bound_at_the_capped_backoff() -> None:
    """DEFERRED: the router answers, it is paying off this client's earlier work: never final."""
    policy = RouteRetryPolicy(max_retries=3, initial_delay_s=1.0, max_delay_s=8.0)
    waits = [policy.next_delay_s(RouteStatus.DEFERRED, done) for done in range(6)]
    assert waits == [1.0, 2.0, 4.0, 8.0, 8.0, 8.0]
    assert policy.next_delay_s(RouteStatus.DEFERRED, 10_000) == 8.0
    assert policy.next_delay_s(None, 3) is None  # no answer: the router may be gone, bounded


@pytest.mark.parametrize(
    "settings",
    [
        {"max_retries": -1},
        {"initial_delay_s": -0.1},
        {"initial_delay_s": 2.0, "max_delay_s": 1.0},
    ],
)
def test_an_impossible_policy_is_refused(settings) -> None:
    with pytest.raises(ValueError):
        RouteRetryPolicy(**settings)
