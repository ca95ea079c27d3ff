"""Map geometry as plain data (metres and radians) for drawing: walls, zones, goals."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from cyborg.maps.arnl_map import ArnlMap


def map_geometry(arnl_map: ArnlMap, max_points: int = 5000) -> dict[str, Any]:
    """JSON-ready geometry: `walls` (segments), `points` (at most `max_points`, evenly
    thinned), `forbidden_areas` (corner lists), `forbidden_lines`, `goals`, `bounds`."""
    points = arnl_map.points
    if len(points) > max_points:
        points = points[np.linspace(0, len(points) - 1, max_points).astype(np.int64)]
    min_x, min_y, max_x, max_y = arnl_map.bounds()
    return {
        "units": "m",
        "walls": (arnl_map.lines / 1000.0).round(3).tolist(),
        "points": (points / 1000.0).round(3).tolist(),
        "forbidden_areas": [
            {"label": c.label, "corners": [[x / 1000.0, y / 1000.0] for x, y in c.area_corners()]}
            for c in arnl_map.forbidden_areas()
        ],
        "forbidden_lines": [
            {"label": c.label, "segment": [v / 1000.0 for v in c.extra or ()]}
            for c in arnl_map.forbidden_lines()
        ],
        "goals": [
            {
                "name": c.label,
                "type": c.type,
                "x": c.x / 1000.0,
                "y": c.y / 1000.0,
                "yaw": math.radians(c.theta),
            }
            for c in arnl_map.goals()
        ],
        "bounds": [min_x / 1000.0, min_y / 1000.0, max_x / 1000.0, max_y / 1000.0],
    }
