"""The paper's CCTC numerical results (section IV-C): Figs. traffic_020 and traffic_040.

Two cells (Fig. traffic2): the red cell has the 2 lanes of a horizontal road, the green cell the
same 2 horizontal lanes and the 2 lanes of a vertical road; W = 3 m, C_r = 12,000 m^2,
C_g = 2 C_r, L = 10, T_pilot = 0.5 ms, B_0 = 10, no speed limit. Both cells use eq. (gL2) at a
common speed. Road-network throughput is the sum over the two roads of their bottleneck flows
(channel_allocation). Approaches:
    naive     speed v*/2 in both cells, B_0 split equally;
    lemma1    speed v* (Lemma 1), B_0 split equally;
    lemma1_2  speed v*, B_0 allocated by Lemma 2 (max total throughput, continuous channels).
traffic_020: throughput against f_c for several alpha at lambda_m T_m = 0.25;
traffic_040: throughput against lambda_m T_m for the same alphas at f_c = 1 GHz.
The paper gives neither its alpha values nor its axis ranges; those below are this module's choice.
"""

from __future__ import annotations

import csv
import pathlib
from dataclasses import dataclass

import numpy as np
from matplotlib.figure import Figure

from ccav_core.cctc.cell_kpi import (
    CctcParameters,
    CellGeometry,
    cell_sum_flow_av_per_min,
    lemma1_optimal_speed_mps,
    max_avs_per_channel,
)
from ccav_core.cctc.channel_allocation import (
    Cell,
    Road,
    RoadSegment,
    allocate_channels,
    allocation_flows,
    equal_split,
)

LANE_WIDTH_M = 3.0
RED_GEOMETRY = CellGeometry(lanes=2, road_area_m2=12_000.0)
GREEN_GEOMETRY = CellGeometry(lanes=4, road_area_m2=2 * 12_000.0)
TWO_CELL_ROADS = (
    Road("horizontal", (RoadSegment("red", 2), RoadSegment("green", 2))),
    Road("vertical", (RoadSegment("green", 2),)),
)
MIMO_USERS = 10
T_PILOT_S = 0.5e-3
TOTAL_CHANNELS = 10.0
# Not in the paper; eq. (gL2) depends only on lambda_m T_m, and T_slot does not enter it.
T_SLOT_S = 0.1e-3  # a 5G mini-slot
MESSAGE_RATE_HZ = 50.0  # T_m = (lambda_m T_m) / lambda_m
ALPHAS = (2.0, 5.0, 10.0)
CARRIER_FREQUENCIES_HZ = np.linspace(0.5e9, 6.0e9, 23)
MESSAGE_LOADS = np.round(np.arange(0.05, 0.951, 0.01), 2)
TRAFFIC_020_MESSAGE_LOAD = 0.25
TRAFFIC_040_CARRIER_FREQUENCY_HZ = 1.0e9
APPROACH_LABELS = {
    "naive": "Naive Approach",
    "lemma1": "Use Lemma 1",
    "lemma1_2": "Use Lemma 1 & 2",
}
CSV_COLUMNS = ("approach", "alpha", "f_c_hz", "lambda_m_t_m", "throughput_av_per_min")


@dataclass(frozen=True)
class ThroughputPoint:
    """One plotted point: an approach's road-network throughput at (alpha, f_c, lambda_m T_m)."""

    approach: str
    alpha: float
    f_c_hz: float
    lambda_m_t_m: float
    throughput_av_per_min: float


def paper_parameters(
    alpha: float, carrier_frequency_hz: float, message_load: float
) -> CctcParameters:
    """Both cells' parameters in the paper's numerical results."""
    return CctcParameters(
        carrier_frequency_hz=carrier_frequency_hz,
        alpha=alpha,
        t_pilot_s=T_PILOT_S,
        t_slot_s=T_SLOT_S,
        message_rate_hz=MESSAGE_RATE_HZ,
        t_message_s=message_load / MESSAGE_RATE_HZ,
        mimo_users=MIMO_USERS,
        lane_width_m=LANE_WIDTH_M,
    )


def two_cell_cells(params: CctcParameters, speed_mps: float) -> tuple[Cell, Cell]:
    """The red and green cells at a common speed, with their per-channel flows (eq. (flow), B = 1)."""
    avs = max_avs_per_channel(speed_mps, params)  # eq. (gL22) = eq. (gL2)
    return tuple(
        Cell(
            name, float(cell_sum_flow_av_per_min(avs, speed_mps, geometry, params)), geometry.lanes
        )
        for name, geometry in (("red", RED_GEOMETRY), ("green", GREEN_GEOMETRY))
    )


def road_network_throughput_av_per_min(approach: str, params: CctcParameters) -> float:
    """The two-cell road-network throughput of one approach (see the module docstring)."""
    if approach not in APPROACH_LABELS:
        raise ValueError(f"approach must be one of {sorted(APPROACH_LABELS)}, got {approach!r}")
    v_star_mps = lemma1_optimal_speed_mps(params)
    cells = two_cell_cells(params, v_star_mps / 2 if approach == "naive" else v_star_mps)
    if approach == "lemma1_2":
        return allocate_channels(cells, TWO_CELL_ROADS, TOTAL_CHANNELS).flows.throughput_av_per_min
    return allocation_flows(
        cells, TWO_CELL_ROADS, equal_split(cells, TOTAL_CHANNELS)
    ).throughput_av_per_min


def _points(settings: list[tuple[float, float, float]]) -> list[ThroughputPoint]:
    """ThroughputPoints of every approach at each (alpha, f_c, lambda_m T_m)."""
    return [
        ThroughputPoint(
            approach,
            alpha,
            float(f_c_hz),
            float(load),
            road_network_throughput_av_per_min(approach, paper_parameters(alpha, f_c_hz, load)),
        )
        for approach in APPROACH_LABELS
        for alpha, f_c_hz, load in settings
    ]


def traffic_020_points() -> list[ThroughputPoint]:
    """Fig. traffic_020: throughput against f_c for each alpha, lambda_m T_m = 0.25."""
    return _points(
        [(a, f, TRAFFIC_020_MESSAGE_LOAD) for a in ALPHAS for f in CARRIER_FREQUENCIES_HZ]
    )


def traffic_040_points() -> list[ThroughputPoint]:
    """Fig. traffic_040: throughput against lambda_m T_m for each alpha, f_c = 1 GHz."""
    return _points(
        [(a, TRAFFIC_040_CARRIER_FREQUENCY_HZ, q) for a in ALPHAS for q in MESSAGE_LOADS]
    )


def _write_csv(points: list[ThroughputPoint], path: pathlib.Path) -> None:
    with path.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(CSV_COLUMNS)
        for p in points:
            writer.writerow(
                (p.approach, p.alpha, p.f_c_hz, p.lambda_m_t_m, p.throughput_av_per_min)
            )


def _plot(
    points: list[ThroughputPoint],
    x_field: str,
    x_scale: float,
    x_label: str,
    title: str,
    path: pathlib.Path,
) -> None:
    figure = Figure(figsize=(6.4, 4.8))
    axes = figure.add_subplot()
    styles = {"naive": ":", "lemma1": "--", "lemma1_2": "-"}
    for colour, alpha in zip(("tab:blue", "tab:orange", "tab:green", "tab:red"), ALPHAS):
        for approach, label in APPROACH_LABELS.items():
            series = [p for p in points if p.approach == approach and p.alpha == alpha]
            axes.plot(
                [getattr(p, x_field) / x_scale for p in series],
                [p.throughput_av_per_min for p in series],
                styles[approach],
                color=colour,
                label=f"{label}, alpha = {alpha:g}",
            )
    axes.set_xlabel(x_label)
    axes.set_ylabel("Road-network throughput (AVs/min)")
    axes.set_title(title)
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="x-small")
    figure.savefig(path, dpi=150)


def write_figures(output_dir: pathlib.Path) -> list[pathlib.Path]:
    """Write traffic_020.png/.csv and traffic_040.png/.csv into `output_dir`; return the paths."""
    output_dir = pathlib.Path(output_dir)
    output_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for name, points, x_field, x_scale, x_label, title in (
        (
            "traffic_020",
            traffic_020_points(),
            "f_c_hz",
            1e9,
            "Carrier frequency f_c (GHz)",
            f"Road-network throughput vs f_c (lambda_m T_m = {TRAFFIC_020_MESSAGE_LOAD:g})",
        ),
        (
            "traffic_040",
            traffic_040_points(),
            "lambda_m_t_m",
            1.0,
            "lambda_m T_m",
            f"Road-network throughput vs lambda_m T_m (f_c = {TRAFFIC_040_CARRIER_FREQUENCY_HZ / 1e9:g} GHz)",
        ),
    ):
        png, csv_path = output_dir / f"{name}.png", output_dir / f"{name}.csv"
        _plot(points, x_field, x_scale, x_label, title, png)
        _write_csv(points, csv_path)
        written += [png, csv_path]
    return written
