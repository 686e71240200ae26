"""When the fleet's trips may start: the rate map has judged the whole survey (by its
/diagnostics, taken only when signed by the rate map with security on: a forged status cannot
start the trips early, rejected_<reason>_DiagnosticStatus), there is a cell map at the latest
ESM, every BS of the map has a cell control (N: capacity-aware routes), and none of them has
changed for `settle_s` since (wall time: under load, ingestion can lag the survey by
minutes). The wait ends unsettled only once nothing has progressed for `convergence_timeout_s`
(the rate map receiving or judging reports or building cells, a new cell map, ESM or cell
control), at most MAX_WAIT_TIMEOUTS such timeouts in all: a loaded machine is slower, not stuck.
How far the converged cells agree with the radio model's: ``model_agreement``."""

from __future__ import annotations

import math

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node

from ccav_core.cells.model_cells import cells_from_model
from ccav_core.cells.types import CellMap, covered_length_agreement
from ccav_core.kernels import interpreted
from ccav_core.model.radio import RadioModel
from ccav_core.model.scenario import Scenario
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_core.trust.identities import RATEMAP_ROLE
from ccav_msgs.msg import GammaCellMap
from ccav_ros.bounded import create_bounded_subscription
from ccav_ros.diagnostics import DIAGNOSTICS_TOPIC, DiagnosticCounters
from ccav_ros.qos import STREAM_QOS
from ccav_ros.security import Security

MAX_WAIT_TIMEOUTS = 10  # the longest convergence wait, in convergence_timeout_s
# the rate map's counters that move while it works (recompute_steps: one gamma's cells or one
# map published; a cell build at load can take minutes without any report counted)
PROGRESS_KEYS = (
    "reports_received",
    "queued_reports",
    "reports_accepted",
    "reports_judged",
    "recompute_steps",
)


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
        self._ratemap_progress: tuple[str | None, ...] = ()  # its PROGRESS_KEYS values last seen
        self._progress_wall_s = 0.0  # when an input last changed (``settled`` sees it)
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
        progress = tuple(self.ratemap_status.get(key) for key in PROGRESS_KEYS)
        if progress != self._ratemap_progress:
            self._ratemap_progress, self._progress_wall_s = progress, now_s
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

    def given_up(self, now_s: float, timeout_s: float) -> bool:
        """Whether to stop waiting unsettled at ``now_s``: nothing progressed for ``timeout_s``
        (the rate map's counters, the cells, ESM and controls), or MAX_WAIT_TIMEOUTS x
        ``timeout_s`` have passed since the wait began."""
        since_s = self.since_s if self.since_s is not None else now_s
        progressed_s = max(
            since_s,
            self._progress_wall_s,
            self.esm_changed_wall_s or 0.0,
            self.cells_changed_wall_s,
            self.controls_changed_wall_s,
        )
        return now_s - progressed_s >= timeout_s or now_s - since_s >= MAX_WAIT_TIMEOUTS * timeout_s


def model_agreement(
    scenario: Scenario,
    radio: RadioModel,
    estimated: CellMap,
    esm_speeds_mps: np.ndarray,
    gamma_mbps: float,
) -> float:
    """The covered road length agreement of the ``estimated`` cells with the cells the radio
    model gives at the ESM speeds (ccav_core.cells.types.covered_length_agreement). The model's
    cells are built once, with the kernels as Python (the same cells; on Manhattan 0.6 s of CPU
    against 1.0 s compiled with numba's import, which would add about 100 MiB to the fleet's
    resident set)."""
    with interpreted():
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
