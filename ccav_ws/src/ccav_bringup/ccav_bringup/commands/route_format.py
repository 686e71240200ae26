"""How `ccav route` prints an answer (a result document: ``ccav_core.offline.result_document``'s
keys), for a person (text) or a program (--json), and the status it exits with."""

from __future__ import annotations

import argparse
import json
import sys
from collections import Counter

# Route statuses that answer a bad request (a user error: one line, status 2), not a routing outcome.
REQUEST_ERRORS = frozenset(
    {
        "UNKNOWN_START",
        "UNKNOWN_GOAL",
        "OFF_NETWORK",
        "INVALID_GAMMA",
        "GAMMA_UNAVAILABLE",
        "UNKNOWN_ALGORITHM",
        "INVALID_PARETO_ROUTES",
    }
)
ROUTED = ("OK", "BEST_EFFORT")  # statuses that carry a route
NO_CELL_MAP_HINT = (
    "  hint: the router has no gamma-rate cell map yet; the rate map builds one from AV rate "
    "reports, so a graph without a fleet never gets one: start it with `ccav launch --simulate` "
    "(or let AVs report), then retry"
)


def batch_status(answers: list[dict]) -> int:
    """A batch's exit status: 0 when some line got a route, 2 when every line was a bad request
    (INVALID_QUERY or a request error), else 1 (as a single query without a route)."""
    if any(a["status"] in ROUTED for a in answers):
        return 0
    if all(a["status"] == "INVALID_QUERY" or a["status"] in REQUEST_ERRORS for a in answers):
        return 2
    return 1


def report_batch(answers: list[dict]) -> int:
    """After the answers: when no line got a route, one line on stderr saying so; the status."""
    status = batch_status(answers)
    if status != 0:
        counts = Counter(a["status"] for a in answers)
        print(
            f"ccav: route --batch: no line got a route ({len(answers)} lines: "
            + ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
            + ")",
            file=sys.stderr,
        )
    return status


def print_route(document: dict, arguments: argparse.Namespace) -> int:
    """Print one route answer (text, or --json); 0 for a route (OK or BEST_EFFORT), 1 for none, 2
    for a bad request."""
    if document["status"] in REQUEST_ERRORS:
        print(f"ccav: {document['message']} ({document['status']})", file=sys.stderr)
        return 2
    print(
        json.dumps(document, indent=2)
        if arguments.json
        else format_route(document, arguments.relax)
    )
    return 0 if document["status"] in ROUTED else 1


def _abbreviated(ids: list[int], keep: int = 4) -> str:
    """'0 → 11 → 22 → … → 549 → 560': the first and last `keep` ids of a long sequence."""
    shown = (
        [str(i) for i in ids]
        if len(ids) <= 2 * keep + 1
        else [*map(str, ids[:keep]), "…", *map(str, ids[-keep:])]
    )
    return " → ".join(shown)


def format_route(document: dict, relax: bool = False) -> str:
    """A `ccav route` answer (result_document's keys) for a person to read."""
    lines = [f"{document['status']}: {document['message']}"]
    if document["status"] in ROUTED:
        ris, cells = document["intersections"], document["cells"]
        lines += [
            f"  duration        {document['trip_duration_s']:.1f} s",
            f"  length          {document['length_m']:.0f} m",
            f"  covered         {100 * document['covered_fraction']:.1f} % of the trip time inside "
            f"the gamma {document['gamma_used_mbps']:g} Mbit/s cells",
            *(  # a best-effort route is no walk through the cells
                [
                    f"  cells crossed   {len(cells)}"
                    + (f" (of BS {_abbreviated(document['bs'])})" if cells else "")
                ]
                if document["status"] == "OK"
                else []
            ),
            f"  RIs             {len(ris)}: {_abbreviated(ris)}",
            f"  RSs             {len(document['segments'])}",
        ]
        lines += _uncovered_lines(document)
    elif document["status"] == "NO_CELL_MAP":
        lines.append(NO_CELL_MAP_HINT)
    elif (
        document["status"] == "NO_ROUTE"
        and "in no γ-rate cell" in document["message"]
        and not relax
    ):
        lines.append(
            "  hint: --relax retries on the scenario's lower gamma levels; it helps only where that end "
            "lies in one of their cells"
        )
    lines += _pareto_lines(document.get("pareto_front", []))
    lines.append(
        f"  planning time   {1e3 * document['planning_time_s']:.2f} ms (--json for every field)"
    )
    return "\n".join(lines)


def _uncovered_lines(document: dict, shown: int = 10) -> list[str]:
    """The uncovered stretches of a route (the first ``shown``; --json lists every one)."""
    stretches = document.get("uncovered_stretches", [])
    if not stretches:
        return []
    lines = [
        f"  uncovered       {document['uncovered_s']:.1f} s outside the cells, "
        f"{len(stretches)} stretches:"
    ]
    lines += [
        f"    RS {s['segment_id']:<8} {s['start_m']:8.1f} – {s['end_m']:8.1f} m  "
        f"{s['duration_s']:6.1f} s"
        for s in stretches[:shown]
    ]
    if len(stretches) > shown:
        lines.append(f"    … {len(stretches) - shown} more")
    return lines


def _pareto_lines(front: list[dict]) -> list[str]:
    """The Pareto front of duration vs uncovered time, fastest first."""
    if not front:
        return []
    lines = [f"  Pareto front    {len(front)} routes (duration, uncovered, RSs):"]
    lines += [
        f"    {i + 1:2d}. {r['trip_duration_s']:8.1f} s  {r['uncovered_s']:7.1f} s uncovered  "
        f"{len(r['segments'])} RSs"
        for i, r in enumerate(front)
    ]
    return lines
