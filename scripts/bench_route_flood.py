"""What a flood of GetRoute calls costs a legitimate route client (docs/security.md).

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_route_flood.py [--in-flight N]
       [--seconds T] [--flooders unsigned,keyed] [--domain ID]

Starts the router alone (security on, anonymous clients refused, fresh keys, the Manhattan
scenario) with every model cell map published to it, signed. A legitimate keyring client
(`client_cli`) asks one signed GetRoute for a covered pair every 0.1 s for --seconds (default
20), first with nothing else running (the same-run baseline), then beside each flooder of
--flooders, a process that keeps --in-flight (default 500, the trust review's) GetRoute calls
outstanding for as long, each answered call replaced at once:
- `unsigned`: requests without a client signature (what anyone on the domain can send);
- `keyed`: requests signed with another keyring client's key (`client_fleet`: a stolen client
  key), which the router serves within that client's routing budget.
Prints, per phase, the legitimate calls answered within 10 s and their response time (median,
p90, max), the flood's answered calls per second by status, the router's CPU and the load.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time
from collections import Counter

from bench_idle_cpu import CLOCK_TICKS_PER_S, cpu_ticks
from router_alone import publish_model_maps, start_router

ANSWER_WAIT_S = 10.0
CALL_PERIOD_S = 0.1

FLOODER = """
import collections, sys, time
import rclpy
from ccav_msgs.srv import GetRoute
from ccav_core.trust import key_files
from ccav_ros.message_signing import sign_client_request
mode, in_flight, seconds, start, goal, keys = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), \
    int(sys.argv[4]), int(sys.argv[5]), sys.argv[6]
key = key_files.load_keyring(keys).clients["client_fleet"] if mode == "keyed" else None
rclpy.init()
node = rclpy.create_node("bench_route_flooder")
client = node.create_client(GetRoute, "/ccav/get_route")
while not client.service_is_ready():
    rclpy.spin_once(node, timeout_sec=0.1)
print("ready", flush=True)
sys.stdin.readline()
statuses, outstanding = collections.Counter(), [0]
def send():
    request = GetRoute.Request(start_intersection=start, goal_intersection=goal, gamma_mbps=55.0)
    if key is not None:
        sign_client_request(request, "client_fleet", "/ccav/get_route", time.time_ns(), key)
    outstanding[0] += 1
    client.call_async(request).add_done_callback(done)
def done(future):
    outstanding[0] -= 1
    statuses[future.result().status] += 1
begun = time.monotonic()
while time.monotonic() < begun + seconds:
    while outstanding[0] < in_flight:
        send()
    rclpy.spin_once(node, timeout_sec=0.01)
print(" ".join(f"{s}:{n}" for s, n in sorted(statuses.items())), flush=True)
"""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--in-flight", type=int, default=500, help="flood calls kept outstanding")
    parser.add_argument("--seconds", type=float, default=20.0, help="each phase's duration [s]")
    parser.add_argument(
        "--flooders",
        default="unsigned,keyed",
        help="comma-separated flood kinds: unsigned, keyed",
    )
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 48)))
    arguments = parser.parse_args()
    flooders = [kind for kind in arguments.flooders.split(",") if kind]
    if not flooders or any(kind not in ("unsigned", "keyed") for kind in flooders):
        parser.error(f"--flooders: unsigned and/or keyed, not {arguments.flooders!r}")
    os.environ["ROS_DOMAIN_ID"] = str(arguments.domain)

    import rclpy
    import rclpy.executors

    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps
    from ccav_core.trust import identities, key_files
    from ccav_msgs.srv import GetRoute
    from ccav_ros.message_signing import sign_client_request

    scenario = load_scenario()
    maps = model_cell_maps(scenario, scenario.gamma_levels_mbps)
    directory = pathlib.Path(tempfile.mkdtemp(prefix="ccav_bench_route_flood_"))
    keys = key_files.provision(directory / "keys", [], range(len(scenario.bs_xy_m)))
    keyring_path = keys / key_files.KEYRING_FILE
    client_key = key_files.load_keyring(keyring_path).clients[identities.CLI_CLIENT]
    ratemap_key = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap"))
    parameters = {"security": "on", "keys_dir": str(keys), "anonymous_clients": False}
    router = start_router(directory, parameters)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=arguments.domain)
    node = rclpy.create_node("bench_route_flood", context=context)
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    results: list[tuple[str, list[tuple[float, int] | None], str, float]] = []
    flooder = None
    try:
        publish_model_maps(node, scenario, maps, ratemap_key)
        cell = next(c for c in maps[1].cells if len(c.intersections) >= 2)
        start, goal = (int(i) for i in sorted(cell.intersections)[:2])
        client = node.create_client(GetRoute, "/ccav/get_route")

        def until(predicate, limit_s: float) -> bool:
            ends = time.monotonic() + limit_s
            while time.monotonic() < ends:
                if predicate():
                    return True
                executor.spin_once(timeout_sec=0.005)
            return False

        def signed_call():
            request = GetRoute.Request(
                start_intersection=start, goal_intersection=goal, gamma_mbps=55.0
            )
            sign_client_request(
                request, identities.CLI_CLIENT, "/ccav/get_route", time.time_ns(), client_key
            )
            future = client.call_async(request)
            future.add_done_callback(lambda f: setattr(f, "answered_s", time.monotonic()))
            return future

        until(client.service_is_ready, 60.0)
        first = signed_call()  # the router routes once its maps are in: wait for an OK
        while not (
            until(first.done, ANSWER_WAIT_S)
            and first.result().status == GetRoute.Response.STATUS_OK
        ):
            first = signed_call()

        def legitimate() -> list[tuple[float, int] | None]:
            """(response time, status) of signed calls sent every CALL_PERIOD_S for --seconds
            (None: no answer within ANSWER_WAIT_S)."""
            calls: list[tuple[float, object]] = []
            began = time.monotonic()
            while time.monotonic() < began + arguments.seconds:
                due = began + len(calls) * CALL_PERIOD_S
                until(lambda due=due: time.monotonic() >= due, CALL_PERIOD_S)
                calls.append((time.monotonic(), signed_call()))
            until(lambda: all(hasattr(f, "answered_s") for _, f in calls), ANSWER_WAIT_S)
            return [
                (f.answered_s - sent, f.result().status)
                if hasattr(f, "answered_s") and f.answered_s - sent <= ANSWER_WAIT_S
                else None
                for sent, f in calls
            ]

        ticks, began = cpu_ticks(router.pid), time.monotonic()
        baseline = legitimate()
        cpu = (cpu_ticks(router.pid) - ticks) / CLOCK_TICKS_PER_S / (time.monotonic() - began)
        results.append(("no flood (baseline)", baseline, "", cpu))
        for kind in flooders:
            flooder = subprocess.Popen(
                [sys.executable, "-c", FLOODER, kind, str(arguments.in_flight),
                 str(arguments.seconds), str(start), str(goal), str(keyring_path)],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                text=True,
            )  # fmt: skip
            assert flooder.stdout.readline().strip() == "ready"
            flooder.stdin.write("go\n")
            flooder.stdin.flush()
            ticks, began = cpu_ticks(router.pid), time.monotonic()
            times = legitimate()
            cpu = (cpu_ticks(router.pid) - ticks) / CLOCK_TICKS_PER_S / (time.monotonic() - began)
            statuses = flooder.stdout.readline().strip()
            flooder.wait(timeout=60)
            flooder = None
            results.append((f"{arguments.in_flight} {kind} calls in flight", times, statuses, cpu))
    finally:
        if flooder is not None:
            flooder.kill()
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
        router.terminate()
        router.wait(timeout=30)

    def summary(calls: list[tuple[float, int] | None]) -> str:
        ok = sorted(c[0] for c in calls if c is not None and c[1] == GetRoute.Response.STATUS_OK)
        others = Counter(
            c[1] for c in calls if c is not None and c[1] != GetRoute.Response.STATUS_OK
        )
        unanswered = sum(c is None for c in calls)
        text = f"{len(ok)} of {len(calls)} answered OK"
        if ok:
            p90 = ok[min(len(ok) - 1, int(0.9 * len(ok)))]
            text += (
                f", response median {1e3 * statistics.median(ok):.1f} ms, p90 {1e3 * p90:.1f}, "
                f"max {1e3 * ok[-1]:.1f} ms"
            )
        if others:
            text += ", other statuses " + " ".join(f"{s}:{n}" for s, n in sorted(others.items()))
        return text + (
            f", {unanswered} unanswered within {ANSWER_WAIT_S:g} s" if unanswered else ""
        )

    print(f"router alone, Manhattan, security on, anonymous clients refused; load "
          f"{os.getloadavg()[0]:.1f}")  # fmt: skip
    for label, times, statuses, cpu in results:
        flood = f"; flood answers by status {statuses}" if statuses else ""
        print(f"  {label}: {summary(times)}; router CPU {100 * cpu:.0f} % of a core{flood}")
    print(f"  router counters: see {directory / 'router.log'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
