"""Figure of Lemma 1 / Lemma 2 measured in traffic (ccav_core.sim.measured_flows), object API."""

from __future__ import annotations

import pathlib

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
