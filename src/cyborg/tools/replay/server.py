"""Load a `--log` file and serve it with the dashboard's own app and page."""

from __future__ import annotations

import asyncio
from collections.abc import Callable
from pathlib import Path
from typing import Any

from cyborg.tools import graph_view
from cyborg.tools.dashboard.server import DashboardServer
from cyborg.tools.replay.log_file import read_log, start_epoch
from cyborg.tools.replay.source import ReplaySource
from cyborg.tools.replay.timeline import Timeline


def load_replay(
    log: str | Path,
    *,
    behaviour_path: str | Path | None = None,
    map_path: str | Path | None = None,
    warn: Callable[[str], None] | None = None,
) -> ReplaySource:
    """The recorded run in `log`, drawn on the behaviour and map it ran with (the shipped
    ones unless given: a log names neither); `warn` hears of a cut last line."""
    from cyborg.launch.config import default_map_path
    from cyborg.maps.arnl_map import read_map
    from cyborg.maps.geometry import map_geometry
    from cyborg.tools.attach import emotion_table, load_behaviour_or_error

    records = read_log(log, warn)
    behaviour, error = load_behaviour_or_error(behaviour_path)
    graph: dict[str, Any] = {"svg": "", "error": error}
    if behaviour is not None:
        try:
            graph["svg"] = graph_view.render_svg(
                graph_view.behaviour_to_dot(behaviour, compact=True)
            )
        except graph_view.GraphUnavailable as exc:
            graph["error"] = str(exc)
    geometry = map_geometry(read_map(map_path or default_map_path()))
    timeline = Timeline(
        records,
        epoch=start_epoch(records),
        behaviour=behaviour,
        graph=graph,
        geometry=geometry,
        emotions=emotion_table(),
    )
    return ReplaySource(timeline, Path(log))


def replay_server(
    source: ReplaySource,
    loop: asyncio.AbstractEventLoop,
    host: str,
    port: int,
    *,
    token: str | None = None,
    allow_origins: tuple[str, ...] = (),
) -> DashboardServer:
    """The dashboard over `source` on `loop` (started; the caller runs the loop)."""
    server = DashboardServer(source, loop, host, port, token, allow_origins)
    server.start()
    return server
