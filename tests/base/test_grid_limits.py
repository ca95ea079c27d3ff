"""The grid refuses what it cannot build: too many cells, bad resolutions, absurd
extents; the planner refuses non-finite positions."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.errors import CyborgError
from cyborg.maps.arnl_map import ArnlMap
from cyborg.maps.default_map import load_default_map
from cyborg.maps.occupancy import (
    GridError,
    GridTooLargeError,
    grid_from_map,
    smallest_resolution,
)
from cyborg.maps.planner import PlanningError, plan_route


def _box(width_mm: float, height_mm: float, x0: float = 0.0, y0: float = 0.0) -> ArnlMap:
    return ArnlMap(points=np.array([[x0, y0], [x0 + width_mm, y0 + height_mm]]))


def test_a_tiny_resolution_is_refused_before_any_allocation() -> None:
    with pytest.raises(GridTooLargeError) as info:
        grid_from_map(load_default_map(), 0.0001)
    message = str(info.value)
    assert isinstance(info.value, CyborgError)
    cells = int(re.search(r"= ([\d,]+) cells", message).group(1).replace(",", ""))  # type: ignore[union-attr]
    assert cells > 10**11
    suggested = float(re.search(r"fits is ([\d.e-]+) m", message).group(1))  # type: ignore[union-attr]
    assert 0.0001 < suggested < 0.1


@settings(max_examples=40, deadline=None)
@given(
    width=st.floats(0, 200_000),
    height=st.floats(0, 200_000),
    x0=st.floats(-1e6, 1e6),
    y0=st.floats(-1e6, 1e6),
    max_cells=st.integers(50, 20_000),
)
def test_the_suggested_resolution_is_the_smallest_that_fits(
    width: float, height: float, x0: float, y0: float, max_cells: int
) -> None:
    amap = _box(width, height, x0, y0)
    bounds = tuple(v / 1000 for v in amap.bounds())
    res = smallest_resolution(bounds, 1.0, max_cells)
    grid = grid_from_map(amap, res, max_cells=max_cells)
    assert grid.shape[0] * grid.shape[1] <= max_cells
    below = round(res - 10 ** (math.floor(math.log10(res)) - 2), 12)  # previous 3-digit value
    with pytest.raises(GridTooLargeError, match=f"limit of {max_cells:,}"):
        grid_from_map(amap, below, max_cells=max_cells)


@pytest.mark.parametrize("resolution", [0.0, -0.1, math.nan, math.inf])
def test_a_bad_resolution_is_refused(resolution: float) -> None:
    with pytest.raises(GridError, match="resolution"):
        grid_from_map(_box(1000, 1000), resolution)


@pytest.mark.parametrize("inflation", [-0.1, math.nan, math.inf])
def test_a_bad_inflation_is_refused(inflation: float) -> None:
    with pytest.raises(GridError, match="inflation"):
        grid_from_map(_box(1000, 1000), 0.1, inflation)


def test_absurd_bounds_built_in_code_are_refused_not_allocated() -> None:
    with pytest.raises(GridTooLargeError):  # 1e30 mm: numpy would fail on the dimension
        grid_from_map(_box(1e30, 10))
    with pytest.raises(GridError, match="not finite"):
        grid_from_map(ArnlMap(points=np.array([[0.0, 0.0], [math.inf, 0.0]])))


@pytest.mark.parametrize(
    ("start", "goal"), [((math.nan, 1.0), (2.0, 2.0)), ((1.0, 1.0), (math.inf, 2.0))]
)
def test_non_finite_positions_are_a_planning_error(
    start: tuple[float, float], goal: tuple[float, float]
) -> None:
    grid = grid_from_map(_box(5000, 5000))
    with pytest.raises(PlanningError, match="finite"):
        plan_route(grid, start, goal)
