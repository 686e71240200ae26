"""When the fleet's trips may start: the rate map has judged the whole survey (by its
/diagnostics, taken only when signed by the rate map with security on: a forged status cannot
start the trips early, rejected_<reason>_DiagnosticStatus), there is a cell map at the latest
ESM, every BS of the map has a cell control (N: capacity-aware routes), and none of them has
changed for `settle_s` since (wall time: under load, ingestion can lag the survey by
minutes). ``progress_s``: when anything last moved (a report judged, a cell map, ESM or cell
control), from which the fleet's `convergence_timeout_s` counts, so a loaded rate map that is
still judging is waited for (at load 15 it judged 79 % of a SUMO survey in 120 s of wall time).
How far the converged cells agree with the radio model's: ``model_agreement``."""

from __future__ import annotations

import math

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node

from ccav_core.cells.model_cells import cells_from_model
from ccav_core.cells.types import CellMap, covered_length_agreement
from ccav_core.model.radio import RadioModel
from ccav_core.model.scenario import Scenario
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_core.trust.identities import RATEMAP_ROLE
from ccav_msgs.msg import GammaCellMap
from ccav_ros.bounded import create_bounded_subscription
from ccav_ros.diagnostics import DIAGNOSTICS_TOPIC, DiagnosticCounters
from ccav_ros.qos import STREAM_QOS
from ccav_ros.security import Security


class Convergence:
    """The rate map's last status and when each input last changed (wall s; set by the node's
    input callbacks: ``esm_changed_wall_s``, None before the first ESM, ``cells_changed_wall_s``,
    ``controls_changed_wall_s``); ``quiet_s``: how long they have all been still."""

    def __init__(
        self,
        node: Node,
        security: Security,
        diagnostics: DiagnosticCounters,
        size_bounds: MessageSizeBounds,
        settle_s: float,
    ) -> None:
        self._settle_s = settle_s
        self.since_s: float | None = None  # wall s the converging phase started at
        self.quiet_s = 0.0
        self.esm_changed_wall_s: float | None = None
        self.cells_changed_wall_s = 0.0
        self.controls_changed_wall_s = 0.0
        self._ratemap_name = f"{node.get_namespace().rstrip('/')}/ratemap"
        self.ratemap_status: dict[str, str] = {}  # the rate map's last /diagnostics values
        self._ratemap_drained_wall_s: float | None = None
        self._judged: str | None = None  # the rate map's reports_judged last seen
        self._judged_changed_wall_s = 0.0
        self._ratemap_status_genuine = security.status_checker(RATEMAP_ROLE)
        create_bounded_subscription(
            node,
            DiagnosticArray,
            DIAGNOSTICS_TOPIC,
            self.on_diagnostics,
            STREAM_QOS,
            size_bounds.max_bytes("DiagnosticArray"),
            diagnostics,
        )

    def on_diagnostics(self, message: DiagnosticArray) -> None:
        """The rate map's status, when genuine."""
        for status in message.status:
            if status.name == self._ratemap_name and (
                self._ratemap_status_genuine(DIAGNOSTICS_TOPIC, status)
            ):
                self.ratemap_status = {kv.key: kv.value for kv in status.values}

    def ratemap_has_judged(self, survey_reports: int) -> bool:
        """The rate map received every survey report, has none queued, and its cell maps reflect
        every report it accepted (its /diagnostics: reports_received, queued_reports, reports_judged;
        a rate map restarted since it last received a report has no reports_received: 0, which
        only a fleet resumed without a survey of its own accepts)."""
        status = self.ratemap_status
        try:
            return (
                int(status.get("reports_received", "0")) >= survey_reports
                and status["queued_reports"] == "0"
                and status["reports_judged"] == str(status.get("reports_accepted"))
            )
        except (KeyError, ValueError):
            return False

    def settled(
        self,
        now_s: float,
        cells: GammaCellMap | None,
        esm_revision: int,
        control_points: dict[int, tuple[int, int]],
        survey_reports: int,
    ) -> bool:
        """Whether the trips may start now (wall s): ``cells`` at ``esm_revision``, a control
        point of every BS of it, all still for `settle_s` since the rate map judged the survey."""
        if self.since_s is None:
            self.since_s = now_s
        judged = self.ratemap_status.get("reports_judged")
        if judged != self._judged:
            self._judged, self._judged_changed_wall_s = judged, now_s
        if self._ratemap_drained_wall_s is None and self.ratemap_has_judged(survey_reports):
            self._ratemap_drained_wall_s = now_s
        quiet_since_s = max(
            self.since_s,
            self.esm_changed_wall_s or 0.0,
            self.cells_changed_wall_s,
            self.controls_changed_wall_s,
            self._ratemap_drained_wall_s or math.inf,
        )
        self.quiet_s = max(0.0, now_s - quiet_since_s)
        return (
            cells is not None
            and cells.esm_revision == esm_revision
            and all(c.bs_id in control_points for c in cells.cells)
            and self.esm_changed_wall_s is not None
            and now_s - quiet_since_s >= self._settle_s
        )

    @property
    def progress_s(self) -> float:
        """When anything last moved (wall s): the phase's start, a report judged, the cell map,
        the ESM or a cell control (as of the last ``settled``)."""
        return max(
            self.since_s or 0.0,
            self._judged_changed_wall_s,
            self.esm_changed_wall_s or 0.0,
            self.cells_changed_wall_s,
            self.controls_changed_wall_s,
        )


def model_agreement(
    scenario: Scenario,
    radio: RadioModel,
    estimated: CellMap,
    esm_speeds_mps: np.ndarray,
    gamma_mbps: float,
) -> float:
    """The covered road length agreement of the ``estimated`` cells with the cells the radio
    model gives at the ESM speeds (ccav_core.cells.types.covered_length_agreement)."""
    model = cells_from_model(
        scenario.network,
        radio,
        scenario.bs_xy_m,
        esm_speeds_mps,
        gamma_mbps,
        scenario.epsilon,
        scenario.bin_length_m,
        cell_rule=scenario.cell_rule,
        handover_tolerance_m=scenario.handover_tolerance_m,
    )
    return covered_length_agreement(scenario.network, estimated, model)
