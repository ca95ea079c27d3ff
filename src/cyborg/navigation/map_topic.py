"""The route check from a map_server map (`nav_msgs/OccupancyGrid` on `/map`).

With Nav2 the robot's map is not a file the system was started with but what Nav2's
map_server publishes (transient local: a late subscriber gets it at once). The module plans
on it as on a map file, so that it promises only places with a route. Cells at or above
map_server's default `occupied_thresh` (0.65, i.e. 65) are obstacles; unknown cells (-1)
are kept out of routes (forbidden), as a visitor should not be led into unmapped space.
Before the first pose arrives the robot is taken to be at the map frame's origin, where
Nav2's AMCL puts it by default.
"""

from __future__ import annotations

import math

import numpy as np

from cyborg.errors import CyborgError
from cyborg.maps.occupancy import DEFAULT_INFLATION, OccupancyGrid
from cyborg.msgs import nav_msgs
from cyborg.navigation.reach import RouteCheck

OCCUPIED_FROM = 65
"""map_server's default occupied_thresh (0.65), in the grid's percent."""


def grid_from_message(
    msg: nav_msgs.OccupancyGrid, inflation: float = DEFAULT_INFLATION
) -> OccupancyGrid:
    """The planning grid of a map_server map (CyborgError when the message is not one)."""
    info = msg.info
    rows, cols = int(info.height), int(info.width)
    if rows <= 0 or cols <= 0 or len(msg.data) != rows * cols:
        raise CyborgError(
            f"map of {cols} x {rows} cells carries {len(msg.data)} values, not {rows * cols}"
        )
    if not (math.isfinite(info.resolution) and info.resolution > 0):
        raise CyborgError(f"map resolution must be > 0 m, got {info.resolution!r}")
    cells = np.asarray(msg.data, dtype=np.int16).reshape(rows, cols)
    origin = (float(info.origin.position.x), float(info.origin.position.y))
    return OccupancyGrid(
        float(info.resolution),
        origin,
        cells >= OCCUPIED_FROM,
        cells < 0,
        inflation=inflation,
    )


def route_check_from_message(msg: nav_msgs.OccupancyGrid) -> RouteCheck:
    """The route check on a map_server map, starting at the map origin."""
    return RouteCheck(grid_from_message(msg), (0.0, 0.0), 0.0)
