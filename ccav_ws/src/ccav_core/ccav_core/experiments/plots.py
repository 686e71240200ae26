"""The routing figures (paper, section III-B): CDFs per algorithm, sweeps, and a route map (Fig. route2).

matplotlib's object API only (``Figure``, no pyplot): importing this module selects no backend
and keeps no global figure state.
"""

from __future__ import annotations

import pathlib
from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib import colormaps, patheffects
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from ccav_core.cells.types import CellMap
from ccav_core.experiments.metrics import ALGORITHM_LABELS, ALGORITHM_ORDER, TripOutcome
from ccav_core.model.roadnet import RoadNetwork

ROUTE_COLOURS = {
    "two_layer": "tab:blue",
    "two_layer_paper": "tab:cyan",
    "shortest_time": "tab:purple",
    "greedy": "tab:red",
    "greedy_cc": "gold",
}


def _cdf(axis, values: np.ndarray, label: str) -> None:
    values = np.sort(values)
    axis.step(values, np.arange(1, len(values) + 1) / len(values), where="post", label=label)


def plot_cdfs(
    outcomes: Sequence[TripOutcome], output_dir: pathlib.Path, gamma_mbps: float
) -> list[pathlib.Path]:
    """cdf_time.png (trip duration, found routes) and cdf_coverage.png (P_c, no route = 0 %)."""
    output_dir.mkdir(parents=True, exist_ok=True)
    algorithms = list(dict.fromkeys(o.algorithm for o in outcomes))
    paths = []
    for name, xlabel, value in (
        ("cdf_time", "trip duration (s)", lambda o: o.trip_duration_s if o.route_found else np.nan),
        (
            "cdf_coverage",
            "share of trip time covered, P_c (%)",
            lambda o: 100.0 * (o.covered_fraction if o.route_found else 0.0),
        ),
    ):
        figure = Figure(figsize=(6.4, 4.2))
        axis = figure.subplots()
        for algorithm in algorithms:
            values = np.array([value(o) for o in outcomes if o.algorithm == algorithm])
            values = values[np.isfinite(values)]
            if len(values):
                _cdf(axis, values, ALGORITHM_LABELS.get(algorithm, algorithm))
        axis.set_xlabel(xlabel)
        axis.set_ylabel("CDF")
        axis.set_title(f"{xlabel.split(' (')[0].capitalize()} (gamma = {gamma_mbps:g} Mbit/s)")
        axis.grid(alpha=0.3)
        axis.legend()
        path = output_dir / f"{name}.png"
        figure.tight_layout()
        figure.savefig(path, dpi=120)
        paths.append(path)
    return paths


def _segment_lines(network: RoadNetwork, segments) -> list[np.ndarray]:
    return [network.segment_shape(int(s)) for s in segments]


def plot_route_map(
    network: RoadNetwork,
    cell_map: CellMap,
    bs_xy_m: np.ndarray,
    routes: Mapping[str, Sequence[int]],
    path: pathlib.Path,
    title: str = "",
) -> pathlib.Path:
    """The network (grey), every cell's covered road (one colour per BS), the BSs, and the
    route of one query under each algorithm (as in the paper's Fig. route2)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    width, height = np.ptp(network.intersection_xy_m, axis=0) + 1.0
    figure = Figure(figsize=(5.5, max(4.0, 5.5 * height / width)))
    axis = figure.subplots()
    axis.add_collection(
        LineCollection(
            _segment_lines(network, range(network.n_segments)), colors="0.85", linewidths=0.6
        )
    )
    colours = colormaps["tab20"]
    for cell in cell_map.cells:
        pieces = [
            network.point_at(np.full(2, c.segment_id), np.array([c.start_m, c.end_m]))
            for c in cell.segments
        ]
        axis.add_collection(
            LineCollection(pieces, colors=[colours(cell.bs_id % 20)], linewidths=2.0, alpha=0.3)
        )
    axis.scatter(bs_xy_m[:, 0], bs_xy_m[:, 1], marker="^", s=40, c="black", zorder=5, label="BS")
    # the baselines first and widest, Two Layer last and narrowest: shared roads show every route
    order = sorted(
        routes, key=lambda a: -(ALGORITHM_ORDER.index(a) if a in ALGORITHM_ORDER else 99)
    )
    for rank, algorithm in enumerate(order):
        lines = _segment_lines(network, routes[algorithm])
        width = 2.5 + 1.8 * (len(order) - 1 - rank)
        if lines:
            axis.add_collection(
                LineCollection(
                    lines,
                    colors=ROUTE_COLOURS.get(algorithm, "black"),
                    linewidths=width,
                    label=ALGORITHM_LABELS.get(algorithm, algorithm),
                    zorder=4 + rank,
                    path_effects=[
                        patheffects.Stroke(linewidth=width + 1.5, foreground="black"),
                        patheffects.Normal(),
                    ],
                )
            )
    axis.autoscale()
    axis.set_aspect("equal")
    axis.set_xlabel("x (m)")
    axis.set_ylabel("y (m)")
    axis.set_title(title or f"gamma = {cell_map.gamma_mbps:g} Mbit/s cells and routes")
    axis.legend(loc="upper right", fontsize=7)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    return path


def plot_sweep(
    points: Mapping[str, Sequence[tuple[float, float]]],
    xlabel: str,
    ylabel: str,
    title: str,
    path: pathlib.Path,
) -> pathlib.Path:
    """One line per algorithm over a sweep (``points[algorithm]`` = (x, y) pairs), in the order given."""
    figure = Figure(figsize=(6.4, 4.2))
    axis = figure.subplots()
    for i, (algorithm, xy) in enumerate(points.items()):
        axis.plot(
            *zip(*xy, strict=True),
            marker="o",
            color=f"C{i}",
            label=ALGORITHM_LABELS.get(algorithm, algorithm),
        )
    axis.set_xlabel(xlabel)
    axis.set_ylabel(ylabel)
    axis.set_ylim(-2, 102)
    axis.set_title(title)
    axis.grid(alpha=0.3)
    axis.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    return path
