"""Dashboard update latency: from a state change on the middleware to the page showing it.

A node publishes `state_change` and `transition` as the controller does; the
page (headless Chromium, opened with `?ack=1`) sends an `ack` over its
websocket once it has drawn the change. Two figures: the one-way time to the
drawn page (the page's `Date.now()` against the publish time: same machine,
same clock, millisecond resolution) and the round trip back to the server (an
upper bound that needs no clock comparison). Without Chromium and playwright
a plain websocket client stands in and the figure says so.
"""

from __future__ import annotations

import asyncio
import json
import os
import shutil
import statistics
import tempfile
import threading
import time
from typing import Any

from cyborg import names
from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.bench.registry import Figure, benchmark
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.cyborg_controller import SystemState, Transition
from cyborg.tools.bridge import Bridge
from cyborg.tools.dashboard.server import DashboardServer

CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


class _Rig:
    """An embedded system on wall time with a bridge and the dashboard, on its own thread."""

    def __init__(self) -> None:
        self.ready = threading.Event()
        self.acked = threading.Event()
        self.ack: tuple[dict[str, Any], float] | None = None
        self.server: DashboardServer | None = None
        self.stop: asyncio.Future[None] | None = None
        self.loop: asyncio.AbstractEventLoop | None = None
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()
        if not self.ready.wait(20):
            raise RuntimeError("dashboard benchmark rig did not start")

    def _run(self) -> None:
        with EmbeddedSystem(simulated=False) as system:
            self.loop = system.loop
            ctl = system.node("cyborg_controller")
            self._state = ctl.publisher(names.STATE_CHANGE, SystemState, latch=True)
            self._transition = ctl.publisher(names.TRANSITION, Transition, latch=True)
            bridge = Bridge(
                system.node("cyborg_dashboard"), behaviour=load_behaviour(default_behaviour_path())
            )
            bridge.ack_listener = self._on_ack
            self.server = DashboardServer(bridge, system.loop, port=0)
            self.server.start()

            async def main() -> None:
                assert self.server is not None
                self.stop = asyncio.get_running_loop().create_future()
                await self.server.wait_started()
                self.ready.set()
                await self.stop
                await self.server.aclose()

            system.run(main())

    def _on_ack(self, data: dict[str, Any], arrived: float) -> None:
        self.ack = (data, arrived)
        self.acked.set()

    def change(self, source: str, target: str, event: str) -> float:
        """Publish one state change on the rig's loop; returns the publish time."""
        assert self.loop is not None
        done = threading.Event()
        box: list[float] = []

        def publish() -> None:
            box.append(time.time())
            self._state.publish(SystemState(event, source, target))
            self._transition.publish(Transition(event, "/bench", (source,), (target,)))
            done.set()

        self.acked.clear()
        self.loop.call_soon_threadsafe(publish)
        done.wait(5)
        return box[0]

    def close(self) -> None:
        if self.loop is not None and self.stop is not None:
            stop = self.stop

            def finish() -> None:
                if not stop.done():
                    stop.set_result(None)

            self.loop.call_soon_threadsafe(finish)
        self.thread.join(10)


def _measure(rig: _Rig, samples: int, wait: Any) -> tuple[list[float], list[float]]:
    one_way: list[float] = []
    round_trip: list[float] = []
    pairs = [("idle", "music", "music_play"), ("music", "idle", "succeeded")]
    for i in range(samples + 3):
        source, target, event = pairs[i % 2]
        sent = rig.change(source, target, event)
        wait()
        if rig.ack is None:
            continue
        data, arrived = rig.ack
        if i < 3 or data.get("state") != target:
            continue  # warm-up, or an ack of something else
        one_way.append((float(data["t"]) - sent) * 1000.0)
        round_trip.append((arrived - sent) * 1000.0)
    return one_way, round_trip


def _figures(prefix: str, one_way: list[float], round_trip: list[float], note: str) -> list[Figure]:
    if not one_way:
        return [Figure(f"{prefix}.samples", 0, "count", note + "; no acknowledgement arrived")]
    ordered = sorted(round_trip)
    return [
        Figure(f"{prefix}.state_change_to_page_p50_ms", statistics.median(one_way), "ms", note),
        Figure(f"{prefix}.state_change_to_page_max_ms", max(one_way), "ms", note),
        Figure(f"{prefix}.round_trip_p50_ms", statistics.median(round_trip), "ms", note),
        Figure(f"{prefix}.round_trip_p95_ms", ordered[int(0.95 * (len(ordered) - 1))], "ms", note),
        Figure(f"{prefix}.samples", len(one_way), "count", note),
    ]


@benchmark("dashboard")
def page_update_latency(quick: bool) -> list[Figure]:
    samples = 15 if quick else 200
    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    rig = _Rig()
    try:
        assert rig.server is not None
        url = rig.server.url.rstrip("/") + "/?ack=1"
        try:
            from playwright.sync_api import sync_playwright
        except ImportError:
            sync_playwright = None  # type: ignore[assignment]
        if sync_playwright is not None and os.path.exists(chromium):
            with tempfile.TemporaryDirectory() as profile, sync_playwright() as p:
                context = p.chromium.launch_persistent_context(
                    profile, executable_path=chromium, headless=True, args=CHROMIUM_ARGS
                )
                page = context.new_page()
                page.goto(url)
                page.wait_for_selector("#graph svg g.node")
                time.sleep(0.2)
                one_way, round_trip = _measure(rig, samples, lambda: rig.acked.wait(2.0))
                context.close()
            return _figures("dashboard", one_way, round_trip, "headless Chromium, loopback")
        one_way, round_trip = _ws_fallback(rig, samples)
        return _figures("dashboard", one_way, round_trip, "websocket client, no browser")
    finally:
        rig.close()


def _ws_fallback(rig: _Rig, samples: int) -> tuple[list[float], list[float]]:
    """Without a browser: a websocket client acknowledges each state delta it receives."""
    import websockets.sync.client

    assert rig.server is not None
    url = f"{rig.server.ws_url}?token={rig.server.secret}"
    with websockets.sync.client.connect(url) as ws:
        ws.recv()  # the snapshot

        def wait() -> None:
            deadline = time.monotonic() + 2.0
            while time.monotonic() < deadline:
                message = json.loads(ws.recv(timeout=2.0))
                for kind, data in message.get("items", []):
                    if kind == "state":
                        ack = {"cmd": "ack", "state": data["current"], "t": time.time()}
                        ws.send(json.dumps(ack))
                        rig.acked.wait(2.0)
                        return

        return _measure(rig, samples, wait)
