"""The planner's parts one by one: path length, components, segment sampling at the grid's
edges, string pulling and its errors (the mutation run's survivors, docs/testing.md)."""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.base.occupancy import Footprint, OccupancyGrid
from cyborg.base.planner import (
    PlanningError,
    cells_length,
    component_labels,
    grid_shortest_path,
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
    assert cells_length([(0, 0), (1, 1), (1, 2), (2, 2), (3, 1)]) == pytest.approx(
        2 * SQRT2 + 2
    )
    assert cells_length([(5, 5)]) == 0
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
    import cyborg.base.planner as planner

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
