"""`ccav cells`: a scenario's gamma-rate cells from the radio model, with coverage statistics."""

from __future__ import annotations

import argparse

from ccav_bringup.commands.common import add_scenario_argument, gamma_argument


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "cells", help="a scenario's gamma-rate cells from the radio model, with coverage statistics"
    )
    add_scenario_argument(parser)
    parser.add_argument(
        "--gamma", type=gamma_argument, help="Mbit/s (default: the scenario's gamma)"
    )
    parser.set_defaults(handler=run)


def run(arguments: argparse.Namespace) -> int:
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import cell_cache_dir, coverage_statistics, model_cell_maps

    scenario = load_scenario(arguments.scenario)
    (cell_map,) = model_cell_maps(
        scenario,
        [scenario.gamma_mbps if arguments.gamma is None else arguments.gamma],
        cell_cache_dir(),
    )
    print(
        f"scenario {scenario.name}: gamma {cell_map.gamma_mbps:g} Mbit/s, epsilon {cell_map.epsilon:g}, "
        f"cells from the radio model at the scenario's ESM"
    )
    print(
        f"{'bs':>3} {'RIs':>5} {'whole RSs':>9} {'covered km':>10} {'core nodes':>10}  neighbours"
    )
    for cell in cell_map.cells:
        neighbours = sorted({k.neighbour_cell_id for k in cell.core_nodes})
        print(
            f"{cell.bs_id:>3} {len(cell.intersections):>5} {len(cell.full_segments):>9} "
            f"{cell.covered_length_m / 1e3:>10.2f} {len(cell.core_nodes):>10}  {neighbours}"
        )
    stats = coverage_statistics(scenario, cell_map)
    print(
        f"covered: {stats['covered_length_m'] / 1e3:.1f} of {stats['road_length_m'] / 1e3:.1f} km of road "
        f"({100 * stats['covered_fraction']:.1f} %); {stats['empty_cells']} empty cells; G_BS has "
        f"{stats['g_bs_edges']} edges in {stats['g_bs_components']} component(s)"
    )
    return 0
