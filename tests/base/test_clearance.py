"""Costmap-style clearance on a map drawn here: doors the Pioneer LX fits through are
open, a gap it does not fit is closed, and corridors are driven down the middle."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cyborg.maps.arnl_map import ArnlMap
from cyborg.maps.occupancy import Footprint, GridError, grid_from_map
from cyborg.maps.planner import PlanningError, plan_route


def _two_rooms(door_m: float) -> ArnlMap:
    """Two 6 x 6 m rooms side by side, the wall between them at x = 6 with a door of
    `door_m` metres centred at y = 3.1 (not on a cell boundary)."""
    lo, hi = 3.1 - door_m / 2, 3.1 + door_m / 2
    lines = [
        (0, 0, 12, 0),
        (12, 0, 12, 6),
        (12, 6, 0, 6),
        (0, 6, 0, 0),
        (6, 0, 6, lo),
        (6, hi, 6, 6),
    ]
    return ArnlMap(lines=np.array(lines, dtype=np.float64) * 1000.0)


@pytest.mark.parametrize("door", [0.8, 0.9])
def test_a_route_passes_through_an_ordinary_door(door: float) -> None:
    grid = grid_from_map(_two_rooms(door))
    route = plan_route(grid, (2.0, 3.0), (10.0, 3.0))
    crossings = [
        (a, b)
        for a, b in zip(route.waypoints, route.waypoints[1:], strict=False)
        if (a[0] - 6.0) * (b[0] - 6.0) <= 0
    ]
    assert crossings
    for (x1, y1), (x2, y2) in crossings:
        y_at = y1 + (6.0 - x1) / (x2 - x1) * (y2 - y1)
        assert abs(y_at - 3.1) < door / 2 - 0.2  # the robot's half width fits either side


def test_no_route_through_a_gap_narrower_than_the_robot() -> None:
    grid = grid_from_map(_two_rooms(0.45))
    with pytest.raises(PlanningError, match="no collision-free path"):
        plan_route(grid, (2.0, 3.0), (10.0, 3.0))


def test_a_narrower_footprint_passes_the_gap() -> None:
    grid = grid_from_map(_two_rooms(0.45), footprint=Footprint(0.3, 0.2))
    plan_route(grid, (2.0, 3.0), (10.0, 3.0))


def _distance_to_walls(x: float, y: float, walls: list[tuple[float, ...]]) -> float:
    best = math.inf
    for x1, y1, x2, y2 in walls:
        dx, dy = x2 - x1, y2 - y1
        t = max(0.0, min(1.0, ((x - x1) * dx + (y - y1) * dy) / (dx * dx + dy * dy)))
        best = min(best, math.hypot(x - (x1 + t * dx), y - (y1 + t * dy)))
    return best


def test_routes_keep_to_the_middle_of_a_3m_corridor() -> None:
    """An L-shaped 3 m corridor: along it and round its inner corner the route keeps
    at least 0.6 m from every wall, though hugging the corner would be shorter."""
    walls = [
        (0, 0, 20, 0),  # outer wall of the east-west leg
        (20, 0, 20, 20),  # outer wall of the north-south leg
        (0, 3, 17, 3),  # inner walls, meeting at the inner corner (17, 3)
        (17, 3, 17, 20),
        (0, 0, 0, 3),
        (17, 20, 20, 20),
    ]
    amap = ArnlMap(lines=np.array(walls, dtype=np.float64) * 1000.0)
    grid = grid_from_map(amap)
    route = plan_route(grid, (1.5, 1.5), (18.5, 18.5))
    for (x1, y1), (x2, y2) in zip(route.waypoints, route.waypoints[1:], strict=False):
        for t in np.linspace(0, 1, 200):
            x, y = x1 + t * (x2 - x1), y1 + t * (y2 - y1)
            assert _distance_to_walls(x, y, walls) >= 0.6, (x, y)
    assert route.length_m < 36.0  # yet no needless detour (the middle line is 34 m)


def test_with_inflation_zero_the_route_hugs_the_corner() -> None:
    """The cost is what keeps the route off the walls: without it the optimum cuts in."""
    walls = [(0, 0, 20, 0), (20, 0, 20, 20), (0, 3, 17, 3), (17, 3, 17, 20), (0, 0, 0, 3)]
    walls += [(17, 20, 20, 20)]
    amap = ArnlMap(lines=np.array(walls, dtype=np.float64) * 1000.0)
    route = plan_route(grid_from_map(amap, inflation=0.0), (1.5, 1.5), (18.5, 18.5))
    closest = min(math.dist(p, (17.0, 3.0)) for p in route.waypoints)
    assert closest < 0.5


@pytest.mark.parametrize("text", ["0.7", "axb", "0x0.5", "0.7x-1", "1x2x3"])
def test_a_bad_footprint_is_refused(text: str) -> None:
    with pytest.raises(GridError, match="footprint"):
        Footprint.parse(text)


def test_footprint_radii() -> None:
    lx = Footprint.parse("0.70x0.50")
    assert lx.inscribed_radius == pytest.approx(0.25)
    assert lx.circumscribed_radius == pytest.approx(0.43, abs=0.005)
