"""What the fleet publishes for its AVs, stamped with the simulated clock: rate report batches
(/ccav/rate_report_batches, signed as their BSs' relay), AV states (/ccav/av_states) and trip
results (/ccav/trip_results), both signed by the fleet. With security on, each simulated AV reports
under a keyring AV id of its own (``credential``); a revoked AV's reports are not relayed
(dropped_revoked_av_reports)."""

from __future__ import annotations

import math

import numpy as np
from builtin_interfaces.msg import Time
from rclpy.node import Node

from ccav_core.sim.fleet import AvSnapshot, TripRecord
from ccav_msgs.msg import AvState, RateReport, RateReportArray, TripResult
from ccav_ros.conversions import MAP_FRAME
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.message_signing import relay_of
from ccav_ros.qos import REPORT_QOS, STREAM_QOS, tunable_publisher
from ccav_ros.security import Security


def sim_stamp(t_s: float) -> Time:
    seconds = math.floor(t_s)
    return Time(sec=int(seconds), nanosec=int(round((t_s - seconds) * 1e9)) % 1_000_000_000)


class FleetOutputs:
    """The reports', AV states' and trip results' publishers (``reports``, ``states``,
    ``results``) and the credentials of the simulated AVs."""

    def __init__(
        self, node: Node, security: Security, diagnostics: DiagnosticCounters, gamma_mbps: float
    ) -> None:
        self._security, self._diagnostics, self._logger = security, diagnostics, node.get_logger()
        self._gamma_mbps = gamma_mbps
        self.reports = tunable_publisher(node, RateReportArray, "rate_report_batches", REPORT_QOS)
        self.states = tunable_publisher(node, AvState, "av_states", STREAM_QOS)
        self.results = node.create_publisher(TripResult, "trip_results", STREAM_QOS)
        self._credentials: dict[str, str] = {}  # simulated AV -> the keyring AV id it reports as

    def credential(self, av: str) -> str:
        """The AV id a simulated AV reports under: with security on, a keyring AV of its own
        (in order of first use; reused cyclically when the keyring has fewer AVs, with a warning)."""
        if self._security.keyring is None:
            return av
        credential = self._credentials.get(av)
        if credential is None:
            ids = sorted(self._security.keyring.avs)
            if not ids:  # every AV revoked: unsigned, refused by its receivers
                return av
            if len(self._credentials) == len(ids):
                self._logger.warn(
                    f"more simulated AVs than the keyring's {len(ids)}: reusing ids", once=True
                )
            credential = self._credentials[av] = ids[len(self._credentials) % len(ids)]
        return credential

    def publish_reports(self, av_ids, bs, xy, speed, rate, t_s, stamp: Time) -> None:
        """One batch of rate reports (the rows of revoked AVs dropped), if any is left."""
        credentials = [self.credential(av) for av in av_ids]
        revoked = self._security.revoked(credentials)
        if revoked.any():  # as a BS relay would: a revoked AV's rows are not relayed
            self._diagnostics.increment("dropped_revoked_av_reports", int(revoked.sum()))
            kept = ~revoked
            credentials = [c for c, keep in zip(credentials, kept) if keep]
            bs, xy, speed, rate, t_s = bs[kept], xy[kept], speed[kept], rate[kept], t_s[kept]
        if not len(bs):
            return
        batch = RateReportArray(
            av_ids=credentials,
            bs_ids=bs.astype(np.int32).tolist(),
            x_m=xy[:, 0].tolist(),
            y_m=xy[:, 1].tolist(),
            segment_ids=[RateReport.NO_SEGMENT] * len(bs),
            offsets_m=[math.nan] * len(bs),
            speeds_mps=speed.tolist(),
            rates_mbps=rate.tolist(),
            stamps_ns=(t_s * 1e9).astype(np.int64).tolist(),
        )
        batch.header.stamp = stamp
        batch.header.frame_id = MAP_FRAME
        self._diagnostics.publish_on(
            self.reports, self._security.sign_batch(batch, relay_of(batch.bs_ids))
        )
        self._diagnostics.increment("reports_published", len(bs))

    def publish_state(self, snapshot: AvSnapshot, stamp: Time) -> AvState:
        """An AV's state, signed by the fleet; the message published."""
        state = AvState(
            av_id=snapshot.av_id,
            trip_id=snapshot.trip_id,
            segment_id=snapshot.segment_id,
            offset_m=snapshot.offset_m,
            speed_mps=snapshot.speed_mps,
            serving_bs_id=snapshot.serving_bs_id,
            rate_mbps=snapshot.rate_mbps,
        )
        state.header.stamp = stamp
        state.header.frame_id = MAP_FRAME
        state.pose.position.x, state.pose.position.y = snapshot.xy_m
        state.pose.orientation.z = math.sin(snapshot.heading_rad / 2)
        state.pose.orientation.w = math.cos(snapshot.heading_rad / 2)
        self._security.publish(self.states, state, refresh=False)
        return state

    def publish_result(
        self,
        record: TripRecord,
        route_found: bool,
        tracked: bool,
        origin_wait_s: float,
        stamp: Time,
    ) -> None:
        """A trip's result, signed by the fleet."""
        result = TripResult(
            av_id=record.av_id,
            trip_id=record.trip_id,
            algorithm=record.algorithm,
            start_intersection=record.start,
            goal_intersection=record.goal,
            gamma_mbps=self._gamma_mbps,
            route_found=route_found,
            planned_duration_s=record.planned_duration_s,
            trip_duration_s=record.trip_duration_s,
            length_m=record.length_m,
            covered_fraction=record.covered_fraction,
            success=route_found and record.success,
            segment_ids=list(record.segment_ids),
            reroutes=record.reroutes,
            first_route_covered_fraction=record.first_route_covered_fraction,
            tracked=tracked,
            origin_wait_s=origin_wait_s,
            reroute_reasons=list(record.reroute_reasons),
        )
        result.header.stamp = stamp
        self._security.publish(self.results, result, refresh=False)
