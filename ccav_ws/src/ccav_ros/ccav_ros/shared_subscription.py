"""Subscriptions that the nodes of one process share: one take and one deserialization per
message, then every node's callback.

Nodes composed in one process (the cell controllers: one per BS, 21 on Manhattan) subscribe to
the same topics (/ccav/av_states, about 500 messages/s while the fleet drives; the cell map; the
channel allocation). With a subscription each, the executor takes, deserializes and dispatches
every message once per node. A shared subscription exists once per (context, type, topic, QoS):
the first node asking for it owns it, and each message is deserialized once and handed to the
callback of every node that asked, in the order they asked; they get the same object, so they
must treat it as read-only. Each executor wake-up takes the messages already waiting (a burst:
the fleet publishes its 50 AVs' states at once), since the executor rebuilds its wait set over
every entity of the process's nodes per wake-up (21 controllers: 126 parameter services, 42
timers), which costs more than the messages. The nodes sharing a subscription are made and
destroyed together, as ``ccav_ros.runtime.run_nodes`` makes them all before it spins and
destroys them at its exit: the subscription is the owner's, and a node that joined after it had
taken a transient-local topic's last message would not get that message. Bytes that are no
message of the type (a rogue writer's) are counted as ``rejected_malformed_<type>`` on each
node's diagnostics and logged; the nodes keep serving. Once the process is asked to stop, the
remaining callbacks of a message and the rest of a burst are skipped, so that the stop is not
delayed by up to 21 nodes' work.
"""

from __future__ import annotations

from collections.abc import Callable

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.serialization import deserialize_message
from rclpy.subscription import Subscription

from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.runtime import stopping

DRAIN_MAX = 1_000  # messages taken per executor wake-up beyond the first (others then run)
Receiver = tuple[Callable[[object], None], DiagnosticCounters]
# per shared subscription: its owner, the subscription and its nodes' callbacks
_shared: dict[tuple, tuple[Node, Subscription, list[Receiver]]] = {}


def create_shared_subscription(
    node: Node,
    message_type: type,
    topic: str,
    callback: Callable[[object], None],
    qos: QoSProfile,
    diagnostics: DiagnosticCounters,
) -> None:
    """``node.create_subscription(message_type, topic, callback, qos)``, shared with the other
    nodes of this process that ask for the same (see the module docstring)."""
    key = (
        id(node.context),
        message_type,
        node.resolve_topic_name(topic),
        (qos.history, qos.depth, qos.reliability, qos.durability),
    )
    shared = _shared.get(key)
    if shared is not None:
        owner, subscription, receivers = shared
        if owner.context is node.context and subscription in owner.subscriptions:
            receivers.append((callback, diagnostics))
            return
        # its owner was destroyed (and with it the nodes sharing it): a new one
    receivers = [(callback, diagnostics)]

    def deliver(raw: bytes) -> None:
        try:
            message = deserialize_message(raw, message_type)
        except RuntimeError as error:  # rclpy's RMWError: not a message of this type
            for _, counters in receivers:
                counters.reject(
                    error,
                    f"a {message_type.__name__} on {topic}",
                    f"malformed_{message_type.__name__}",
                )
            return
        for receive, _ in receivers:
            if stopping():  # a stop request is not delayed by the other nodes' callbacks
                return
            receive(message)

    def on_raw(raw: bytes) -> None:
        """The executor's message, then the others already waiting (at most DRAIN_MAX): one
        executor wake-up, and wait-set rebuild over all the process's nodes, per burst."""
        deliver(raw)
        for _ in range(DRAIN_MAX):
            if stopping():
                return
            with subscription.handle:
                taken = subscription.handle.take_message(message_type, True)
            if taken is None:
                return
            deliver(taken[0])

    subscription = node.create_subscription(message_type, topic, on_raw, qos, raw=True)
    _shared[key] = (node, subscription, receivers)
