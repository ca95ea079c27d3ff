"""`/graph.svg` rendered at most once per `interval` real seconds, whoever asks.

A hostile page can make the browser load the download again and again; each
was a graphviz run (the robot slowed to 0.69x). The renderer itself caches per
behaviour and highlighted state (`graph_view.download_svg`); on top of that,
`RateLimitedRender` shares one render among concurrent requests and serves
the last one to requests within `interval` of it, so a state that changes
all the time still costs at most one run a second. Every graph the app renders
(the download and the collapsed views) goes through one `Renderer`: one
graphviz run at a time, so a flood of distinct views queues instead of taking
every core from the robot.
"""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")

GRAPH_INTERVAL = 1.0


class Renderer:
    """Runs blocking renders in a thread, one at a time (see the module docstring)."""

    def __init__(self) -> None:
        self._lock = asyncio.Lock()

    async def run(self, render: Callable[..., T], *args: object) -> T:
        """`render(*args)` in a thread, after any render already running."""
        async with self._lock:
            return await asyncio.get_running_loop().run_in_executor(None, render, *args)


class RateLimitedRender:
    """`render()` (blocking, run in a thread) at most once per `interval` (real time)."""

    def __init__(
        self, render: Callable[[], str], renderer: Renderer, interval: float = GRAPH_INTERVAL
    ) -> None:
        self.render = render
        self.renderer = renderer
        self.interval = interval
        self._last: str | None = None
        self._at = -float("inf")
        self._lock = asyncio.Lock()

    async def get(self) -> str:
        """The rendering: fresh, or the last one when it is under `interval` old."""
        async with self._lock:
            if self._last is not None and time.monotonic() - self._at < self.interval:
                return self._last
            svg = await self.renderer.run(self.render)
            self._last, self._at = svg, time.monotonic()
            return svg
