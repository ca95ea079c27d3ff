"""The planner's parts one by one: path length, components, segment sampling at the grid's
edges, string pulling and its errors (the mutation run's survivors, docs/testing.md)."""

from __future__ import annotations

import itertools
import math
import time
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.maps.occupancy import Footprint, OccupancyGrid
from cyborg.maps.planner import (
    BOXED_IN_M2,
    PlanningError,
    cells_length,
    component_labels,
    free_regions,
    grid_shortest_path,
    nearest_free_cell,
    octile,
    plan_route,
    segment_clear,
    segment_cost,
    smooth,
)

SQRT2 = math.sqrt(2)
SMALL = Footprint(0.1, 0.1)
"""A robot of one cell: only obstacle cells and their neighbours block."""


def free_grid(rows: int, cols: int, origin: tuple[float, float] = (0.0, 0.0)) -> OccupancyGrid:
    """A grid without obstacles (every cell costs 1), at 0.1 m."""
    empty = np.zeros((rows, cols), dtype=bool)
    return OccupancyGrid(0.1, origin, empty.copy(), empty.copy())


def test_path_length_counts_diagonal_steps_sqrt2_and_straight_ones_1() -> None:
    assert cells_length([(0, 0), (1, 1), (1, 2), (2, 2), (3, 1)]) == pytest.approx(2 * SQRT2 + 2)
    assert cells_length([(5, 5)]) == 0
    assert cells_length([(0, 1), (0, 2)]) == 1  # along a row, off the diagonal
    assert octile(3, -1) == pytest.approx(3 - 1 + SQRT2)


def test_components_label_free_cells_joined_at_corners_and_blocked_cells_zero() -> None:
    blocked = np.array(
        [
            [0, 1, 1, 0],
            [1, 0, 1, 0],
            [1, 1, 1, 0],
        ],
        dtype=bool,
    )
    labels = component_labels(blocked)
    assert labels.dtype == np.int32
    assert (labels[blocked] == 0).all() and (labels[~blocked] > 0).all()
    assert labels[0, 0] == labels[1, 1]  # diagonal neighbours are one component
    assert labels[0, 0] != labels[0, 3]
    assert labels[0, 3] == labels[2, 3]


def test_grid_path_errors_name_the_end_and_the_reason() -> None:
    blocked = np.zeros((4, 5), dtype=bool)
    blocked[:, 2] = True
    for start, goal, reason in (
        ((4, 0), (0, 0), "start is outside the map"),
        ((0, 5), (0, 0), "start is outside the map"),
        ((0, 0), (0, 5), "goal is outside the map"),
        ((0, 0), (-1, 0), "goal is outside the map"),
        ((0, 2), (0, 0), "start is not in free space"),
        ((0, 0), (0, 4), "no collision-free path to the goal"),
    ):
        with pytest.raises(PlanningError) as caught:
            grid_shortest_path(blocked, start, goal)
        assert caught.value.reason == reason
        assert str(caught.value) == reason
    # the last column and row are inside
    assert grid_shortest_path(blocked, (3, 4), (0, 3))[1] == pytest.approx(2 + SQRT2)


def test_a_goal_in_another_component_is_refused_without_searching(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import cyborg.maps.planner as planner

    searched: list[object] = []
    search = planner._search_within

    def counted(*args: Any) -> Any:
        searched.append(args)
        return search(*args)

    monkeypatch.setattr(planner, "_search_within", counted)
    blocked = np.zeros((30, 30), dtype=bool)
    blocked[:, 15] = True
    with pytest.raises(PlanningError, match="no collision-free path"):
        grid_shortest_path(blocked, (0, 0), (29, 29))
    assert searched == []  # the component labels answered


def test_segments_along_the_grid_s_edges_are_inside_and_beyond_them_are_not() -> None:
    grid = free_grid(10, 20, origin=(3.0, -1.0))  # x from 3.0 to 5.0, y from -1.0 to 0.0
    x0, y0, x1, y1 = 3.0, -1.0, 5.0 - 1e-6, -1e-6
    for a, b in (
        ((x0, y0), (x1, y0)),  # along row 0
        ((x0, y0), (x0, y1)),  # along col 0
        ((x0, y1), (x1, y1)),  # along the last row
        ((x1, y0), (x1, y1)),  # along the last col
    ):
        assert segment_clear(grid, a, b), (a, b)
        assert segment_cost(grid, a, b) == pytest.approx(math.dist(a, b) / 0.1)
    for outside in ((x0 - 0.01, -0.5), (5.0, -0.5), (4.0, y0 - 0.01), (4.0, 0.0)):
        assert not segment_clear(grid, (4.0, -0.5), outside), outside
        assert segment_cost(grid, (4.0, -0.5), outside) == math.inf


@pytest.mark.parametrize("length_cells", [9, 100])
def test_a_segment_across_a_wall_one_cell_thick_is_not_clear(length_cells: int) -> None:
    """Samples every third of a cell: no thin wall is stepped over, short or long."""
    obstacles = np.zeros((5, length_cells + 2), dtype=bool)
    wall = length_cells // 2 + 1
    obstacles[:, wall] = True
    grid = OccupancyGrid(0.1, (0.0, 0.0), obstacles, np.zeros_like(obstacles))
    grid.blocked = obstacles.copy()  # no inflation: only the wall's own cells
    a, b = (0.15, 0.25), (0.15 + length_cells * 0.1, 0.25)
    assert not segment_clear(grid, a, b)
    assert segment_clear(grid, a, ((wall - 0.01) * 0.1, 0.25))


def _cost_of_path(grid: OccupancyGrid, points: list[tuple[float, float]]) -> float:
    """The cost along a path by smooth's rule: each step the mean of its ends' cells."""
    total = 0.0
    for a, b in itertools.pairwise(points):
        ca, cb = grid.cost_at(*a), grid.cost_at(*b)
        total += (ca + cb) / 2 * math.dist(a, b) / grid.resolution
    return total


def test_on_an_empty_grid_any_path_pulls_straight() -> None:
    grid = free_grid(20, 20)
    cells = [(1, 1), (2, 2), (3, 3), (3, 4), (3, 5), (4, 6), (5, 6), (6, 6), (7, 7)]
    points = [grid.centre_of(r, c) for r, c in cells]
    assert smooth(grid, points) == [points[0], points[-1]]
    assert smooth(grid, points[:2]) == points[:2]
    assert smooth(grid, points[:1]) == points[:1]


def test_around_a_corner_the_corner_point_stays() -> None:
    obstacles = np.zeros((30, 30), dtype=bool)
    obstacles[5:, 5:] = True  # an L-shaped free region: along the bottom, then up the left
    grid = OccupancyGrid(0.1, (0.0, 0.0), obstacles, np.zeros_like(obstacles), 0.0, SMALL)
    route = plan_route(grid, (2.5, 0.15), (0.15, 2.5))
    assert route.waypoints[0] == (2.5, 0.15) and route.waypoints[-1] == (0.15, 2.5)
    bends = route.waypoints[1:-1]
    assert 1 <= len(bends) <= 2  # greedy string pulling: one or two points at the bend
    assert all(x < 0.8 and y < 0.8 for x, y in bends)  # at the bend, not along the arms
    assert all(segment_clear(grid, a, b) for a, b in itertools.pairwise(route.waypoints))


@st.composite
def maps(draw: st.DrawFn) -> tuple[OccupancyGrid, list[tuple[float, float]]]:
    rows, cols = draw(st.integers(8, 30)), draw(st.integers(8, 30))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    obstacles = rng.random((rows, cols)) < draw(st.sampled_from([0.0, 0.02, 0.05]))
    origin = (draw(st.sampled_from([0.0, -1.3, 2.05])), draw(st.sampled_from([0.0, 0.7])))
    grid = OccupancyGrid(
        0.1, origin, obstacles, np.zeros_like(obstacles), inflation=0.5, footprint=SMALL
    )
    free = np.argwhere(~grid.blocked)
    if len(free) < 2:
        return grid, []
    i, j = draw(st.integers(0, len(free) - 1)), draw(st.integers(0, len(free) - 1))
    start, goal = tuple(int(v) for v in free[i]), tuple(int(v) for v in free[j])
    try:
        cells, _ = grid_shortest_path(grid.costs, start, goal)  # type: ignore[arg-type]
    except PlanningError:
        return grid, []
    return grid, [grid.centre_of(r, c) for r, c in cells]


@settings(max_examples=150, deadline=None)
@given(maps())
def test_string_pulling_keeps_ends_clearance_and_cost_and_drops_only_what_it_may(
    case: tuple[OccupancyGrid, list[tuple[float, float]]],
) -> None:
    grid, points = case
    if len(points) < 3:
        return
    out = smooth(grid, points)
    assert out[0] == points[0] and out[-1] == points[-1]
    positions = [points.index(p) for p in out]
    assert positions == sorted(positions)  # a subsequence of the path, in order
    assert all(segment_clear(grid, a, b) for a, b in itertools.pairwise(out))
    corners = {0, len(points) - 1}
    for k in range(1, len(points) - 1):
        before = np.round(np.subtract(points[k], points[k - 1]), 9)
        after = np.round(np.subtract(points[k + 1], points[k]), 9)
        if (before != after).any():
            corners.add(k)
    ordered = sorted(corners)
    # a line that replaces a bend of the path costs no more than the path it replaces
    for p, q in itertools.pairwise(positions):
        if any(p < c < q for c in corners):
            replaced = _cost_of_path(grid, points[p : q + 1])
            assert segment_cost(grid, points[p], points[q]) <= replaced * (1 + 1e-9) + 1e-9
    # every kept interior point was needed: from the point kept before it, the line to
    # the path's next corner after it was blocked or cost more than the path there
    for prev, here in itertools.pairwise(positions[:-1]):
        assert here in corners
        nxt = ordered[ordered.index(here) + 1]
        shortcut = segment_cost(grid, points[prev], points[nxt])
        assert shortcut > _cost_of_path(grid, points[prev : nxt + 1]) * (1 + 1e-9)


@settings(max_examples=200, deadline=None)
@given(
    st.integers(0, 2**32 - 1),
    st.floats(-0.5, 2.5),
    st.floats(-0.5, 1.5),
    st.sampled_from([0.0, 0.05, 0.12, 0.3]),
)
def test_the_nearest_free_cell_is_the_nearest_within_the_radius(
    seed: int, x: float, y: float, radius: float
) -> None:
    rng = np.random.default_rng(seed)
    obstacles = rng.random((10, 20)) < 0.7
    grid = OccupancyGrid(0.1, (0.0, 0.0), obstacles, np.zeros_like(obstacles), 0.0, SMALL)
    grid.blocked = obstacles.copy()
    row, col = grid.cell_of(x, y)
    reach = math.ceil(radius / grid.resolution)
    free = [(int(r), int(c)) for r, c in np.argwhere(~grid.blocked)]
    d2 = {cell: (cell[0] - row) ** 2 + (cell[1] - col) ** 2 for cell in free}
    within = [cell for cell in free if d2[cell] <= reach**2]
    found = nearest_free_cell(grid, x, y, radius)
    if grid.inside(row, col) and not grid.blocked[row, col]:
        assert found == (row, col)
    elif not within:
        assert found is None
    else:
        assert found is not None and d2[found] == min(d2[cell] for cell in within)


def test_component_labels_are_cached_per_grid_until_it_changes() -> None:
    first, second = free_grid(10, 10), free_grid(12, 12)
    labels = free_regions(first)
    assert free_regions(second) is not labels
    assert free_regions(first) is labels  # each grid keeps its own
    first.add_disc(0.5, 0.5, 0.1)
    changed = free_regions(first)
    assert changed is not labels and changed[5, 5] == 0
    first.blocked = first.blocked.copy()  # a layer swapped without a version bump
    assert free_regions(first) is not changed


def test_route_errors_are_one_reason_each() -> None:
    obstacles = np.zeros((40, 40), dtype=bool)
    obstacles[20, :] = True  # a wall across the middle
    grid = OccupancyGrid(0.1, (0.0, 0.0), obstacles, np.zeros_like(obstacles), 0.0, SMALL)
    grid.blocked[5:8, 5:8] = False
    for start, goal, reason in (
        ((1.0, 1.0), (math.nan, 1.0), "start (1.0, 1.0) and goal (nan, 1.0) must be finite"),
        ((1.0, 1.0), (5.0, 1.0), "goal is outside the map"),
        ((1.0, 1.0), (1.0, 2.05), "goal is not in free space (in or too close to an obstacle"
         " or a forbidden area)"),
        ((1.0, 2.05), (1.0, 1.0), "start is not in free space (the robot is boxed in)"),
        ((1.0, 1.0), (1.0, 3.0), "no collision-free path to the goal"),
    ):  # fmt: skip
        with pytest.raises(PlanningError) as caught:
            plan_route(grid, start, goal, start_tolerance=0.05)
        assert caught.value.reason == reason


def test_a_start_in_a_pocket_smaller_than_boxed_in_m2_is_boxed_in() -> None:
    """A free pocket of exactly BOXED_IN_M2 is not boxed in; one cell less is."""
    cell_area = 0.5**2  # 0.5 m cells: areas are exact in binary floating point
    cells_needed = round(BOXED_IN_M2 / cell_area)
    for free_cells, reason in (
        (cells_needed - 1, "start is boxed in: no free way out of where the robot is"),
        (cells_needed, "no collision-free path to the goal"),
    ):
        blocked = np.ones((20, 20), dtype=bool)
        blocked[0, :free_cells] = False  # the pocket, along the first row
        blocked[15:, 15:] = False  # the goal's region, far away
        empty = np.zeros_like(blocked)
        grid = OccupancyGrid(0.5, (0.0, 0.0), empty, empty.copy(), 0.0, SMALL)
        grid.blocked = blocked
        grid.costs = np.where(blocked, np.inf, 1.0)
        with pytest.raises(PlanningError) as caught:
            plan_route(grid, (0.25, 0.25), (9.0, 9.0))
        assert caught.value.reason == reason


def test_a_route_reports_its_grid_path_cost_and_length() -> None:
    grid = free_grid(30, 30)
    began = time.perf_counter()
    route = plan_route(grid, (0.05, 0.05), (2.05, 1.05))
    outer_ms = (time.perf_counter() - began) * 1000.0
    cells, cost = grid_shortest_path(grid.costs, (0, 0), (10, 20))
    assert route.cells == cells and route.cost == pytest.approx(cost)
    assert route.grid_length_m == pytest.approx(cells_length(cells) * 0.1)
    assert route.waypoints == [(0.05, 0.05), (2.05, 1.05)]
    assert 0 < route.plan_ms <= outer_ms
    same_cell = plan_route(grid, (0.01, 0.01), (0.09, 0.02))
    assert same_cell.cells == [(0, 0)] and same_cell.waypoints == [(0.01, 0.01), (0.09, 0.02)]
