"""Subscriptions that the nodes of one process share: one take and one deserialization per
message, then every node's callback.

Nodes composed in one process (the cell controllers: one per BS, 21 on Manhattan) subscribe to
the same topics (/ccav/av_states, about 500 messages/s while the fleet drives; the cell map; the
channel allocation). With a subscription each, the executor takes, deserializes and dispatches
every message once per node (and Fast DDS reassembles it once per reader). A shared
subscription (one DDS reader) exists once per (context, type, topic, QoS):
the first node asking for it owns it, and each message is deserialized once and handed to the
callback of every node that asked, in the order they asked; they get the same object, so they
must treat it as read-only. Each executor wake-up takes the messages already waiting (a burst:
the fleet publishes its 50 AVs' states at once), since the executor rebuilds its wait set over
every entity of the process's nodes per wake-up (21 controllers: 126 parameter services, 42
timers), which costs more than the messages. It is a bounded subscription (ccav_ros.bounded:
one above the type's size bound is dropped by rmw uncopied, a 24 MB forged map costs the process
the DDS reassembly and one copy, scripts/bench_forged_map.py). The nodes sharing a subscription are made and
destroyed together, as ``ccav_ros.runtime.run_nodes`` makes them all before it spins and
destroys them at its exit: the subscription is the owner's, and a node that joined after it had
taken a transient-local topic's last message would not get that message. Bytes refused before
decoding (above the type's size bound, unsigned or forged: ccav_ros.security.Security.screen, done
once) and bytes that are no message of the type are counted as ``rejected_<reason>_<type>`` on
each node's diagnostics and logged; the nodes keep serving. A forged map thus costs the process
one signature check, not one decoding per node. Once the process is asked to stop, the
remaining callbacks of a message and the rest of a burst are skipped, so that the stop is not
delayed by up to 21 nodes' work.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.subscription import Subscription

from ccav_ros.bounded import decode, refuse, subscribe_bytes
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.runtime import stopping

if TYPE_CHECKING:
    from ccav_ros.security import Security

# a node's callback, its counters and its own admission (ccav_ros.security.Security.admitter)
Receiver = tuple[Callable[[object], None], DiagnosticCounters, Callable[[bytes, str], bool]]
# per shared subscription: its owner, the subscription and its nodes' callbacks
_shared: dict[tuple, tuple[Node, Subscription, list[Receiver]]] = {}


def create_shared_subscription(
    node: Node,
    message_type: type,
    topic: str,
    callback: Callable[[object], None],
    qos: QoSProfile,
    security: Security,
) -> None:
    """``security.subscribe(message_type, topic, callback, qos)``, shared with the other nodes
    of this process that ask for the same (see the module docstring): the bytes are screened
    (size bound, signature) by the owner's ``security``, admitted (their freshness) by each
    node's own, and decoded once."""
    key = (
        id(node.context),
        message_type,
        node.resolve_topic_name(topic),
        (qos.history, qos.depth, qos.reliability, qos.durability),
    )
    receiver = (callback, security.diagnostics, security.admitter(message_type))
    shared = _shared.get(key)
    if shared is not None:
        owner, subscription, receivers = shared
        if owner.context is node.context and subscription in owner.subscriptions:
            receivers.append(receiver)
            return
        # its owner was destroyed (and with it the nodes sharing it): a new one
    receivers = [receiver]
    kind = message_type.__name__

    def deliver(raw: bytes) -> None:
        name = subscription.topic_name
        counters = [counters for _, counters, _ in receivers]
        reason = security.screen(raw, message_type, name)
        if reason:
            refuse(counters, kind, reason, name)
            return
        admitted = [receive for receive, _, admit in receivers if admit(raw, name)]
        message = decode(raw, message_type, name, counters) if admitted else None
        if message is None:
            return
        for receive in admitted:
            if stopping():  # a stop request is not delayed by the other nodes' callbacks
                return
            receive(message)

    subscription = subscribe_bytes(
        node,
        message_type,
        topic,
        deliver,
        qos,
        lambda: security.size_bounds.max_bytes(kind),
        lambda: [counters for _, counters, _ in receivers],
    )
    _shared[key] = (node, subscription, receivers)
