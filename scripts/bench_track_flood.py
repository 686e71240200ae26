"""What a flood of unsigned TrackRoute goals costs a legitimate AV (docs/security.md).

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_track_flood.py [--rate R]
       [--seconds T] [--goals N] [--resend-s S] [--domain ID]

Starts the router alone (security on, fresh keys, the Manhattan scenario) with every model cell
map published to it, signed. A flooder process sends unsigned TrackRoute goals at --rate per
second (default 338, the trust review's) for --seconds (default 40) and never asks for their
results; meanwhile one keyring AV sends --goals (default 30) signed goals, one a second, each
for a covered pair, and cancels each once it is answered; with --resend-s S it sends a goal
again (signed anew) when no response came within S s, as the fleet does after its
`track_goal_timeout_s`. Prints the legitimate goals answered (goal response within 10 s of the
first send), their response time (median, max) and resends, the same without the flood (first,
as the same-run baseline), the router's CPU over the flood, and the goals the flooder sent and
got answered.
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

import numpy as np
from bench_idle_cpu import CLOCK_TICKS_PER_S, cpu_ticks
from router_alone import publish_model_maps, start_router

ANSWER_WAIT_S = 10.0

FLOODER = """
import sys, time
import rclpy
from rclpy.action import ActionClient
from ccav_msgs.action import TrackRoute
rate, seconds, start, goal = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
rclpy.init()
node = rclpy.create_node("bench_track_flooder")
client = ActionClient(node, TrackRoute, "/ccav/track_route")
while not client.server_is_ready():
    rclpy.spin_once(node, timeout_sec=0.1)
print("ready", flush=True)
sys.stdin.readline()
sent, answered, begun = 0, [0], time.monotonic()
while time.monotonic() < begun + seconds:
    due = int((time.monotonic() - begun) * rate)
    while sent < due:
        goal_message = TrackRoute.Goal(start_intersection=start, goal_intersection=goal,
                                       gamma_mbps=55.0, av_id="mallory", trip_id=sent)
        client.send_goal_async(goal_message).add_done_callback(
            lambda _f: answered.__setitem__(0, answered[0] + 1))
        sent += 1
    rclpy.spin_once(node, timeout_sec=0.001)
print(f"sent {sent} answered {answered[0]}", flush=True)
"""


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--rate", type=float, default=338.0, help="unsigned goals per second")
    parser.add_argument("--seconds", type=float, default=40.0, help="flood duration [s]")
    parser.add_argument("--goals", type=int, default=30, help="legitimate goals (one a second)")
    parser.add_argument(
        "--resend-s",
        type=float,
        default=0.0,
        help="send a legitimate goal again after this long without a response (0: never)",
    )
    parser.add_argument("--domain", type=int, default=int(os.environ.get("ROS_DOMAIN_ID", 48)))
    arguments = parser.parse_args()
    os.environ["ROS_DOMAIN_ID"] = str(arguments.domain)

    import rclpy
    import rclpy.executors
    from rclpy.action import ActionClient

    from ccav_core.model.scenario import load_scenario
    from ccav_core.offline import model_cell_maps
    from ccav_core.trust import identities, key_files, replay
    from ccav_msgs.action import TrackRoute
    from ccav_ros.message_signing import mac_av_message

    scenario = load_scenario()
    maps = model_cell_maps(scenario, scenario.gamma_levels_mbps)
    directory = pathlib.Path(tempfile.mkdtemp(prefix="ccav_bench_track_flood_"))
    keys = key_files.provision(
        directory / "keys", identities.av_ids(1), range(len(scenario.bs_xy_m))
    )
    keyring = key_files.load_keyring(keys / key_files.KEYRING_FILE)
    av_id = next(iter(keyring.avs))
    ratemap_key = key_files.load_signing_key(key_files.signing_key_path(keys, "ratemap"))
    parameters = {"security": "on", "keys_dir": str(keys), "anonymous_clients": True}
    router = start_router(directory, parameters)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=arguments.domain)
    node = rclpy.create_node("bench_track_flood", context=context)
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    flooder = None
    try:
        publish_model_maps(node, scenario, maps, ratemap_key)
        cell = next(c for c in maps[1].cells if len(c.intersections) >= 2)
        start, goal = (int(i) for i in sorted(cell.intersections)[:2])
        client = ActionClient(node, TrackRoute, "/ccav/track_route")
        while not client.server_is_ready():
            executor.spin_once(timeout_sec=0.1)
        sequence = replay.SequenceCounter()

        def until(predicate, limit_s: float) -> bool:
            ends = time.monotonic() + limit_s
            while time.monotonic() < ends:
                if predicate():
                    return True
                executor.spin_once(timeout_sec=0.01)
            return False

        resends = [0]

        def send_signed(message: TrackRoute.Goal):
            mac_av_message(message, av_id, sequence.next(), keyring.avs[av_id])
            return client.send_goal_async(message)

        def legitimate(goals: int) -> list[float | None]:
            """Response times of ``goals`` signed goals sent one a second (None: unanswered),
            each sent again every --resend-s without a response; every accepted send is
            cancelled."""
            times: list[float | None] = []
            for _ in range(goals):
                began = time.monotonic()
                message = TrackRoute.Goal(
                    start_intersection=start,
                    goal_intersection=goal,
                    gamma_mbps=55.0,
                    av_id=av_id,
                    trip_id=int(time.time_ns()),
                )
                futures = [send_signed(message)]
                answered = None
                while answered is None and time.monotonic() - began < ANSWER_WAIT_S:
                    wait_s = ANSWER_WAIT_S - (time.monotonic() - began)
                    if arguments.resend_s > 0:
                        wait_s = min(wait_s, arguments.resend_s)
                    if until(lambda sent=futures: any(f.done() for f in sent), wait_s):
                        answered = time.monotonic() - began
                    elif time.monotonic() - began < ANSWER_WAIT_S:
                        futures.append(send_signed(message))
                        resends[0] += 1
                times.append(answered)
                until(lambda: False, max(0.0, 1.0 - (time.monotonic() - began)))
                for future in futures:
                    future.add_done_callback(
                        lambda f: f.result().accepted and f.result().cancel_goal_async()
                    )
            return times

        # the first route needs the maps: wait until a goal is accepted with a route
        until(lambda: False, 2.0)
        baseline = legitimate(min(10, arguments.goals))
        flooder = subprocess.Popen(
            [sys.executable, "-c", FLOODER, str(arguments.rate), str(arguments.seconds),
             str(start), str(goal)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )  # fmt: skip
        assert flooder.stdout.readline().strip() == "ready"
        flooder.stdin.write("go\n")
        flooder.stdin.flush()
        ticks, began = cpu_ticks(router.pid), time.monotonic()
        flooded = legitimate(arguments.goals)
        router_cpu = (
            (cpu_ticks(router.pid) - ticks) / CLOCK_TICKS_PER_S / (time.monotonic() - began)
        )
        flood_line = flooder.stdout.readline().strip()
    finally:
        if flooder is not None:
            flooder.kill()
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
        router.terminate()
        router.wait(timeout=30)

    def summary(times: list[float | None]) -> str:
        answered = [t for t in times if t is not None]
        if not answered:
            return f"0 of {len(times)} answered"
        return (
            f"{len(answered)} of {len(times)} answered, response median "
            f"{1e3 * statistics.median(answered):.0f} ms, max {1e3 * max(answered):.0f} ms"
        )

    print(f"router alone, Manhattan, security on; load {os.getloadavg()[0]:.1f}")
    print(f"  no flood (baseline): {summary(baseline)}")
    resent = f", resend after {arguments.resend_s:g} s" if arguments.resend_s > 0 else ""
    print(
        f"  {arguments.rate:g} unsigned goals/s: {summary(flooded)}{resent} "
        f"({resends[0]} resends, baseline included)"
    )
    print(
        f"  router CPU during the flood: {100 * router_cpu:.0f} % of a core; flooder: {flood_line}"
    )
    print(f"  router counters: see {directory / 'router.log'}")
    return 0 if np.isfinite(router_cpu) else 1


if __name__ == "__main__":
    sys.exit(main())
