"""Capacity-aware routing at scale (docs/capacity.md#scale), on the radio model's cells at 55
Mbit/s: Manhattan with 10,000 tracked AVs, the packaged city with 1,000.

Each tracked AV drives a two-layer route between random covered RIs, departing uniformly over
an hour; its stays are booked (``CapacityPlanner.track``). Every BS's N is set to its booked
peak, so every BS is full somewhere in the hour and some requests must be held or detoured.
Printed, per network: the bookings' build time and memory (tracemalloc), the p50 / p90 of one
route request without capacity (``facade.route``) and with it (``route`` + ``admit``, same
queries and departures, same run: the ratio is the figure), how many requests were held,
detoured or refused, and the p50 cost of one progress update (an AV entering its next segment:
``track`` re-books its remaining route).

    . scripts/env.sh && .venv/bin/python scripts/bench_capacity.py [--quick]
"""

from __future__ import annotations

import argparse
import statistics
import time
import tracemalloc

import numpy as np

from ccav_core.capacity.planner import CapacityPlanner, CapacitySettings
from ccav_core.model.scenario import load_scenario
from ccav_core.offline import model_snapshot
from ccav_core.routing.facade import RouteStatus, route, route_many

GAMMA_MBPS = 55.0
HOUR_S = 3600.0


def percentiles(values: list[float]) -> str:
    ordered = sorted(values)
    return (
        f"p50 {statistics.median(ordered):.2f} / p90 {ordered[int(0.9 * (len(ordered) - 1))]:.2f}"
    )


def bench(name: str, tracked: int, queries: int) -> None:
    scenario = load_scenario(name)
    snapshot = model_snapshot(scenario, [GAMMA_MBPS])
    network = scenario.network
    covered = sorted(set().union(*(c.intersections for c in snapshot.maps[0].cell_map.cells)))
    rng = np.random.default_rng(1)
    pairs = rng.choice(covered, size=(tracked + queries, 2))
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    routed = route_many(snapshot, [(int(a), int(b), GAMMA_MBPS, "") for a, b in pairs[:tracked]])
    results = [r for r in routed.results() if r.status is RouteStatus.OK]
    planner = CapacityPlanner(network, CapacitySettings())
    planner.association(snapshot.maps[0].cell_map)  # built once per map, outside the figures
    planner.advance(0.0)
    departures = rng.uniform(0.0, HOUR_S, len(results))
    tracemalloc.start()
    began = time.perf_counter()
    for k, (result, depart_s) in enumerate(zip(results, departures)):
        planner.track(
            ("av", k), snapshot, GAMMA_MBPS, result.segment_ids, 0.0, float(depart_s), first=True
        )
    build_s = time.perf_counter() - began
    memory_mb = tracemalloc.get_traced_memory()[0] / 1e6
    tracemalloc.stop()
    for bs_id in {s.bs_id for k in range(len(results)) for s in planner.bookings.stays(("av", k))}:
        planner.set_capacity(bs_id, planner.bookings.peak(bs_id, -np.inf, np.inf))
    blind_ms, aware_ms, outcomes = [], [], {"kept": 0, "held": 0, "detoured": 0, "refused": 0}
    for a, b in pairs[tracked : tracked + queries].tolist():
        depart_s = float(rng.uniform(0.0, HOUR_S))
        began = time.perf_counter()
        answer = route(snapshot, a, b, GAMMA_MBPS)
        blind_ms.append(1e3 * (time.perf_counter() - began))
        began = time.perf_counter()
        aware = planner.admit(snapshot, route(snapshot, a, b, GAMMA_MBPS), a, b, depart_s)
        aware_ms.append(1e3 * (time.perf_counter() - began))
        if answer.status is RouteStatus.OK:
            outcomes[
                "refused"
                if aware.status is RouteStatus.NO_CAPACITY
                else "held"
                if aware.departure_delay_s > 0
                else "kept"
                if aware.segment_ids == answer.segment_ids
                else "detoured"
            ] += 1
    update_us = []
    for k in rng.choice(len(results), size=min(1000, len(results)), replace=False).tolist():
        segments = results[k].segment_ids
        index = len(segments) // 2
        began = time.perf_counter()
        planner.track(
            ("av", k),
            snapshot,
            GAMMA_MBPS,
            segments[index:],
            0.0,
            float(departures[k]),
            first=False,
        )
        update_us.append(1e6 * (time.perf_counter() - began))
    blind_p50, aware_p50 = statistics.median(blind_ms), statistics.median(aware_ms)
    print(
        f"{name}: {len(results)} tracked AVs booked in {build_s:.2f} s, {memory_mb:.1f} MB "
        f"({len(planner.bookings)} bookings, {network.n_intersections} RIs)\n"
        f"  route without capacity: {percentiles(blind_ms)} ms; with: {percentiles(aware_ms)} ms "
        f"(p50 ratio {aware_p50 / blind_p50:.2f}); {outcomes} of {queries}\n"
        f"  progress update (re-book the remaining route): p50 {statistics.median(update_us):.0f} us"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a tenth of the AVs and queries")
    quick = parser.parse_args().quick
    bench("manhattan", 1000 if quick else 10_000, 50 if quick else 200)
    bench("city", 100 if quick else 1000, 50 if quick else 200)


if __name__ == "__main__":
    main()
