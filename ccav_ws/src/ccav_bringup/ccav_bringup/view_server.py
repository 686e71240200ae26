"""The web view's server: the page's static files and a read-only WebSocket of layers (tornado).

Runs its own asyncio loop on a thread, so whoever produces the layers (the view node's ROS
thread, or a recording's Timeline) never waits for a viewer. Each client has one sender task
that writes, one message at a time, the newest version of every layer it has not been sent
(``view_scene.changed_layers``): a client that reads slowly skips versions (a state replaced
before it was sent counts as a dropped frame) and holds at most one message in its socket; one
that never reads is closed by the ping timeout. Beyond ``max_viewers`` a client is refused
(close code 1013). The only message a page sends is ``{"at_s": seconds}`` (a recording's
slider); anything else is counted as ``malformed_messages``, logged, and answered with an
``error`` layer; the connection stays.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import logging
import math
import pathlib
import threading
from collections import Counter
from collections.abc import Callable

import tornado.web
import tornado.websocket
from tornado.httpserver import HTTPServer
from tornado.netutil import bind_sockets

from ccav_bringup.commands.view import LOOPBACK
from ccav_bringup.view_scene import changed_layers

STATIC_DIR = pathlib.Path(__file__).with_name("view_static")
MAX_INCOMING_BYTES = 4096  # a page only ever sends {"at_s": x}
PING_INTERVAL_S = 10.0  # a client that answers no ping within this (tornado: at most the
PING_TIMEOUT_S = 10.0  # interval) is closed, e.g. one that stopped reading

Layers = dict[str, tuple[int, str]]
logger = logging.getLogger("ccav.view")


class _Client(tornado.websocket.WebSocketHandler):
    def initialize(self, server: ViewServer) -> None:
        self.server = server
        self.sent: dict[str, int] = {}
        self.layers: Layers = {}
        self.changed = asyncio.Event()
        self.dropped_frames = 0
        self.seeked_at: float | None = None  # answered with a "seeked" message once sent

    def check_origin(self, origin: str) -> bool:
        return True  # read-only, loopback by default

    def open(self) -> None:
        server = self.server
        if len(server.clients) >= server.max_viewers:
            server.counts["refused_viewers"] += 1
            logger.warning("refusing a viewer: %d connected (max_viewers)", len(server.clients))
            self.close(1013, "too many viewers")
            return
        server.clients.add(self)
        server.counts["viewers_connected"] += 1
        self.layers = server.layers if server.seek is None else server.seek(0.0)
        self.changed.set()
        asyncio.ensure_future(self._send_loop())

    def on_message(self, message: str | bytes) -> None:
        try:
            request = json.loads(message)
            at_s = float(request["at_s"])
            if self.server.seek is None or not math.isfinite(at_s):
                raise ValueError("only a recording can be seeked, to a finite time")
        except (ValueError, TypeError, KeyError, UnicodeDecodeError) as error:
            self.server.counts["malformed_messages"] += 1
            logger.warning("ignoring a malformed viewer message: %s", error)
            self._safe_write(json.dumps({"layer": "error", "message": f"ignored: {error}"}))
            return
        self.layers, self.seeked_at = self.server.seek(at_s), at_s
        self.changed.set()

    def _safe_write(self, text: str) -> None:
        with contextlib.suppress(tornado.websocket.WebSocketClosedError):
            self.write_message(text)

    def on_close(self) -> None:
        self.server.clients.discard(self)
        self.changed.set()  # ends the sender

    async def _send_loop(self) -> None:
        server = self.server
        try:
            while self in server.clients:
                await self.changed.wait()
                self.changed.clear()
                layers, seeked_at, self.seeked_at = self.layers, self.seeked_at, None
                for layer, version, text in list(changed_layers(layers, self.sent)):
                    self.sent[layer] = version
                    await self.write_message(text)
                    server.counts["messages_sent"] += 1
                    server.counts["bytes_sent"] += len(text)
                    if layer == "state":
                        await self.write_message(
                            json.dumps(
                                {
                                    "layer": "stats",
                                    "dropped_frames": self.dropped_frames,
                                    "viewers": len(server.clients),
                                }
                            )
                        )
                if seeked_at is not None:  # after the layers of that time
                    await self.write_message(json.dumps({"layer": "seeked", "at_s": seeked_at}))
        except tornado.websocket.WebSocketClosedError:
            pass


class ViewServer:
    """HTTP + WebSocket on ``host:port`` (port 0: any free one; ``port`` holds the bound one)."""

    def __init__(
        self,
        host: str = LOOPBACK,
        port: int = 0,
        max_viewers: int = 128,
        seek: Callable[[float], Layers] | None = None,
        info: dict | None = None,
    ) -> None:
        """``seek`` (a recording): the layers at a time; None: live, fed by publish()."""
        self.host, self.port = host, port
        self.max_viewers = max_viewers
        self.seek = seek
        self.info = info or {}
        self.layers: Layers = {}
        self.clients: set[_Client] = set()
        self.counts: Counter[str] = Counter()
        self._loop: asyncio.AbstractEventLoop | None = None
        self._server: HTTPServer | None = None
        self._ready = threading.Event()
        self._thread = threading.Thread(target=self._run, name="ccav-view", daemon=True)
        self._error: BaseException | None = None

    @property
    def url(self) -> str:
        return f"http://{self.host}:{self.port}/"

    def start(self) -> ViewServer:
        """Bind and serve on the server thread; raises OSError when the port cannot be bound."""
        self._thread.start()
        self._ready.wait()
        if self._error is not None:
            raise self._error
        return self

    def _run(self) -> None:
        self._loop = asyncio.new_event_loop()
        asyncio.set_event_loop(self._loop)
        info = self.info
        application = tornado.web.Application(
            [
                (r"/ws", _Client, {"server": self}),
                (r"/info.json", _Info, {"server": self, "info": info}),
                (
                    r"/(.*)",
                    tornado.web.StaticFileHandler,
                    {"path": str(STATIC_DIR), "default_filename": "index.html"},
                ),
            ],
            websocket_max_message_size=MAX_INCOMING_BYTES,
            websocket_ping_interval=PING_INTERVAL_S,
            websocket_ping_timeout=PING_TIMEOUT_S,
        )
        try:
            self._server = HTTPServer(application)
            sockets = bind_sockets(self.port, self.host)
            self._server.add_sockets(sockets)
            self.port = sockets[0].getsockname()[1]
        except OSError as error:
            self._error = error
            self._ready.set()
            return
        self._ready.set()
        self._loop.run_forever()

    def publish(self, layers: Layers) -> None:
        """Hand new layers to every live client (any thread; never waits for a client)."""
        if self._loop is not None:
            self._loop.call_soon_threadsafe(self._set_layers, layers)

    def _set_layers(self, layers: Layers) -> None:
        self.layers = layers
        for client in self.clients:
            pending = client.layers.get("state", (None, ""))[0]
            if pending is not None and client.sent.get("state") != pending:
                client.dropped_frames += 1  # replaced before this client was sent it
                self.counts["dropped_frames"] += 1
            client.layers = layers
            client.changed.set()

    @property
    def viewers(self) -> int:
        return len(self.clients)

    def stop(self) -> None:
        if self._loop is None or not self._thread.is_alive():
            return

        def shutdown() -> None:
            if self._server is not None:
                self._server.stop()
            for client in list(self.clients):
                client.close()
            self._loop.stop()

        self._loop.call_soon_threadsafe(shutdown)
        self._thread.join(timeout=5.0)


class _Info(tornado.web.RequestHandler):
    """/info.json: the source (live or a recording's duration) and the server's counters."""

    def initialize(self, server: ViewServer, info: dict) -> None:
        self.server, self.static_info = server, info

    def get(self) -> None:
        self.set_header("Cache-Control", "no-store")
        self.write(
            {
                **self.static_info,
                "viewers": self.server.viewers,
                "counts": dict(self.server.counts),
            }
        )
