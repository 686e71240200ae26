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
timers), which costs more than the messages. Its messages are taken through rcl
(ccav_ros.raw_take) into a buffer that may not grow beyond the type's size bound, so that one
above it is dropped by rmw uncopied (neither rmw's copy into the buffer nor rclpy's into bytes:
a 24 MB forged map costs the process the DDS reassembly and one copy, scripts/bench_forged_map.py);
the subscription itself stays out of the executor's wait set (raw_take.TakenGroup) and a waitable
of the owner takes its messages. The nodes sharing a subscription are made and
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
from rclpy.waitable import NumberOfEntities, Waitable

from ccav_ros.bounded import decode, refuse
from ccav_ros.diagnostics import DiagnosticCounters
from ccav_ros.raw_take import RawTaker, TakenGroup
from ccav_ros.runtime import stopping

if TYPE_CHECKING:
    from ccav_ros.security import Security

DRAIN_MAX = 1_000  # messages taken per executor wake-up beyond the first (others then run)
# a node's callback, its counters and its own admission (ccav_ros.security.Security.admitter)
Receiver = tuple[Callable[[object], None], DiagnosticCounters, Callable[[bytes, str], bool]]
# per shared subscription: its owner, the subscription and its nodes' callbacks
_shared: dict[tuple, tuple[Node, Subscription, list[Receiver]]] = {}


class _Ready(Waitable):
    """Waits on one subscription kept out of the executor's wait set and, when it has data,
    runs ``drain`` (which takes the messages)."""

    def __init__(self, subscription: Subscription, drain: Callable[[], None], group) -> None:
        super().__init__(group)
        self._handle = subscription.handle
        self._drain = drain
        self._entered = False  # a destroyed subscription cannot be entered, nor waited on
        self._index = -1
        self._ready = False

    def __enter__(self) -> None:
        self._handle.__enter__()
        self._entered = True

    def __exit__(self, *exception) -> None:
        self._entered = False
        self._handle.__exit__(*exception)

    def add_to_wait_set(self, wait_set) -> None:
        self._index = wait_set.add_subscription(self._handle) if self._entered else -1

    def is_ready(self, wait_set) -> bool:
        self._ready = self._index >= 0 and wait_set.is_ready("subscription", self._index)
        return self._ready

    def take_data(self) -> bool:
        ready, self._ready = self._ready, False
        return ready

    async def execute(self, taken_data: bool) -> None:
        if taken_data:
            self._drain()

    def get_num_entities(self) -> NumberOfEntities:
        return NumberOfEntities(num_subs=1)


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

    def drain() -> None:
        """The messages waiting (at most 1 + DRAIN_MAX): one executor wake-up, and wait-set
        rebuild over all the process's nodes, per burst; one above the bound is counted."""
        for raw, size in taker.take_bounded(1 + DRAIN_MAX):
            if raw is None:
                refuse(
                    [counters for _, counters, _ in receivers],
                    kind,
                    "oversized",
                    subscription.topic_name,
                    f"{size:,} bytes, at most {security.size_bounds.max_bytes(kind):,}",
                )
            else:
                deliver(raw)
            if stopping():
                return

    subscription = node.create_subscription(
        message_type, topic, lambda _raw: None, qos, raw=True, callback_group=TakenGroup()
    )
    taker = RawTaker(subscription, lambda: security.size_bounds.max_bytes(kind))
    node.add_waitable(_Ready(subscription, drain, node.default_callback_group))
    _shared[key] = (node, subscription, receivers)
