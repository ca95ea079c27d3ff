"""An hour of wandering on the default map: no collisions, good coverage.

Collisions are checked independently of the simulator's grid: the exact
0.70 x 0.50 m footprint at every recorded pose against the map's wall segments,
and the centre against the forbidden areas and lines.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from cyborg.base.simulator import BaseSimulator
from cyborg.maps.default_map import load_default_map
from cyborg.maps.occupancy import PIONEER_LX_LENGTH, PIONEER_LX_WIDTH
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.std_msgs import Empty, EmptyRequest

MAP = load_default_map()
WALLS = MAP.lines / 1000.0
HALF_L, HALF_W = PIONEER_LX_LENGTH / 2, PIONEER_LX_WIDTH / 2


def _segment_hits_rectangle(x1: float, y1: float, x2: float, y2: float) -> bool:
    """Liang-Barsky: does the segment (robot frame) meet [-HALF_L, HALF_L] x [-HALF_W, HALF_W]?"""
    t0, t1 = 0.0, 1.0
    dx, dy = x2 - x1, y2 - y1
    for p, q in ((-dx, x1 + HALF_L), (dx, HALF_L - x1), (-dy, y1 + HALF_W), (dy, HALF_W - y1)):
        if p == 0:
            if q < 0:
                return False
            continue
        t = q / p
        if p < 0:
            t0 = max(t0, t)
        else:
            t1 = min(t1, t)
        if t0 > t1:
            return False
    return True


def _distance_to_segments(px: np.ndarray, py: np.ndarray, segs: np.ndarray) -> np.ndarray:
    """Distance of each point to the nearest segment: shape (points,)."""
    x1, y1, x2, y2 = (segs[:, i][None, :] for i in range(4))
    dx, dy = x2 - x1, y2 - y1
    length2 = np.maximum(dx * dx + dy * dy, 1e-12)
    t = np.clip(((px[:, None] - x1) * dx + (py[:, None] - y1) * dy) / length2, 0.0, 1.0)
    return np.hypot(px[:, None] - (x1 + t * dx), py[:, None] - (y1 + t * dy)).min(axis=1)


def collisions(trace: np.ndarray) -> int:
    near = _distance_to_segments(trace[:, 0], trace[:, 1], WALLS) < math.hypot(HALF_L, HALF_W)
    hits = 0
    for x, y, yaw in trace[near]:
        c, s = math.cos(-yaw), math.sin(-yaw)
        for wx1, wy1, wx2, wy2 in WALLS:
            ax, ay = c * (wx1 - x) - s * (wy1 - y), s * (wx1 - x) + c * (wy1 - y)
            bx, by = c * (wx2 - x) - s * (wy2 - y), s * (wx2 - x) + c * (wy2 - y)
            if _segment_hits_rectangle(ax, ay, bx, by):
                hits += 1
                break
    return hits


def forbidden_entries(trace: np.ndarray) -> int:
    count = 0
    for area in MAP.forbidden_areas():
        corners = np.array(area.area_corners()) / 1000.0
        edges = np.hstack([corners, np.roll(corners, -1, axis=0)])
        inside = np.ones(len(trace), dtype=bool)
        for x1, y1, x2, y2 in edges:
            inside &= (x2 - x1) * (trace[:, 1] - y1) - (y2 - y1) * (trace[:, 0] - x1) >= 0
        count += int(inside.sum())
    lines = np.array([c.extra for c in MAP.forbidden_lines()], dtype=np.float64) / 1000.0
    if len(lines):
        count += int((_distance_to_segments(trace[:, 0], trace[:, 1], lines) < HALF_W).sum())
    return count


def visited_share(sim: BaseSimulator, trace: np.ndarray, tile_m: float = 1.0) -> float:
    """Share of the 1 m tiles holding reachable free space that the robot's centre entered."""
    grid = sim.grid
    clear = grid.clearance >= grid.turn_clearance  # where wandering may go
    labels, _ = ndimage.label(clear, structure=np.ones((3, 3)))
    r0, c0 = grid.cell_of(trace[0, 0], trace[0, 1])
    reachable = labels == labels[r0, c0]
    k = round(tile_m / grid.resolution)
    rows_t, cols_t = -(-grid.shape[0] // k), -(-grid.shape[1] // k)
    padded = np.zeros((rows_t * k, cols_t * k), dtype=bool)
    padded[: grid.shape[0], : grid.shape[1]] = reachable
    free_tiles = padded.reshape(rows_t, k, cols_t, k).any(axis=(1, 3))
    rows = np.floor((trace[:, 1] - grid.origin[1]) / grid.resolution).astype(int) // k
    cols = np.floor((trace[:, 0] - grid.origin[0]) / grid.resolution).astype(int) // k
    visited = np.zeros_like(free_tiles)
    visited[rows, cols] = True
    return float((visited & free_tiles).sum() / free_tiles.sum())


def wander_for(seconds: float, seed: int) -> tuple[BaseSimulator, np.ndarray]:
    with EmbeddedSystem(seed=seed) as system:
        sim = BaseSimulator(system.node("rosarnl_node"), MAP, record_trace=True)
        caller = system.node("tester")
        system.run(caller.call("/rosarnl_node/wander", Empty, EmptyRequest()))
        system.run_for(seconds)
        return sim, np.array(sim.stats.trace)


def test_checker_sees_a_collision() -> None:
    """The independent checker must flag a footprint across a wall (else it proves nothing)."""
    wall_x = 0.0  # the atrium's west wall runs along x = 0 for y in 0..6
    assert collisions(np.array([[wall_x + 0.3, 3.0, 0.0]])) == 1  # 0.35 m half length
    assert collisions(np.array([[wall_x + 0.3, 3.0, math.pi / 2]])) == 0  # 0.25 m half width
    assert collisions(np.array([[wall_x + 0.2, 3.0, math.pi / 2]])) == 1
    assert collisions(np.array([[wall_x + 0.3, 3.0, math.pi / 4]])) == 1  # the corner
    assert collisions(np.array([[wall_x + 0.45, 3.0, 0.0]])) == 0


def test_one_simulated_hour_of_wandering() -> None:
    sim, trace = wander_for(3600.0, seed=3)
    assert len(trace) >= 35_000
    assert collisions(trace) == 0
    assert forbidden_entries(trace) == 0
    assert sim.stats.blocked_steps == 0
    share = visited_share(sim, trace)
    print(f"\nwander 1 h: {sim.stats.distance_m:.0f} m driven, visited {share:.0%} of free space")
    assert sim.stats.distance_m > 800  # it keeps moving (0.4 m/s minus turns)
    assert share > 0.5


def test_wander_from_inside_the_inflated_zone_moves_out() -> None:
    """A robot left close to a wall (e.g. after a goal) wanders off without scraping it."""
    with EmbeddedSystem(seed=5) as system:
        sim = BaseSimulator(
            system.node("rosarnl_node"), MAP, start=(0.5, 3.0, math.pi), record_trace=True
        )
        assert not sim.grid.is_clear(0.5, 3.0)
        sim._on_wander(EmptyRequest())
        system.run_for(60.0)
        trace = np.array(sim.stats.trace)
        assert collisions(trace) == 0
        assert sim.grid.is_clear(*sim.pose[:2])
        assert sim.stats.distance_m > 5.0
