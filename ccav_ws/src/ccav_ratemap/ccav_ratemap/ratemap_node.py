"""ccav_ratemap: AV rate reports in, one gamma-rate cell map per configured gamma out.

Subscribes /ccav/rate_reports (RateReport), /ccav/rate_report_batches (RateReportArray) and
/ccav/esm; publishes /ccav/cell_maps/gamma_<g> (GammaCellMap, transient local), the cells as
/ccav/cell_markers (MarkerArray) and report counters on /diagnostics. Recomputation is
debounced: at most once per `recompute_period_s`, only after new data or a new ESM, and a map
is republished (with a new revision) only when its cells changed. With `checkpoint_path` set,
the estimator is checkpointed every `checkpoint_period_s` and restored when the node starts
(ccav_ros.checkpointing), so a restarted rate map keeps the reports it had.
"""
from __future__ import annotations

import dataclasses

import numpy as np
from ccav_msgs.msg import EffectiveSpeedMap, GammaCellMap, RateReport, RateReportArray
from rclpy.node import Node
from visualization_msgs.msg import MarkerArray

from ccav_core.gamma_cells import RateMapError, RateMapEstimator
from ccav_ros.conversions import InvalidSpeedMap, cell_map_to_msg, esm_from_msg, gamma_topic
from ccav_ros.checkpointing import PeriodicCheckpoint
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.markers import cell_markers
from ccav_ros.qos import MAP_QOS, STREAM_QOS
from ccav_ros.runtime import main_for
from ccav_ros.scenario_param import declare_scenario


class RateMapNode(Node):
    """Holds the estimator; the core (ccav_core.gamma_cells) does the estimation."""

    def __init__(self, **node_options) -> None:
        super().__init__("ratemap", **node_options)
        self.scenario = declare_scenario(self)
        period_s = self.declare_parameter("recompute_period_s", 1.0).value
        min_samples = self.declare_parameter("min_samples", self.scenario.min_samples).value
        self._estimator = RateMapEstimator(
            self.scenario.network, self.scenario.bs_xy_m, self.scenario.bin_length_m,
            self.scenario.speed_classes_mps, self.scenario.gamma_levels_mbps, min_samples)
        self._esm_speeds_mps = np.array(self.scenario.esm_speeds_mps)
        self._esm_revision = 0
        self._revision = 0
        self._published_state: tuple[int, int] | None = None
        self._last_cells: dict[float, tuple] = {}  # gamma -> (cells, esm revision) last published
        self._diagnostics = DiagnosticCounters(self)
        self._cell_publishers = {g: self.create_publisher(GammaCellMap, gamma_topic(g), MAP_QOS)
                                 for g in self.scenario.gamma_levels_mbps}
        self._markers = self.create_publisher(MarkerArray, "cell_markers", MAP_QOS)
        self.create_subscription(RateReport, "rate_reports", self._on_report, STREAM_QOS)
        self.create_subscription(RateReportArray, "rate_report_batches", self._on_batch, STREAM_QOS)
        self.create_subscription(EffectiveSpeedMap, "esm", self._on_esm, MAP_QOS)
        self.create_timer(period_s, self._recompute)
        checkpoint_path = self.declare_parameter("checkpoint_path", "").value
        checkpoint_period_s = self.declare_parameter("checkpoint_period_s", 5.0).value
        self._checkpoint = checkpoint_path and PeriodicCheckpoint(
            self, self._diagnostics, checkpoint_path, "ratemap_estimator", checkpoint_period_s,
            self._checkpoint_state, self._restore_state)

    def _ingest(self, bs, x, y, speed, rate, segment, offset) -> None:
        before = sum(self._estimator.rejections.values())
        accepted = self._estimator.add_reports(bs, x, y, speed, rate, segment, offset)
        self._diagnostics.increment("reports_accepted", accepted)
        rejected = sum(self._estimator.rejections.values()) - before
        if rejected:
            self.get_logger().warn(f"rejected {rejected} rate reports: "
                                   f"{dict((k, v) for k, v in self._estimator.rejections.items() if v)}",
                                   throttle_duration_sec=5.0)
        for reason, count in self._estimator.rejections.items():
            self._diagnostics.counts[f"rejected_{reason}"] = count

    def _on_report(self, report: RateReport) -> None:
        self._ingest([report.bs_id], [report.position.x], [report.position.y], [report.speed_mps],
                     [report.rate_mbps], [report.segment_id], [report.offset_m])

    def _on_batch(self, batch: RateReportArray) -> None:
        self._ingest(batch.bs_ids, batch.x_m, batch.y_m, batch.speeds_mps, batch.rates_mbps,
                     batch.segment_ids, batch.offsets_m)

    def _on_esm(self, message: EffectiveSpeedMap) -> None:
        try:
            self._esm_speeds_mps = esm_from_msg(message, self.scenario.network.n_segments,
                                                self._esm_speeds_mps)
        except InvalidSpeedMap as error:
            self._diagnostics.increment("rejected_esm")
            self.get_logger().error(f"ignoring ESM revision {message.revision}: {error}")
            return
        self._esm_revision = message.revision

    def _recompute(self) -> None:
        """Rebuild every gamma's cells after new data or a new ESM; publish the ones that changed."""
        state = (self._estimator.revision, self._esm_revision)
        if state == self._published_state or self._estimator.reports_accepted == 0:
            return
        self._published_state = state
        changed = {}
        for gamma_mbps in self._cell_publishers:
            cells = self._estimator.cells(gamma_mbps, self.scenario.epsilon, self._esm_speeds_mps,
                                          self._esm_revision)
            if self._last_cells.get(gamma_mbps) != (cells.cells, cells.esm_revision):
                changed[gamma_mbps] = cells
        if not changed:
            return
        self._revision += 1
        stamp = self.get_clock().now().to_msg()
        for gamma_mbps, cells in changed.items():
            self._last_cells[gamma_mbps] = (cells.cells, cells.esm_revision)
            cell_map = dataclasses.replace(cells, revision=self._revision)
            self._cell_publishers[gamma_mbps].publish(cell_map_to_msg(
                cell_map, stamp, self.scenario.bin_length_m, self._estimator.reports_accepted))
            if gamma_mbps == self.scenario.gamma_mbps:
                self._markers.publish(cell_markers(self.scenario.network, cell_map, stamp))
        self._diagnostics.values["cell_map_revision"] = str(self._revision)
        self._diagnostics.values["esm_revision"] = str(self._esm_revision)

    # ------------------------------------------------------------------ checkpoints
    def _checkpoint_state(self) -> tuple[object, dict, dict]:
        return ((self._estimator.revision, self._revision), self._estimator.state(),
                {"cell_map_revision": self._revision})

    def _restore_state(self, arrays: dict, metadata: dict) -> None:
        revision = metadata.get("cell_map_revision")
        if not isinstance(revision, int) or revision < 0:
            raise RateMapError(f"checkpoint metadata: cell_map_revision {revision!r} is not an integer >= 0")
        self._estimator.restore(arrays)
        self._revision = revision  # published maps keep counting up from the checkpoint's
        self._diagnostics.counts["reports_accepted"] = self._estimator.reports_accepted

    def close(self) -> None:
        """On a clean stop, checkpoint the latest state."""
        if self._checkpoint:
            self._checkpoint.close()


main = main_for(RateMapNode)
