"""Subscriptions whose messages the nodes of one process deserialize once.

Nodes composed in one process (the cell controllers: one per BS, 21 on Manhattan) subscribe to
the same topics (/ccav/av_states, the cell map, the channel allocation); rclpy deserializes each
subscription's copy of a message into new Python objects, once per node. A shared subscription
takes the serialized message (``raw=True``) and deserializes it only when its bytes differ from
the last message of that type this process deserialized, so the nodes' callbacks get the same
message object: they must treat it as read-only. Equal bytes are equal messages, so what a node
does with it is unchanged. Bytes that do not deserialize (a rogue writer's) are counted as
``rejected_malformed_<type>`` on the node's diagnostics and logged; the node keeps serving.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message
from rclpy.subscription import Subscription

from ccav_ros.diagnostics import DiagnosticCounters

_lock = threading.Lock()
_last: dict[type, tuple[bytes, object]] = {}  # per message type: the last bytes and message


def deserialized(message_type: type, raw: bytes):
    """``deserialize_message(raw, message_type)``, the previous call's object when ``raw``
    repeats the last bytes of that type (raises what deserialize_message raises)."""
    with _lock:
        last = _last.get(message_type)
    if last is not None and last[0] == raw:
        return last[1]
    message = deserialize_message(raw, message_type)
    with _lock:
        _last[message_type] = (raw, message)
    return message


def create_shared_subscription(
    node: Node,
    message_type: type,
    topic: str,
    callback: Callable[[object], None],
    qos: QoSProfile,
    diagnostics: DiagnosticCounters,
) -> Subscription:
    """``node.create_subscription(message_type, topic, callback, qos)`` whose messages are
    deserialized once per process (see the module docstring)."""

    def on_raw(raw: bytes) -> None:
        try:
            message = deserialized(message_type, raw)
        except RuntimeError as error:  # rclpy's RMWError: not a message of this type
            diagnostics.reject(
                error, f"a {message_type.__name__} on {topic}", f"malformed_{message_type.__name__}"
            )
            return
        callback(message)

    return node.create_subscription(message_type, topic, on_raw, qos, raw=True)
