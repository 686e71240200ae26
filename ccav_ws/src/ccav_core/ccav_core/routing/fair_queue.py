"""Requests queued per client and served in turn (the router's fair queueing of calls).

A service answered first come, first served lets one caller with many calls in flight put
every other caller's call behind all of its own. Here each client has its own queue and the
clients take turns, one call each (round robin): a call waits for at most one call of each
other client per call its own client queued before it, whatever the others have in flight.
Bounded: at most ``max_per_client`` calls queued per client and ``max_clients`` clients with
calls queued; a call beyond either bound is refused by ``push`` (the caller counts and drops it).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Hashable
from typing import Generic, TypeVar

from ccav_core.errors import CcavError

Item = TypeVar("Item")


class FairQueueError(CcavError):
    """Queue bounds that cannot be used."""


class FairQueue(Generic[Item]):
    """Items queued per client, popped one client at a time in turn (oldest item first)."""

    def __init__(self, max_per_client: int, max_clients: int = 1024) -> None:
        for name, value in (("max_per_client", max_per_client), ("max_clients", max_clients)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise FairQueueError(f"{name}: must be an integer >= 1, got {value!r}")
        self.max_per_client, self.max_clients = max_per_client, max_clients
        self._queues: dict[Hashable, deque[Item]] = {}
        self._turns: deque[Hashable] = deque()  # the clients with items, next in turn first
        self._count = 0

    def __len__(self) -> int:
        return self._count

    def queued(self, client: Hashable) -> int:
        """Items of ``client`` waiting."""
        queue = self._queues.get(client)
        return len(queue) if queue is not None else 0

    def push(self, client: Hashable, item: Item) -> bool:
        """Queue ``item`` for ``client``; False (nothing queued) beyond a bound."""
        queue = self._queues.get(client)
        if queue is None:
            if len(self._queues) >= self.max_clients:
                return False
            queue = self._queues[client] = deque()
            self._turns.append(client)
        elif len(queue) >= self.max_per_client:
            return False
        queue.append(item)
        self._count += 1
        return True

    def pop(self) -> tuple[Hashable, Item] | None:
        """The next client in turn and its oldest item (None: nothing queued)."""
        if not self._turns:
            return None
        client = self._turns.popleft()
        queue = self._queues[client]
        item = queue.popleft()
        self._count -= 1
        if queue:
            self._turns.append(client)
        else:
            del self._queues[client]
        return client, item
