"""ARIA-style wander: drive straight at 400 mm/s, turn away from anything within 450 mm.

Obstacles here are everything the robot may not enter (walls, furniture, forbidden
zones, run-time obstacles), kept at the distance at which the footprint can turn
in any orientation (`OccupancyGrid.is_clear`, from the grid's footprint): the probe
looks ahead by the avoid distance plus the stopping distance, so the robot turns
before free space ends. Unlike ARIA's plain bounce, the new heading (after an
obstacle, and every 2-6 m) is drawn at random weighted by how much little-visited
free space lies that way (1 m tiles), so an hour covers rooms behind doors and not
only the biggest hall. The simulator refuses any step that would leave that clear space,
so wandering stays in it by construction.
"""

from __future__ import annotations

import math
import random

from cyborg.base.kinematics import BaseLimits, Pose2D, wrap_angle
from cyborg.maps.occupancy import OccupancyGrid


class Wander:
    def __init__(self, grid: OccupancyGrid, limits: BaseLimits, rng: random.Random) -> None:
        self.grid = grid
        self.limits = limits
        self.rng = rng
        self._turn_target: float | None = None
        self._next_swerve = self._swerve_distance()
        self._travelled = 0.0
        self._visits: dict[tuple[int, int], int] = {}
        """Entries into each 1 m tile: wander prefers directions it has seen least."""
        self._last_tile: tuple[int, int] | None = None

    def _swerve_distance(self) -> float:
        return self.rng.uniform(2.0, 6.0)

    def _passable(self, x: float, y: float, here: float) -> bool:
        """Free space, or (for a robot that ended up too close to something) a place
        no closer to obstacles than where it is now, so it can back out."""
        return self.grid.is_clear(x, y) or self.grid.clearance_at(x, y) >= here

    def clear_ahead(self, pose: Pose2D, heading: float, v: float) -> bool:
        x, y, _ = pose
        here = self.grid.clearance_at(x, y)
        reach = self.limits.wander_avoid_distance + v * v / (2 * self.limits.trans_decel)
        steps = max(2, math.ceil(reach / (self.grid.resolution / 2)))
        for i in range(1, steps + 1):
            d = reach * i / steps
            if not self._passable(x + d * math.cos(heading), y + d * math.sin(heading), here):
                return False
        return True

    def _novelty(self, pose: Pose2D, heading: float, limit: float = 10.0) -> float:
        """How much little-visited free space lies straight ahead along `heading`:
        the sum over the free stretch (0.5 m steps) of 1 / (1 + visits of its tile)."""
        x, y, _ = pose
        here = self.grid.clearance_at(x, y)
        score = 0.0
        d = 0.0
        while d < limit:
            d += 0.5
            px, py = x + d * math.cos(heading), y + d * math.sin(heading)
            if not self._free_line(
                x + (d - 0.5) * math.cos(heading), y + (d - 0.5) * math.sin(heading), px, py, here
            ):
                break
            score += 1.0 / (1.0 + self._visits.get(self._tile(px, py), 0))
        return score

    def _free_line(self, x1: float, y1: float, x2: float, y2: float, here: float) -> bool:
        steps = 5
        return all(
            self._passable(x1 + (x2 - x1) * i / steps, y1 + (y2 - y1) * i / steps, here)
            for i in range(1, steps + 1)
        )

    @staticmethod
    def _tile(x: float, y: float) -> tuple[int, int]:
        return (math.floor(x), math.floor(y))

    def command(self, pose: Pose2D, v: float, dt: float) -> tuple[float, float]:
        yaw = pose[2]
        self._travelled += abs(v) * dt
        tile = self._tile(pose[0], pose[1])
        if tile != self._last_tile:
            self._visits[tile] = self._visits.get(tile, 0) + 1
            self._last_tile = tile
        if self._turn_target is None and self._travelled >= self._next_swerve:
            self._travelled = 0.0
            self._next_swerve = self._swerve_distance()
            self._turn_target = self._open_heading(pose, include_ahead=True)
        if (
            not self.grid.is_clear(pose[0], pose[1])
            and not self.clear_ahead(pose, yaw, v)
            and self.clear_ahead(pose, wrap_angle(yaw + math.pi), 0.0)
        ):
            # too close to something to turn safely: back out first (ARIA's stall recover)
            self._turn_target = None
            return -0.2, 0.0
        if self._turn_target is None and not self.clear_ahead(pose, yaw, v):
            self._turn_target = self._escape_heading(pose)
        if self._turn_target is not None:
            error = wrap_angle(self._turn_target - yaw)
            if abs(error) < math.radians(8) and self.clear_ahead(pose, yaw, 0.0):
                self._turn_target = None
            elif abs(error) < math.radians(8):
                self._turn_target = self._escape_heading(pose)
            else:
                w = max(-self.limits.path_rot_speed, min(self.limits.path_rot_speed, 2.0 * error))
                return 0.0, w
        return self.limits.wander_speed, 0.0

    def _escape_heading(self, pose: Pose2D) -> float:
        return self._open_heading(pose, include_ahead=False)

    def _open_heading(self, pose: Pose2D, include_ahead: bool) -> float:
        """A random open direction, more likely the more unvisited space lies that way
        (so doors and side corridors get explored, not only the biggest hall)."""
        yaw = pose[2]
        angles = range(0 if include_ahead else 30, 360, 30)
        candidates = [
            wrap_angle(yaw + math.radians(a) + self.rng.uniform(-0.2, 0.2)) for a in angles
        ]
        scores = [self._novelty(pose, h) for h in candidates]
        weights = [score**2 for score in scores]
        if not any(weights):
            return self.rng.choice(candidates)
        return self.rng.choices(candidates, weights)[0]
