"""Planner properties on random grids, checked against an independent exact search."""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from cyborg.maps.arnl_map import ArnlMap, Cairn
from cyborg.maps.occupancy import OccupancyGrid, grid_from_map
from cyborg.maps.planner import (
    PlanningError,
    grid_shortest_path,
    plan_route,
    segment_clear,
)

SQRT2 = math.sqrt(2)


def exact_shortest(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> float:
    """Plain Dijkstra over the 8-connected grid (straight 1, diagonal sqrt 2); inf if none."""
    rows, cols = blocked.shape
    dist = {start: 0.0}
    heap = [(0.0, start)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if (r, c) == goal:
            return d
        if d > dist[(r, c)]:
            continue
        for dr in (-1, 0, 1):
            for dc in (-1, 0, 1):
                if dr == dc == 0:
                    continue
                nr, nc = r + dr, c + dc
                if not (0 <= nr < rows and 0 <= nc < cols) or blocked[nr, nc]:
                    continue
                nd = d + (SQRT2 if dr and dc else 1.0)
                if nd < dist.get((nr, nc), math.inf):
                    dist[(nr, nc)] = nd
                    heapq.heappush(heap, (nd, (nr, nc)))
    return math.inf


@st.composite
def grids(draw: st.DrawFn) -> tuple[np.ndarray, tuple[int, int], tuple[int, int]]:
    rows = draw(st.integers(2, 24))
    cols = draw(st.integers(2, 24))
    density = draw(st.sampled_from([0.0, 0.15, 0.3, 0.45]))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    blocked = rng.random((rows, cols)) < density
    # sometimes a wall with a gap (or without: then the goal may be unreachable)
    if draw(st.booleans()) and cols > 3:
        wall = draw(st.integers(1, cols - 2))
        blocked[:, wall] = True
        if draw(st.booleans()):
            blocked[draw(st.integers(0, rows - 1)), wall] = False
    start = (draw(st.integers(0, rows - 1)), draw(st.integers(0, cols - 1)))
    goal = (draw(st.integers(0, rows - 1)), draw(st.integers(0, cols - 1)))
    blocked[start] = False
    blocked[goal] = False
    return blocked, start, goal


def exact_cheapest(costs: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> float:
    """Plain Dijkstra where a step costs the mean of its two cells times its length."""
    rows, cols = costs.shape
    dist = {start: 0.0}
    heap = [(0.0, start)]
    while heap:
        d, (r, c) = heapq.heappop(heap)
        if (r, c) == goal:
            return d
        if d > dist[(r, c)]:
            continue
        for dr, dc in itertools.product((-1, 0, 1), repeat=2):
            nr, nc = r + dr, c + dc
            if (dr, dc) == (0, 0) or not (0 <= nr < rows and 0 <= nc < cols):
                continue
            if not math.isfinite(costs[nr, nc]):
                continue
            step = (SQRT2 if dr and dc else 1.0) * (costs[r, c] + costs[nr, nc]) / 2
            if d + step < dist.get((nr, nc), math.inf):
                dist[(nr, nc)] = d + step
                heapq.heappush(heap, (d + step, (nr, nc)))
    return math.inf


def path_cost(cells: list[tuple[int, int]]) -> float:
    total = 0.0
    for (r1, c1), (r2, c2) in itertools.pairwise(cells):
        dr, dc = abs(r2 - r1), abs(c2 - c1)
        assert max(dr, dc) == 1, f"not an 8-neighbour step: {(r1, c1)} -> {(r2, c2)}"
        total += SQRT2 if dr and dc else 1.0
    return total


@settings(max_examples=120, deadline=None)
@given(grids())
def test_path_is_collision_free_and_optimal(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]],
) -> None:
    blocked, start, goal = case
    best = exact_shortest(blocked, start, goal)
    if math.isinf(best):
        with pytest.raises(PlanningError, match="no collision-free path"):
            grid_shortest_path(blocked, start, goal)
        return
    cells, length = grid_shortest_path(blocked, start, goal)
    assert cells[0] == start and cells[-1] == goal
    assert not any(blocked[c] for c in cells)
    assert math.isclose(path_cost(cells), length, rel_tol=1e-9, abs_tol=1e-9)
    assert math.isclose(length, best, rel_tol=1e-9, abs_tol=1e-9)


@settings(max_examples=80, deadline=None)
@given(grids(), st.integers(0, 2**32 - 1))
def test_path_is_optimal_for_its_cost(
    case: tuple[np.ndarray, tuple[int, int], tuple[int, int]], seed: int
) -> None:
    """With cell costs >= 1 (as inflation gives) the pruned search is still exact."""
    blocked, start, goal = case
    costs = np.where(
        blocked, np.inf, 1.0 + 20.0 * np.random.default_rng(seed).random(blocked.shape)
    )
    best = exact_cheapest(costs, start, goal)
    if math.isinf(best):
        with pytest.raises(PlanningError, match="no collision-free path"):
            grid_shortest_path(costs, start, goal)
        return
    cells, cost = grid_shortest_path(costs, start, goal)
    assert cells[0] == start and cells[-1] == goal
    assert math.isclose(cost, best, rel_tol=1e-9, abs_tol=1e-9)


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([0.2, 0.35]))
def test_winding_mazes_need_the_bound_to_grow(seed: int, density: float) -> None:
    """Walls with single gaps at alternating ends force long detours (cost far above
    the straight line), so the search region must be widened to stay exact."""
    rng = np.random.default_rng(seed)
    blocked = rng.random((30, 30)) < density * 0.3
    for i, col in enumerate(range(4, 28, 4)):
        blocked[:, col] = True
        blocked[1 if i % 2 else 28, col] = False
    start, goal = (15, 0), (15, 29)
    blocked[start] = blocked[goal] = False
    best = exact_shortest(blocked, start, goal)
    if math.isinf(best):
        with pytest.raises(PlanningError):
            grid_shortest_path(blocked, start, goal)
        return
    cells, length = grid_shortest_path(blocked, start, goal)
    assert math.isclose(length, best, rel_tol=1e-9)
    assert length > 1.5 * 29
    assert math.isclose(path_cost(cells), length, rel_tol=1e-9)


def test_blocked_start_or_goal_gives_reasons() -> None:
    blocked = np.zeros((5, 5), dtype=bool)
    blocked[0, 0] = blocked[4, 4] = True
    with pytest.raises(PlanningError, match="start is not in free space"):
        grid_shortest_path(blocked, (0, 0), (2, 2))
    with pytest.raises(PlanningError, match="goal is not in free space"):
        grid_shortest_path(blocked, (2, 2), (4, 4))
    with pytest.raises(PlanningError, match="outside"):
        grid_shortest_path(blocked, (2, 2), (9, 9))


# -- on maps: forbidden areas, smoothing -------------------------------------------


def _room(cairns: list[Cairn]) -> ArnlMap:
    w = 12000.0
    lines = np.array([[0, 0, w, 0], [w, 0, w, w], [w, w, 0, w], [0, w, 0, 0]], dtype=np.float64)
    return ArnlMap(lines=lines, cairns=cairns)


def _distance_to_polygon(px: float, py: float, corners: list[tuple[float, float]]) -> float:
    """Euclidean distance from a point to a convex polygon (0 inside)."""
    inside = True
    best = math.inf
    n = len(corners)
    for i in range(n):
        (x1, y1), (x2, y2) = corners[i], corners[(i + 1) % n]
        cross = (x2 - x1) * (py - y1) - (y2 - y1) * (px - x1)
        if cross < 0:
            inside = False
        dx, dy = x2 - x1, y2 - y1
        t = max(0.0, min(1.0, ((px - x1) * dx + (py - y1) * dy) / (dx * dx + dy * dy)))
        best = min(best, math.hypot(px - (x1 + t * dx), py - (y1 + t * dy)))
    return 0.0 if inside else best


@settings(max_examples=25, deadline=None)
@given(
    theta=st.floats(-180, 180),
    cx=st.floats(4.0, 8.0),
    cy=st.floats(4.0, 8.0),
    w=st.floats(0.3, 5.0),
    h=st.floats(0.3, 5.0),
    start=st.tuples(st.floats(0.8, 11.2), st.floats(0.8, 11.2)),
    goal=st.tuples(st.floats(0.8, 11.2), st.floats(0.8, 11.2)),
)
def test_routes_never_enter_forbidden_areas(theta, cx, cy, w, h, start, goal) -> None:  # type: ignore[no-untyped-def]
    # the area's rectangle in the unrotated frame, so that rotated it is centred at (cx, cy)
    c, s = math.cos(math.radians(-theta)), math.sin(math.radians(-theta))
    ux, uy = c * cx - s * cy, s * cx + c * cy
    extra = ((ux - w / 2) * 1000, (uy - h / 2) * 1000, (ux + w / 2) * 1000, (uy + h / 2) * 1000)
    area = Cairn("ForbiddenArea", 0, 0, theta, "", "ICON", "zone", extra)
    grid = grid_from_map(_room([area]), 0.1, 0.5)
    corners = [(x / 1000, y / 1000) for x, y in area.area_corners()]
    assume(_distance_to_polygon(start[0], start[1], corners) > 0.7)
    assume(_distance_to_polygon(goal[0], goal[1], corners) > 0.7)
    try:
        route = plan_route(grid, start, goal)
    except PlanningError as exc:
        # only possible when the zone really cuts the room in two
        assert "no collision-free path" in exc.reason
        assert max(w, h) > 3.5
        return
    for (x1, y1), (x2, y2) in zip(route.waypoints, route.waypoints[1:], strict=False):
        for t in np.linspace(0, 1, 50):
            px, py = x1 + t * (x2 - x1), y1 + t * (y2 - y1)
            assert _distance_to_polygon(px, py, corners) > 0.3
    assert route.length_m <= route.grid_length_m + 0.2
    assert route.length_m >= math.dist(start, goal) - 1e-9


def test_forbidden_line_cannot_be_crossed() -> None:
    fence = Cairn("ForbiddenLine", 0, 0, 0, "", "ICON", "fence", (6000.0, 0.0, 6000.0, 12000.0))
    grid = grid_from_map(_room([fence]), 0.1, 0.5)
    with pytest.raises(PlanningError, match="no collision-free path"):
        plan_route(grid, (3.0, 6.0), (9.0, 6.0))
    # a gap of 2 m lets the route through, and only there
    gapped = [
        Cairn("ForbiddenLine", 0, 0, 0, "", "ICON", "a", (6000.0, 0.0, 6000.0, 5000.0)),
        Cairn("ForbiddenLine", 0, 0, 0, "", "ICON", "b", (6000.0, 7000.0, 6000.0, 12000.0)),
    ]
    route = plan_route(grid_from_map(_room(gapped), 0.1, 0.5), (3.0, 1.0), (9.0, 1.0))
    crossing = [
        (a, b)
        for a, b in zip(route.waypoints, route.waypoints[1:], strict=False)
        if (a[0] - 6.0) * (b[0] - 6.0) <= 0
    ]
    for (x1, y1), (x2, y2) in crossing:
        y_at = y1 + (6.0 - x1) / (x2 - x1) * (y2 - y1) if x2 != x1 else y1
        assert 5.4 <= y_at <= 6.6


def test_smoothed_route_stays_in_free_space() -> None:
    walls = np.array(
        [
            [0, 0, 20000, 0],
            [20000, 0, 20000, 10000],
            [20000, 10000, 0, 10000],
            [0, 10000, 0, 0],
            [7000, 0, 7000, 7000],
            [13000, 3000, 13000, 10000],
        ],
        dtype=np.float64,
    )
    grid = grid_from_map(ArnlMap(lines=walls), 0.1, 0.5)
    route = plan_route(grid, (2.0, 2.0), (18.0, 8.0))
    assert len(route.waypoints) < len(route.cells) / 5
    for a, b in zip(route.waypoints, route.waypoints[1:], strict=False):
        assert segment_clear(grid, a, b)
    assert route.length_m < route.grid_length_m


def test_start_slightly_inside_the_lethal_zone_is_accepted() -> None:
    walls = np.array(
        [[0, 0, 10000, 0], [10000, 0, 10000, 10000], [10000, 10000, 0, 10000], [0, 10000, 0, 0]],
        dtype=np.float64,
    )
    grid = grid_from_map(ArnlMap(lines=walls), 0.1, 0.5)
    assert not grid.is_free(0.3, 5.0)
    route = plan_route(grid, (0.3, 5.0), (5.0, 5.0))
    assert route.waypoints[0] == (0.3, 5.0)
    with pytest.raises(PlanningError, match="start is not in free space"):
        plan_route(grid, (0.02, 5.0), (5.0, 5.0))


def test_add_disc_blocks_and_forces_a_detour() -> None:
    lines = np.array([[0, 0, 10000, 0], [0, 2000, 10000, 2000]], dtype=np.float64)
    grid: OccupancyGrid = grid_from_map(ArnlMap(lines=lines), 0.1, 0.5)
    route = plan_route(grid, (1.0, 1.0), (9.0, 1.0))
    assert route.length_m == pytest.approx(8.0, abs=0.01)
    grid.add_disc(5.0, 1.0, 0.6)  # leaves 0.4 m either side: less than the robot's width
    detour = plan_route(grid, (1.0, 1.0), (9.0, 1.0))  # around the open corridor ends
    assert detour.length_m > 12.0
    for (x1, y1), (x2, y2) in zip(detour.waypoints, detour.waypoints[1:], strict=False):
        for t in np.linspace(0, 1, 100):
            assert math.hypot(x1 + t * (x2 - x1) - 5.0, y1 + t * (y2 - y1) - 1.0) > 0.85
    grid.add_disc(0.0, 1.0, 0.6)  # now close the west end too
    grid.add_disc(10.0, 1.0, 0.6)
    with pytest.raises(PlanningError, match="no collision-free path"):
        plan_route(grid, (2.0, 1.0), (8.0, 1.0))
