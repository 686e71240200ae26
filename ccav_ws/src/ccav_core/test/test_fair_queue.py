"""The router's fair queueing of calls (ccav_core.routing.fair_queue): clients take turns, each
client's calls keep their order, the bounds hold."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ccav_core.routing.fair_queue import FairQueue, FairQueueError

pushes = st.lists(st.integers(min_value=0, max_value=5), max_size=200)


@settings(max_examples=60, deadline=None)
@given(pushes)
def test_each_clients_calls_keep_their_order_and_wait_for_one_call_of_each_other_client(
    clients: list[int],
) -> None:
    queue: FairQueue[int] = FairQueue(max_per_client=1_000)
    for index, client in enumerate(clients):
        assert queue.push(client, index)
    order = [queue.pop() for _ in range(len(clients))]
    assert queue.pop() is None and len(queue) == 0
    assert sorted(index for _, index in order) == list(range(len(clients)))  # nothing lost
    waiting = {c: clients.count(c) for c in set(clients)}
    for client in waiting:
        mine = [i for i, (c, index) in enumerate(order) if c == client]
        assert [order[i][1] for i in mine] == sorted(order[i][1] for i in mine)  # FIFO
        for k, position in enumerate(mine):
            # before its (k+1)-th call, at most k+1 calls of each other client
            assert position <= (k + 1) * len(waiting) - 1


def test_one_call_is_served_next_round_behind_a_flood() -> None:
    queue: FairQueue[str] = FairQueue(max_per_client=1_000)
    for n in range(500):
        queue.push("flooder", f"flood {n}")
    queue.push("fleet", "mine")
    assert [queue.pop(), queue.pop()] == [("flooder", "flood 0"), ("fleet", "mine")]
    assert len(queue) == 499 and queue.queued("flooder") == 499 and queue.queued("fleet") == 0


def test_the_bounds_refuse_what_is_beyond_them() -> None:
    queue: FairQueue[int] = FairQueue(max_per_client=2, max_clients=2)
    assert queue.push("a", 1) and queue.push("a", 2)
    assert not queue.push("a", 3)  # a's queue is full
    assert queue.push("b", 1)
    assert not queue.push("c", 1)  # two clients already queued
    assert queue.pop() == ("a", 1) and queue.pop() == ("b", 1)  # b's queue emptied: b is gone
    assert queue.push("c", 1) and len(queue) == 2


@pytest.mark.parametrize("bad", [0, -1, 1.5, True, None])
def test_unusable_bounds_are_refused(bad) -> None:
    with pytest.raises(FairQueueError, match="max_per_client"):
        FairQueue(max_per_client=bad)
    with pytest.raises(FairQueueError, match="max_clients"):
        FairQueue(max_per_client=1, max_clients=bad)
