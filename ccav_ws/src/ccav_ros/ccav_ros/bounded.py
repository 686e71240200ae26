"""Subscriptions that refuse a message above its type's size bound before decoding it.

rclpy decodes a message before the callback sees it, so a 50 MB string or a 24 MB forged map
would be decoded (and kept) in full first. These subscriptions take the serialized bytes
(``raw=True``), refuse and count the ones above ``max_bytes`` (``rejected_oversized_<Kind>``)
and the ones that do not decode as the type (``rejected_malformed_<Kind>``), and hand the
callback the decoded rest. The bounds are ccav_core.trust.envelope.MessageSizeBounds.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message

from ccav_ros.diagnostics import DiagnosticCounters

LOG_THROTTLE_S = 5.0


def refuse(
    counters: Iterable[DiagnosticCounters], kind: str, reason: str, topic: str, detail: str = ""
) -> None:
    """Count a refused message as rejected_<reason>_<kind> on each of ``counters`` (the nodes
    sharing a subscription) and log it once, by the first one's node (throttled)."""
    counters = list(counters)
    for diagnostics in counters:
        diagnostics.increment(f"rejected_{reason}_{kind}")
    counters[0].node.get_logger().warn(
        f"ignoring a {reason} {kind} on {topic}"
        + (f": {detail}" if detail else "")
        + (f" (counted by the {len(counters)} nodes sharing it)" if len(counters) > 1 else ""),
        throttle_duration_sec=LOG_THROTTLE_S,
    )


def decode(
    raw: bytes, message_type: type, topic: str, counters: Iterable[DiagnosticCounters]
) -> object | None:
    """The message ``raw`` serializes, or None (counted as malformed) when it is none."""
    try:
        return deserialize_message(raw, message_type)
    except RuntimeError as error:  # rclpy's RMWError: not a message of this type
        refuse(counters, message_type.__name__, "malformed", topic, str(error).splitlines()[0])
        return None


def oversized(
    raw: bytes, max_bytes: int, kind: str, topic: str, counters: Iterable[DiagnosticCounters]
) -> bool:
    """Whether ``raw`` exceeds ``max_bytes`` (then counted and logged)."""
    if len(raw) <= max_bytes:
        return False
    refuse(counters, kind, "oversized", topic, f"{len(raw):,} bytes, at most {max_bytes:,}")
    return True


def create_bounded_subscription(
    node: Node,
    message_type: type,
    topic: str,
    callback: Callable[[object], None],
    qos: QoSProfile,
    max_bytes: int | Callable[[], int],
    diagnostics: DiagnosticCounters,
    create: Callable | None = None,
    **options,
):
    """``node.create_subscription(message_type, topic, callback, qos, **options)`` that refuses
    messages above ``max_bytes`` or malformed before the callback (see the module docstring).
    ``max_bytes``: a number, or a function giving it (a bound that a parameter changes at run
    time). ``create``: the factory to use instead of ``node.create_subscription``, e.g.
    ccav_ros.qos.tunable_subscription bound to the node."""
    kind = message_type.__name__
    counters = (diagnostics,)
    bound = max_bytes if callable(max_bytes) else lambda: max_bytes

    def on_raw(raw: bytes) -> None:
        if oversized(raw, bound(), kind, topic, counters):
            return
        message = decode(raw, message_type, topic, counters)
        if message is not None:
            callback(message)

    factory = create or node.create_subscription
    return factory(message_type, topic, on_raw, qos, raw=True, **options)
