"""The capacity-aware search (ccav_core.capacity.search) against an independent oracle: the
explicit time-expanded graph (networkx) of small random graphs with whole-second edge times and
full windows, where earliest arrival is plain reachability over (node, second); with arrival
margins, one such graph per departure. The relaxation that prunes the search and proves
refusals is thereby checked exact too."""

import random

import networkx as nx
import numpy as np
import pytest
from scipy.sparse import csr_array
from scipy.sparse.csgraph import dijkstra

from ccav_core.capacity.arrival_margin import ArrivalMargin
from ccav_core.capacity.bookings import ALWAYS
from ccav_core.capacity.search import (
    SearchBudgetExceeded,
    allowed,
    earliest_feasible_walk,
    latest_departures,
)


def random_case(rng: random.Random):
    n = rng.randint(3, 7)
    edges = {}
    for _ in range(rng.randint(n, 3 * n)):
        u, v = rng.randrange(n), rng.randrange(n)
        if u != v:
            edges[(u, v)] = rng.randint(1, 5)
    tails, heads = zip(*sorted(edges)) if edges else ((), ())
    times = [edges[e] for e in sorted(edges)]
    occupancy = []
    for _ in times:
        parts = rng.choice([(), ((0, 0.0, 1.0),), ((0, 0.0, 0.5), (1, 0.5, 1.0)), ((1, 0.0, 1.0),)])
        occupancy.append(tuple(parts))
    full = {}
    for bs in (0, 1):
        windows, t = [], 0
        for _ in range(rng.randint(0, 3)):
            start = t + rng.randint(0, 4)
            end = start + rng.randint(1, 4)
            windows.append((start, end))
            t = end + 1
        if windows:
            full[bs] = (
                np.array([w[0] for w in windows], float),
                np.array([w[1] for w in windows], float),
            )
    return n, list(tails), list(heads), times, occupancy, full


def csr_of(n, tails, heads, times):
    order = np.lexsort((heads, tails))
    tails, heads, times = (np.asarray(a)[order] for a in (tails, heads, times))
    indptr = np.searchsorted(tails, np.arange(n + 1))
    return indptr, heads.astype(np.int64), times.astype(float), order


def oracle_arrival(n, tails, heads, times, occupancy, full, source, target, bound, wait_step):
    """Earliest second at which the target is reached in the time-expanded graph, or None."""
    graph = nx.DiGraph()
    for t in range(int(bound) + 1):
        if t + wait_step <= bound:
            graph.add_edge(("wait", t), ("wait", t + wait_step))
        for k, (u, v, d) in enumerate(zip(tails, heads, times)):
            if t + d > bound:
                continue
            if all(allowed(full.get(bs), t + a * d, t + b * d) for bs, a, b in occupancy[k]):
                graph.add_edge((u, t), (v, t + d))
                if u == source:
                    graph.add_edge(("wait", t), (v, t + d))
    if ("wait", 0) not in graph:
        return None
    reached = [t for (v, t) in nx.descendants(graph, ("wait", 0)) if v == target]
    return min(reached) if reached else None


@pytest.mark.parametrize("seed", range(150))
def test_the_search_arrives_when_the_time_expanded_oracle_does(seed):
    rng = random.Random(seed)
    n, tails, heads, times, occupancy, full = random_case(rng)
    if not tails:
        return
    source, target = rng.sample(range(n), 2)
    indptr, sorted_heads, sorted_times, order = csr_of(n, tails, heads, times)
    sorted_occupancy = [occupancy[k] for k in order]
    reverse = csr_array(
        (sorted_times, (sorted_heads, np.repeat(np.arange(n), np.diff(indptr)))), shape=(n, n)
    )
    h = dijkstra(reverse, indices=target)
    max_delay = rng.randint(0, 8)
    walk = earliest_feasible_walk(
        indptr,
        sorted_heads,
        sorted_times,
        sorted_occupancy.__getitem__,
        source,
        target,
        0.0,
        full,
        h,
        h[source] + max_delay,
        1.0,
        100_000,
    )
    bound = h[source] + max_delay if np.isfinite(h[source]) else -1
    expected = (
        None
        if bound < 0
        else oracle_arrival(n, tails, heads, times, occupancy, full, source, target, bound, 1)
    )
    if expected is None:
        assert walk is None
        return
    assert walk is not None and walk.arrive_s == pytest.approx(expected)
    # the walk itself: consecutive edges from the source, each allowed when driven
    t = walk.depart_s
    assert walk.nodes[0] == source and walk.nodes[-1] == target and walk.depart_s % 1 == 0
    for edge, (u, v) in zip(walk.edges, zip(walk.nodes, walk.nodes[1:])):
        assert (indptr[u] <= edge < indptr[u + 1]) and sorted_heads[edge] == v
        d = sorted_times[edge]
        assert all(
            allowed(full.get(bs), t + a * d, t + b * d) for bs, a, b in sorted_occupancy[edge]
        )
        t += d
    assert t == pytest.approx(walk.arrive_s)


def line_graph():
    """0 -> 1 -> 2, 10 s each, both edges under BS 0; 0 -> 2 directly, 30 s, under BS 1."""
    indptr = np.array([0, 2, 3, 3])
    heads = np.array([1, 2, 2])
    times = np.array([10.0, 30.0, 10.0])
    occupancy = [((0, 0.0, 1.0),), ((1, 0.0, 1.0),), ((0, 0.0, 1.0),)]
    h = np.array([20.0, 10.0, 0.0])
    return indptr, heads, times, occupancy.__getitem__, h


def test_a_full_window_is_waited_out_or_detoured_whichever_arrives_first():
    indptr, heads, times, occupancy, h = line_graph()
    search = lambda full, delay: earliest_feasible_walk(  # noqa: E731
        indptr, heads, times, occupancy, 0, 2, 0.0, full, h, 20.0 + delay, 5.0, 10_000
    )
    free = search({}, 0.0)
    assert (free.depart_s, free.arrive_s, free.nodes) == (0.0, 20.0, (0, 1, 2))
    # BS 0 full over [5, 15): waiting 15 s (arrive 35) loses to the direct road (arrive 30)
    full = {0: (np.array([5.0]), np.array([15.0]))}
    detour = search(full, 20.0)
    assert (detour.depart_s, detour.arrive_s, detour.nodes) == (0.0, 30.0, (0, 2))
    # BS 1 always full (N = 0): wait until BS 0 frees, depart at 15
    full[1] = ALWAYS
    held = search(full, 20.0)
    assert (held.depart_s, held.arrive_s, held.nodes) == (15.0, 35.0, (0, 1, 2))
    assert search(full, 10.0) is None  # beyond the delay bound


def test_the_label_budget_is_a_typed_error():
    indptr, heads, times, occupancy, h = line_graph()
    # feasible only from a departure at 1,000 s (BS 0 full over [5, 1000), BS 1 always): 1,000
    # waiting labels, which waiting anywhere (the relaxation) does not rule out
    full = {0: (np.array([5.0]), np.array([1000.0])), 1: ALWAYS}
    search = lambda labels: earliest_feasible_walk(  # noqa: E731
        indptr, heads, times, occupancy, 0, 2, 0.0, full, h, 1e6, 1.0, labels
    )
    with pytest.raises(SearchBudgetExceeded):
        search(50)
    assert search(10_000).depart_s == 1000.0


def test_a_refusal_the_relaxation_proves_needs_no_label_budget():
    indptr, heads, times, occupancy, h = line_graph()
    # every road full until 1,000 s, arrival bound 100 s: no walk, even waiting anywhere
    windows = (np.array([0.0]), np.array([1000.0]))
    full = {0: windows, 1: windows}
    assert (
        earliest_feasible_walk(indptr, heads, times, occupancy, 0, 2, 0.0, full, h, 100.0, 1.0, 1)
        is None
    )
    # node 1 can be left for node 2 only until 5 s (BS 0 full from 15 s on): labels reaching it
    # later are dropped; node 0 would have to be left by -5 s (not listed): refused at once
    full = {0: (np.array([15.0]), np.array([1000.0])), 1: ALWAYS}
    latest = latest_departures(indptr, heads, times, occupancy, 2, np.zeros(3), full, 100.0)
    assert latest == {2: 100.0, 1: 5.0}
    assert (
        earliest_feasible_walk(indptr, heads, times, occupancy, 0, 2, 0.0, full, h, 100.0, 1.0, 1)
        is None
    )


def oracle_arrival_with_margin(
    n, tails, heads, times, occupancy, full, source, target, bound, margin
):
    """Earliest arrival over departures 0, 1, .. (whole seconds), each its own time-expanded
    graph whose edges are checked widened by ``margin`` from that departure; None: none."""
    best = None
    for depart in range(int(bound) + 1):
        graph = nx.DiGraph()
        graph.add_node((source, depart))
        for t in range(depart, int(bound) + 1):
            for k, (u, v, d) in enumerate(zip(tails, heads, times)):
                if t + d <= bound and all(
                    allowed(full.get(bs), *margin.interval(t + a * d, t + b * d, depart))
                    for bs, a, b in occupancy[k]
                ):
                    graph.add_edge((u, t), (v, t + d))
        reached = [t for (v, t) in nx.descendants(graph, (source, depart)) if v == target]
        if reached and (best is None or min(reached) < best):
            best = min(reached)
    return best


@pytest.mark.parametrize("seed", range(60))
def test_with_arrival_margins_the_search_arrives_when_the_oracle_does(seed):
    rng = random.Random(1000 + seed)
    n, tails, heads, times, occupancy, full = random_case(rng)
    if not tails:
        return
    source, target = rng.sample(range(n), 2)
    indptr, sorted_heads, sorted_times, order = csr_of(n, tails, heads, times)
    reverse = csr_array(
        (sorted_times, (sorted_heads, np.repeat(np.arange(n), np.diff(indptr)))), shape=(n, n)
    )
    h = dijkstra(reverse, indices=target)
    if not np.isfinite(h[source]):
        return
    margin = ArrivalMargin(
        early_per_s=rng.choice([0.0, 0.1, 0.3]), late_per_s=rng.choice([0.1, 0.25])
    )
    bound = h[source] + rng.randint(0, 8)
    walk = earliest_feasible_walk(
        indptr,
        sorted_heads,
        sorted_times,
        [occupancy[k] for k in order].__getitem__,
        source,
        target,
        0.0,
        full,
        h,
        bound,
        1.0,
        100_000,
        margin,
    )
    expected = oracle_arrival_with_margin(
        n, tails, heads, times, occupancy, full, source, target, bound, margin
    )
    assert (walk.arrive_s if walk is not None else None) == expected
