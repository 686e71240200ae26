"""ccav_ratemap: aggregates AV rate reports (/ccav/rate_reports, /ccav/rate_report_batches)."""
from __future__ import annotations

from ccav_msgs.msg import RateReport, RateReportArray
from rclpy.node import Node

from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.qos import STREAM_QOS
from ccav_ros.runtime import main_for


class RateMapNode(Node):
    """Receives rate reports; gamma-rate cell estimation is attached to these callbacks."""

    def __init__(self, **node_options) -> None:
        super().__init__("ratemap", **node_options)
        self._diagnostics = DiagnosticCounters(self)
        self.create_subscription(RateReport, "rate_reports", self._on_report, STREAM_QOS)
        self.create_subscription(RateReportArray, "rate_report_batches", self._on_batch, STREAM_QOS)

    def _on_report(self, report: RateReport) -> None:
        self._diagnostics.increment("reports_received")

    def _on_batch(self, batch: RateReportArray) -> None:
        self._diagnostics.increment("reports_received", len(batch.rates_mbps))


main = main_for(RateMapNode)
