"""Benchmark of the rate-map estimator on the default (paper's Manhattan) scenario.

Prints batched ingestion throughput against a per-report Python loop (same run), the time to
recompute all gamma-rate cells for one gamma, and the estimator's memory.
Run: python bench/bench_ratemap.py  (from ccav_ws/src/ccav_core)
"""

from __future__ import annotations

import time

import numpy as np

from ccav_core.cells.estimator import RateMapEstimator
from ccav_core.cells.model_cells import cells_from_model
from ccav_core.model.scenario import load_scenario

BATCH = 1_000_000
LOOP = 2_000
REPEATS = 10


def main() -> None:
    scenario = load_scenario()
    net, radio, esm = scenario.network, scenario.radio_model(), scenario.esm_speeds_mps
    estimator = RateMapEstimator(
        net,
        scenario.bs_xy_m,
        scenario.bin_length_m,
        scenario.speed_classes_mps,
        scenario.gamma_levels_mbps,
        scenario.min_samples,
    )
    layout = estimator.layout
    rng = np.random.default_rng(0)

    # Realistic reports: every bin, every BS, min_samples reports from the radio model's sampler.
    k_bs = radio.n_bs
    repeats = scenario.min_samples
    centres = layout.bin_center_xy_m
    rates = radio.sample_rate_mbps(
        np.broadcast_to(np.arange(k_bs), (repeats, layout.n_bins, k_bs)),
        centres[:, None, :],
        esm[layout.bin_segment][:, None],
        rng,
    )
    bins = np.broadcast_to(
        np.arange(layout.n_bins)[:, None], (repeats, layout.n_bins, k_bs)
    ).ravel()
    segment = layout.bin_segment[bins]
    offset = rng.uniform(layout.bin_start_m[bins], layout.bin_end_m[bins])
    xy = net.point_at(segment, offset)
    bs = np.broadcast_to(np.arange(k_bs), (repeats, layout.n_bins, k_bs)).ravel()
    speed = esm[segment]
    rates = rates.ravel()
    start = time.perf_counter()
    estimator.add_reports(bs, xy[:, 0], xy[:, 1], speed, rates, segment, offset)
    fill_s = time.perf_counter() - start
    print(f"filled estimator with {len(bs):,} model reports ({fill_s:.2f} s)")

    pick = rng.integers(0, len(bs), BATCH)
    start = time.perf_counter()
    estimator.add_reports(
        bs[pick], xy[pick, 0], xy[pick, 1], speed[pick], rates[pick], segment[pick], offset[pick]
    )
    direct_rate = BATCH / (time.perf_counter() - start)
    start = time.perf_counter()
    estimator.add_reports(bs[pick], xy[pick, 0], xy[pick, 1], speed[pick], rates[pick])
    matched_rate = BATCH / (time.perf_counter() - start)
    start = time.perf_counter()
    for i in pick[:LOOP]:
        estimator.add_reports(
            bs[i : i + 1],
            xy[i : i + 1, 0],
            xy[i : i + 1, 1],
            speed[i : i + 1],
            rates[i : i + 1],
            segment[i : i + 1],
            offset[i : i + 1],
        )
    loop_rate = LOOP / (time.perf_counter() - start)
    print(f"ingestion, batches of {BATCH:,} with segment/offset: {direct_rate:,.0f} reports/s")
    print(f"ingestion, batches of {BATCH:,} map-matched:         {matched_rate:,.0f} reports/s")
    print(f"ingestion, per-report Python loop ({LOOP:,} calls):   {loop_rate:,.0f} reports/s")
    print(
        f"batched / per-report: {direct_rate / loop_rate:,.0f}x (with segment), "
        f"{matched_rate / loop_rate:,.0f}x (map-matched)"
    )

    gamma, epsilon = scenario.gamma_mbps, scenario.epsilon
    times = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        cells = estimator.cells(gamma, epsilon, esm)
        times.append(time.perf_counter() - start)
    covered = sum(c.covered_length_m for c in cells.cells) / 1000.0
    core = sum(len(c.core_nodes) for c in cells.cells)
    print(
        f"cell recompute, {k_bs} BSs, gamma = {gamma} Mbit/s, {layout.n_bins:,} bins: "
        f"median {1e3 * np.median(times):.1f} ms, max {1e3 * max(times):.1f} ms "
        f"({covered:.0f} km in cells, {core} core nodes)"
    )
    start = time.perf_counter()
    cells_from_model(net, radio, scenario.bs_xy_m, esm, gamma, epsilon, scenario.bin_length_m)
    print(
        f"ground truth cells_from_model (radio model at every bin and BS): "
        f"{1e3 * (time.perf_counter() - start):.0f} ms"
    )
    print(
        f"estimator state: counts {estimator.counts.shape} {estimator.counts.dtype}, "
        f"{estimator.bytes_per_bin} bytes per bin, {estimator.memory_bytes / 1e6:.1f} MB total"
    )


if __name__ == "__main__":
    main()
