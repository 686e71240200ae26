"""The fleet's wait for the cells to converge (ccav_sim.convergence) ends unsettled only once
nothing has progressed for `convergence_timeout_s`, not at a fixed time after the survey: a
rate map still ingesting a loaded machine's survey keeps the fleet waiting (within a bound).
In process, on the wait's own clock (the times are given)."""

from __future__ import annotations

import pytest
from conftest import in_process_fleet
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from ccav_sim.convergence import MAX_WAIT_TIMEOUTS

pytestmark = pytest.mark.ros
TIMEOUT_S = 120.0


def ratemap_status(received: int, recompute_steps: int = 0) -> DiagnosticArray:
    values = {
        "reports_received": str(received),
        "queued_reports": "5",
        "recompute_steps": str(recompute_steps),
    }
    return DiagnosticArray(
        status=[
            DiagnosticStatus(
                name="/ccav/ratemap",
                values=[KeyValue(key=k, value=v) for k, v in values.items()],
            )
        ]
    )


def test_the_wait_goes_on_while_the_rate_map_progresses_and_is_bounded(ros_context) -> None:
    fleet = in_process_fleet(ros_context)
    convergence = fleet.convergence

    def tick(now_s: float) -> bool:  # the fleet's converging tick: not settled, given up?
        assert not convergence.settled(now_s, None, 0, {}, 10_000)
        return convergence.given_up(now_s, TIMEOUT_S)

    try:
        assert not tick(0.0) and not tick(TIMEOUT_S - 1)
        assert tick(TIMEOUT_S)  # nothing came since the wait began
        for received, now_s in ((100, 130.0), (200, 240.0)):  # the rate map ingests
            convergence.on_diagnostics(ratemap_status(received))
            assert not tick(now_s)
        assert not tick(240.0 + TIMEOUT_S - 1)
        assert tick(240.0 + TIMEOUT_S)  # its counters stood still for the timeout
        convergence.on_diagnostics(ratemap_status(200))  # the same counters again: no progress
        assert tick(240.0 + TIMEOUT_S + 1)
        received, now_s = 300, 400.0
        while now_s < MAX_WAIT_TIMEOUTS * TIMEOUT_S:  # progress forever: the bound ends it
            convergence.on_diagnostics(ratemap_status(received))
            assert not tick(now_s)
            received, now_s = received + 100, now_s + 60.0
        convergence.on_diagnostics(ratemap_status(received))
        assert tick(MAX_WAIT_TIMEOUTS * TIMEOUT_S)
    finally:
        fleet.destroy_node()


def test_a_rate_map_building_cells_is_progress(ros_context) -> None:
    """Once the survey is in, a loaded rate map can build cells for minutes with no report
    counted (a SUMO rush at load 38 gave up 434 s after its survey, the cells unbuilt): its
    recompute steps keep the wait going; steps that stop leave it to the timeout."""
    fleet = in_process_fleet(ros_context)
    convergence = fleet.convergence

    def tick(now_s: float) -> bool:
        assert not convergence.settled(now_s, None, 0, {}, 10_000)
        return convergence.given_up(now_s, TIMEOUT_S)

    try:
        convergence.on_diagnostics(ratemap_status(10_000))
        assert not tick(0.0)
        for step in range(1, 6):  # one gamma's cells every 100 s, reports unchanged
            convergence.on_diagnostics(ratemap_status(10_000, recompute_steps=step))
            assert not tick(100.0 * step)
        assert not tick(500.0 + TIMEOUT_S - 1)
        assert tick(500.0 + TIMEOUT_S)  # no step for the timeout
    finally:
        fleet.destroy_node()
