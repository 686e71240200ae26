"""What the live web view costs the graph, and what it sends: CPU with 0, 1 and 5 viewers.

Starts `ccav demo --view PORT` (Manhattan, --sim-rate low so the trips phase lasts), waits
until the page's state layer holds AVs (the trips run), then cycles 0, 1 and 5 viewers
(WebSocket clients that read everything, in this process) over --rounds rounds of --window s
each, interleaved so every count sees the same phase of the run. Per window: CPU of the view
node's process and of the whole graph (utime + stime of the launcher's descendants,
bench_idle_cpu), state updates per second each viewer received (the page's frame rate) and
bytes per update; and, as the same-run floor, the CPU of an rclpy node that takes the same AV
state stream with an empty callback (what receiving the fleet's states costs any subscriber),
and the view node's threads (Python's main thread, Fast DDS's). Prints medians per viewer
count and their ratio to the 0-viewer windows and to the floor of the same run, and the
frames/s a real page (headless Chromium) draws. Then times `ccav view BAG --screenshot` on the
small test recording.

    CCAV_ROOT=$PWD ROS_DOMAIN_ID=71 ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST \\
      bash -c '. scripts/env.sh; python scripts/bench_view.py [--window 4] [--rounds 4]'
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import pathlib
import re
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time

from tornado.websocket import websocket_connect

SCRIPTS = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(SCRIPTS))
sys.path.insert(0, str(SCRIPTS.parent / "tests"))
from bench_idle_cpu import CLOCK_TICKS_PER_S, cpu_ticks, descendants  # noqa: E402

# the same-run floor: an rclpy node taking the same AvState stream, one empty callback each
FLOOR_SUBSCRIBER = """
import rclpy
from rclpy.node import Node
from ccav_bringup.view_node import AV_STATES_QOS
from ccav_msgs.msg import AvState
rclpy.init()
node = Node("bench_view_floor")
node.create_subscription(AvState, "/ccav/av_states", lambda _data: None, AV_STATES_QOS, raw=True)
try:
    rclpy.spin(node)
except KeyboardInterrupt:
    pass
"""


def view_pid(launcher: int) -> int | None:
    for pid in descendants(launcher):
        try:
            argv = pathlib.Path(f"/proc/{pid}/cmdline").read_bytes()
        except FileNotFoundError:
            continue
        if b"view_node" in argv:
            return pid
    return None


def thread_ticks(pid: int) -> dict[str, int]:
    """utime + stime of each thread of a process, summed by thread name (Python's main thread is
    the process's name; Fast DDS names its own threads, e.g. dds.shm.*, dds.udp.*)."""
    ticks: dict[str, int] = {}
    for task in pathlib.Path(f"/proc/{pid}/task").glob("*"):
        try:
            comm = (task / "comm").read_text().strip()
            fields = (task / "stat").read_text().rsplit(")", 1)[1].split()
        except (FileNotFoundError, ProcessLookupError):
            continue
        name = "main" if task.name == str(pid) else re.sub(r"[.\d]+$", "", comm)
        ticks[name] = ticks.get(name, 0) + int(fields[11]) + int(fields[12])
    return ticks


class Viewer:
    """A WebSocket client that reads every message and counts state updates and bytes."""

    def __init__(self) -> None:
        self.states = 0
        self.state_bytes = 0
        self.bytes = 0

    async def run(self, url: str, stop: asyncio.Event) -> None:
        socket = await websocket_connect(url, max_message_size=2**28)
        while not stop.is_set():
            try:
                message = await asyncio.wait_for(socket.read_message(), 0.2)
            except TimeoutError:
                continue
            if message is None:
                break
            self.bytes += len(message)
            if message.startswith('{"layer":"state"'):
                self.states += 1
                self.state_bytes += len(message)
        socket.close()


async def state_has_avs(url: str) -> bool:
    socket = await websocket_connect(url, max_message_size=2**28)
    try:
        while (message := await socket.read_message()) is not None:
            if message.startswith('{"layer":"state"'):
                return bool(json.loads(message)["avs"])
        return False
    finally:
        socket.close()


async def window(
    url: str, viewers: int, window_s: float, launcher: int, view: int, floor: int
) -> dict:
    stop = asyncio.Event()
    clients = [Viewer() for _ in range(viewers)]
    tasks = [asyncio.ensure_future(c.run(url, stop)) for c in clients]
    await asyncio.sleep(0.5)  # connected and past the first (full) layers
    for c in clients:
        c.states = c.state_bytes = c.bytes = 0
    pids = [launcher, *descendants(launcher)]
    before = {pid: cpu_ticks(pid) for pid in pids}
    floor_before = cpu_ticks(floor)
    threads_before = thread_ticks(view)
    started = time.monotonic()
    await asyncio.sleep(window_s)
    elapsed = time.monotonic() - started
    after = {pid: cpu_ticks(pid) for pid in pids}
    floor_after = cpu_ticks(floor)
    threads = thread_ticks(view)
    stop.set()
    await asyncio.gather(*tasks)
    ticks = {
        p: after[p] - before[p] for p in pids if before[p] is not None and after[p] is not None
    }
    return {
        "viewers": viewers,
        "graph_pct": 100 * sum(ticks.values()) / CLOCK_TICKS_PER_S / elapsed,
        "view_pct": 100 * ticks.get(view, 0) / CLOCK_TICKS_PER_S / elapsed,
        "floor_pct": 100 * (floor_after - floor_before) / CLOCK_TICKS_PER_S / elapsed,
        "updates_per_s": statistics.fmean(c.states / elapsed for c in clients) if clients else 0.0,
        "bytes_per_update": (
            sum(c.state_bytes for c in clients) / max(1, sum(c.states for c in clients))
            if clients
            else 0.0
        ),
        "bytes_per_s": sum(c.bytes for c in clients) / elapsed / max(1, viewers),
        **{
            f"thread {name}": 100
            * (ticks - threads_before.get(name, 0))
            / CLOCK_TICKS_PER_S
            / elapsed
            for name, ticks in threads.items()
        },
    }


async def page_frame_rate(port: int, seconds: float) -> float:
    """State layers drawn per second by a real page (headless Chromium, its data-frames)."""
    from ccav_bringup.browser import Browser

    async with Browser() as browser:
        await browser.open(f"http://127.0.0.1:{port}/")
        await browser.wait_for("Number(document.body.dataset.frames) > 0")
        first = int(await browser.evaluate("document.body.dataset.frames"))
        started = time.monotonic()
        await asyncio.sleep(seconds)
        last = int(await browser.evaluate("document.body.dataset.frames"))
        return (last - first) / (time.monotonic() - started)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--window", type=float, default=4.0, help="seconds per window")
    parser.add_argument("--rounds", type=int, default=4)
    parser.add_argument("--port", type=int, default=0, help="the view's port (0: a free one)")
    parser.add_argument("--sim-rate", type=float, default=10.0)
    arguments = parser.parse_args()
    if not arguments.port:
        with socket.socket() as probe:  # a port free now (the view binds it a few seconds later)
            probe.bind(("127.0.0.1", 0))
            arguments.port = probe.getsockname()[1]
    url = f"ws://127.0.0.1:{arguments.port}/ws"
    with tempfile.TemporaryDirectory(prefix="ccav_bench_view_") as directory:
        log = open(pathlib.Path(directory, "demo.log"), "w")
        demo = subprocess.Popen(
            [sys.executable, "-m", "ccav_bringup.cli", "demo", "--view", str(arguments.port)]
            + ["--sim-rate", str(arguments.sim_rate), "--trips", "150", "--insecure"]
            + ["--bag", str(pathlib.Path(directory, "bench.mcap"))]
            + ["--output", str(pathlib.Path(directory, "out"))],
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        floor = None
        try:
            while demo.poll() is None:  # the view serves, and the trips have started
                try:
                    if asyncio.run(state_has_avs(url)):
                        break
                except OSError:
                    pass
                time.sleep(1.0)
            if demo.poll() is not None:
                print(pathlib.Path(directory, "demo.log").read_text()[-3000:], file=sys.stderr)
                return 1
            view = view_pid(demo.pid)
            floor = subprocess.Popen([sys.executable, "-c", FLOOR_SUBSCRIBER])
            time.sleep(2 * arguments.window)  # matched, and past its start-up
            rows = []
            for _round in range(arguments.rounds):
                for viewers in (0, 1, 5):
                    try:
                        rows.append(
                            asyncio.run(
                                window(url, viewers, arguments.window, demo.pid, view, floor.pid)
                            )
                        )
                    except OSError:  # the trips ended and the graph with them: keep the rows
                        break
                if demo.poll() is not None or len(rows) % 3:
                    break
            frame_rate = (
                asyncio.run(page_frame_rate(arguments.port, 2 * arguments.window))
                if demo.poll() is None
                else float("nan")
            )
        finally:
            if floor is not None:
                floor.send_signal(signal.SIGINT)
                floor.wait(timeout=60)
            if demo.poll() is None:
                os.killpg(demo.pid, signal.SIGINT)
                demo.wait(timeout=120)
    print(f"{len(rows)} windows of {arguments.window:g} s, viewer counts interleaved (same run)")
    print(
        "viewers | graph CPU (% core) | view node CPU | its ratio to the floor | updates/s per viewer"
        " | bytes/update | bytes/s per viewer"
    )
    base = {}
    for viewers in (0, 1, 5):
        picked = [r for r in rows if r["viewers"] == viewers]
        if not picked:
            continue
        keys = sorted({k for r in picked for k in r})
        median = {k: statistics.median(r.get(k, 0.0) for r in picked) for k in keys}
        base.setdefault("graph", median["graph_pct"])
        base.setdefault("view", median["view_pct"])
        print(
            f"{viewers} | {median['graph_pct']:.1f} ({median['graph_pct'] / base['graph']:.2f}x) | "
            f"{median['view_pct']:.1f} ({median['view_pct'] / max(base['view'], 1e-9):.2f}x) | "
            f"{median['view_pct'] / max(median['floor_pct'], 1e-9):.2f} of {median['floor_pct']:.1f} | "
            f"{median['updates_per_s']:.2f} | {median['bytes_per_update']:.0f} | {median['bytes_per_s']:.0f}"
        )
        threads = {
            k.removeprefix("thread "): v for k, v in median.items() if k.startswith("thread ")
        }
        print(
            "    view node by thread (% core): "
            + ", ".join(f"{name} {pct:.1f}" for name, pct in sorted(threads.items()) if pct >= 0.05)
        )
    print(f"a real page (headless Chromium): {frame_rate:.2f} frames/s")
    from view_bag import write_view_bag

    with tempfile.TemporaryDirectory(prefix="ccav_bench_shot_") as directory:
        bag = write_view_bag(pathlib.Path(directory, "view.mcap"))
        times = []
        for _ in range(3):
            started = time.monotonic()
            subprocess.run(
                [sys.executable, "-m", "ccav_bringup.cli", "view", str(bag)]
                + ["--screenshot", str(pathlib.Path(directory, "shot.png"))],
                check=True,
                capture_output=True,
            )
            times.append(time.monotonic() - started)
        print(
            f"ccav view BAG --screenshot (small recording): median {statistics.median(times):.2f} s of 3"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
