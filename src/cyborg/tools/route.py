"""The robot's route for viewers: from the simulator, or planned on the map (on ROS).

ARNL does not publish its planned path, so off the simulator the bridge plans
the route itself from the robot's pose to `/rosarnl_node/current_goal` with
the same planner the simulator uses, and trims it as the robot drives.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

Point = tuple[float, float]
RouteProvider = Callable[[], list[Point]]
DONE_STATES = frozenset({"REACHED_GOAL", "FAILED_PLAN", "FAILED_MOVE", "ABORTED_PATHPLAN"})


class RouteTracker:
    def __init__(self, provider: RouteProvider | None = None, arnl_map: Any = None) -> None:
        self._provider = provider
        self._map = arnl_map
        self._grid: Any = None
        self._planned: list[Point] = []
        self.error = ""

    def route(self, pose: Point | None) -> list[Point]:
        if self._provider is not None:
            return [(float(x), float(y)) for x, y in self._provider()]
        if pose is None or not self._planned:
            return []
        # drop the waypoints already passed: keep from the nearest one on
        nearest = min(range(len(self._planned)), key=lambda i: math.dist(pose, self._planned[i]))
        if nearest + 1 < len(self._planned) and math.dist(pose, self._planned[nearest]) < 0.5:
            nearest += 1
        return [pose, *self._planned[nearest:]]

    def on_goal(self, pose: Point | None, goal: Point) -> None:
        """Plan to `goal` when there is no simulator to ask (needs the map)."""
        if self._provider is not None or self._map is None or pose is None:
            return
        from cyborg.maps.occupancy import grid_from_map
        from cyborg.maps.planner import PlanningError, plan_route

        if self._grid is None:
            self._grid = grid_from_map(self._map)
        try:
            self._planned = list(plan_route(self._grid, pose, goal).waypoints)
            self.error = ""
        except PlanningError as exc:
            self._planned = []
            self.error = str(exc)

    def on_path_state(self, state: str) -> None:
        if state in DONE_STATES:
            self._planned = []
