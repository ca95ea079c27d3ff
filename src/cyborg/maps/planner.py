"""Cheapest collision-free paths on an occupancy grid.

The grid's cells cost 1 far from obstacles and more near them (costmap-style
inflation, see `cyborg.maps.occupancy`); blocked cells are impassable. The search
is scikit-image's `MCP_Geometric` (Dijkstra in Cython over the 8-connected grid, a
step costs the mean of its two cells times its length, sqrt(2) cells diagonally),
limited to an ellipse-like region around start and goal that is
widened until it provably holds the optimum (see `grid_shortest_path`). MCP was
chosen over pyastar2d, which is A* in C++ but charges a diagonal step the same as
a straight one, and over scipy's csgraph, which needs the grid turned into a
sparse graph first (slower than the search itself). The grid path is then
shortened by string pulling: a straight shortcut replaces part of the path only
when it is collision-free and costs no more than the part it replaces, so the
robot drives straight lines instead of 45-degree zig-zags without cutting closer
to walls than the optimal grid path did.
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy import ndimage
from skimage.graph import MCP_Geometric

from cyborg.errors import CyborgError
from cyborg.maps.occupancy import BoolGrid, FloatGrid, OccupancyGrid

Cell = tuple[int, int]


class PlanningError(CyborgError):
    """No route: `reason` says why (start or goal not free, or no path)."""

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


@dataclass(frozen=True, slots=True)
class Route:
    cells: list[Cell]
    """The cheapest 8-connected grid path, start cell to goal cell."""
    grid_length_m: float
    """Its length: straight steps count one cell, diagonal steps sqrt(2) cells."""
    cost: float
    """Its cost (cell costs times step lengths, in cells): what the search minimised."""
    waypoints: list[tuple[float, float]]
    """The smoothed path in metres, from the start point to the goal point."""
    plan_ms: float

    @property
    def length_m(self) -> float:
        return polyline_length(self.waypoints)


def polyline_length(points: list[tuple[float, float]]) -> float:
    return sum(math.dist(a, b) for a, b in itertools.pairwise(points))


SQRT2 = math.sqrt(2.0)
FIRST_BOUND_FACTOR = 1.25
"""The first search covers cells on paths up to this times the octile distance."""
BOXED_IN_M2 = 0.5
"""A start whose free space covers less than this (m2; the robot's centre can move
about 0.4 m at most) is boxed in rather than cut off from the goal."""
_EPS = 1e-9


def octile(dr: float | np.ndarray, dc: float | np.ndarray) -> Any:
    """Length of the shortest 8-connected path on an empty grid (a lower bound)."""
    dr, dc = np.abs(dr), np.abs(dc)
    return np.maximum(dr, dc) + (SQRT2 - 1.0) * np.minimum(dr, dc)


def cells_length(cells: list[Cell]) -> float:
    """Length in cells of an 8-connected path (straight 1, diagonal sqrt 2)."""
    return sum(
        SQRT2 if (a[0] != b[0] and a[1] != b[1]) else 1.0 for a, b in itertools.pairwise(cells)
    )


def as_costs(grid: BoolGrid | FloatGrid) -> FloatGrid:
    """A cost grid: a boolean grid means blocked (inf) or free (1)."""
    if grid.dtype == np.bool_:
        return np.where(grid, np.inf, 1.0)
    return grid.astype(np.float64, copy=False)


def component_labels(blocked: BoolGrid) -> npt.NDArray[np.int32]:
    """8-connected components of the free cells (0 = blocked)."""
    labels, _ = ndimage.label(~blocked, structure=np.ones((3, 3), dtype=bool))
    return labels.astype(np.int32, copy=False)


def _search_within(
    costs: FloatGrid, start: Cell, goal: Cell, bound: float
) -> tuple[list[Cell], float, bool]:
    """Dijkstra (MCP) over the cells x with octile(start, x) + octile(x, goal) <= bound,
    cropped to their bounding box. Returns the path, its cost (inf if none) and whether
    no free cell of the grid was left out (then the answer holds for the whole grid)."""
    rows, cols = costs.shape
    (sr, sc), (gr, gc) = start, goal
    # a cell with octile sum <= bound lies within (bound - axis gap) / 2 of the pair
    reach_r = (bound - abs(sr - gr)) / 2.0
    reach_c = (bound - abs(sc - gc)) / 2.0
    r0 = max(0, math.floor(min(sr, gr) - reach_r))
    r1 = min(rows, math.ceil(max(sr, gr) + reach_r) + 1)
    c0 = max(0, math.floor(min(sc, gc) - reach_c))
    c1 = min(cols, math.ceil(max(sc, gc) + reach_c) + 1)
    rr = np.arange(r0, r1)[:, None]
    cc = np.arange(c0, c1)[None, :]
    lower = octile(rr - sr, cc - sc) + octile(rr - gr, cc - gc)
    outside = lower > bound + _EPS
    crop = costs[r0:r1, c0:c1]
    complete = (r0, r1, c0, c1) == (0, rows, 0, cols) and not bool(
        (outside & np.isfinite(crop)).any()
    )
    mcp = MCP_Geometric(np.where(outside, np.inf, crop), fully_connected=True)
    local_start, local_goal = (sr - r0, sc - c0), (gr - r0, gc - c0)
    cumulative, _ = mcp.find_costs([local_start], [local_goal], find_all_ends=True)
    length = float(cumulative[local_goal])
    if not math.isfinite(length):
        return [], math.inf, complete
    cells = [(int(r) + r0, int(c) + c0) for r, c in mcp.traceback(local_goal)]
    return cells, length, complete


def grid_shortest_path(
    grid: BoolGrid | FloatGrid,
    start: Cell,
    goal: Cell,
    labels: npt.NDArray[np.int32] | None = None,
) -> tuple[list[Cell], float]:
    """The cheapest 8-connected path from `start` to `goal` avoiding blocked cells,
    and its cost in cells. `grid` is a cost grid (every cell >= 1, inf = blocked) or
    a boolean blocked grid (free cells cost 1: the cost is the length). Raises
    PlanningError when there is none.

    Exact, but faster than one Dijkstra over the whole grid: as no cell costs less
    than 1, every cell of a path of cost C has octile(start, x) + octile(x, goal) <= C,
    so a search limited to the
    cells within a bound B that finds a path of cost <= B has found the optimum.
    B starts a little above the octile distance and grows (to the cost found, or
    by a widening slack) until that holds. `labels` (from `component_labels`) lets an
    unreachable goal fail at once."""
    costs = as_costs(grid)
    blocked = ~np.isfinite(costs)
    for name, (row, col) in (("start", start), ("goal", goal)):
        if not (0 <= row < blocked.shape[0] and 0 <= col < blocked.shape[1]):
            raise PlanningError(f"{name} is outside the map")
        if blocked[row, col]:
            raise PlanningError(f"{name} is not in free space")
    if labels is None:
        labels = component_labels(blocked)
    if labels[start] != labels[goal]:
        raise PlanningError("no collision-free path to the goal")
    straight = float(octile(start[0] - goal[0], start[1] - goal[1]))
    slack = max(2.0, 0.02 * straight)
    # routes in buildings cost a little more than their length (detours, and the
    # inflation near doors): start wide enough that one search usually suffices
    bound = straight * FIRST_BOUND_FACTOR + slack
    while True:
        cells, length, complete = _search_within(costs, start, goal, bound)
        if length <= bound + _EPS or (complete and math.isfinite(length)):
            return cells, length
        if complete:  # pragma: no cover - excluded by the component check
            raise PlanningError("no collision-free path to the goal")
        if math.isfinite(length):
            bound = length  # the optimum is at most this: the next search is final
        else:
            slack *= 4.0
            bound = straight * FIRST_BOUND_FACTOR + slack


def _samples(
    grid: OccupancyGrid, a: tuple[float, float], b: tuple[float, float]
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]] | None:
    """Cells under points every third of a cell along a-b; None if any is off the grid."""
    res = grid.resolution
    steps = max(2, math.ceil(math.dist(a, b) / (res / 3)) + 1)
    t = np.linspace(0.0, 1.0, steps)
    xs = a[0] + t * (b[0] - a[0])
    ys = a[1] + t * (b[1] - a[1])
    cols = np.floor((xs - grid.origin[0]) / res).astype(np.int64)
    rows = np.floor((ys - grid.origin[1]) / res).astype(np.int64)
    rows_n, cols_n = grid.shape
    if rows.min() < 0 or cols.min() < 0 or rows.max() >= rows_n or cols.max() >= cols_n:
        return None
    return rows, cols


def segment_clear(grid: OccupancyGrid, a: tuple[float, float], b: tuple[float, float]) -> bool:
    """Whether every point of the segment a-b (metres) lies in free space."""
    cells = _samples(grid, a, b)
    return cells is not None and not bool(grid.blocked[cells].any())


def segment_cost(grid: OccupancyGrid, a: tuple[float, float], b: tuple[float, float]) -> float:
    """The cost of driving straight from a to b, in cells (inf if it meets a blocked cell):
    its length times the mean cost of the cells under it."""
    cells = _samples(grid, a, b)
    if cells is None:
        return math.inf
    return float(grid.costs[cells].mean()) * math.dist(a, b) / grid.resolution


def smooth(grid: OccupancyGrid, points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """String pulling: skip points while the straight line from the last kept point
    is collision-free and costs no more than the stretch of path it replaces."""
    if len(points) <= 2:
        return list(points)
    # the cost along the path so far, by the same rule as `segment_cost` (a step costs
    # the mean of its ends' cells times its length)
    xy = np.asarray(points, dtype=np.float64)
    cols = np.floor((xy[:, 0] - grid.origin[0]) / grid.resolution).astype(np.int64)
    rows = np.floor((xy[:, 1] - grid.origin[1]) / grid.resolution).astype(np.int64)
    rows = np.clip(rows, 0, grid.shape[0] - 1)
    cols = np.clip(cols, 0, grid.shape[1] - 1)
    cell_costs = grid.costs[rows, cols]
    steps = np.hypot(*np.diff(xy, axis=0).T) / grid.resolution
    prefix = np.concatenate([[0.0], np.cumsum(steps * (cell_costs[:-1] + cell_costs[1:]) / 2)])
    # only the corners of the grid path are candidates: dropping the points inside a
    # straight run leaves the same polyline, and saves most of the line checks
    delta = np.round(np.diff(xy, axis=0), 9)
    turns = np.any(delta[1:] != delta[:-1], axis=1)
    keep = [0, *(np.nonzero(turns)[0] + 1).tolist(), len(points) - 1]
    out = [points[0]]
    anchor = 0
    k = 1
    while k < len(keep) - 1:
        i, nxt = keep[k], keep[k + 1]
        along = float(prefix[nxt] - prefix[anchor])
        if segment_cost(grid, points[anchor], points[nxt]) <= along * (1 + 1e-9) + _EPS:
            k += 1
            continue
        out.append(points[i])
        anchor = i
        k += 1
    out.append(points[-1])
    return out


def nearest_free_cell(grid: OccupancyGrid, x: float, y: float, radius: float) -> Cell | None:
    """The free cell nearest to (x, y) within `radius` metres, or None."""
    row, col = grid.cell_of(x, y)
    if grid.inside(row, col) and not grid.blocked[row, col]:
        return (row, col)
    reach = math.ceil(radius / grid.resolution)
    r0, r1 = max(0, row - reach), min(grid.shape[0], row + reach + 1)
    c0, c1 = max(0, col - reach), min(grid.shape[1], col + reach + 1)
    if r0 >= r1 or c0 >= c1:
        return None
    window = ~grid.blocked[r0:r1, c0:c1]
    if not window.any():
        return None
    rr, cc = np.nonzero(window)
    d2 = (rr + r0 - row) ** 2 + (cc + c0 - col) ** 2
    best = int(np.argmin(d2))
    if d2[best] > reach**2:
        return None
    return (int(rr[best] + r0), int(cc[best] + c0))


_LABELS: dict[int, tuple[int, BoolGrid, npt.NDArray[np.int32]]] = {}


def free_regions(grid: OccupancyGrid) -> npt.NDArray[np.int32]:
    """The connected free regions of the grid's current state, as one label per cell
    (cached, one entry per grid): two cells with the same label are reachable from each
    other."""
    key = id(grid)
    cached = _LABELS.get(key)
    if cached is not None and cached[0] == grid.version and cached[1] is grid.blocked:
        return cached[2]
    if len(_LABELS) > 8:
        _LABELS.clear()
    labels = component_labels(grid.blocked)
    _LABELS[key] = (grid.version, grid.blocked, labels)
    return labels


def plan_route(
    grid: OccupancyGrid,
    start: tuple[float, float],
    goal: tuple[float, float],
    start_tolerance: float = 0.3,
) -> Route:
    """Plan from `start` to `goal` (metres). A start just inside the inflated zone (a
    robot that stopped close to a wall) is moved to the nearest free cell within
    `start_tolerance`; a goal must be in free space."""
    began = time.perf_counter()
    if not all(math.isfinite(v) for v in (*start, *goal)):
        raise PlanningError(f"start {start} and goal {goal} must be finite")
    goal_cell = grid.cell_of(*goal)
    if not grid.inside(*goal_cell):
        raise PlanningError("goal is outside the map")
    if grid.blocked[goal_cell]:
        raise PlanningError(
            "goal is not in free space (in or too close to an obstacle or a forbidden area)"
        )
    start_cell = nearest_free_cell(grid, start[0], start[1], start_tolerance)
    if start_cell is None:
        raise PlanningError("start is not in free space (the robot is boxed in)")
    labels = free_regions(grid)
    if labels[start_cell] != labels[goal_cell]:
        area = np.count_nonzero(labels == labels[start_cell]) * grid.resolution**2
        if area < BOXED_IN_M2:
            raise PlanningError("start is boxed in: no free way out of where the robot is")
    cells, cost = grid_shortest_path(grid.costs, start_cell, goal_cell, labels)
    centres = [grid.centre_of(r, c) for r, c in cells]
    points = [start, *centres[1:-1], goal] if len(centres) >= 2 else [start, goal]
    if start_cell != grid.cell_of(*start):
        # the start is inside the lethal zone: leave it straight to the first free cell
        waypoints = [start, *smooth(grid, [centres[0], *points[1:]])]
    else:
        waypoints = smooth(grid, points)
    return Route(
        cells,
        cells_length(cells) * grid.resolution,
        cost,
        waypoints,
        (time.perf_counter() - began) * 1000.0,
    )
