"""Trips lost to restarts: kill -9 the router (and the fleet) while the fleet routes its trips.

usage: CCAV_ROOT=$PWD . scripts/env.sh && python scripts/bench_fleet_restarts.py
       [--scenario F] [--trips N] [--router-kills K] [--interval S] [--kill-fleet] [--no-retries]

Starts `ccav launch --simulate` (security on; default the small test grid) with `--trips` trips
per algorithm, at most 8 on the road at once (so that they are routed in many batches), waits
for the trips phase, then kills the router `--router-kills` times, `--interval` s apart (the
launcher restarts it each time), and with `--kill-fleet` the fleet once after that; waits for
the fleet's clean end and reads the recording: trips recorded (TripResult), those without a
route and the fleet's route_retries / route_retries_exhausted (/diagnostics). `--no-retries`
sets max_route_retries 0: the fleet as it was before it retried transient answers.
"""

from __future__ import annotations

import argparse
import collections
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import time

import yaml

REPO = pathlib.Path(__file__).resolve().parents[1]
SMALL_GRID = REPO / "tests" / "data" / "small_grid.yaml"


def child_running(launcher_pid: int, executable: str) -> int | None:
    """The launcher's child running `executable` (a woken warm standby took its node's name)."""
    children = pathlib.Path(f"/proc/{launcher_pid}/task/{launcher_pid}/children")
    for pid in map(int, children.read_text().split()):
        try:
            argv = pathlib.Path(f"/proc/{pid}/cmdline").read_bytes().decode().split("\0")
            comm = pathlib.Path(f"/proc/{pid}/comm").read_text().strip()
        except OSError:
            continue
        if any(a.endswith(executable) for a in argv[:2]) or (
            "--standby" in argv and comm == executable.removesuffix("_node")
        ):
            return pid
    return None


def wait_for_line(log: pathlib.Path, text: str, launcher: subprocess.Popen, timeout_s: float):
    deadline = time.monotonic() + timeout_s
    while text not in log.read_text():
        if launcher.poll() is not None or time.monotonic() > deadline:
            sys.exit(f"no {text!r} in {log} (launcher status {launcher.poll()})")
        time.sleep(0.2)


def recorded(bags: list[pathlib.Path]) -> tuple[collections.Counter, dict[str, str]]:
    """(trips by whether they found a route, "distinct" trips, the fleet's last /diagnostics)."""
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.serialization import deserialize_message

    from ccav_bringup.bag import iter_raw_messages
    from ccav_msgs.msg import TripResult

    trips: collections.Counter = collections.Counter()
    fleet: dict[str, str] = {}
    distinct = set()
    for bag in bags:
        for topic, _type, data, _log_ns, _publish_ns in iter_raw_messages(bag):
            if topic == "/ccav/trip_results":
                result = deserialize_message(data, TripResult)
                trips["routed" if result.route_found else "not routed"] += 1
                distinct.add((result.av_id, result.trip_id))
            elif topic == "/diagnostics":
                for status in deserialize_message(data, DiagnosticArray).status:
                    if status.name == "/ccav/fleet":
                        fleet = {kv.key: kv.value for kv in status.values}
    trips["distinct"] = len(distinct)
    return trips, fleet


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default=str(SMALL_GRID))
    parser.add_argument("--trips", type=int, default=25)
    parser.add_argument("--router-kills", type=int, default=3)
    parser.add_argument("--interval", type=float, default=4.0)
    parser.add_argument("--kill-fleet", action="store_true")
    parser.add_argument("--no-retries", action="store_true")
    arguments = parser.parse_args()
    from ccav_bringup.graph import default_params_file

    work = pathlib.Path(tempfile.mkdtemp(prefix="ccav_bench_restarts_"))
    params = yaml.safe_load(default_params_file().read_text())
    fleet = params["/ccav/fleet"]["ros__parameters"]
    fleet.update(trips_per_algorithm=arguments.trips, max_concurrent_trips=8)
    if arguments.no_retries:
        fleet["max_route_retries"] = 0
    (work / "params.yaml").write_text(yaml.safe_dump(params))
    log = work / "launcher.log"
    command = [sys.executable, "-m", "ccav_bringup.cli", "launch", "--simulate"]
    command += ["--scenario", arguments.scenario, "--params-file", str(work / "params.yaml")]
    command += ["--bag", str(work / "run.mcap"), "--verbose"]
    with open(log, "w") as output:
        launcher = subprocess.Popen(command, stdout=output, stderr=subprocess.STDOUT)
    try:
        wait_for_line(log, "trip pairs drawn", launcher, 900.0)
        kills = [("router_node", arguments.interval)] * arguments.router_kills
        kills += [("fleet_node", arguments.interval)] if arguments.kill_fleet else []
        for executable, interval_s in kills:
            time.sleep(interval_s)
            pid = child_running(launcher.pid, executable)
            if pid is None or launcher.poll() is not None:
                print(f"{executable}: not running (the fleet may be done already)")
                break
            os.kill(pid, signal.SIGKILL)
            print(f"killed {executable} (pid {pid})")
        status = launcher.wait(timeout=1800)
    finally:
        if launcher.poll() is None:
            launcher.send_signal(signal.SIGINT)
            launcher.wait(timeout=120)
    trips, diagnostics = recorded(sorted(work.glob("run*.mcap")))
    print(
        f"launcher status {status}; trips recorded {trips['routed'] + trips['not routed']} "
        f"({trips['distinct']} distinct) of {len(fleet['algorithms']) * arguments.trips} "
        f"planned: {trips['routed']} routed, {trips['not routed']} not routed; the last fleet's "
        f"route_retries {diagnostics.get('route_retries', '0')}, route_retries_exhausted "
        f"{diagnostics.get('route_retries_exhausted', '0')}, fleet_resumed "
        f"{diagnostics.get('fleet_resumed', '0')} (log: {log})"
    )
    return status


if __name__ == "__main__":
    sys.exit(main())
