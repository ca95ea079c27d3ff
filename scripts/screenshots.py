"""Regenerate the dashboard and replay screenshots in docs/screenshots/ (1280x720, 1920x1080).

    .venv/bin/python scripts/screenshots.py [--out docs/screenshots]

Runs the embedded demo system with the dashboard (a trip to the cafeteria under
way), then `cyborg replay` of a recorded scenario C at the arrival, and shoots
both in Debian's Chromium through playwright (no browser is downloaded).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import shutil
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
SIZES = ((1280, 720), (1920, 1080))
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run"]


def wait(predicate: Callable[[], Any], timeout: float = 30.0, what: str = "") -> None:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            raise SystemExit(f"screenshots: timed out waiting for {what or predicate}")
        time.sleep(0.05)


class Serving:
    """A dashboard server (live or replay) run on its own thread and loop."""

    def __init__(self, make: Callable[[], tuple[Any, Any]]) -> None:
        self._make = make
        self.server: Any = None
        self.owner: Any = None
        self._ready = threading.Event()
        self._stop: asyncio.Future[None] | None = None
        self.loop: asyncio.AbstractEventLoop | None = None
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()
        if not self._ready.wait(30) or self.server is None:
            raise SystemExit("screenshots: the dashboard did not start")

    def _run(self) -> None:
        try:
            self.owner, self.server = self._make()
        except Exception as exc:
            print(f"screenshots: {exc}", file=sys.stderr)
            self._ready.set()
            return
        self.loop = self.server.loop

        async def main() -> None:
            self._stop = asyncio.get_running_loop().create_future()
            await self.server.wait_started()
            self._ready.set()
            await self._stop
            await self.server.aclose()

        try:
            self.loop.run_until_complete(main())
        finally:
            shutdown = getattr(self.owner, "shutdown", None)
            if shutdown is not None:
                shutdown()

    def call(self, fn: Callable[[], Any]) -> Any:
        assert self.loop is not None

        async def run() -> Any:
            return fn()

        return asyncio.run_coroutine_threadsafe(run(), self.loop).result(10)

    def stop(self) -> None:
        if self.loop is not None and self._stop is not None:
            self.loop.call_soon_threadsafe(lambda: self._stop.done() or self._stop.set_result(None))  # type: ignore[union-attr]
        self._thread.join(15)


def live(home: Path) -> Serving:
    def make() -> tuple[Any, Any]:
        from cyborg.launch.config import SystemConfig
        from cyborg.launch.embedded import EmbeddedLauncher
        from cyborg.tools.dashboard import serve_embedded

        home.mkdir(parents=True, exist_ok=True)
        launcher = EmbeddedLauncher(SystemConfig(home=home), speed=5.0)
        return launcher, serve_embedded(launcher, "127.0.0.1", 0)

    return Serving(make)


def replay(log: Path) -> Serving:
    def make() -> tuple[Any, Any]:
        from cyborg.tools.replay.server import load_replay, replay_server

        loop = asyncio.new_event_loop()
        return None, replay_server(load_replay(log), loop, "127.0.0.1", 0)

    return Serving(make)


def record_c(path: Path) -> None:
    from cyborg.scenarios.runner import run_scenario

    with path.open("w", encoding="utf-8") as out:
        result = run_scenario("C", record=lambda r: out.write(json.dumps(r) + "\n"))
    if not result.passed:
        raise SystemExit("screenshots: scenario C failed; no replay screenshot")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "screenshots")
    args = parser.parse_args(argv)
    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    if not Path(chromium).exists():
        print("screenshots: needs Chromium (apt-get install chromium)", file=sys.stderr)
        return 1
    args.out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="cyborg-shots-") as tmp:
        log = Path(tmp) / "c.jsonl"
        record_c(log)  # before playwright, whose sync API keeps an asyncio loop on this thread
        shoot(chromium, Path(tmp), log, args.out)
    for png in sorted(args.out.glob("*.png")):
        print(png.relative_to(ROOT) if png.is_relative_to(ROOT) else png)
    return 0


def shoot(chromium: str, tmp: Path, log: Path, out: Path) -> None:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, headless=True, args=CHROMIUM_ARGS)
        system = live(tmp / "home")
        try:
            page = browser.new_page()
            page.goto(system.server.url)
            wait(lambda: page.text_content("#status") == "live", what="the page")
            page.fill("#speech-input", "go to the cafeteria")
            page.click("#speech-form button")
            wait(
                lambda: "navigation_moving" in (page.get_attribute("#graph", "data-active") or ""),
                what="the trip",
            )
            time.sleep(3.0)  # a few metres of trail on the map
            for width, height in SIZES:
                page.set_viewport_size({"width": width, "height": height})
                page.click("#graph-fit")
                page.locator(
                    "#graph g.node", has=page.locator("title:text-is('navigation_moving')")
                ).click()
                page.wait_for_timeout(300)
                page.screenshot(path=str(out / f"dashboard-{width}x{height}.png"), full_page=True)
        finally:
            system.stop()
        shown = replay(log)
        try:
            page = browser.new_page()
            page.goto(shown.server.url)
            wait(lambda: page.text_content("#status") == "replay", what="the replay")
            source = shown.server.bridge
            arrival = source.timeline.first_index(
                "state", from_state="navigation_moving", to_state="navigation_talking"
            )
            page.evaluate(f"send({{cmd: 'seek', index: {arrival}}})")
            wait(
                lambda: page.text_content("#current-state") == "navigation_talking", what="arrival"
            )
            for width, height in SIZES:
                page.set_viewport_size({"width": width, "height": height})
                page.click("#graph-fit")
                page.wait_for_timeout(300)
                page.screenshot(path=str(out / f"replay-{width}x{height}.png"), full_page=True)
        finally:
            shown.stop()
        browser.close()


if __name__ == "__main__":
    sys.exit(main())
