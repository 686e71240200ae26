"""The web view in a real browser (Debian's Chromium, headless; `./ccav test` installs it).

The page of a small recording loads with no console errors, shows as many cells, BSs and AVs as
the recording holds (its body's data attributes), moves its AVs when the slider moves, says what
a recording lacks; screenshots are kept in out/test_artifacts/.
"""

from __future__ import annotations

import asyncio
import shutil
import subprocess
import sys
import time

import pytest
from conftest import REPO
from view_bag import AV_COUNT, CELL_SEGMENTS, MOVED_S, START_S, write_view_bag

from ccav_bringup.browser import READY, Browser, find_chromium
from ccav_bringup.commands.view import serve_recording

ARTIFACTS = REPO / "out" / "test_artifacts"

pytestmark = pytest.mark.skipif(
    find_chromium() is None,
    reason="no Chromium on PATH (./ccav test installs Debian's chromium: scripts/setup_browser.sh)",
)


def _dataset(browser: Browser):
    return browser.evaluate("Object.assign({}, document.body.dataset)")


def test_page_of_a_recording_loads_counts_and_moves(tmp_path) -> None:
    bag = write_view_bag(tmp_path / "view.mcap")
    server, _timeline = serve_recording(bag, port=0)

    async def scenario() -> tuple[dict, dict, list[str]]:
        async with Browser() as browser:
            await browser.open(f"{server.url}?at={START_S}")
            await browser.wait_for(READY)
            first = await _dataset(browser)
            frames = int(first["frames"])
            await browser.evaluate(
                f"(() => {{ const s = document.getElementById('slider'); s.value = {MOVED_S};"
                " s.dispatchEvent(new Event('input')); })()"
            )
            await browser.wait_for(f"document.body.dataset.seekedAt === '{MOVED_S:g}'")
            await browser.wait_for(f"Number(document.body.dataset.frames) > {frames}")
            moved = await _dataset(browser)
            await browser.screenshot(tmp_path / "view.png")
            return first, moved, browser.console_errors

    try:
        started = time.monotonic()
        first, moved, errors = asyncio.run(scenario())
        print(f"browser scenario: {time.monotonic() - started:.2f} s")
    finally:
        server.stop()
    assert errors == []
    assert int(first["cells"]) == len(CELL_SEGMENTS)
    assert int(first["bss"]) == 2
    assert int(first["avs"]) == AV_COUNT and int(first["avsInCell"]) == 2
    assert int(first["routes"]) == 1 and int(first["reroutes"]) == 0  # re-routed at 1.3 s
    assert int(moved["reroutes"]) == 1
    assert first["missing"] == "0"
    assert moved["avPositionSum"] != first["avPositionSum"]
    png = (tmp_path / "view.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 10_000
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    shutil.copy(tmp_path / "view.png", ARTIFACTS / "view_recording.png")


def test_page_says_what_a_recording_lacks(tmp_path) -> None:
    bag = write_view_bag(tmp_path / "bare.mcap", with_cells=False, with_avs=False)
    server, _timeline = serve_recording(bag, port=0)

    async def scenario() -> tuple[str, list[str]]:
        async with Browser() as browser:
            await browser.open(server.url)
            await browser.wait_for(READY)
            text = await browser.evaluate("document.getElementById('missing').textContent")
            return text, browser.console_errors

    try:
        text, errors = asyncio.run(scenario())
    finally:
        server.stop()
    assert errors == []
    assert "no cell map" in text and "no AVs" in text


@pytest.mark.slow
def test_ccav_view_screenshot_writes_a_png(tmp_path) -> None:
    """The command line a user runs: `ccav view BAG --screenshot OUT.png --at SECONDS`."""
    bag = write_view_bag(tmp_path / "view.mcap")
    out = tmp_path / "shot.png"
    started = time.monotonic()
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "ccav_bringup.cli",
            "view",
            str(bag),
            "--screenshot",
            str(out),
            "--at",
            str(MOVED_S),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    print(f"ccav view --screenshot: {time.monotonic() - started:.2f} s")
    assert result.returncode == 0, result.stderr
    assert out.read_bytes().startswith(b"\x89PNG")
    assert f"t = {MOVED_S:g} s" in result.stdout
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    shutil.copy(out, ARTIFACTS / "view_screenshot_cli.png")
