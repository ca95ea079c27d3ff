"""Whether the robot can stand at a place, and reach it from where it starts.

One-line reasons, for `cyborg places add` (refuse a place in a wall or off the map)
and `cyborg places check` (list the places the robot cannot reach from its start).
"""

from __future__ import annotations

from cyborg.maps.occupancy import OccupancyGrid
from cyborg.maps.planner import PlanningError, free_regions, nearest_free_cell, plan_route


def standing_problem(grid: OccupancyGrid, x: float, y: float) -> str | None:
    """Why a robot cannot stand at (x, y) m, or None if it can."""
    x0, y0 = grid.origin
    x1 = x0 + grid.shape[1] * grid.resolution
    y1 = y0 + grid.shape[0] * grid.resolution
    if not (x0 <= x < x1 and y0 <= y < y1):
        return (
            f"({x:.2f}, {y:.2f}) m is off the map, which spans x {x0:.1f}..{x1:.1f} m"
            f" and y {y0:.1f}..{y1:.1f} m"
        )
    if grid.occupied_at(x, y):
        return f"({x:.2f}, {y:.2f}) m is inside a wall or obstacle of the map"
    if not grid.is_free(x, y):
        return (
            f"({x:.2f}, {y:.2f}) m is too close to a wall, obstacle or forbidden area for"
            f" the robot ({grid.clearance_at(x, y):.2f} m clear, it needs"
            f" {grid.footprint.inscribed_radius:.2f} m)"
        )
    return None


def reach_problem(
    grid: OccupancyGrid, start: tuple[float, float], x: float, y: float
) -> str | None:
    """Why the robot starting at `start` cannot get to (x, y) m, or None if it can."""
    problem = standing_problem(grid, x, y)
    if problem is not None:
        return problem
    start_cell = nearest_free_cell(grid, start[0], start[1], 0.3)  # as plan_route does
    if (
        start_cell is not None
        and free_regions(grid)[start_cell] == free_regions(grid)[grid.cell_of(x, y)]
    ):
        return None  # one free 8-connected region: a route exists (no search needed)
    try:
        plan_route(grid, start, (x, y))
    except PlanningError as exc:
        return f"no route from the start ({start[0]:.2f}, {start[1]:.2f}) m: {exc.reason}"
    return None
