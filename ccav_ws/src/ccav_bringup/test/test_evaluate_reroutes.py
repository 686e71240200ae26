"""`ccav eval`'s re-route counts: per algorithm, the re-routed trips, their re-routes and the
coverage they saved against their first routes."""

import math

import pytest

from ccav_bringup.evaluate import reroute_summaries
from ccav_msgs.msg import TripResult


def trip(algorithm: str, reroutes: int, covered: float, first: float, found: bool = True):
    return TripResult(
        algorithm=algorithm,
        route_found=found,
        reroutes=reroutes,
        covered_fraction=covered,
        first_route_covered_fraction=first,
    )


def test_reroutes_and_the_coverage_they_saved_per_algorithm() -> None:
    trips = [
        trip("two_layer", 2, 1.0, 0.8),
        trip("two_layer", 1, 0.9, 0.6),
        trip("two_layer", 0, 0.5, 0.5),  # not re-routed: not in the means
        trip("two_layer", 3, 0.0, math.nan, found=False),  # no route: ignored
        trip("shortest_time", 0, 0.7, 0.7),
    ]
    shortest, two_layer = reroute_summaries(trips)
    assert (two_layer.algorithm, two_layer.rerouted_trips, two_layer.reroutes) == (
        "two_layer",
        2,
        3,
    )
    assert two_layer.mean_covered_fraction == pytest.approx(0.95)
    assert two_layer.mean_first_route_covered_fraction == pytest.approx(0.7)
    assert two_layer.coverage_saved == pytest.approx(0.25)
    assert (shortest.rerouted_trips, shortest.reroutes) == (0, 0)
    assert math.isnan(shortest.coverage_saved)
