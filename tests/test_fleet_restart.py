"""A fleet restarted after a crash goes on with its run (docs/robustness.md): with its trip journal
(ccav_core.sim.trip_journal) it skips the survey and drives only the planned trips without a
result, each recorded once. In process; a crash is the first node gone without a goodbye."""

from __future__ import annotations

import json
import math

import pytest
from conftest import in_process_fleet
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from fuzz_strategies import valid_cell_map

from ccav_core.sim.fleet import TripRecord

pytestmark = pytest.mark.ros


def fleet_node(context, journal: str):
    return in_process_fleet(
        context,
        trips_per_algorithm=2,
        convergence_timeout_s=0.0,  # planned at the first tick
        trip_journal_path=journal,
    )


def converge(fleet) -> None:
    from ccav_sim.fleet_node import Phase

    fleet.cell_map = valid_cell_map()
    fleet._converging_tick()
    assert fleet.phase is Phase.TRIPS


def unrouted(trip) -> TripRecord:
    av_id, trip_id, algorithm, start, goal = trip
    return TripRecord(av_id, trip_id, algorithm, start, goal, math.nan, math.nan, 0.0, 0.0, ())


def test_a_restarted_fleet_drives_only_the_trips_without_a_result(ros_context, tmp_path) -> None:
    from ccav_sim.fleet_node import Phase

    journal = tmp_path / "fleet_trips.jsonl"
    first = fleet_node(ros_context, str(journal))
    try:
        assert first.phase is Phase.SURVEY
        first.t_s += 5000.0  # simulated time runs ahead of the wall clock (sim_rate)
        first._tick()
        stamped_s = first.t_s  # signed stamps must not go back after the restart
        first.phase = Phase.CONVERGING  # as after the survey
        converge(first)
        plan = list(first._queue)
        assert len(plan) == 2 * len(first.algorithms)
        first._record(unrouted(plan[0]), route_found=False)
        first._record(unrouted(plan[3]), route_found=False)
    finally:
        first.destroy_node()  # killed: the rest of the plan never ran
    restarted = fleet_node(ros_context, str(journal))
    try:
        assert restarted.phase is Phase.CONVERGING  # no second survey
        assert restarted.t_s >= stamped_s
        judged = {"queued_reports": "0", "reports_accepted": "9", "reports_judged": "9"}
        # a rate map restarted since the survey: none received
        restarted.convergence.on_diagnostics(
            DiagnosticArray(
                status=[
                    DiagnosticStatus(
                        name="/ccav/ratemap",
                        values=[KeyValue(key=k, value=v) for k, v in judged.items()],
                    )
                ]
            )
        )
        assert restarted.convergence.ratemap_has_judged(restarted.survey.reports)
        assert restarted._diagnostics.counts["fleet_resumed"] == 1
        converge(restarted)
        assert restarted._queue == [t for i, t in enumerate(plan) if i not in (0, 3)]
        assert restarted._trips_done() == 2
    finally:
        restarted.destroy_node()


def test_without_a_journal_or_with_a_broken_one_the_fleet_starts_over(
    ros_context, tmp_path
) -> None:
    from ccav_sim.fleet_node import Phase

    fresh = fleet_node(ros_context, "")
    try:
        assert fresh.phase is Phase.SURVEY and not fresh.journal.writing
    finally:
        fresh.destroy_node()
    journal = tmp_path / "fleet_trips.jsonl"
    journal.write_text("not json\n" + json.dumps({"plan": []}) + "\n")
    broken = fleet_node(ros_context, str(journal))
    try:
        assert broken.phase is Phase.SURVEY
        assert broken._diagnostics.counts["rejected_trip_journal"] == 1
        assert not journal.exists()  # replaced by this run's at its planning
    finally:
        broken.destroy_node()
