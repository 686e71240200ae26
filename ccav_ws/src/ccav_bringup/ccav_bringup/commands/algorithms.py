"""`ccav algorithms`: the routing algorithms of the registry (built-in and installed plugins)."""

from __future__ import annotations

import argparse
import json


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "algorithms", help="the routing algorithms of the registry (built-in and installed plugins)"
    )
    parser.add_argument("--json", action="store_true", help="as one JSON document")
    parser.set_defaults(handler=run)


def run(arguments: argparse.Namespace) -> int:
    from ccav_core.routing.registry import ALGORITHMS, DEFAULT_ALGORITHM, description

    rows = [
        {
            "name": a.name,
            "label": a.label,
            "is_cc": a.is_cc,
            "uses_cells": a.uses_cells,
            "in_paper_comparison": a.in_paper_comparison,
            "default": a.name == DEFAULT_ALGORITHM,
            "description": description(a),
        }
        for a in ALGORITHMS.values()
    ]
    if arguments.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(f"{'name':<16} {'label':<24} {'CC':<4} {'cells':<6} paper")
    for row in rows:
        mark = " (default)" if row["default"] else ""
        print(
            f"{row['name']:<16} {row['label']:<24} {'yes' if row['is_cc'] else 'no':<4} "
            f"{'yes' if row['uses_cells'] else 'no':<6} {'yes' if row['in_paper_comparison'] else 'no'}{mark}"
        )
    print()
    for row in rows:
        print(f"{row['name']}: {row['description']}")
    return 0
