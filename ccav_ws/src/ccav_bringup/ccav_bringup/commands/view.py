"""`ccav view BAG` (a recording, with a time slider) and `--view [PORT]` of `ccav launch|demo`.

The recording is read once (``view_scene.Timeline``), then served by ``view_server.ViewServer``
on loopback until Ctrl-C; ``--screenshot OUT.png [--at SECONDS]`` renders the page in headless
Chromium instead and exits.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import threading
import time
from collections.abc import Iterator
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # heavy (numpy, tornado): imported by the commands, so `ccav --help` is fast
    from ccav_bringup.view_scene import Timeline
    from ccav_bringup.view_server import ViewServer
    from ccav_core.trust.envelope import RecordedSignatures

LOOPBACK = "127.0.0.1"
DEFAULT_PORT = 8765
DEFAULT_STEP_S = 0.5


def bag_records(
    path: pathlib.Path | str, signatures: RecordedSignatures | None = None
) -> Iterator[tuple[str, object, int]]:
    """(topic, message, log_time_ns) of the topics the view draws, in file order (an AV state
    as a view_scene.AvSample, a cell map as a CellMapSample, None when malformed); with
    ``signatures`` (verifying), signed topics' messages that are not genuine are left out."""
    from rclpy.serialization import deserialize_message

    from ccav_bringup.bag import iter_raw_messages
    from ccav_bringup.view_scene import (
        AV_STATES_TOPIC,
        CELL_MAPS_PREFIX,
        MalformedAvState,
        MalformedCellMap,
        av_sample_from_cdr,
        cell_map_from_cdr,
        is_view_topic,
    )
    from ccav_ros.interfaces import interface_class

    classes: dict[str, type] = {}
    for topic, type_name, data, log_ns, _publish_ns in iter_raw_messages(path):
        if not is_view_topic(topic) or (
            signatures and not signatures.genuine(topic, data, type_name)
        ):
            continue
        read = {AV_STATES_TOPIC: av_sample_from_cdr}.get(topic)  # most of a recording, and
        if topic.startswith(CELL_MAPS_PREFIX):  # the largest messages: straight from the CDR
            read = cell_map_from_cdr
        if read is not None:
            try:
                yield topic, read(data), log_ns
            except (MalformedAvState, MalformedCellMap):
                yield topic, None, log_ns  # counted by ViewState.ignored
            continue
        if type_name not in classes:
            classes[type_name] = interface_class(type_name)
        yield topic, deserialize_message(data, classes[type_name]), log_ns


def port_argument(text: str) -> int:
    port = int(text)
    if not 0 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"{text}: a TCP port is 0..65535")
    return port


def add_view_argument(parser: argparse.ArgumentParser) -> None:
    """`--view [PORT]` of `ccav launch` and `ccav demo`."""
    parser.add_argument(
        "--view",
        nargs="?",
        type=port_argument,
        const=DEFAULT_PORT,
        metavar="PORT",
        help=f"serve the live web view on http://{LOOPBACK}:PORT/ (default {DEFAULT_PORT})",
    )


def add_parser(commands) -> None:
    """Register `ccav view` on the CLI's subparsers."""
    parser = commands.add_parser(
        "view", help="web view of a recording (roads, cells, BSs, AVs, routes) with a time slider"
    )
    parser.add_argument("bag", help="MCAP recording (e.g. of `ccav demo`)")
    parser.add_argument(
        "--port", type=port_argument, default=DEFAULT_PORT, help="TCP port (0: any)"
    )
    parser.add_argument(
        "--host",
        default=LOOPBACK,
        help=f"address to serve on (default {LOOPBACK}: this machine only)",
    )
    parser.add_argument(
        "--step", type=float, default=DEFAULT_STEP_S, help="slider step in seconds of the recording"
    )
    parser.add_argument("--screenshot", metavar="OUT.png", help="write the page as a PNG and exit")
    parser.add_argument(
        "--at",
        type=float,
        default=None,
        metavar="SECONDS",
        help="--screenshot: time in the recording (default: its end)",
    )
    parser.set_defaults(handler=run)


def serve_recording(
    bag: pathlib.Path | str, host: str = LOOPBACK, port: int = 0, step_s: float = DEFAULT_STEP_S
) -> tuple[ViewServer, Timeline]:
    """Read a recording and serve its view (started); the caller stops the server."""
    from ccav_bringup.recorded_trust import format_signatures, recorded_signatures
    from ccav_bringup.view_scene import Timeline
    from ccav_bringup.view_server import ViewServer

    started = time.monotonic()
    signatures = recorded_signatures(bag)
    timeline = Timeline(bag_records(bag, signatures), step_s=step_s)
    print(
        f"[ccav] view: {bag}: {len(timeline.frames)} frames over {timeline.duration_s:.1f} s "
        f"read in {time.monotonic() - started:.1f} s; {format_signatures(signatures)}",
        file=sys.stderr,
    )
    info = {
        "mode": "recording",
        "bag": pathlib.Path(bag).name,
        "duration_s": timeline.duration_s,
        "step_s": step_s,
    }
    return ViewServer(host, port, seek=timeline.at, info=info).start(), timeline


async def screenshot(url: str, path: pathlib.Path | str) -> list[str]:
    """Render `url` in headless Chromium once its data arrived; write the PNG; the console errors."""
    from ccav_bringup.browser import READY, Browser

    async with Browser() as browser:
        await browser.open(url)
        await browser.wait_for(READY)
        await browser.screenshot(path)
        return browser.console_errors


def run(arguments: argparse.Namespace) -> int:
    if arguments.step <= 0:
        print("ccav: view: --step must be > 0", file=sys.stderr)
        return 2
    server, timeline = serve_recording(
        arguments.bag,
        arguments.host,
        0 if arguments.screenshot else arguments.port,
        arguments.step,
    )
    try:
        if arguments.screenshot:
            at_s = timeline.duration_s if arguments.at is None else arguments.at
            import asyncio  # only for a screenshot (keeps every command's start fast)

            errors = asyncio.run(screenshot(f"{server.url}?at={at_s:g}", arguments.screenshot))
            for error in errors:
                print(f"[ccav] view: page console error: {error}", file=sys.stderr)
            print(f"wrote {arguments.screenshot} (t = {at_s:g} s of {timeline.duration_s:.1f} s)")
            return 1 if errors else 0
        print(f"[ccav] view of {arguments.bag} on {server.url} (Ctrl-C stops)", file=sys.stderr)
        threading.Event().wait()
    except KeyboardInterrupt:
        return 0
    finally:
        server.stop()
    return 0
