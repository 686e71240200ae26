"""Every routing figure, rendered, has what a reader needs (docs/view.md#figures): one colour and
line style per algorithm in all of them (the registry's), CDFs from 0, coinciding curves both
visible and named, P_c spelled so, units on the axes, and a route map whose thin routes lie over
visible roads and cells, with start and goal marked and the legend beside the data, not over it."""

from __future__ import annotations

import re

import matplotlib.colors as mcolors
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection

from ccav_core.cells.types import CellMap, GammaCell, SegmentCoverage
from ccav_core.experiments.metrics import ALGORITHM_LABELS, TripOutcome
from ccav_core.experiments.plots import (
    ROAD_COLOUR,
    ROUTE_LINE_WIDTH,
    cdf_figures,
    route_map_figure,
    sweep_figure,
)
from ccav_core.model.roadnet import manhattan_grid
from ccav_core.routing.registry import ALGORITHMS, PLOT_STYLES, plot_styles

ALL = list(ALGORITHMS)
SAME = ("two_layer", "shortest_time")  # given identical outcomes: their curves coincide


def outcomes() -> list[TripOutcome]:
    rng = np.random.default_rng(3)
    base = rng.uniform(100, 400, 20)
    found = []
    for index, algorithm in enumerate(ALL):
        durations = base if algorithm in SAME else base * (1 + 0.1 * index)
        covered = np.ones(20) if algorithm in SAME else rng.uniform(0.5, 1.0, 20)
        found += [TripOutcome(algorithm, True, d, c) for d, c in zip(durations, covered)]
    return found


def rendered(figure):
    FigureCanvasAgg(figure).draw()
    return figure


def texts(figure) -> list[str]:
    axis = figure.axes[0]
    legend = axis.get_legend()
    return [axis.get_title(), axis.get_xlabel(), axis.get_ylabel()] + (
        [t.get_text() for t in legend.get_texts()] if legend else []
    )


def legend_beside_axes(figure) -> bool:
    axis = figure.axes[0]
    box, legend = axis.get_window_extent(), axis.get_legend().get_window_extent()
    return legend.x0 >= box.x1 or legend.x1 <= box.x0


def algorithm_lines(figure) -> dict[str, tuple]:
    """Label (coincidence note dropped) -> (colour, line style, marker) of each curve."""
    names = {v: k for k, v in ALGORITHM_LABELS.items()}
    found = {}
    for line in figure.axes[0].get_lines():
        name = names.get(re.sub(r" \(= .*\)$", "", line.get_label()))
        if name is not None:
            found[name] = (
                mcolors.to_hex(line.get_color()),
                line.get_linestyle(),
                line.get_marker(),
            )
    return found


def sample_map():
    network = manhattan_grid(avenues=4, streets=6)
    bs_xy_m = network.intersection_xy_m[[5, 17]]
    cells = tuple(
        GammaCell(
            bs_id=i,
            bs_xy_m=tuple(bs_xy_m[i]),
            gamma_mbps=55.0,
            epsilon=0.05,
            intersections=frozenset(),
            segments=tuple(
                SegmentCoverage(s, 0.0, float(network.segment_length_m[s])) for s in segments
            ),
            full_segments=frozenset(segments),
            core_nodes=(),
            cell_id=i,
        )
        for i, segments in enumerate(((0, 1, 2, 3), (10, 11, 12)))
    )
    return network, CellMap(55.0, 0.05, cells, 1, 1), bs_xy_m


@pytest.fixture(scope="module")
def figures():
    cdfs = dict(cdf_figures(outcomes(), 55.0))
    sweep = sweep_figure(
        {a: [(10.0, 50.0), (20.0, 70.0 if a in SAME else 60.0 + i)] for i, a in enumerate(ALL)},
        "gamma (Mbit/s)",
        "successful trips (%)",
        "Successful trips vs gamma",
    )
    network, cell_map, bs_xy_m = sample_map()
    route_map = route_map_figure(
        network, cell_map, bs_xy_m, {a: [0, 1, 2] if a in SAME else [0, 4, 8] for a in ALL}
    )
    return {**cdfs, "sweep": sweep, "route_map": route_map}


def test_every_figure_renders_with_units_pc_spelled_and_legend_beside_the_data(figures) -> None:
    for name, figure in figures.items():
        rendered(figure)
        words = " ".join(texts(figure))
        assert "p_c" not in words, name
        assert re.search(r"\((s|%|m|Mbit/s|share of trips)\)", figure.axes[0].get_xlabel()), name
        assert legend_beside_axes(figure), f"{name}: the legend overlaps the axes"
    assert "P_c" in figures["cdf_coverage"].axes[0].get_title()


def test_each_algorithm_has_its_registry_style_in_every_figure(figures) -> None:
    expected = {
        a: (mcolors.to_hex(s.colour), s.line_style, s.marker) for a, s in PLOT_STYLES.items()
    }
    for name in ("cdf_time", "cdf_coverage", "sweep"):
        lines = algorithm_lines(figures[name])
        assert set(lines) == set(ALL), name
        for algorithm, (colour, _style, marker) in lines.items():
            assert (colour, marker) == (expected[algorithm][0], expected[algorithm][2]), name
    routes = {
        c.get_label(): c
        for c in figures["route_map"].axes[0].collections
        if c.get_label() in ALGORITHM_LABELS.values()
    }
    for algorithm in ALL:
        colour = mcolors.to_hex(routes[ALGORITHM_LABELS[algorithm]].get_edgecolor()[0])
        assert colour == expected[algorithm][0]
    assert len({s.colour for s in PLOT_STYLES.values()}) == len(PLOT_STYLES)
    assert len({(s.line_style, s.marker) for s in PLOT_STYLES.values()}) == len(PLOT_STYLES)


def test_a_plugin_without_a_style_gets_a_distinct_fixed_one() -> None:
    class Plugin:
        name = "plugin"

    styles = plot_styles({**ALGORITHMS, "plugin": Plugin()})
    assert styles["plugin"] not in set(PLOT_STYLES.values())
    assert plot_styles({**ALGORITHMS, "plugin": Plugin()})["plugin"] == styles["plugin"]


def test_cdfs_rise_from_zero_and_coinciding_curves_are_both_visible(figures) -> None:
    for name in ("cdf_time", "cdf_coverage"):
        axis = figures[name].axes[0]
        assert axis.get_ylim()[0] == 0.0 and axis.get_xlim()[0] == 0.0, name
        lines = {line.get_label(): line for line in axis.get_lines()}
        assert all(min(line.get_ydata()) == 0.0 for line in lines.values()), name
        first, second = (ALGORITHM_LABELS[a] for a in SAME)
        under, over = lines[first], lines[f"{second} (= {first})"]
        assert np.array_equal(under.get_xydata(), over.get_xydata())  # they coincide...
        assert under.get_linewidth() > over.get_linewidth()  # ...the one under shows around it
        assert under.get_linestyle() != over.get_linestyle()
        assert under.get_markevery() != over.get_markevery()  # markers at different points


def test_route_map_thin_routes_over_visible_roads_and_cells_with_start_and_goal(figures) -> None:
    axis = figures["route_map"].axes[0]
    collections = axis.collections
    roads = [
        c for c in collections if isinstance(c, LineCollection) and c.get_label().startswith("_")
    ]
    road = next(
        c for c in roads if mcolors.to_hex(c.get_edgecolor()[0]) == mcolors.to_hex(ROAD_COLOUR)
    )
    cells = [c for c in roads if c is not road]
    assert len(cells) == 2 and len({mcolors.to_hex(c.get_edgecolor()[0]) for c in cells}) == 2
    assert all(c.get_zorder() < road.get_zorder() for c in cells)  # roads drawn over the cells
    assert mcolors.to_rgb(ROAD_COLOUR)[0] < 0.7  # a grey that stays visible on white
    routes = [c for c in collections if c.get_label() in ALGORITHM_LABELS.values()]
    assert len(routes) == len(ALL)
    assert all(c.get_linewidth()[0] == ROUTE_LINE_WIDTH <= 2.0 for c in routes)
    assert all(r.get_zorder() > road.get_zorder() for r in routes)
    labels = {c.get_label() for c in collections}
    assert {"start", "goal", "BS"} <= labels
    assert "2 cells" in axis.get_legend().get_title().get_text()
