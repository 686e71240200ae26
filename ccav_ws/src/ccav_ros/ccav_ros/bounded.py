"""Subscriptions that refuse a message above its type's size bound before it is copied out of rmw.

rclpy decodes a message before the callback sees it, and even its raw take copies the whole
message twice (rmw into its serialized message, rclpy into bytes), so a 50 MB string or a 24 MB
forged map would be copied (and, decoded, kept) in full first. A bounded subscription is kept out
of the executor's wait set (raw_take.TakenGroup); a waitable of the node, in the callback group
asked for, takes its messages through rcl (raw_take.RawTaker) into a buffer that may not grow
beyond ``max_bytes``, so that rmw drops a larger message uncopied; that one is counted
(``rejected_oversized_<Kind>``) and logged, and the node keeps serving. Each executor wake-up
takes the messages already waiting (at most 1 + DRAIN_MAX), one wait-set rebuild over the
process's nodes per burst. ``subscribe_bytes`` hands the callback the bytes within the bound
(Security.subscribe checks their signature, the shared subscription serves several nodes);
``create_bounded_subscription`` decodes them first (a message that does not decode as the type:
``rejected_malformed_<Kind>``). The bounds are ccav_core.trust.envelope.MessageSizeBounds.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence

from rclpy.callback_groups import CallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message
from rclpy.subscription import Subscription

from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.raw_take import RawTaker, TakenGroup, TakenReady
from ccav_ros.runtime import stopping

LOG_THROTTLE_S = 5.0
DRAIN_MAX = 1_000  # messages taken per executor wake-up beyond the first (others then run)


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


class BoundedTaker:
    """The serialized messages ready on ``subscription`` (kept out of the wait set) within
    ``max_bytes()``; a larger one is dropped by rmw uncopied and counted on ``counters()``."""

    def __init__(
        self,
        subscription: Subscription,
        message_type: type,
        max_bytes: Callable[[], int],
        counters: Callable[[], Sequence[DiagnosticCounters]],
    ) -> None:
        self._taker = RawTaker(subscription, max_bytes)
        self._kind, self._max_bytes, self._counters = message_type.__name__, max_bytes, counters

    @property
    def subscription(self) -> Subscription:
        return self._taker.subscription

    def take(self, limit: int) -> Iterator[bytes]:
        """Up to ``limit`` ready messages' CDR (the oversized ones among them counted)."""
        for raw, size in self._taker.take_bounded(limit):
            if raw is None:
                refuse(
                    self._counters(),
                    self._kind,
                    "oversized",
                    self.subscription.topic_name,
                    f"{size:,} bytes, at most {self._max_bytes():,}",
                )
            else:
                yield raw

    def close(self) -> None:
        """Free the take buffer (once; else when the taker is collected)."""
        self._taker.close()


def subscribe_bytes(
    node: Node,
    message_type: type,
    topic: str,
    on_bytes: Callable[[bytes], None],
    qos: QoSProfile,
    max_bytes: int | Callable[[], int],
    counters: Callable[[], Sequence[DiagnosticCounters]],
    create: Callable | None = None,
    callback_group: CallbackGroup | None = None,
    **options,
) -> Subscription:
    """A subscription of ``topic`` whose messages within ``max_bytes`` (a number, or a function
    giving it: a bound that a parameter changes at run time) are handed to ``on_bytes`` as CDR,
    in ``callback_group`` (the node's default one unless given; not a reentrant one: its
    messages are taken into one buffer); the larger ones are counted on ``counters()`` (see the
    module docstring). ``create``: the factory to use instead of ``node.create_subscription``,
    e.g. ccav_ros.qos.tunable_subscription bound to the node; ``options``: its own (QoS event
    callbacks)."""
    group = callback_group or node.default_callback_group
    if isinstance(group, ReentrantCallbackGroup):
        raise ValueError(f"{topic}: a bounded subscription's group may not be reentrant")
    bound = max_bytes if callable(max_bytes) else lambda: max_bytes
    factory = create or node.create_subscription
    subscription = factory(
        message_type,
        topic,
        lambda _raw: None,
        qos,
        raw=True,
        callback_group=TakenGroup(),
        **options,
    )
    taker = BoundedTaker(subscription, message_type, bound, counters)

    def drain() -> None:
        for raw in taker.take(1 + DRAIN_MAX):
            on_bytes(raw)
            if stopping():  # a stop request is not delayed by the rest of a burst
                return

    node.add_waitable(TakenReady(subscription, drain, group))
    return subscription


def create_bounded_subscription(
    node: Node,
    message_type: type,
    topic: str,
    callback: Callable[[object], None],
    qos: QoSProfile,
    max_bytes: int | Callable[[], int],
    diagnostics: DiagnosticCounters,
    **options,
) -> Subscription:
    """``subscribe_bytes`` whose callback gets the decoded messages (malformed ones counted);
    ``options``: subscribe_bytes's (``create``, ``callback_group``, QoS event callbacks)."""
    counters = (diagnostics,)
    subscription = None

    def on_bytes(raw: bytes) -> None:
        message = decode(raw, message_type, subscription.topic_name, counters)
        if message is not None:
            callback(message)

    subscription = subscribe_bytes(
        node, message_type, topic, on_bytes, qos, max_bytes, lambda: counters, **options
    )
    return subscription
