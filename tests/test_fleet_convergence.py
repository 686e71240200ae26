"""The fleet's wait for the cells follows the rate map's progress (docs/robustness.md): a rate map
still judging the survey is waited for however long that takes; the wait ends unconverged only
after `convergence_timeout_s` in which nothing moved. In process, on a stepped wall clock."""

from __future__ import annotations

import pytest
from conftest import in_process_fleet
from fuzz_strategies import valid_cell_map

pytestmark = pytest.mark.ros


def test_a_rate_map_still_judging_is_waited_for_and_a_stalled_one_is_not(ros_context) -> None:
    from ccav_sim.fleet_node import Phase

    fleet = in_process_fleet(ros_context, trips_per_algorithm=1, convergence_timeout_s=10.0)
    try:
        wall = [1000.0]
        fleet._wall_s = lambda: wall[0]
        fleet.phase = Phase.CONVERGING  # as after the survey
        fleet.cell_map = valid_cell_map()  # a map, but the survey not judged: never settled
        for t_s, judged in ((1000.0, "100"), (1008.0, "200"), (1016.0, "300"), (1025.0, "300")):
            wall[0] = t_s
            fleet.convergence.ratemap_status = {"reports_judged": judged}
            fleet._converging_tick()
            # 25 s since the phase began, more than the timeout: still judging, still waited for
            assert fleet.phase is Phase.CONVERGING, t_s
        wall[0] = 1026.5  # 10.5 s without a report judged
        fleet._converging_tick()
        assert fleet.phase is Phase.TRIPS  # started on the map it has, as before
    finally:
        fleet.destroy_node()
