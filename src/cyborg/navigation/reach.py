"""Whether the robot can plan a route to a place from where it is now.

Navigation offers to show the way, accepts a command or picks a place for its
mood only when a route exists on the map the robot drives on: a promise it
cannot keep ("would you like me to show you?", "yes", "At once.", "I am stuck")
is worse than saying at once that it cannot get there. The check plans on its
own copy of the map (the one the system was started with, as the base's), from
the robot's last reported position, or from where the base starts before the
first pose arrives.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from cyborg.maps.occupancy import DEFAULT_INFLATION, DEFAULT_RESOLUTION, OccupancyGrid
from cyborg.maps.planner import PlanningError, plan_route
from cyborg.maps.reachability import reach_problem


@dataclass
class RouteCheck:
    grid: OccupancyGrid
    start: tuple[float, float]
    """metres: where the robot is assumed to be before it reports a pose"""
    start_heading: float = 0.0
    """radians: which way it faces there"""

    def problem(self, here: tuple[float, float] | None, x: float, y: float) -> str | None:
        """Why the robot at `here` (None: at its start) cannot get to (x, y) m, or None."""
        return reach_problem(self.grid, here if here is not None else self.start, x, y)

    def route(
        self, here: tuple[float, float] | None, x: float, y: float
    ) -> list[tuple[float, float]] | None:
        """The planner's route (metres) from `here` (None: the start) to (x, y), as the base
        would drive it, or None when there is none: what 'where is ...' is told from."""
        try:
            return plan_route(self.grid, here if here is not None else self.start, (x, y)).waypoints
        except PlanningError:
            return None

    @classmethod
    def from_map_file(
        cls,
        path: str | Path,
        *,
        resolution: float = DEFAULT_RESOLUTION,
        inflation: float = DEFAULT_INFLATION,
    ) -> RouteCheck:
        """The check on the map at `path`, with the base's grid settings."""
        from cyborg.maps.arnl_map import start_pose
        from cyborg.maps.map_files import load_map
        from cyborg.maps.occupancy import grid_from_map

        amap = load_map(path)
        x, y, theta = start_pose(amap)
        return cls(grid_from_map(amap, resolution, inflation), (x, y), theta)
