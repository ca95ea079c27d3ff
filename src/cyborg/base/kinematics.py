"""Pioneer LX motion: limits, unicycle integration, footprint collision and path following."""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass

import numpy as np

from cyborg.maps.occupancy import OccupancyGrid

Pose2D = tuple[float, float, float]
"""x (m), y (m), yaw (rad) in the map frame."""


@dataclass(frozen=True, slots=True)
class BaseLimits:
    """Pioneer LX / ARNL parameters in SI units (the issue's mm and degree values)."""

    trans_vel_max: float = 1.8
    rot_vel_max: float = math.radians(180)
    trans_accel: float = 0.5
    trans_decel: float = 0.6
    rot_accel: float = math.radians(180)
    """Not given for the LX; ARIA's default rotational acceleration for Pioneers."""
    path_speed: float = 0.75
    path_rot_speed: float = math.radians(100)
    goal_tolerance: float = 0.2
    heading_tolerance: float = math.radians(10)
    wander_speed: float = 0.4
    wander_avoid_distance: float = 0.45


def wrap_angle(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _approach(current: float, target: float, up: float, down: float, dt: float) -> float:
    """Move `current` towards `target`: speeding up by at most `up*dt`, slowing by `down*dt`."""
    speeding_up = abs(target) > abs(current) and (current == 0 or (target > 0) == (current > 0))
    limit = (up if speeding_up else down) * dt
    return current + max(-limit, min(limit, target - current))


def apply_limits(
    v: float, w: float, v_cmd: float, w_cmd: float, limits: BaseLimits, dt: float
) -> tuple[float, float]:
    v_cmd = max(-limits.trans_vel_max, min(limits.trans_vel_max, v_cmd))
    w_cmd = max(-limits.rot_vel_max, min(limits.rot_vel_max, w_cmd))
    return (
        _approach(v, v_cmd, limits.trans_accel, limits.trans_decel, dt),
        _approach(w, w_cmd, limits.rot_accel, limits.rot_accel, dt),
    )


def integrate(pose: Pose2D, v: float, w: float, dt: float) -> Pose2D:
    """Unicycle step (midpoint heading: exact enough at 10 Hz)."""
    x, y, yaw = pose
    mid = yaw + w * dt / 2
    return (x + v * dt * math.cos(mid), y + v * dt * math.sin(mid), wrap_angle(yaw + w * dt))


@functools.cache
def _perimeter_offsets(length: float, width: float, spacing: float = 0.05) -> np.ndarray:
    half_l, half_w = length / 2, width / 2
    corners = [(half_l, half_w), (-half_l, half_w), (-half_l, -half_w), (half_l, -half_w)]
    pts: list[tuple[float, float]] = []
    for (x1, y1), (x2, y2) in zip(corners, corners[1:] + corners[:1], strict=True):
        n = max(1, math.ceil(math.hypot(x2 - x1, y2 - y1) / spacing))
        pts += [(x1 + (x2 - x1) * i / n, y1 + (y2 - y1) * i / n) for i in range(n)]
    return np.array(pts)


def footprint_collides(grid: OccupancyGrid, pose: Pose2D) -> bool:
    """Whether the grid's footprint (the Pioneer LX's 0.70 x 0.50 m unless configured)
    at `pose` overlaps a physical obstacle cell."""
    x, y, yaw = pose
    footprint = grid.footprint
    row, col = grid.cell_of(x, y)
    if not grid.inside(row, col):
        return True
    clearance = float(grid.obstacle_clearance[row, col])
    if clearance >= footprint.circumscribed_radius:
        return False
    if clearance < footprint.inscribed_radius:
        return True
    perimeter = _perimeter_offsets(footprint.length, footprint.width)
    c, s = math.cos(yaw), math.sin(yaw)
    xs = x + c * perimeter[:, 0] - s * perimeter[:, 1]
    ys = y + s * perimeter[:, 0] + c * perimeter[:, 1]
    cols = np.floor((xs - grid.origin[0]) / grid.resolution).astype(np.int64)
    rows = np.floor((ys - grid.origin[1]) / grid.resolution).astype(np.int64)
    n_rows, n_cols = grid.shape
    if rows.min() < 0 or cols.min() < 0 or rows.max() >= n_rows or cols.max() >= n_cols:
        return True
    return bool(grid.obstacles[rows, cols].any())


class PathFollower:
    """Drive along waypoints: turn in place towards the next one when it is far off the
    heading, slow down before sharp corners and the goal so the deceleration limit holds."""

    SHARP_TURN = math.radians(35)
    SWITCH_RADIUS = 0.15

    def __init__(self, waypoints: list[tuple[float, float]], limits: BaseLimits) -> None:
        self.waypoints = list(waypoints)
        self.limits = limits
        self.index = 1 if len(self.waypoints) > 1 else 0

    def remaining(self, pose: Pose2D) -> list[tuple[float, float]]:
        return [(pose[0], pose[1]), *self.waypoints[self.index :]]

    def distance_to_goal(self, pose: Pose2D) -> float:
        pts = self.remaining(pose)
        return sum(math.dist(a, b) for a, b in itertools.pairwise(pts))

    def command(self, pose: Pose2D) -> tuple[float, float]:
        x, y, yaw = pose
        last = len(self.waypoints) - 1
        while (
            self.index < last and math.dist((x, y), self.waypoints[self.index]) < self.SWITCH_RADIUS
        ):
            self.index += 1
        tx, ty = self.waypoints[self.index]
        dist = math.hypot(tx - x, ty - y)
        error = wrap_angle(math.atan2(ty - y, tx - x) - yaw)
        w_cmd = max(-self.limits.path_rot_speed, min(self.limits.path_rot_speed, 2.5 * error))
        if abs(error) > self.SHARP_TURN:
            return 0.0, w_cmd
        brake_distance = (
            dist
            if self.index == last or self._turn_at(self.index) > self.SHARP_TURN
            else self.distance_to_goal(pose)
        )
        v_cap = math.sqrt(2 * self.limits.trans_decel * 0.8 * max(0.0, brake_distance)) + 0.05
        v_cmd = min(self.limits.path_speed, v_cap) * max(0.0, math.cos(error))
        return v_cmd, w_cmd

    def _turn_at(self, i: int) -> float:
        if i <= 0 or i >= len(self.waypoints) - 1:
            return 0.0
        (ax, ay), (bx, by), (cx, cy) = self.waypoints[i - 1 : i + 2]
        return abs(wrap_angle(math.atan2(cy - by, cx - bx) - math.atan2(by - ay, bx - ax)))
