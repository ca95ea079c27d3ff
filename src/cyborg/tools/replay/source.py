"""A recorded run served like a live one: the page's time slider sends `seek`.

A seek moves the cursor and sends every page a fresh snapshot (the `resync`
item the hub understands); every other command is refused, since a replay
cannot steer anything.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cyborg.tools import graph_view
from cyborg.tools.commands import CommandError
from cyborg.tools.dashboard.source import Item
from cyborg.tools.replay.timeline import Timeline


class ReplaySource:
    def __init__(self, timeline: Timeline, path: Path) -> None:
        self.timeline = timeline
        self.path = path
        self.index = -1
        self.t = timeline.start
        first_state = timeline.first_index("state")
        if first_state is not None:  # open on the first state, not on an empty page
            self.index, self.t = first_state, timeline.times[first_state]
        self._listeners: list[Callable[[list[Item]], None]] = []

    def now(self) -> float:
        return self.timeline.epoch + self.t

    def snapshot(self) -> dict[str, Any]:
        return self.timeline.snapshot(self.index, self.t)

    def add_listener(self, listener: Callable[[list[Item]], None]) -> None:
        self._listeners.append(listener)

    def seek(self, *, t: float | None = None, index: int | None = None) -> str:
        tl = self.timeline
        if index is not None:
            self.index = max(0, min(index, len(tl.records) - 1))
            self.t = tl.times[self.index]
        elif t is not None:
            self.t = max(tl.start, min(t, tl.end))
            self.index = tl.index_at(self.t)
        for listener in list(self._listeners):
            listener([("resync", None)])
        return f"at {self.t - tl.start:.2f} s (record {self.index + 1} of {len(tl.records)})"

    def command(self, data: Any) -> str:
        if not isinstance(data, dict) or data.get("cmd") != "seek":
            raise CommandError(f"this is a replay of {self.path.name}: it cannot be steered")
        index, t = data.get("index"), data.get("t")
        if index is not None:
            if isinstance(index, bool) or not isinstance(index, int):
                raise CommandError("'index' must be a record number")
            return self.seek(index=index)
        if isinstance(t, bool) or not isinstance(t, int | float) or not math.isfinite(t):
            raise CommandError("'t' must be a time in seconds since the run started")
        return self.seek(t=float(t))

    def download_svg(self) -> str:
        b = self.timeline.behaviour
        if b is None:
            raise graph_view.GraphUnavailable(self.timeline.graph.get("error") or "no behaviour")
        state = self.snapshot()["state"]
        last = graph_view.last_transition(b, state["previous"].split("+"), state["event"])
        return graph_view.download_svg(b, state["active"], last)

    def view_svg(self, collapsed: list[str]) -> str:
        b = self.timeline.behaviour
        if b is None:
            raise graph_view.GraphUnavailable(self.timeline.graph.get("error") or "no behaviour")
        return graph_view.view_svg(b, collapsed)

    def close(self) -> None:
        self._listeners.clear()
