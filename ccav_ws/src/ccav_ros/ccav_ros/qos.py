"""QoS profiles of the CCAV topics (one place, so publishers and subscribers agree).

Where users tune QoS (the report streams, the maps), entities are made with `tunable_publisher`
/ `tunable_subscription`: history, depth and reliability become read-only parameters that a
parameter file sets, e.g. `qos_overrides./ccav/rate_reports.subscription.depth: 50000` for the
rate map (rclpy's QoSOverridingOptions.with_default_policies).
"""

from __future__ import annotations

import copy

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions

# Map-like state (cell maps, ESM, cell control, allocation): a late joiner gets the latest.
MAP_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)
# Event streams (rate reports, AV states, trip results): reliable, no history for late joiners.
STREAM_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=100,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
# Rate reports (singles and batches): reliable with a deep history on both sides, so a burst is
# queued, not overwritten, while the rate map is busy: a report is lost only when more than
# REPORT_HISTORY_DEPTH messages wait unacknowledged (the rate map counts such losses from the
# DDS message-lost event). Publishers never block (keep-last), unlike keep-all.
REPORT_HISTORY_DEPTH = 10_000
REPORT_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=REPORT_HISTORY_DEPTH,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
# Services: a deep request queue, so a burst of route requests (a fleet, 8 clients) is queued,
# never dropped, while the router is busy (the default depth is 10).
SERVICE_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1000,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.VOLATILE,
)
# The batch service (/ccav/get_routes): its request reader is preallocated (the graph's Fast DDS
# profile: a request larger than the type's bound is refused before decoding), and such a reader
# keeps every payload it allocated, each of the type's largest size (1.4 MB), one per request
# queued at once; its depth bounds what a burst leaves in the router's memory (32 x 1.4 MB),
# while a fleet sends one batch at a time and the router takes every waiting call before each
# answer (ccav_ros.fair_service).
BATCH_SERVICE_QOS = copy.copy(SERVICE_QOS)
BATCH_SERVICE_QOS.depth = 32
# Actions (/ccav/track_route): their goal, result and cancel services queue a burst as
# SERVICE_QOS does (a fleet departing many AVs in one tick sends their goals at once; at rclpy's
# depth 10 the oldest were dropped while the router was busy), their feedback is a stream.
ACTION_SERVER_QOS = {
    "goal_service_qos_profile": SERVICE_QOS,
    "result_service_qos_profile": SERVICE_QOS,
    "cancel_service_qos_profile": SERVICE_QOS,
    "feedback_pub_qos_profile": STREAM_QOS,
}
ACTION_CLIENT_QOS = {
    "goal_service_qos_profile": SERVICE_QOS,
    "result_service_qos_profile": SERVICE_QOS,
    "cancel_service_qos_profile": SERVICE_QOS,
    "feedback_sub_qos_profile": STREAM_QOS,
}


def tunable_publisher(node: Node, message_type, topic: str, profile: QoSProfile, **options):
    """`node.create_publisher` with QoS overridable by parameters (see the module docstring)."""
    return node.create_publisher(
        message_type,
        topic,
        copy.copy(profile),  # rclpy writes overrides
        qos_overriding_options=OVERRIDABLE,
        **options,
    )  # into the profile given


def tunable_subscription(
    node: Node, message_type, topic: str, callback, profile: QoSProfile, **options
):
    """`node.create_subscription` with QoS overridable by parameters (see the module docstring)."""
    return node.create_subscription(
        message_type,
        topic,
        callback,
        copy.copy(profile),
        qos_overriding_options=OVERRIDABLE,
        **options,
    )


OVERRIDABLE = QoSOverridingOptions.with_default_policies()
