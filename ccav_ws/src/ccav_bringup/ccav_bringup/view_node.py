"""The live web view's ROS shell: subscribes to what the page draws and serves it (view_server).

Nothing the view subscribes wakes the executor: every subscription is in a TakenGroup and its
messages are taken through rcl (``raw_take``) by one timer every ``publish_period_s`` into a
buffer bounded by the type's size bound (a larger one is dropped uncopied, counted), then checked
on their bytes (with security on, the owner's signature: ``Security.acceptor``) before any
decoding, and handed to ``view_scene.ViewState`` (the
functional core). AV states, hundreds a second, and cell maps (~10^4 Python objects of a
Manhattan map if rclpy built them) are read straight from their CDR
(``view_scene.av_sample_from_cdr``, ``cell_map_from_cdr``; a malformed one is counted as
rejected_malformed_av_state / _cell_map and logged); of /diagnostics only the rate map's status
is decoded, and drawn only when the rate map signed it. The same timer renders the changed
layers and hands them to the server's thread, only while a viewer is connected (no viewer: no
rendering; when the last one leaves, the served layers are dropped, so the next viewer's first
layers are fresh). The streams (AV states, action feedback, /diagnostics) are subscribed best
effort, so a busy view never holds a publisher back; the maps (cell map, cell control, action
status) reliable and transient local, so a late start still gets them. The server's counters
are on /diagnostics (DIAGNOSTIC_KEYS).
"""

from __future__ import annotations

import sys
from collections.abc import Callable

from action_msgs.msg import GoalStatusArray
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from ccav_bringup.view_scene import (
    AV_STATES_TOPIC,
    DIAGNOSTICS_TOPIC,
    FEEDBACK_TOPIC,
    RATEMAP_NODE_SUFFIX,
    STATUS_TOPIC,
    MalformedAvState,
    MalformedCellMap,
    ViewState,
    av_sample_from_cdr,
    cell_map_from_cdr,
)
from ccav_bringup.view_server import ViewServer
from ccav_core.trust.envelope import MessageSizeBounds
from ccav_core.trust.identities import RATEMAP_ROLE
from ccav_msgs.action import TrackRoute
from ccav_msgs.msg import AvState, CellControl, GammaCellMap
from ccav_ros.bounded import BoundedTaker, decode
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.parameters import declare
from ccav_ros.qos import MAP_QOS
from ccav_ros.raw_take import TakenGroup
from ccav_ros.runtime import run_nodes
from ccav_ros.scenario_param import declare_gamma, declare_scenario
from ccav_ros.security import Security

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
RATEMAP_NAME_BYTES = RATEMAP_NODE_SUFFIX.encode()  # in the bytes of each array that has its status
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
        self.server = ViewServer(host, port, max_viewers, info={"mode": "live"}).start()
        # drained by the publish timer (what arrived since the last period, at most a QoS depth)
        self._drains: list[tuple[BoundedTaker, int, Callable[[bytes, float], None]]] = []
        self._taken = TakenGroup()
        self._drain(AvState, AV_STATES_TOPIC, AV_STATES_QOS, self._take_av_state)
        self._drain(GammaCellMap, self.state.gamma_topic, MAP_QOS, self._take_cell_map)
        for bs_id in range(len(scenario.bs_xy_m)):
            topic = f"/ccav/bs_{bs_id}/cell_control"
            self._drain(CellControl, topic, MAP_QOS, self._decoding(CellControl, topic), bs_id)
        self._ratemap_status_genuine = self._security.status_checker(RATEMAP_ROLE)
        self._drain(DiagnosticArray, DIAGNOSTICS_TOPIC, STREAM_BEST_EFFORT, self._take_diagnostics)
        feedback_type = TrackRoute.Impl.FeedbackMessage
        self._drain(
            feedback_type,
            FEEDBACK_TOPIC,
            STREAM_BEST_EFFORT,
            self._decoding(feedback_type, FEEDBACK_TOPIC),
        )
        self._drain(
            GoalStatusArray,
            STATUS_TOPIC,
            ACTION_STATUS_QOS,
            self._decoding(GoalStatusArray, STATUS_TOPIC),
        )
        self._had_viewers = False
        self.create_timer(period_s, self._publish)
        self.get_logger().info(f"web view on {self.server.url}")

    def _drain(
        self,
        message_type: type,
        topic: str,
        qos: QoSProfile,
        take: Callable[[bytes, float], None],
        bs_id: int = -1,
    ) -> None:
        """Subscribe ``topic`` out of the wait set; the publish timer hands ``take`` each
        message's CDR that passes its size bound (and, for a signed kind, its owner's signature;
        ``bs_id``: a CellControl topic's BS)."""
        subscription = self.create_subscription(
            message_type,
            topic,
            lambda _data: None,
            qos,
            callback_group=self._taken,
            raw=True,
            # no QoS event handlers: rclpy re-adds each to the wait set at every wake
            event_callbacks=SubscriptionEventCallbacks(use_default_callbacks=False),
        )
        accepts = self._security.acceptor(message_type, bs_id)

        def take_accepted(data: bytes, now_s: float) -> None:
            if accepts(data, topic):
                take(data, now_s)

        taker = BoundedTaker(
            subscription,
            message_type,
            lambda: self._security.size_bounds.max_bytes(message_type.__name__),
            lambda: (self._diagnostics,),
        )
        self._drains.append((taker, max(1, qos.depth), take_accepted))

    def _decoding(self, message_type: type, topic: str) -> Callable[[bytes, float], None]:
        """A take that decodes the message (counted as malformed when it is none) for the state."""

        def take(data: bytes, now_s: float) -> None:
            message = decode(data, message_type, topic, (self._diagnostics,))
            if message is not None:
                self.state.apply(topic, message, now_s)

        return take

    def _take_av_state(self, data: bytes, now_s: float) -> None:
        try:
            sample = av_sample_from_cdr(data)
        except MalformedAvState as error:
            self._diagnostics.reject(error, "an AvState", "malformed_av_state")
            return
        self.state.apply(AV_STATES_TOPIC, sample, now_s)

    def _take_cell_map(self, data: bytes, now_s: float) -> None:
        """A cell map read straight from its CDR (about 340 kB on Manhattan)."""
        try:
            sample = cell_map_from_cdr(data)
        except MalformedCellMap as error:
            self._diagnostics.reject(error, "a cell map", "malformed_cell_map")
            return
        self.state.apply(self.state.gamma_topic, sample, now_s)

    def _take_diagnostics(self, data: bytes, now_s: float) -> None:
        """The rate map's status, when the rate map signed it; the other nodes' arrays (most of
        the topic) are not decoded."""
        if RATEMAP_NAME_BYTES not in data:
            return
        message = decode(data, DiagnosticArray, DIAGNOSTICS_TOPIC, (self._diagnostics,))
        if message is None:
            return
        message.status = [
            status
            for status in message.status
            if status.name.endswith(RATEMAP_NODE_SUFFIX)
            and self._ratemap_status_genuine(DIAGNOSTICS_TOPIC, status)
        ]
        if message.status:
            self.state.apply(DIAGNOSTICS_TOPIC, message, now_s)

    def _publish(self) -> None:
        viewers = self.server.viewers
        now_s = (self.get_clock().now().nanoseconds - self._started_ns) / 1e9
        for taker, limit, take in self._drains:
            for data in taker.take(limit):
                take(data, now_s)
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
        for taker, _limit, _take in self._drains:
            taker.close()


def main() -> None:
    sys.exit(run_nodes([ViewNode]))
