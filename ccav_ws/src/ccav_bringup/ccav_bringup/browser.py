"""Headless Chromium driven over the DevTools protocol (CDP): load a page, read the DOM, keep a PNG.

Used by ``ccav view BAG --screenshot`` and the browser tests. Chromium listens for DevTools on
loopback only (``--remote-debugging-address=127.0.0.1``, port chosen by Chromium), with a
throw-away profile; console errors and uncaught exceptions of the page are collected.
"""

from __future__ import annotations

import asyncio
import base64
import itertools
import json
import os
import pathlib
import shutil
import subprocess
import tempfile
import urllib.request

from tornado.websocket import websocket_connect

from ccav_core.errors import CcavError

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "chrome")
START_TIMEOUT_S = 30.0  # Chromium writes its DevTools port within this (safety bound only)


class BrowserUnavailable(CcavError):
    """No Chromium on PATH (./ccav test installs Debian's), or it would not start."""


class PageNotReady(CcavError):
    """The page did not reach the awaited state (its console errors are in the message)."""


def find_chromium() -> str | None:
    """Path of a Chromium-family browser on PATH, or None."""
    return next((path for name in CANDIDATES if (path := shutil.which(name))), None)


class Browser:
    """One headless Chromium with one page; use as ``async with Browser() as browser``."""

    def __init__(self, width_px: int = 1400, height_px: int = 900) -> None:
        self.width_px, self.height_px = width_px, height_px
        self.console_errors: list[str] = []
        self._ids = itertools.count(1)
        self._pending: dict[int, asyncio.Future] = {}

    async def __aenter__(self) -> Browser:
        executable = find_chromium()
        if executable is None:
            raise BrowserUnavailable(f"no Chromium on PATH (tried {', '.join(CANDIDATES)})")
        self._profile = tempfile.mkdtemp(prefix="ccav_chromium_")
        arguments = [
            executable,
            "--headless=new",
            "--remote-debugging-address=127.0.0.1",
            "--remote-debugging-port=0",
            f"--user-data-dir={self._profile}",
            f"--window-size={self.width_px},{self.height_px}",
            "--hide-scrollbars",
            "--disable-gpu",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-extensions",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--metrics-recording-only",
            "about:blank",
        ]
        if os.geteuid() == 0:
            arguments.insert(1, "--no-sandbox")  # Chromium refuses its sandbox as root
        self._process = subprocess.Popen(
            arguments, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
        )
        port_file = pathlib.Path(self._profile, "DevToolsActivePort")
        loop = asyncio.get_running_loop()
        deadline = loop.time() + START_TIMEOUT_S
        while not port_file.exists() or not port_file.read_text().strip():
            if self._process.poll() is not None or loop.time() > deadline:
                await self.__aexit__()
                raise BrowserUnavailable(
                    f"{executable} did not start (status {self._process.poll()})"
                )
            await asyncio.sleep(0.05)
        port = int(port_file.read_text().split()[0])
        targets = await loop.run_in_executor(
            None, lambda: json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list"))
        )
        page = next(t for t in targets if t.get("type") == "page")
        self._socket = await websocket_connect(page["webSocketDebuggerUrl"], max_message_size=2**28)
        self._reader = asyncio.ensure_future(self._read())
        for domain in ("Runtime", "Log", "Page"):
            await self.call(f"{domain}.enable")
        return self

    async def __aexit__(self, *exception) -> None:
        if getattr(self, "_reader", None) is not None:
            self._reader.cancel()
            self._socket.close()
        if self._process.poll() is None:
            self._process.terminate()
            try:
                self._process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        shutil.rmtree(self._profile, ignore_errors=True)

    async def _read(self) -> None:
        while (text := await self._socket.read_message()) is not None:
            message = json.loads(text)
            if "id" in message and message["id"] in self._pending:
                self._pending.pop(message["id"]).set_result(message)
            elif message.get("method") == "Runtime.consoleAPICalled":
                if message["params"]["type"] in ("error", "assert"):
                    self.console_errors.append(
                        " ".join(
                            str(a.get("value", a.get("description", "")))
                            for a in message["params"]["args"]
                        )
                    )
            elif message.get("method") == "Runtime.exceptionThrown":
                details = message["params"]["exceptionDetails"]
                self.console_errors.append(
                    details.get("exception", {}).get("description", details.get("text", ""))
                )
            elif message.get("method") == "Log.entryAdded":
                entry = message["params"]["entry"]
                if entry["level"] == "error":
                    self.console_errors.append(f"{entry.get('url', '')}: {entry['text']}")

    async def call(self, method: str, **params) -> dict:
        """One CDP command; its result (raises CcavError on a protocol error)."""
        identifier = next(self._ids)
        future = asyncio.get_running_loop().create_future()
        self._pending[identifier] = future
        await self._socket.write_message(
            json.dumps({"id": identifier, "method": method, "params": params})
        )
        answer = await future
        if "error" in answer:
            raise CcavError(f"DevTools {method}: {answer['error'].get('message')}")
        return answer["result"]

    async def evaluate(self, expression: str):
        """The JSON value of a JavaScript expression in the page."""
        result = await self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return result["result"].get("value")

    async def open(self, url: str) -> None:
        await self.call("Page.navigate", url=url)

    async def wait_for(self, expression: str, timeout_s: float = 60.0, poll_s: float = 0.05):
        """Poll until the expression is truthy; its value. ``timeout_s`` is only a safety bound:
        the page becomes ready as soon as its data has arrived."""
        loop = asyncio.get_running_loop()
        deadline = loop.time() + timeout_s
        while not (value := await self.evaluate(expression)):
            if loop.time() > deadline:
                raise PageNotReady(
                    f"page not ready ({expression}) after {timeout_s:g} s; console errors: "
                    f"{self.console_errors or 'none'}"
                )
            await asyncio.sleep(poll_s)
        return value

    async def screenshot(self, path: pathlib.Path | str) -> pathlib.Path:
        """Write the page as a PNG."""
        path = pathlib.Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        result = await self.call("Page.captureScreenshot", format="png")
        path.write_bytes(base64.b64decode(result["data"]))
        return path


READY = "document.body.dataset.ready === '1'"
