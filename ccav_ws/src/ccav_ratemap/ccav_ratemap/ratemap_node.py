"""ccav_ratemap: AV rate reports in, one gamma-rate cell map per configured gamma out.

Subscribes /ccav/rate_reports (RateReport), /ccav/rate_report_batches (RateReportArray) and
/ccav/esm; publishes /ccav/cell_maps/gamma_<g> (GammaCellMap, transient local), the cells as
/ccav/cell_markers (MarkerArray) and report counters on /diagnostics. Recomputation is
debounced: at most once per `recompute_period_s`, only after new data or a new ESM, and a map
is republished (with a new revision) only when its cells changed.

Every message is validated before it is queued (ccav_core.trust.validation: bounded batch size and
strings, equal column lengths; rows are then checked by the estimator). Work runs in bounded
steps of a timer, so no callback holds the node for long: a step ingests at most
`ingest_slice_reports` queued reports, or computes one gamma's cells (ingestion waits until
all gammas are done, so they are judged on the same reports). The longest steps are on
/diagnostics (max_ingest_slice_ms, max_recompute_step_ms). Once the queue has drained after a
burst of at least `TRIM_AFTER_REPORTS` reports, the freed heap goes back to the kernel
(ccav_ros.heap; max_heap_trim_ms). Counters (all in reports, on /diagnostics):
reports_received, reports_accepted, rejected_<reason>, dropped_queue_full (no room in the
`max_queued_reports` queue) and lost_messages (messages DDS reports lost before delivery).
With security on, an AV revoked while the node runs (``ccav keys revoke``) loses its past
reports too: its votes are taken back from the estimate (revoked_votes_taken_back, in votes)
and its reports still queued are dropped (dropped_revoked_av_reports). The value
esm_segments_above_speed_classes counts the segments the current ESM drives faster than the
fastest speed class (judged not covered: ccav_core.cells.speed_classes).

With `checkpoint_path` set, the estimator is checkpointed every `checkpoint_period_s` and
restored when the node starts (ccav_ros.checkpointing), so a restarted rate map keeps the
reports it had. Map revisions count on from a wall-clock floor (or the checkpoint's, when
higher), so a restarted rate map never publishes a lower one (ccav_core.revision).
"""

from __future__ import annotations

import dataclasses
import functools
import time
from collections import Counter
from collections.abc import Iterator

import numpy as np
from rclpy.event_handler import QoSMessageLostInfo, SubscriptionEventCallbacks
from rclpy.node import Node
from visualization_msgs.msg import MarkerArray

from ccav_core.cells.estimator import RateMapEstimator
from ccav_core.cells.report_queue import Columns, ReportQueue
from ccav_core.cells.types import RateMapError
from ccav_core.revision import revision_floor
from ccav_core.trust.envelope import MessageSizeBounds, report_array_max_bytes
from ccav_core.trust.identities import RATEMAP_ROLE
from ccav_core.trust.validation import (
    REPORT_COLUMNS,
    InvalidInput,
    bounded_name,
    check_report_batch,
)
from ccav_msgs.msg import EffectiveSpeedMap, GammaCellMap, RateReport, RateReportArray
from ccav_ros.bounded import create_bounded_subscription
from ccav_ros.checkpointing import PeriodicCheckpoint
from ccav_ros.conversions import (
    InvalidSpeedMap,
    cell_map_to_msg,
    cell_revisions,
    esm_from_msg,
    gamma_topic,
)
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.heap import release_free_heap
from ccav_ros.markers import cell_markers
from ccav_ros.parameters import declare
from ccav_ros.qos import MAP_QOS, REPORT_QOS, tunable_publisher, tunable_subscription
from ccav_ros.runtime import main_for
from ccav_ros.scenario_param import declare_scenario
from ccav_ros.security import Security

WORK_PERIOD_S = 0.002  # the work timer's period while reports are queued or cells recomputed
TRIM_AFTER_REPORTS = 100_000  # a drained burst this large gives its freed heap back


class RateMapNode(Node):
    """Holds the estimator; the core (ccav_core.cells) does the estimation."""

    def __init__(self, **node_options) -> None:
        super().__init__("ratemap", **node_options)
        self.scenario = declare_scenario(self)
        period_s = declare(self, "recompute_period_s")
        min_samples = declare(self, "min_samples", default=self.scenario.min_samples)
        sender_limits = {  # per-sender limits on authenticated reports (docs/security.md)
            "trim_senders": declare(self, "trim_senders"),
            "sender_rate_per_s": declare(self, "sender_rate_per_s"),
            "sender_burst": declare(self, "sender_burst"),
        }
        self._estimator = RateMapEstimator(
            self.scenario.network,
            self.scenario.bs_xy_m,
            self.scenario.bin_length_m,
            self.scenario.speed_classes_mps,
            self.scenario.gamma_levels_mbps,
            min_samples,
            **sender_limits,
            cell_rule=self.scenario.cell_rule,
            handover_tolerance_m=self.scenario.handover_tolerance_m,
        )
        self._esm_speeds_mps = np.array(self.scenario.esm_speeds_mps)
        self._esm_revision = 0
        self._revision = revision_floor(
            time.time()
        )  # never back after a restart: ccav_core.revision
        self._published_state: tuple[int, int] | None = None
        self._last_maps: dict[float, tuple] = {}  # gamma -> (CellMap, cell revisions, message) sent
        self.max_batch_reports = declare(
            self,
            "max_batch_reports",
            on_change=lambda value: setattr(self, "max_batch_reports", value),
        )
        self.ingest_slice_reports = declare(
            self,
            "ingest_slice_reports",
            on_change=lambda value: setattr(self, "ingest_slice_reports", value),
        )
        self._queue = ReportQueue(declare(self, "max_queued_reports"))
        self._ingested_since_trim = 0  # reports popped from the queue since the last heap trim
        self._rejected: Counter[str] = Counter()  # whole messages refused, in reports, by reason
        self._diagnostics = DiagnosticCounters(self)
        self._count_segments_above_classes()
        bounds = MessageSizeBounds.of(self.scenario.network, len(self.scenario.bs_xy_m))
        self._security = Security(self, self._diagnostics, bounds, RATEMAP_ROLE, keyring=True)
        self._revoked_senders: set[str] = set()
        self._security.on_keys_changed(self._forget_revoked_senders)
        self._cell_publishers = {
            g: tunable_publisher(self, GammaCellMap, gamma_topic(g), MAP_QOS)
            for g in self.scenario.gamma_levels_mbps
        }
        self._markers = self.create_publisher(MarkerArray, "cell_markers", MAP_QOS)
        lost = SubscriptionEventCallbacks(message_lost=self._on_lost)
        for message_type, topic, callback in (
            (RateReport, "rate_reports", self._on_report),
            (RateReportArray, "rate_report_batches", self._on_batch),
        ):
            create_bounded_subscription(
                self,
                message_type,
                topic,
                callback,
                REPORT_QOS,
                (lambda: report_array_max_bytes(self.max_batch_reports))
                if message_type is RateReportArray
                else bounds.max_bytes("RateReport"),
                self._diagnostics,
                create=functools.partial(tunable_subscription, self),
                event_callbacks=lost,
            )
        self._security.subscribe(EffectiveSpeedMap, "esm", self._on_esm, MAP_QOS)
        self.create_timer(period_s, self._recompute)
        self._cell_job: Iterator[None] | None = None
        self._work_timer = self.create_timer(WORK_PERIOD_S, self._work)
        self._work_timer.cancel()  # runs only while there is work
        self._update_counters()
        checkpoint_path = declare(self, "checkpoint_path")
        checkpoint_period_s = declare(self, "checkpoint_period_s")
        self._checkpoint = checkpoint_path and PeriodicCheckpoint(
            self,
            self._diagnostics,
            checkpoint_path,
            "ratemap_estimator",
            checkpoint_period_s,
            self._checkpoint_state,
            self._restore_state,
            self._security.file_signer(),
            self._security.file_verifier(),
        )

    # ------------------------------------------------------------------ reports
    def _on_lost(self, info: QoSMessageLostInfo) -> None:
        self._diagnostics.increment("lost_messages", info.total_count_change)
        self.get_logger().warn(
            f"DDS lost {info.total_count} report messages so far", throttle_duration_sec=5.0
        )

    def _refuse(self, error: InvalidInput, n_reports: int) -> None:
        self._rejected[error.reason] += n_reports
        self.get_logger().warn(
            f"refused a report message ({n_reports} reports): {error}", throttle_duration_sec=5.0
        )
        self._update_counters()

    def _enqueue(self, columns: Columns) -> None:
        self._diagnostics.increment("reports_received", len(columns[0]))
        pushed = self._queue.push(columns)
        # with the count received: never received == sent beside a stale queued_reports 0
        self._diagnostics.values["queued_reports"] = str(len(self._queue))
        if not pushed:
            self.get_logger().warn(
                f"ingestion queue full ({len(self._queue)} reports): dropped "
                f"{self._queue.dropped} so far",
                throttle_duration_sec=5.0,
            )
            self._update_counters()
        elif len(self._queue):
            self._wake()

    def _on_report(self, report: RateReport) -> None:
        try:
            bounded_name(report.av_id, "av_id")
        except InvalidInput as error:
            self._diagnostics.increment("reports_received")
            self._refuse(error, 1)
            return
        if not self._security.verify_report(report):
            return
        self._enqueue(
            (
                *(
                    np.array([v], dtype=np.float64)
                    for v in (
                        report.bs_id,
                        report.position.x,
                        report.position.y,
                        report.speed_mps,
                        report.rate_mbps,
                        report.segment_id,
                        report.offset_m,
                    )
                ),
                np.array([report.av_id]),
            )
        )

    def _on_batch(self, batch: RateReportArray) -> None:
        try:
            check_report_batch(
                {name: getattr(batch, name) for name in REPORT_COLUMNS}, self.max_batch_reports
            )
        except InvalidInput as error:
            n = max(len(getattr(batch, name)) for name in REPORT_COLUMNS)
            self._diagnostics.increment("reports_received", n)
            self._refuse(error, n)
            return
        if not self._security.verify_batch(batch):
            return
        self._enqueue(
            tuple(
                np.asarray(c)
                for c in (
                    batch.bs_ids,
                    batch.x_m,
                    batch.y_m,
                    batch.speeds_mps,
                    batch.rates_mbps,
                    batch.segment_ids,
                    batch.offsets_m,
                    batch.av_ids,
                )
            )
        )

    @property
    def busy(self) -> bool:
        """Work is waiting: queued reports or a cell recomputation in progress."""
        return self._cell_job is not None or len(self._queue) > 0

    def _wake(self) -> None:
        if self._work_timer.is_canceled():
            self._work_timer.reset()

    def _work(self) -> None:
        """One bounded step: one gamma of a cell recomputation, else one slice of the queue (at
        most `ingest_slice_reports` reports). The timer runs only while there is work."""
        started = time.perf_counter(), time.thread_time()
        if self._cell_job is not None:
            if next(self._cell_job, StopIteration) is StopIteration:
                self._cell_job = None
            self._diagnostics.increment("recompute_steps")  # progress the fleet's wait sees
            self._record_stall("recompute_step", started)
        else:
            columns = self._queue.pop(max(1, self.ingest_slice_reports))
            if columns is not None:
                self._ingested_since_trim += len(columns[0])
                *report_columns, senders = columns
                senders = (
                    senders if self._security.enabled else None
                )  # sender limits need authentic ids
                if senders is not None and self._revoked_senders:
                    kept = np.array([s not in self._revoked_senders for s in senders], dtype=bool)
                    self._diagnostics.increment("dropped_revoked_av_reports", int((~kept).sum()))
                    report_columns = [np.asarray(c)[kept] for c in report_columns]
                    senders = [s for s, keep in zip(senders, kept) if keep]
                accepted = self._estimator.add_reports(
                    *report_columns, senders, self.get_clock().now().nanoseconds / 1e9
                )
                self._diagnostics.increment("reports_accepted", accepted)
                if accepted < len(report_columns[0]):
                    self.get_logger().warn(
                        f"rejected {len(report_columns[0]) - accepted} rate reports: "
                        f"{dict((k, v) for k, v in self._estimator.rejections.items() if v)}",
                        throttle_duration_sec=5.0,
                    )
            self._update_counters()
            self._record_stall("ingest_slice", started)
        if not self.busy:
            self._work_timer.cancel()
            if self._ingested_since_trim >= TRIM_AFTER_REPORTS:
                started = time.perf_counter(), time.thread_time()
                release_free_heap()
                self._ingested_since_trim = 0
                self._record_stall("heap_trim", started)

    def close(self) -> None:
        """On shutdown: ingest every queued report, checkpoint the latest state, then publish the
        final counters (so that a recording ends with the complete account of what the rate map
        received)."""
        self._cell_job = None
        while len(self._queue):
            self._work()
        if self._checkpoint:
            self._checkpoint.close()
        self._diagnostics.flush()

    def _record_stall(self, what: str, started: tuple[float, float]) -> None:
        """Keep the longest time one step of kind `what` held the node: max_<what>_ms (wall
        time, grows with the machine's load) and max_<what>_cpu_ms (this thread's CPU time)."""
        for key, elapsed_s in (
            (f"max_{what}_ms", time.perf_counter() - started[0]),
            (f"max_{what}_cpu_ms", time.thread_time() - started[1]),
        ):
            if 1e3 * elapsed_s > float(self._diagnostics.values.get(key, "0")):
                self._diagnostics.values[key] = f"{1e3 * elapsed_s:.1f}"

    def _update_counters(self) -> None:
        counts = self._diagnostics.counts
        for reason in set(self._estimator.rejections) | set(self._rejected):
            counts[f"rejected_{reason}"] = (
                self._estimator.rejections[reason] + self._rejected[reason]
            )
        counts["dropped_queue_full"] = self._queue.dropped
        self._diagnostics.values["queued_reports"] = str(len(self._queue))

    def _on_esm(self, message: EffectiveSpeedMap) -> None:
        try:
            self._esm_speeds_mps = esm_from_msg(
                message, self.scenario.network.n_segments, self._esm_speeds_mps
            )
        except InvalidSpeedMap as error:
            self._diagnostics.increment("rejected_esm")
            self.get_logger().error(f"ignoring ESM revision {message.revision}: {error}")
            return
        self._esm_revision = message.revision
        self._count_segments_above_classes()

    def _count_segments_above_classes(self) -> None:
        """Diagnostics value ``esm_segments_above_speed_classes``: the segments the ESM drives
        faster than the fastest speed class, hence judged not covered (logged on change)."""
        above = self._estimator.segments_above_classes(self._esm_speeds_mps)
        if str(above) != self._diagnostics.values.get("esm_segments_above_speed_classes", "0"):
            self.get_logger().warn(
                f"{above} segments of the ESM are faster than the fastest speed class "
                f"({self.scenario.speed_classes_mps[-1]:g} m/s; not covered)"
            )
        self._diagnostics.values["esm_segments_above_speed_classes"] = str(above)

    def _forget_revoked_senders(self) -> None:
        """After a keys reload: the reports of AVs no longer in the keyring (``ccav keys
        revoke``) leave the estimate, and the next recomputation judges the cells without them."""
        keyring = self._security.keyring
        if keyring is None:
            return
        revoked = [s for s in self._estimator.votes.senders if s not in keyring.avs]
        self._revoked_senders = set(revoked)  # their reports still queued are dropped too
        taken_back = self._estimator.forget_senders(revoked)
        if taken_back:
            self._diagnostics.increment("revoked_votes_taken_back", taken_back)
            self.get_logger().warn(
                f"took back {taken_back:,} votes of {len(revoked)} revoked AVs"
                f" ({', '.join(sorted(revoked)[:5])}{', ...' if len(revoked) > 5 else ''})"
            )

    def _recompute(self) -> None:
        """After new data or a new ESM, start rebuilding every gamma's cells (in steps, see _work)."""
        state = (self._estimator.revision, self._esm_revision)
        if (
            self._cell_job is not None
            or state == self._published_state
            or self._estimator.reports_accepted == 0
        ):
            return
        self._published_state = state
        self._cell_job = self._cell_map_steps()
        self._wake()

    def _cell_map_steps(self) -> Iterator[None]:
        """One gamma's cells per step, then the maps that changed (one per step, the markers in a
        step of their own), under one new revision. Ingestion waits meanwhile (see _work), so
        every gamma is judged on the same reports. At the end, `reports_judged` on /diagnostics
        says how many accepted reports the published maps reflect (the fleet waits for it)."""
        esm_speeds_mps, esm_revision = self._esm_speeds_mps, self._esm_revision
        judged = str(self._estimator.reports_accepted)
        changed = {}
        for gamma_mbps in self._cell_publishers:
            cells = self._estimator.cells(
                gamma_mbps, self.scenario.epsilon, esm_speeds_mps, esm_revision
            )
            last = self._last_maps.get(gamma_mbps, (None,))[0]
            if last is None or (last.cells, last.esm_revision) != (cells.cells, cells.esm_revision):
                changed[gamma_mbps] = cells
            yield
        if not changed:
            self._diagnostics.values["reports_judged"] = judged
            return
        self._revision += 1
        stamp = self.get_clock().now().to_msg()
        for gamma_mbps, cells in changed.items():
            cell_map = dataclasses.replace(cells, revision=self._revision)
            last, last_revisions, last_message = self._last_maps.get(gamma_mbps, (None, (), None))
            revisions = cell_revisions(last, last_revisions, cell_map)  # equal cells keep theirs
            message = cell_map_to_msg(
                cell_map,
                stamp,
                self.scenario.bin_length_m,
                self._estimator.reports_accepted,
                revisions,
                last_message,
            )
            self._last_maps[gamma_mbps] = (cell_map, revisions, message)
            self._security.publish(self._cell_publishers[gamma_mbps], message)
            if gamma_mbps == self.scenario.gamma_mbps:
                yield
                self._diagnostics.publish_on(
                    self._markers, cell_markers(self.scenario.network, cell_map, stamp)
                )
            yield
        self._diagnostics.values.update(
            cell_map_revision=str(self._revision),
            esm_revision=str(esm_revision),
            reports_judged=judged,
        )

    # ------------------------------------------------------------------ checkpoints
    def _checkpoint_state(self) -> tuple[object, dict, dict]:
        return (
            (self._estimator.revision, self._revision),
            self._estimator.state(),
            {"cell_map_revision": self._revision},
        )

    def _restore_state(self, arrays: dict, metadata: dict) -> None:
        revision = metadata.get("cell_map_revision")
        if not isinstance(revision, int) or revision < 0:
            raise RateMapError(
                f"checkpoint metadata: cell_map_revision {revision!r} is not an integer >= 0"
            )
        self._estimator.restore(arrays)
        self._revision = max(self._revision, revision)  # maps count on from the higher one
        self._diagnostics.counts["reports_accepted"] = self._estimator.reports_accepted


main = main_for(RateMapNode)
