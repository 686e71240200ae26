"""`ccav scenario export | check`: scenario tools."""

from __future__ import annotations

import argparse
import json
import pathlib
import sys

from ccav_bringup.commands.common import add_scenario_argument, gamma_argument


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser("scenario", help="scenario tools")
    scenario_commands = parser.add_subparsers(dest="scenario_command", required=True)
    export = scenario_commands.add_parser(
        "export", help="network, BSs, ESM and model cells as one JSON document"
    )
    add_scenario_argument(export)
    export.add_argument("--gamma", type=gamma_argument, required=True, help="Mbit/s")
    export.add_argument("--output", required=True, help="JSON file to write")
    export.set_defaults(handler=run_export)
    check = scenario_commands.add_parser(
        "check",
        help="network size, allowed moves, strongly connected components, BS sites and warnings",
    )
    add_scenario_argument(check)
    check.set_defaults(handler=run_check)


def run_export(arguments: argparse.Namespace) -> int:
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import cell_cache_dir, export_document, model_cell_maps

    scenario = load_scenario(arguments.scenario)
    (cell_map,) = model_cell_maps(scenario, [arguments.gamma], cell_cache_dir())
    output = pathlib.Path(arguments.output)
    output.parent.mkdir(parents=True, exist_ok=True)
    output.write_text(json.dumps(export_document(scenario, cell_map)))
    print(f"wrote {output}")
    return 0


def run_check(arguments: argparse.Namespace) -> int:
    """The report on stdout; then, for a scenario no fleet can use, its one line (status 2)."""
    from ccav_core.model.scenario import load_scenario, require_usable
    from ccav_core.offline import scenario_check

    scenario = load_scenario(arguments.scenario)  # ScenarioError: main
    report = scenario_check(scenario)
    print(
        f"scenario {report['scenario']}: {report['intersections']} RIs, {report['segments']} RSs "
        f"({report['two_way_segments']} in two-way pairs), {report['road_length_m'] / 1e3:.1f} km of road"
    )
    print(
        f"moves: {report['allowed_moves']} allowed ({report['allowed_u_turns']} U-turns), {report['move_rules']}; "
        f"{report['turn_states']} turn states"
    )
    print(
        f"strongly connected components: {report['components']} (largest first: {report['component_sizes']}); "
        f"the largest holds {report['largest_component']} RIs ({100 * report['largest_component_share']:.1f} %), "
        "trips are drawn inside it"
    )
    print(f"base stations: {report['base_stations']} on {report['bs_sites']} distinct sites")
    if report["bs_closest_pair"] is not None:
        i, j = report["bs_closest_pair"]
        minimum = (
            f"snapped: the minimum is {report['bs_min_distance_m']:.0f} m, closer pairs are warned"
            if report["bs_snapped"]
            else "sites as given, not snapped"
        )
        print(
            f"closest BSs: {i} and {j}, {report['bs_closest_distance_m']:.0f} m apart ({minimum})"
        )
    for warning in report["warnings"]:
        print(f"warning: {warning}")
    sys.stdout.flush()
    require_usable(scenario)  # UnusableNetworkError: main, one line
    return 0
