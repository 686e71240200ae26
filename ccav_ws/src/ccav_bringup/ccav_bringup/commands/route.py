"""`ccav route`: one route query (in-process, or --live against the running graph), or --batch
FILE of JSON lines. Every argument is judged before any cell is built or node contacted."""

from __future__ import annotations

import argparse
import json
import sys

from ccav_bringup.commands.common import (
    InputError,
    add_scenario_argument,
    did_you_mean,
    gamma_argument,
    positive_float_argument,
    positive_int_argument,
    require_readable_file,
    require_ros_domain_id,
)
from ccav_bringup.commands.route_format import print_route, report_batch

SEED_MAX = 2**32 - 1  # GetRoute's seed is a uint32


def add_parser(commands: argparse._SubParsersAction) -> None:
    parser = commands.add_parser(
        "route",
        help="one route query (in-process, or --live against the running graph), "
        "or --batch FILE of JSON lines",
    )
    parser.add_argument("start", type=int, nargs="?", help="start intersection id")
    parser.add_argument("goal", type=int, nargs="?", help="goal intersection id")
    parser.add_argument(
        "--gamma", type=gamma_argument, help="Mbit/s (default: the scenario's gamma)"
    )
    parser.add_argument(
        "--algorithm",
        default="",
        help="a routing algorithm's name (`ccav algorithms` lists them; default two_layer)",
    )
    parser.add_argument("--seed", type=int, default=0, help=f"in [0, {SEED_MAX}] (default 0)")
    parser.add_argument(
        "--relax",
        action="store_true",
        help="lower gamma when no route exists (Remark 1; "
        "two_layer* only): retries on the scenario's lower gamma levels",
    )
    parser.add_argument(
        "--best-effort",
        action="store_true",
        help="where no fully covered route exists (NO_ROUTE), the route with the least time "
        "outside the cells, the fastest of those (BEST_EFFORT), with its uncovered stretches",
    )
    parser.add_argument(
        "--pareto",
        type=int,
        default=0,
        metavar="K",
        help="also up to K (at most 16) routes on the Pareto front of duration vs uncovered time",
    )
    parser.add_argument("--json", action="store_true", help="the answer as one JSON document")
    add_scenario_argument(parser)
    parser.add_argument(
        "--live",
        action="store_true",
        help="call /ccav/get_route of the running graph (gamma default: --scenario's); "
        "with --batch, /ccav/get_routes (one batch per --batch-size lines)",
    )
    parser.add_argument(
        "--timeout", type=positive_float_argument, default=10.0, help="--live: seconds to wait"
    )
    parser.add_argument(
        "--keys",
        metavar="DIR",
        help="--live: sign the requests as route client client_cli with DIR's keyring (a "
        "secure run's keys directory, <bag>.keys/, printed by ccav launch); without it the "
        "requests are anonymous, which a secure router refuses unless anonymous_clients is true",
    )
    parser.add_argument(
        "--batch",
        help="JSON lines {start, goal[, gamma_mbps][, algorithm][, seed][, id]}; '-' = stdin; "
        "each answer starts with the line's number (line) and its id; gamma_mbps defaults to "
        "the scenario's; the exit status is 0 when some line got a route",
    )
    parser.add_argument(
        "--batch-size",
        type=positive_int_argument,
        default=1000,
        help="--batch --live: requests per /ccav/get_routes call, each answered on one routing "
        "snapshot (at most the router's max_batch_routes)",
    )
    parser.set_defaults(handler=run)


def check_arguments(arguments: argparse.Namespace) -> None:
    """What can be judged from the arguments alone (InputError)."""
    from ccav_core.routing.best_effort import ParetoRoutesError, check_pareto_routes
    from ccav_core.routing.registry import ALGORITHMS

    try:
        check_pareto_routes(arguments.pareto)
    except ParetoRoutesError as error:
        raise InputError(f"route: --pareto: {error}") from None
    if arguments.batch and (arguments.best_effort or arguments.pareto):
        raise InputError("route: --best-effort and --pareto answer one query, not --batch")
    if not arguments.batch and (arguments.start is None or arguments.goal is None):
        raise InputError("route: give START and GOAL (or --batch FILE) (see `ccav route --help`)")
    if arguments.keys is not None:
        if not arguments.live:
            raise InputError("route: --keys signs --live requests; add --live")
        client_key(arguments.keys)
    if arguments.algorithm and arguments.algorithm not in ALGORITHMS:
        raise InputError(
            f"unknown algorithm {arguments.algorithm!r}; one of {list(ALGORITHMS)}"
            f"{did_you_mean(arguments.algorithm, ALGORITHMS)} (UNKNOWN_ALGORITHM)"
        )
    if not 0 <= arguments.seed <= SEED_MAX:
        raise InputError(f"route: --seed must be in [0, {SEED_MAX}], not {arguments.seed}")
    if arguments.batch and arguments.batch != "-":
        require_readable_file(arguments.batch)
    if arguments.live:
        from ccav_ros.runtime import DiscoveryRangeNotSet, require_discovery_range

        require_ros_domain_id()
        try:
            require_discovery_range()
        except DiscoveryRangeNotSet as error:
            raise InputError(str(error)) from None


def require_intersections(n_intersections: int, **ends: int) -> None:
    """Each end an RI id of the scenario's network (as the router words it)."""
    for name, value in ends.items():
        if not 0 <= value < n_intersections:
            status = f"UNKNOWN_{name.upper()}"
            raise InputError(
                f"{name} {value!r} is not an intersection id in [0, {n_intersections}) ({status})"
            )


def run(arguments: argparse.Namespace) -> int:
    from ccav_core.model.scenario import load_scenario

    check_arguments(arguments)
    scenario = load_scenario(arguments.scenario)  # ScenarioError: main
    if arguments.batch:
        source = sys.stdin if arguments.batch == "-" else open(arguments.batch)
        with source:
            lines = source.readlines()
        if not any(line.strip() for line in lines):
            raise InputError(f"route --batch {arguments.batch}: no query in it")
        if arguments.live:
            from ccav_bringup.commands.route_live import route_batch_live

            return route_batch_live(arguments, lines, scenario.gamma_mbps)
        return route_batch(scenario, lines)
    gamma = scenario.gamma_mbps if arguments.gamma is None else arguments.gamma
    if arguments.live:  # the graph may run another scenario: the router judges the RIs
        from ccav_bringup.commands.route_live import route_live

        return route_live(arguments, gamma)
    require_intersections(
        scenario.network.n_intersections, start=arguments.start, goal=arguments.goal
    )
    return route_offline(arguments, scenario, gamma)


def route_batch(scenario, lines: list[str]) -> int:
    """Each line answered on the model cells, one JSON document per line, in order."""
    from ccav_core import offline

    answers = []
    for answer in offline.answer_batch(scenario, lines, offline.cell_cache_dir()):
        answers.append(answer)
        print(json.dumps(answer), flush=True)
    return report_batch(answers)


def route_offline(arguments: argparse.Namespace, scenario, gamma_mbps: float) -> int:
    """One query on the scenario's model cells, in this process, on the maps it can use
    (``offline.query_gammas``). With the routing snapshot from the cell cache, its kernels run
    as Python (``kernels.interpreted``: the same answer; numba's import and the kernels'
    loading would take longer than the query)."""
    from ccav_core import offline
    from ccav_core.kernels import interpreted
    from ccav_core.routing.facade import route

    gammas = offline.query_gammas(scenario, gamma_mbps, arguments.relax)
    snapshot = offline.model_snapshot(scenario, gammas, offline.cell_cache_dir())
    with interpreted():
        result = route(
            snapshot,
            arguments.start,
            arguments.goal,
            gamma_mbps,
            arguments.algorithm,
            arguments.relax,
            arguments.seed,
            best_effort=arguments.best_effort,
            pareto_routes=arguments.pareto,
        )
    return print_route(offline.result_document(result), arguments)


def client_key(keys_dir: str) -> bytes:
    """The CLI's route-client key in ``keys_dir``'s keyring (InputError when there is none)."""
    import pathlib

    from ccav_core.trust import identities, key_files

    try:
        keyring = key_files.load_keyring(pathlib.Path(keys_dir) / key_files.KEYRING_FILE)
    except key_files.KeyFileError as error:
        raise InputError(f"route: --keys: {error}") from None
    key = keyring.clients.get(identities.CLI_CLIENT)
    if key is None:
        raise InputError(
            f"route: --keys {keys_dir}: no route client {identities.CLI_CLIENT} in its keyring "
            "(revoked, or keys made before route clients: ccav keys generate)"
        )
    return key
