"""The live web view's ROS shell: subscribes to what the page draws and serves it (view_server).

Every subscription hands its message to ``view_scene.ViewState`` (the functional core); a timer
renders the changed layers and hands them to the server's thread, only while a viewer is
connected (no viewer: no rendering; when the last one leaves, the served layers are dropped, so
the next viewer's first layers are fresh). AV states, hundreds a second, never wake the
executor: the timer takes those that arrived since the last period through rcl (``raw_take``)
and reads
them straight from their CDR (``view_scene.av_sample_from_cdr``; a malformed one is counted as
rejected_malformed_av_state and logged); cell maps too (``cell_map_from_cdr``: rclpy would
build ~10^4 Python objects of a Manhattan map; rejected_malformed_cell_map). The streams (AV
states, action feedback, /diagnostics) are subscribed best effort, so a busy view never holds
a publisher back; the maps (cell map, cell control, action status) reliable and transient
local, so a late start still gets them. The server's counters are on /diagnostics
(DIAGNOSTIC_KEYS).
"""

from __future__ import annotations

import functools
import sys

from action_msgs.msg import GoalStatusArray
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ccav_bringup.raw_take import RawTaker, TakenGroup
from ccav_bringup.view_scene import (
    AV_STATES_TOPIC,
    DIAGNOSTICS_TOPIC,
    FEEDBACK_TOPIC,
    STATUS_TOPIC,
    MalformedAvState,
    MalformedCellMap,
    ViewState,
    av_sample_from_cdr,
    cell_map_from_cdr,
)
from ccav_bringup.view_server import ViewServer
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_msgs.action import TrackRoute
from ccav_msgs.msg import AvState, CellControl, GammaCellMap
from ccav_ros.auth import Security
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.parameters import declare
from ccav_ros.qos import MAP_QOS
from ccav_ros.runtime import run_nodes
from ccav_ros.scenario_param import declare_gamma, declare_scenario

AV_STATES_QOS = QoSProfile(  # one publish period of a fleet's states (older ones: overwritten)
    history=HistoryPolicy.KEEP_LAST,
    depth=2000,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=DurabilityPolicy.VOLATILE,
)
STREAM_BEST_EFFORT = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=100,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=DurabilityPolicy.VOLATILE,
)
DIAGNOSTIC_KEYS = {  # /diagnostics key -> the server's counter
    "viewer_frames_skipped": "dropped_frames",  # a slow viewer's skipped versions (by design)
    "rejected_viewer_message": "malformed_messages",
    "refused_viewers": "refused_viewers",
    "viewer_bytes_sent": "bytes_sent",
}
ACTION_STATUS_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)


class ViewNode(Node):
    """Serves the live web view of the graph on loopback (parameters host, port)."""

    def __init__(self, **node_options) -> None:
        super().__init__("view", **node_options)
        scenario = declare_scenario(self)
        gamma_mbps = declare_gamma(self, scenario)
        host = declare(self, "host")
        port = declare(self, "port")
        max_viewers = declare(self, "max_viewers")
        period_s = declare(self, "publish_period_s")
        self.state = ViewState(scenario, gamma_mbps)
        self._started_ns = self.get_clock().now().nanoseconds  # the page's t = 0
        self._diagnostics = DiagnosticCounters(self)
        self._security = Security(  # the trust file only: forged maps are not drawn
            self, self._diagnostics, MessageSizeBounds.of(scenario.network, len(scenario.bs_xy_m))
        )
        self._accepts_cell_map = self._security.acceptor(GammaCellMap)
        self.server = ViewServer(host, port, max_viewers, info={"mode": "live"}).start()
        # no QoS event handlers: rclpy re-adds each to the wait set at every wake (with the 26
        # subscriptions' defaults, 80 % of this node's CPU under a fleet, profiled)
        subscribe = functools.partial(
            self.create_subscription,
            event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False),
        )
        self._av_states = RawTaker(  # drained by the publish timer, never one callback each
            subscribe(
                AvState,
                AV_STATES_TOPIC,
                lambda _data: None,
                AV_STATES_QOS,
                callback_group=TakenGroup(),
                raw=True,
            )
        )
        subscribe(GammaCellMap, self.state.gamma_topic, self._take_cell_map, MAP_QOS, raw=True)
        for bs_id in range(len(scenario.bs_xy_m)):
            topic = f"/ccav/bs_{bs_id}/cell_control"
            self._security.subscribe(
                CellControl,
                topic,
                self._taker(topic),
                MAP_QOS,
                bs_id=bs_id,
                event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False),
            )
        subscribe(
            DiagnosticArray, DIAGNOSTICS_TOPIC, self._taker(DIAGNOSTICS_TOPIC), STREAM_BEST_EFFORT
        )
        subscribe(
            TrackRoute.Impl.FeedbackMessage,
            FEEDBACK_TOPIC,
            self._taker(FEEDBACK_TOPIC),
            STREAM_BEST_EFFORT,
        )
        subscribe(GoalStatusArray, STATUS_TOPIC, self._taker(STATUS_TOPIC), ACTION_STATUS_QOS)
        self._had_viewers = False
        self.create_timer(period_s, self._publish)
        self.get_logger().info(f"web view on {self.server.url}")

    def _taker(self, topic: str):
        def take(message) -> None:
            now_ns = self.get_clock().now().nanoseconds
            self.state.apply(topic, message, (now_ns - self._started_ns) / 1e9)

        return take

    def _take_cell_map(self, data: bytes) -> None:
        """A cell map read straight from its CDR (about 340 kB on Manhattan), once its bytes
        pass the size bound and, with security on, its signature and freshness."""
        if not self._accepts_cell_map(data, self.state.gamma_topic):
            return
        try:
            sample = cell_map_from_cdr(data)
        except MalformedCellMap as error:
            self._diagnostics.reject(error, "a cell map", "malformed_cell_map")
            return
        self.state.apply(self.state.gamma_topic, sample)

    def _take_av_states(self) -> None:
        """Every AvState that arrived since the last period, read straight from its CDR."""
        now_s = (self.get_clock().now().nanoseconds - self._started_ns) / 1e9
        for data, *_info in self._av_states.take(AV_STATES_QOS.depth):
            try:
                sample = av_sample_from_cdr(data)
            except MalformedAvState as error:
                self._diagnostics.reject(error, "an AvState", "malformed_av_state")
                continue
            self.state.apply(AV_STATES_TOPIC, sample, now_s)

    def _publish(self) -> None:
        viewers = self.server.viewers
        self._take_av_states()
        counts = self.server.counts
        for key, server_key in DIAGNOSTIC_KEYS.items():
            self._diagnostics.counts[key] = counts[server_key]
        self._diagnostics.values["viewers"] = str(viewers)
        if viewers:
            self.server.publish(self.state.layers())
        elif self._had_viewers:  # the last one left: the next waits for fresh layers, rather
            self.server.publish({})  # than first getting those of this session's end
        self._had_viewers = bool(viewers)

    def close(self) -> None:
        self.server.stop()
        self._av_states.close()


def main() -> None:
    sys.exit(run_nodes([ViewNode]))
