"""Figure of Lemma 1 / Lemma 2 measured in traffic (ccav_core.sim.measured_flows), object API."""

from __future__ import annotations

import pathlib
from collections.abc import Mapping

import numpy as np
from matplotlib.figure import Figure

from ccav_core.sim.measured_flows import FlowMeasurement, spread

SPREAD_CAP = 10.0  # larger spreads (a road part no AV entered: infinite) are drawn at the cap


def plot_flow_measurement(measurement: FlowMeasurement, path: pathlib.Path) -> pathlib.Path:
    """Left: per cell, measured flow vs eq. (flow) at the measured occupancy and speed, and
    Lemma 1's capacity F_m*; right: per road, the spread max/min of its flows along its cells,
    measured and predicted (Lemma 2's allocation, equal split)."""
    figure = Figure(figsize=(11.0, 4.4))
    cells_axis, roads_axis = figure.subplots(1, 2)
    cells = [c for c in measurement.cells if c.mean_avs > 0]
    ids = np.arange(len(cells))
    cells_axis.bar(ids - 0.2, [c.measured_av_per_min for c in cells], 0.4, label="measured")
    cells_axis.bar(
        ids + 0.2,
        [c.model_at_measured_av_per_min for c in cells],
        0.4,
        label="eq. (flow) at measured N, v",
    )
    cells_axis.scatter(
        ids,
        [c.lemma1_capacity_av_per_min for c in cells],
        marker="_",
        s=200,
        color="k",
        label="Lemma 1: F_m* at v*",
    )
    cells_axis.set_yscale("log")
    cells_axis.set_xticks(ids, [str(c.bs_id) for c in cells])
    cells_axis.set_xlabel("cell (BS)")
    cells_axis.set_ylabel("flow (AVs / min)")
    cells_axis.set_title("Cell sum traffic flow")
    cells_axis.legend(fontsize=8)
    cells_axis.grid(alpha=0.3, axis="y")
    roads = measurement.roads
    for label, values in (
        ("measured", [spread(r.measured_av_per_min) for r in roads]),
        ("Lemma 2 allocation", [spread(r.lemma2_av_per_min) for r in roads]),
        ("equal split", [spread(r.equal_split_av_per_min) for r in roads]),
    ):
        clipped = np.sort(np.minimum(np.array(values, dtype=float), SPREAD_CAP))
        if len(clipped):
            roads_axis.step(
                clipped, np.arange(1, len(clipped) + 1) / len(clipped), where="post", label=label
            )
    roads_axis.set_xlabel(
        f"max / min of a road's flows along its cells (>= {SPREAD_CAP:g} at {SPREAD_CAP:g})"
    )
    roads_axis.set_ylabel("share of roads (CDF)")
    roads_axis.set_title(f"Road flows along {len(roads)} multi-cell roads")
    roads_axis.legend(fontsize=8)
    roads_axis.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    return path


def plot_capacity_load(
    runs: Mapping[str, tuple[np.ndarray, np.ndarray]], path: pathlib.Path
) -> pathlib.Path:
    """The highest AVs under a BS / its N over time, one step curve per run (label -> times
    from the run's first sample, ratios), and the line where a BS holds N."""
    figure = Figure(figsize=(8.0, 3.8))
    axis = figure.subplots()
    for (label, (times_s, ratio)), style in zip(runs.items(), ("-", "--", ":", "-.")):
        if len(times_s):
            axis.step(times_s - times_s[0], ratio, where="post", linestyle=style, label=label)
    axis.axhline(1.0, color="k", linewidth=0.8, label="N (the BS's capacity)")
    axis.set_xlabel("time from the first trip sample (s)")
    axis.set_ylabel("max over BSs of AVs under the BS / N")
    axis.set_title("Cell load over time")
    axis.set_ylim(bottom=0.0)
    axis.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axis.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    return path
