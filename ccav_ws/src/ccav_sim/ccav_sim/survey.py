"""The fleet's survey phase: every directed road segment (both directions of a two-way road
wherever they are separate polylines) at every speed class, `min_samples` passes
(ccav_core.sim.fleet.survey_traces), so the rate map has enough reports per bin. One survey AV
drives each trace (pass and speed: one vote per bin each); its reports go out as one batch on
/ccav/rate_report_batches, and only once `report_subscribers` listen: the rate map (and the
recorder) must hear the survey from its first report."""

from __future__ import annotations

from ccav_core.model.radio import RadioModel
from ccav_core.model.scenario import Scenario
from ccav_core.sim.fleet import Fleet, survey_traces
from ccav_core.sim.trip import measure
from ccav_sim.fleet_outputs import FleetOutputs, sim_stamp


class Survey:
    """The traces still to drive; ``reports`` published and ``traces_done`` of
    ``traces_total`` so far."""

    def __init__(
        self, scenario: Scenario, passes: int, radio: RadioModel, report_subscribers: int
    ) -> None:
        self._radio, self._report_subscribers = radio, report_subscribers
        self._traces = survey_traces(
            scenario.network, scenario.speed_classes_mps, passes, scenario.bin_length_m
        )
        self.reports = 0
        self.traces_done = 0
        self.traces_total = passes * len(scenario.speed_classes_mps)

    def drive(self, fleet: Fleet, outputs: FleetOutputs, t_s: float) -> bool:
        """The next trace's reports, measured with the fleet's receivers from simulated time
        ``t_s`` on (none while too few listen); whether every trace has been driven."""
        if outputs.reports.get_subscription_count() < self._report_subscribers:
            return False
        trace = next(self._traces, None)
        if trace is None:
            return True
        m = measure(self._radio, trace, fleet.rng, fleet.bs_per_report, fleet.gps_noise_m)
        self.traces_done += 1
        outputs.publish_reports(
            [f"survey_{self.traces_done}"] * len(m.bs_id),
            m.bs_id,
            m.xy_m,
            m.speed_mps,
            m.rate_mbps,
            m.t_s + t_s,
            sim_stamp(t_s),
        )
        self.reports += len(m.bs_id)
        return False
