"""The routing figures (paper, section III-B): CDFs per algorithm, sweeps, and a route map (Fig. route2).

matplotlib's object API only (``Figure``, no pyplot): importing this module selects no backend
and keeps no global figure state. Every figure draws an algorithm with its registry style
(``registry.PLOT_STYLES``: colour, line style, marker), so it looks the same in all of them;
curves that coincide are drawn widest-first with markers at staggered points and say so in the
legend; CDFs rise from 0; legends sit beside the axes, never over the data. The ``*_figure``
functions build the Figure (tests inspect it), the ``plot_*`` functions write the PNG.
"""

from __future__ import annotations

import colorsys
import pathlib
from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib import patheffects
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from ccav_core.cells.types import CellMap
from ccav_core.experiments.metrics import ALGORITHM_LABELS, ALGORITHM_ORDER, TripOutcome
from ccav_core.model.roadnet import RoadNetwork
from ccav_core.routing.algorithm import PlotStyle
from ccav_core.routing.registry import FALLBACK_STYLES, PLOT_STYLES

GAMMA = "\N{GREEK SMALL LETTER GAMMA}"
BASE_LINE_WIDTH = 1.5  # the last curve drawn; one drawn under k coinciding ones is wider
COINCIDING_EXTRA_WIDTH = 2.0
ROUTE_LINE_WIDTH = 1.6
ROUTE_OFFSET_PT = 1.6  # routes on a shared road are drawn side by side, this far apart
ROAD_COLOUR = "0.55"  # visible under the cells and routes
LEGEND_BESIDE = {"loc": "upper left", "bbox_to_anchor": (1.02, 1.0), "borderaxespad": 0.0}


def style(algorithm: str) -> PlotStyle:
    """The algorithm's registry style (an unknown name: the first fallback style)."""
    return PLOT_STYLES.get(algorithm, FALLBACK_STYLES[0])


def label(algorithm: str) -> str:
    return ALGORITHM_LABELS.get(algorithm, algorithm)


def _ordered(algorithms) -> list[str]:
    return sorted(
        algorithms, key=lambda a: (ALGORITHM_ORDER.index(a) if a in ALGORITHM_ORDER else 99, a)
    )


def _coinciding_order(values: Mapping[str, np.ndarray]) -> list[tuple[str, int, str]]:
    """(algorithm, curves drawn over it, legend label) in drawing order: of the curves that
    coincide (equal sorted values), the first in registry order is drawn first and widest; the
    others' labels name it."""
    drawn: list[tuple[str, int, str]] = []
    groups: list[list[str]] = []
    for algorithm in _ordered(values):
        group = next((g for g in groups if np.array_equal(values[g[0]], values[algorithm])), None)
        if group is None:
            groups.append([algorithm])
        else:
            group.append(algorithm)
    for group in groups:
        for rank, algorithm in enumerate(group):
            note = f" (= {label(group[0])})" if rank else ""
            drawn.append((algorithm, len(group) - 1 - rank, label(algorithm) + note))
    return drawn


def cdf_figures(outcomes: Sequence[TripOutcome], gamma_mbps: float) -> list[tuple[str, Figure]]:
    """("cdf_time", Figure) and ("cdf_coverage", Figure): trip duration (found routes) and P_c
    (no route = 0 %) per algorithm."""
    figures = []
    for name, xlabel, title, value in (
        (
            "cdf_time",
            "trip duration (s)",
            "Trip duration",
            lambda o: o.trip_duration_s if o.route_found else np.nan,
        ),
        (
            "cdf_coverage",
            "share of trip time covered, P_c (%)",
            "Share of trip time covered, P_c",
            lambda o: 100.0 * (o.covered_fraction if o.route_found else 0.0),
        ),
    ):
        figure = Figure(figsize=(8.0, 4.2), layout="constrained")
        axis = figure.subplots()
        values = {}
        for algorithm in dict.fromkeys(o.algorithm for o in outcomes):
            array = np.array([value(o) for o in outcomes if o.algorithm == algorithm])
            array = np.sort(array[np.isfinite(array)])
            if len(array):
                values[algorithm] = array
        curves = _coinciding_order(values)
        for index, (algorithm, over, legend) in enumerate(curves):
            array = values[algorithm]
            share = np.arange(len(array) + 1) / len(array)
            look = style(algorithm)
            axis.step(
                np.concatenate([[array[0]], array]),  # the step rises from 0 at the first value
                share,
                where="post",
                color=look.colour,
                linestyle=look.line_style,
                linewidth=BASE_LINE_WIDTH + COINCIDING_EXTRA_WIDTH * over,
                marker=look.marker,
                markersize=5,
                markevery=(1 + index % 3, 3) if len(array) > 6 else None,
                label=legend,
                zorder=2 + index,
            )
        axis.set_xlabel(xlabel)
        axis.set_ylabel("CDF (share of trips)")
        axis.set_ylim(0.0, 1.02)
        axis.set_xlim(left=0.0, right=100.5 if name == "cdf_coverage" else None)
        axis.set_title(f"{title} ({GAMMA} = {gamma_mbps:g} Mbit/s)")
        axis.grid(alpha=0.3)
        if curves:
            axis.legend(**LEGEND_BESIDE)
        figures.append((name, figure))
    return figures


def plot_cdfs(
    outcomes: Sequence[TripOutcome], output_dir: pathlib.Path, gamma_mbps: float
) -> list[pathlib.Path]:
    """cdf_time.png and cdf_coverage.png (``cdf_figures``) in ``output_dir``."""
    output_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, figure in cdf_figures(outcomes, gamma_mbps):
        path = output_dir / f"{name}.png"
        figure.savefig(path, dpi=120)
        paths.append(path)
    return paths


def _segment_lines(network: RoadNetwork, segments) -> list[np.ndarray]:
    return [network.segment_shape(int(s)) for s in segments]


def cell_colour(cell_id: int) -> tuple[float, float, float]:
    """One colour per cell: hues a golden angle apart (neighbouring ids differ most)."""
    hue = (cell_id * 0.618033988749895) % 1.0
    return colorsys.hsv_to_rgb(hue, 0.75, 0.85)


def route_map_figure(
    network: RoadNetwork,
    cell_map: CellMap,
    bs_xy_m: np.ndarray,
    routes: Mapping[str, Sequence[int]],
    title: str = "",
) -> Figure:
    """The roads (grey, over the cells), every cell's covered road (one colour per cell), the
    BSs labelled, and one query's route under each algorithm, thin, side by side where they
    share a road, with its start and goal marked (as in the paper's Fig. route2)."""
    width, height = np.ptp(network.intersection_xy_m, axis=0) + 1.0
    figure = Figure(figsize=(8.0, max(4.5, 5.5 * height / width)), layout="constrained")
    axis = figure.subplots()
    for cell in cell_map.cells:
        pieces = [
            network.point_at(np.full(2, c.segment_id), np.array([c.start_m, c.end_m]))
            for c in cell.segments
        ]
        axis.add_collection(
            LineCollection(
                pieces, colors=[cell_colour(cell.cell_id)], linewidths=4.0, alpha=0.35, zorder=1
            )
        )
    axis.add_collection(
        LineCollection(
            _segment_lines(network, range(network.n_segments)),
            colors=ROAD_COLOUR,
            linewidths=0.6,
            zorder=2,
        )
    )
    axis.scatter(bs_xy_m[:, 0], bs_xy_m[:, 1], marker="^", s=36, c="black", zorder=5, label="BS")
    for bs_id, (x, y) in enumerate(bs_xy_m):
        axis.annotate(
            str(bs_id),
            (x, y),
            xytext=(4, 4),
            textcoords="offset points",
            fontsize=6,
            zorder=6,
            path_effects=[patheffects.withStroke(linewidth=2, foreground="white")],
        )
    drawn = [a for a in _ordered(routes) if len(routes[a])]
    for rank, algorithm in enumerate(drawn):
        look = style(algorithm)
        shift = ROUTE_OFFSET_PT * (rank - (len(drawn) - 1) / 2)
        axis.add_collection(
            LineCollection(
                _segment_lines(network, routes[algorithm]),
                colors=look.colour,
                linestyles=[look.line_style],
                linewidths=ROUTE_LINE_WIDTH,
                label=label(algorithm),
                zorder=7 + rank,
                path_effects=[  # a white halo keeps a thin route readable over the cells
                    patheffects.Stroke(
                        linewidth=ROUTE_LINE_WIDTH + 1.6, foreground="white", offset=(shift, -shift)
                    ),
                    patheffects.Normal(offset=(shift, -shift)),
                ],
            )
        )
    if drawn:
        first = routes[drawn[0]]
        start = network.point_at(int(first[0]), 0.0)
        goal = network.point_at(int(first[-1]), float(network.segment_length_m[int(first[-1])]))
        axis.scatter(
            *start, marker="o", s=70, c="limegreen", edgecolors="black", zorder=20, label="start"
        )
        axis.scatter(*goal, marker="*", s=140, c="red", edgecolors="black", zorder=20, label="goal")
    axis.autoscale()
    axis.set_aspect("equal")
    axis.set_xlabel("x (m)")
    axis.set_ylabel("y (m)")
    axis.set_title(title or f"{GAMMA} = {cell_map.gamma_mbps:g} Mbit/s cells and routes")
    axis.legend(
        **LEGEND_BESIDE,
        fontsize=7,
        title=f"{len(cell_map.cells)} cells: one colour each\nBS ids beside the BSs",
        title_fontsize=7,
    )
    return figure


def plot_route_map(
    network: RoadNetwork,
    cell_map: CellMap,
    bs_xy_m: np.ndarray,
    routes: Mapping[str, Sequence[int]],
    path: pathlib.Path,
    title: str = "",
) -> pathlib.Path:
    """Write ``route_map_figure`` to ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    route_map_figure(network, cell_map, bs_xy_m, routes, title).savefig(path, dpi=120)
    return path


def sweep_figure(
    points: Mapping[str, Sequence[tuple[float, float]]], xlabel: str, ylabel: str, title: str
) -> Figure:
    """One line per algorithm over a sweep (``points[algorithm]`` = (x, y) pairs)."""
    figure = Figure(figsize=(8.0, 4.2), layout="constrained")
    axis = figure.subplots()
    series = {a: np.array(xy, dtype=float).reshape(-1, 2) for a, xy in points.items()}
    curves = _coinciding_order({a: xy[:, 1] for a, xy in series.items()})
    for index, (algorithm, over, legend) in enumerate(curves):
        look = style(algorithm)
        axis.plot(
            series[algorithm][:, 0],
            series[algorithm][:, 1],
            marker=look.marker,
            color=look.colour,
            linestyle=look.line_style,
            linewidth=BASE_LINE_WIDTH + COINCIDING_EXTRA_WIDTH * over,
            markersize=5 + 2 * over,
            label=legend,
            zorder=2 + index,
        )
    axis.set_xlabel(xlabel)
    axis.set_ylabel(ylabel)
    axis.set_ylim(-2, 102)
    axis.set_title(title)
    axis.grid(alpha=0.3)
    if curves:
        axis.legend(**LEGEND_BESIDE)
    return figure


def plot_sweep(
    points: Mapping[str, Sequence[tuple[float, float]]],
    xlabel: str,
    ylabel: str,
    title: str,
    path: pathlib.Path,
) -> pathlib.Path:
    """Write ``sweep_figure`` to ``path``."""
    sweep_figure(points, xlabel, ylabel, title).savefig(path, dpi=120)
    return path
