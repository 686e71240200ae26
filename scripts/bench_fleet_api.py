"""Batch routing throughput: /ccav/get_routes vs single /ccav/get_route calls, graph running.

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_fleet_api.py [--seconds S]
       [--batch N] [--scenario F] [--domain ID] [--phase {survey,trips}] [--router-alone]
       [--message-costs]

Starts `ccav launch --simulate --insecure` (the whole graph with the fleet driving; default the
Manhattan scenario) on its own ROS domain, waits until the router answers on a gamma-55 cell map
(--phase trips: also until the fleet has finished its survey and drives trips, with enough trips
configured to last the whole run; default survey: the start-up survey drive, 2.2 M rate reports
in about 100 s, is still on). --router-alone starts the router alone instead (security off, the
client budget lifted so that no request is deferred), fed the scenario's model cell maps: the
batch service without the graph's other processes on the 2 cores. Then it takes one live answer
of --batch requests without and one with paths, and starts an empty-handler server process
(GetRoutes and GetRoute servers that route nothing: GetRoutes answers every call with the live
answer of the same kind, so its response has the router's type and size; GetRoute a default
response), and, for --seconds each, from this process (one client): GetRoutes batches of --batch
requests (without and with paths) to the router and to the empty handler, and sequential single
GetRoute calls to both; then the same routes in this process on the model cells, one core
(ccav_core.routing.facade.route one at a time, and route_many on batches of --batch, as the
batch service routes them: the routing's own cost). Starts and goals are random RIs inside the
gamma-55 cells (from the cell map topic). Prints routes/s per case, the share of a live batch's
round trip spent routing in the router (planning_time_s), and the ratios batch / single, live /
empty handler of the same type and size and live / in process, all from this one run, and the
load average.

--message-costs (no graph): the per-route cost of each step of a batch in this process, on the
model cells — routing, building the answer columns, serialising and parsing request and answer,
decoding the answers to RouteResults — so the routing is compared with the message handling.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

GAMMA_MBPS = 55.0
ANSWER_FILES = {False: "with_paths.cdr", True: "without_paths.cdr"}  # by omit_paths


def empty_server(answers: pathlib.Path) -> None:
    """GetRoutes and GetRoute servers under /bench that route nothing: GetRoutes answers with the
    router's answer of the same kind held in ``answers`` (serialised, with and without paths)."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.serialization import deserialize_message

    from ccav_msgs.srv import GetRoute, GetRoutes
    from ccav_ros.qos import SERVICE_QOS

    canned = {
        omit: deserialize_message((answers / ANSWER_FILES[omit]).read_bytes(), GetRoutes.Response)
        for omit in (False, True)
    }
    rclpy.init()
    node = rclpy.create_node("bench_empty_handler", namespace="/bench")
    node.create_service(
        GetRoutes, "get_routes", lambda r, _response: canned[r.omit_paths], qos_profile=SERVICE_QOS
    )
    node.create_service(
        GetRoute, "get_route", lambda _req, response: response, qos_profile=SERVICE_QOS
    )
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()


def save_live_answers(node, client, rng, ris, size: int, directory: pathlib.Path) -> None:
    """One live answer to a batch of ``size`` requests without and one with paths, serialised
    into ``directory`` (the empty handler's answers)."""
    from rclpy.serialization import serialize_message

    from ccav_msgs.srv import GetRoutes

    for omit, name in ANSWER_FILES.items():
        answer = call(
            node, client, GetRoutes.Request(requests=requests(rng, ris, size), omit_paths=omit)
        )
        if answer is None or answer.status != GetRoutes.Response.STATUS_OK:
            raise SystemExit(f"no live answer to a batch of {size} for the empty handler")
        (directory / name).write_bytes(serialize_message(answer))


def start_router_alone(node, directory: pathlib.Path, scenario: str | None) -> subprocess.Popen:
    """The router alone (security off, no client budget), fed the scenario's model cell maps
    from ``node`` (kept: their publishers are transient local)."""
    from router_alone import start_router

    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps
    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.conversions import cell_map_to_msg, gamma_topic
    from ccav_ros.qos import MAP_QOS

    loaded = load_scenario(scenario)
    parameters = {"security": "off", "client_work_rate": 1000.0, "client_work_burst_s": 86400.0}
    if scenario:
        parameters["scenario"] = scenario
    router = start_router(directory, parameters)
    for cell_map in model_cell_maps(loaded, loaded.gamma_levels_mbps):
        publisher = node.create_publisher(
            GammaCellMap, f"/ccav/{gamma_topic(cell_map.gamma_mbps)}", MAP_QOS
        )
        publisher.publish(
            cell_map_to_msg(cell_map, node.get_clock().now().to_msg(), loaded.bin_length_m, 0)
        )
    return router


def covered_intersections(node, timeout_s: float) -> np.ndarray:
    """RIs inside the gamma-55 cells, from the (transient-local) cell map topic."""
    import rclpy

    from ccav_msgs.msg import GammaCellMap
    from ccav_ros.conversions import gamma_topic
    from ccav_ros.qos import MAP_QOS

    got: list[GammaCellMap] = []
    node.create_subscription(GammaCellMap, f"/ccav/{gamma_topic(GAMMA_MBPS)}", got.append, MAP_QOS)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.2)
        if got and any(len(c.intersection_ids) for c in got[-1].cells):
            return np.unique(np.concatenate([c.intersection_ids for c in got[-1].cells]))
    raise SystemExit(f"no gamma-{GAMMA_MBPS:g} cell map within {timeout_s:g} s")


def wait_for_fleet_phase(node, phase: str, timeout_s: float) -> None:
    """Until the fleet's /diagnostics status reports ``phase``."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray

    seen: list[str] = []

    def on_diagnostics(message: DiagnosticArray) -> None:
        for status in message.status:
            if status.name.endswith("fleet"):
                seen.extend(v.value for v in status.values if v.key == "phase")

    subscription = node.create_subscription(DiagnosticArray, "/diagnostics", on_diagnostics, 100)
    deadline = time.monotonic() + timeout_s
    while phase not in seen:
        if time.monotonic() > deadline:
            raise SystemExit(f"the fleet did not reach phase {phase!r} within {timeout_s:g} s")
        rclpy.spin_once(node, timeout_sec=0.2)
    node.destroy_subscription(subscription)


def long_trips_params(directory: pathlib.Path) -> pathlib.Path:
    """The default parameter file with enough trips for the fleet to drive during the whole run."""
    import yaml

    from ccav_bringup.graph import default_params_file

    parameters = yaml.safe_load(default_params_file().read_text())
    fleet = parameters["/ccav/fleet"]["ros__parameters"]
    fleet["trips_per_algorithm"] = 100_000
    path = directory / "long_trips.params.yaml"
    path.write_text(yaml.safe_dump(parameters))
    return path


def requests(rng, ris: np.ndarray, count: int):
    from ccav_ros.route_batch import request_columns

    pairs = rng.choice(ris, size=(count, 2))
    return request_columns(pairs[:, 0], pairs[:, 1], np.full(count, GAMMA_MBPS))


def call(node, client, request, timeout_s: float = 30.0):
    import rclpy

    future = client.call_async(request)
    rclpy.spin_until_future_complete(node, future, timeout_sec=timeout_s)
    if not future.done():
        client.remove_pending_request(future)
        return None
    return future.result()


def batches_per_s(node, client, rng, ris, size: int, seconds: float, paths: bool):
    """(routes/s, share answered OK, failed calls, share of the time the server spent routing)
    of back-to-back batches for `seconds` (answers decoded as the fleet does)."""
    from ccav_msgs.srv import GetRoutes
    from ccav_ros.route_batch import columns_of_response

    routes, ok, failed, server_s, began = 0, 0, 0, 0.0, time.perf_counter()
    while time.perf_counter() - began < seconds:
        answer = call(
            node, client, GetRoutes.Request(requests=requests(rng, ris, size), omit_paths=not paths)
        )
        if answer is None or answer.status != GetRoutes.Response.STATUS_OK:
            failed += 1
            continue
        results = columns_of_response(answer.responses).results()
        routes += len(results)
        ok += sum(r.status == 0 for r in results)
        server_s += answer.planning_time_s
    elapsed_s = time.perf_counter() - began
    return routes / elapsed_s, ok / max(routes, 1), failed, server_s / elapsed_s


def in_process_per_s(scenario: str | None, rng, ris, seconds: float, batch: int = 0):
    """(routes/s, share OK) on the model cells, here, of ccav_core.routing.facade.route one
    query at a time, or with ``batch`` of route_many (what the router's batch service calls)."""
    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_snapshot
    from ccav_core.routing.facade import route, route_many

    snapshot = model_snapshot(load_scenario(scenario), [GAMMA_MBPS])
    routes, ok, began = 0, 0, time.perf_counter()
    while time.perf_counter() - began < seconds:
        if batch:
            pairs = rng.choice(ris, size=(batch, 2)).tolist()
            answers = route_many(snapshot, [(s, g, GAMMA_MBPS, "") for s, g in pairs])
            routes += len(answers)
            ok += int((answers.status == 0).sum())
        else:
            s, g = (int(v) for v in rng.choice(ris, size=2))
            routes += 1
            ok += route(snapshot, s, g, GAMMA_MBPS).status == 0
    return routes / (time.perf_counter() - began), ok / max(routes, 1), 0, 1.0


def singles_per_s(node, client, rng, ris, seconds: float):
    """(calls/s, share answered OK) of sequential single calls for `seconds`."""
    from ccav_msgs.srv import GetRoute

    calls, ok, failed, server_s, began = 0, 0, 0, 0.0, time.perf_counter()
    while time.perf_counter() - began < seconds:
        s, g = (int(v) for v in rng.choice(ris, size=2))
        answer = call(
            node,
            client,
            GetRoute.Request(start_intersection=s, goal_intersection=g, gamma_mbps=GAMMA_MBPS),
        )
        if answer is None:
            failed += 1
            continue
        calls += 1
        ok += answer.status == 0
        server_s += answer.planning_time_s
    elapsed_s = time.perf_counter() - began
    return calls / elapsed_s, ok / max(calls, 1), failed, server_s / elapsed_s


def message_costs(scenario: str | None, size: int) -> None:
    """Best of 3, per route, of each step of one batch of `size` random covered queries."""
    from rclpy.serialization import deserialize_message, serialize_message

    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps, model_snapshot
    from ccav_core.routing.batch import SegmentShapes, columns_of
    from ccav_core.routing.facade import route, route_many
    from ccav_msgs.srv import GetRoutes
    from ccav_ros.route_batch import columns_of_response, response_columns

    loaded = load_scenario(scenario)
    snapshot = model_snapshot(loaded, [GAMMA_MBPS])
    cells = model_cell_maps(loaded, [GAMMA_MBPS])[0].cells
    ris = np.unique(np.concatenate([c.intersections.ids for c in cells]))
    rng = np.random.default_rng(7)
    request = GetRoutes.Request(requests=requests(rng, ris, size))
    pairs = list(zip(request.requests.start_intersection, request.requests.goal_intersection))
    results = [route(snapshot, s, g, GAMMA_MBPS) for s, g in pairs]
    shapes = SegmentShapes.of(loaded.network)
    table = columns_of(results)
    response = GetRoutes.Response(responses=response_columns(table, shapes.polylines(table)))
    request_bytes, response_bytes = serialize_message(request), serialize_message(response)
    steps = {
        "route() per request": lambda: [route(snapshot, s, g, GAMMA_MBPS) for s, g in pairs],
        "route_many() on the batch": lambda: route_many(
            snapshot, [(s, g, GAMMA_MBPS, "") for s, g in pairs]
        ),
        "build request columns": lambda: requests(rng, ris, size),
        "serialise request": lambda: serialize_message(request),
        "parse request": lambda: deserialize_message(request_bytes, GetRoutes.Request),
        "answer columns (with paths)": lambda: response_columns(
            columns_of(results), shapes.polylines(table)
        ),
        "serialise answer": lambda: serialize_message(response),
        "parse answer": lambda: deserialize_message(response_bytes, GetRoutes.Response),
        "decode answers to RouteResults": lambda: columns_of_response(response.responses).results(),
    }
    print(
        f"per route, batches of {size} ({len(request_bytes) / size:.0f} B request, "
        f"{len(response_bytes) / size:.0f} B answer per route)"
    )
    for name, step in steps.items():
        best_s = min(_timed(step) for _ in range(3))
        print(f"{name:<34} {best_s / size * 1e6:>9.2f} us")


def _timed(step) -> float:
    began = time.perf_counter()
    step()
    return time.perf_counter() - began


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--seconds", type=float, default=5.0, help="per case")
    parser.add_argument("--batch", type=int, default=1000, help="requests per GetRoutes call")
    parser.add_argument("--scenario", help="scenario YAML (default: Manhattan)")
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 44)))
    parser.add_argument("--startup-timeout", type=float, default=600.0, help="s, for cells")
    parser.add_argument(
        "--phase", choices=("survey", "trips"), default="survey", help="see above (default survey)"
    )
    parser.add_argument(
        "--router-alone", action="store_true", help="the router alone on the model maps (above)"
    )
    parser.add_argument("--empty-server", type=pathlib.Path, help=argparse.SUPPRESS)
    parser.add_argument("--message-costs", action="store_true", help="see above; no graph")
    arguments = parser.parse_args()
    if arguments.message_costs:
        message_costs(arguments.scenario, arguments.batch)
        return
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    os.environ["ROS_DOMAIN_ID"] = str(arguments.domain)
    if arguments.empty_server:
        empty_server(arguments.empty_server)
        return
    import rclpy

    from ccav_msgs.srv import GetRoute, GetRoutes
    from ccav_ros.qos import SERVICE_QOS

    with tempfile.TemporaryDirectory(prefix="ccav_bench_fleet_api_") as directory:
        rclpy.init()
        node = rclpy.create_node("bench_fleet_api")
        processes = [start_graph(arguments, node, pathlib.Path(directory))]
        try:
            if arguments.phase == "trips" and not arguments.router_alone:
                wait_for_fleet_phase(node, "trips", arguments.startup_timeout)  # converged cells
            ris = covered_intersections(node, arguments.startup_timeout)
            live_batch = node.create_client(GetRoutes, "/ccav/get_routes", qos_profile=SERVICE_QOS)
            live_single = node.create_client(GetRoute, "/ccav/get_route", qos_profile=SERVICE_QOS)
            rng = np.random.default_rng(7)
            ready(node, [live_batch, live_single], rng, ris)
            save_live_answers(node, live_batch, rng, ris, arguments.batch, pathlib.Path(directory))
            processes.append(
                subprocess.Popen([sys.executable, __file__, "--empty-server", directory])
            )
            empty_batch = node.create_client(
                GetRoutes, "/bench/get_routes", qos_profile=SERVICE_QOS
            )
            empty_single = node.create_client(GetRoute, "/bench/get_route", qos_profile=SERVICE_QOS)
            ready(node, [empty_batch, empty_single], rng, ris, arguments.batch)
            graph = "the router alone" if arguments.router_alone else "graph running"
            print(
                f"{len(ris)} RIs inside the gamma-{GAMMA_MBPS:g} cells; {arguments.seconds:g} s "
                f"per case; batches of {arguments.batch}; {graph} (fleet phase at the "
                f"start: {arguments.phase}); load {load()}"
            )
            router_pid = (
                processes[0].pid
                if arguments.router_alone
                else descendant(processes[0].pid, "__node:=router\0")
            )
            servers = {"live": router_pid, "empty": processes[1].pid}
            print(
                f"{'case':<44} {'routes/s':>10} {'OK':>6} {'failed':>6} {'routing':>8} "
                f"{'server CPU us/route':>20} {'client':>7}"
            )
            rows, cpu_us = {}, {}

            def batches(client, paths: bool):
                return lambda: batches_per_s(
                    node, client, rng, ris, arguments.batch, arguments.seconds, paths
                )

            for name, run in (
                ("GetRoutes batch, live, no paths", batches(live_batch, False)),
                ("GetRoutes batch, empty handler, no paths", batches(empty_batch, False)),
                ("GetRoutes batch, live, with paths", batches(live_batch, True)),
                ("GetRoutes batch, empty handler, with paths", batches(empty_batch, True)),
                (
                    "GetRoute single calls, live",
                    lambda: singles_per_s(node, live_single, rng, ris, arguments.seconds),
                ),
                (
                    "GetRoute single calls, empty handler",
                    lambda: singles_per_s(node, empty_single, rng, ris, arguments.seconds),
                ),
                (
                    "route() in process (one core)",
                    lambda: in_process_per_s(arguments.scenario, rng, ris, arguments.seconds),
                ),
                (
                    "route_many() in process (one core)",
                    lambda: in_process_per_s(
                        arguments.scenario, rng, ris, arguments.seconds, arguments.batch
                    ),
                ),
            ):
                server = next((pid for kind, pid in servers.items() if f" {kind}" in name), None)
                server_began_s, client_began_s = cpu_s(server), time.process_time()
                began_s = time.perf_counter()
                rate, ok, failed, routing = rows[name] = run()
                routes = max(rate * (time.perf_counter() - began_s), 1.0)
                server_us = 1e6 * (cpu_s(server) - server_began_s) / routes
                client_us = 1e6 * (time.process_time() - client_began_s) / routes
                cpu_us[name] = server_us + client_us
                cpu = f"{server_us:>20,.0f} {client_us:>7,.0f}" if server else f"{'-':>20} {'-':>7}"
                print(f"{name:<44} {rate:>10,.0f} {ok:>6.1%} {failed:>6} {routing:>8.0%} {cpu}")
            rate = {name: row[0] for name, row in rows.items()}
            batch_rate = rate["GetRoutes batch, live, no paths"]
            paths_rate = rate["GetRoutes batch, live, with paths"]
            print(
                f"ratios: live batch / empty handler, no paths "
                f"{batch_rate / rate['GetRoutes batch, empty handler, no paths']:.2f}, with paths "
                f"{paths_rate / rate['GetRoutes batch, empty handler, with paths']:.2f}; "
                f"live batch / live single {batch_rate / rate['GetRoute single calls, live']:.1f}x; "
                f"live single / empty single handler "
                f"{rate['GetRoute single calls, live'] / rate['GetRoute single calls, empty handler']:.2f}; "
                f"with paths / without {paths_rate / batch_rate:.2f}; "
                f"live batch / route_many in process "
                f"{batch_rate / rate['route_many() in process (one core)']:.2f}; load {load()}"
            )
            no_paths, paths = (
                cpu_us[f"GetRoutes batch, live, {kind}"]
                / cpu_us[f"GetRoutes batch, empty handler, {kind}"]
                for kind in ("no paths", "with paths")
            )
            print(
                "CPU per route (server + this client), live / empty handler: "
                f"no paths {no_paths:.2f}x, with paths {paths:.2f}x"
            )
            print(
                "routing: share of the wall time the server spent answering (planning_time_s; "
                "the empty handler repeats the live answer's); server CPU: /proc/<pid>/stat"
            )
        finally:
            node.destroy_node()
            rclpy.shutdown()
            for process in processes:
                process.send_signal(signal.SIGINT)
            for process in processes:
                try:
                    process.wait(timeout=60)
                except subprocess.TimeoutExpired:
                    process.kill()


def start_graph(arguments, node, directory: pathlib.Path) -> subprocess.Popen:
    """The graph (`ccav launch --simulate`) or, with --router-alone, the router alone."""
    if arguments.router_alone:
        return start_router_alone(node, directory, arguments.scenario)
    command = [sys.executable, "-m", "ccav_bringup.cli", "launch", "--simulate"]
    command += ["--insecure", "--bag", str(directory / "bench.mcap")]
    if arguments.scenario:
        command += ["--scenario", arguments.scenario]
    if arguments.phase == "trips":
        command += ["--params-file", str(long_trips_params(directory))]
    log = open(directory / "launch.log", "w")
    return subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)


def ready(node, clients, rng, ris, size: int = 10, timeout_s: float = 600.0) -> None:
    """Until every client's service is up and its batches are answered with routes (the router
    has built its snapshot), one warm-up second each (the reply paths are matched)."""
    from ccav_msgs.srv import GetRoutes

    deadline = time.monotonic() + timeout_s
    for client in clients:
        if not client.wait_for_service(timeout_sec=60):
            raise SystemExit(f"{client.srv_name} not available")
        if client.srv_type is not GetRoutes:
            singles_per_s(node, client, rng, ris, 1.0)
            continue
        while batches_per_s(node, client, rng, ris, size, 1.0, False)[1] < 0.5:
            if time.monotonic() > deadline:
                raise SystemExit(f"{client.srv_name}: no routes within {timeout_s:g} s")


def cpu_s(pid: int | None) -> float:
    """User + system CPU seconds of process ``pid`` so far (0 for None), from /proc."""
    if pid is None:
        return 0.0
    fields = pathlib.Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def descendant(pid: int, name: str) -> int | None:
    """The process below ``pid`` whose command line holds ``name`` (None: none)."""
    for stat in pathlib.Path("/proc").glob("[0-9]*/stat"):
        try:
            command = (stat.parent / "cmdline").read_bytes().decode(errors="replace")
            parent = int(stat.read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, ValueError):
            continue
        while name in command and parent > 1:
            if parent == pid:
                return int(stat.parent.name)
            try:
                parent = int(
                    (pathlib.Path("/proc") / str(parent) / "stat")
                    .read_text()
                    .rsplit(")", 1)[1]
                    .split()[1]
                )
            except (OSError, ValueError):
                break
    return None


def load() -> str:
    return "/".join(f"{v:.1f}" for v in os.getloadavg())


if __name__ == "__main__":
    main()
