"""A simulated Pioneer LX behind the rosarnl_node interface, on the node clock.

Everything lives under `/rosarnl_node/` (the node should be named `rosarnl_node`):
- action `move_base` (MoveBaseAction): plans on the map and drives; succeeds on
  arrival ("Goal succeeded"), aborts with "Goal failed: <reason>" when there is no
  plan, the robot is stuck, or wander/stop/another goal interrupts it; a cancel
  preempts it; a new goal replaces the old one. Feedback carries the pose.
- services `wander` and `stop` (std_srvs/Empty).
- topics `amcl_pose` (PoseWithCovarianceStamped, frame `map`), `current_goal`
  (Pose), `arnl_path_state` (String), `battery_status` (Float64, percent);
  subscribed: `goalname` (String, drive to a map goal by its label).
- `/map` (nav_msgs/OccupancyGrid, latched / transient-local), as map_server
  publishes it: the map's walls and obstacles (100) and free cells (0) on the
  planner's grid, once at start.

The robot moves by unicycle kinematics with the Pioneer LX limits at 10 Hz. Standing
still with nothing to do it is not ticked at 10 Hz but every `KEEPALIVE_S` seconds
(`cyborg.base.ticks`): its pose is published when it changes and at that keep-alive
rate, its battery as before, every 10 s. A step
that would make the footprint overlap an obstacle is refused (the robot stops and
replans; it is "stuck" after a few seconds of that), so collisions cannot happen;
refused steps are counted in `blocked_steps`.
"""

from __future__ import annotations

import asyncio
import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cyborg import names
from cyborg.base.kinematics import (
    BaseLimits,
    PathFollower,
    Pose2D,
    apply_limits,
    footprint_collides,
    integrate,
    wrap_angle,
)
from cyborg.base.ticks import ControlTicks
from cyborg.base.wander import Wander
from cyborg.maps.arnl_map import ArnlMap, Cairn, MapError, start_pose
from cyborg.maps.occupancy import DEFAULT_INFLATION, DEFAULT_RESOLUTION, grid_from_map
from cyborg.maps.planner import PlanningError, Route, plan_route, segment_clear
from cyborg.msgs.base import MessageError
from cyborg.msgs.geometry_msgs import (
    Pose,
    PoseStamped,
    PoseWithCovariance,
    PoseWithCovarianceStamped,
)
from cyborg.msgs.move_base_msgs import MoveBaseAction, MoveBaseFeedback, MoveBaseResult
from cyborg.msgs.nav_msgs import FREE, OCCUPIED, MapMetaData, OccupancyGrid
from cyborg.msgs.std_msgs import Empty, EmptyResponse, Float64, Header, String
from cyborg.node.actions import ServerGoal
from cyborg.node.api import Node

PLANNING_PATH = "PLANNING_PATH"
MOVING_TO_GOAL = "MOVING_TO_GOAL"
REACHED_GOAL = "REACHED_GOAL"
FAILED_PLAN = "FAILED_PLAN"
FAILED_MOVE = "FAILED_MOVE"
ABORTED_PATHPLAN = "ABORTED_PATHPLAN"

STUCK_AFTER = 3.0
"""Seconds of refused steps (with replanning) before a goal fails as stuck."""
KEEPALIVE_S = 10.0
"""Seconds between two ticks of a base at rest: its pose and battery are published then."""
_COVARIANCE = tuple(0.0025 if i in (0, 7) else 0.0007 if i == 35 else 0.0 for i in range(36))


@dataclass
class _GoalRun:
    x: float
    y: float
    yaw: float | None
    name: str
    done: asyncio.Future[tuple[bool, str]]
    follower: PathFollower | None = None
    route: Route | None = None
    blocked_since: float | None = None
    feedback: Any = None


@dataclass
class BaseStats:
    distance_m: float = 0.0
    blocked_steps: int = 0
    goals_succeeded: int = 0
    goals_failed: int = 0
    trace: list[Pose2D] = field(default_factory=list)


class BaseSimulator:
    def __init__(
        self,
        node: Node,
        arnl_map: ArnlMap,
        start: Pose2D | None = None,
        *,
        rate_hz: float = 10.0,
        resolution: float = DEFAULT_RESOLUTION,
        inflation: float = DEFAULT_INFLATION,
        limits: BaseLimits | None = None,
        record_trace: bool = False,
        keepalive_s: float = KEEPALIVE_S,
    ) -> None:
        self.node = node
        self.map = arnl_map
        self.limits = limits or BaseLimits()
        self.grid = grid_from_map(arnl_map, resolution, inflation)
        self.dt = 1.0 / rate_hz
        x, y, yaw = start if start is not None else start_pose(arnl_map)
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            raise ValueError(f"start pose must be finite, got {(x, y, yaw)!r}")
        self.pose: Pose2D = (x, y, wrap_angle(yaw))
        if footprint_collides(self.grid, self.pose):
            node.log.warning(
                "start pose (%.2f, %.2f) overlaps an obstacle: the robot is stuck", x, y
            )
        self.v = 0.0
        self.w = 0.0
        self.mode = "idle"
        """'idle', 'goal' or 'wander'."""
        self._pose_msg: tuple[Pose2D, PoseWithCovariance] | None = None
        self._published: Pose2D | None = None
        """The pose last published on amcl_pose."""
        self.path_state = ""
        self.stats = BaseStats()
        self.record_trace = record_trace
        self.battery = 100.0
        self._goal: _GoalRun | None = None
        self._wander = Wander(self.grid, self.limits, node.random)
        self._seq = 0
        self._pose_pub = node.publisher(names.BASE_POSE, PoseWithCovarianceStamped)
        self._goal_pub = node.publisher(names.BASE_GOAL, Pose, latch=True)
        self._state_pub = node.publisher(names.BASE_PATH_STATE, String, latch=True)
        self._battery_pub = node.publisher(names.BASE_BATTERY, Float64, latch=True)
        node.subscribe(names.BASE_GOALNAME, String, self._on_goalname)
        node.serve(names.BASE_WANDER, Empty, self._on_wander)
        node.serve(names.BASE_STOP, Empty, self._on_stop)
        self._server = node.action_server(names.BASE_MOVE, MoveBaseAction, self._execute)
        self._tick_count = 0
        self._ticks = ControlTicks(node, self.dt, self._tick, max(1, round(keepalive_s / self.dt)))
        self._publish_battery()
        self._map_pub = self._publish_map()

    # -- plain data for tools and the dashboard --------------------------------
    @property
    def route(self) -> list[tuple[float, float]]:
        """What is left of the planned route (metres), from the robot on; empty if none."""
        goal = self._goal
        if goal is None or goal.follower is None:
            return []
        return goal.follower.remaining(self.pose)

    def snapshot(self) -> dict[str, Any]:
        x, y, yaw = self.pose
        goal = self._goal
        return {
            "pose": {"x": x, "y": y, "yaw": yaw},
            "velocity": {"v": self.v, "w": self.w},
            "mode": self.mode,
            "path_state": self.path_state,
            "goal": None if goal is None else {"name": goal.name, "x": goal.x, "y": goal.y},
            "route": [list(p) for p in self.route],
            "battery": self.battery,
        }

    # -- run-time world changes -------------------------------------------------
    def add_obstacle(self, x: float, y: float, radius: float = 0.3) -> None:
        """Put a round obstacle (metres) into the world; a driving robot replans."""
        if not all(math.isfinite(v) for v in (x, y, radius)) or radius <= 0:
            raise ValueError("obstacle needs a finite position and a positive radius")
        self.grid.add_disc(x, y, radius)
        goal = self._goal
        if goal is not None and goal.follower is not None:
            remaining = goal.follower.remaining(self.pose)
            if not all(segment_clear(self.grid, a, b) for a, b in itertools.pairwise(remaining)):
                self._replan(goal)

    # -- topics ----------------------------------------------------------------
    def _set_path_state(self, state: str) -> None:
        self.path_state = state
        if not self.node.closed:
            self._state_pub.publish(String(state))

    def _publish_pose(self) -> None:
        self._seq += 1
        self._published = self.pose
        msg = PoseWithCovarianceStamped(
            Header(self._seq, self.node.now(), "map"), self._pose_with_covariance()
        )
        self._pose_pub.publish(msg)
        goal = self._goal
        if goal is not None and goal.feedback is not None:
            goal.feedback.publish_feedback(MoveBaseFeedback(PoseStamped(msg.header, msg.pose.pose)))

    def map_message(self) -> OccupancyGrid:
        """The map as map_server would publish it: the grid's physical obstacles."""
        grid = self.grid
        rows, cols = grid.shape
        cells = np.where(grid.obstacles, OCCUPIED, FREE).astype(np.int8)
        now = self.node.now()
        info = MapMetaData(
            now, grid.resolution, cols, rows, Pose.from_xy_yaw(grid.origin[0], grid.origin[1])
        )
        return OccupancyGrid(Header(0, now, "map"), info, tuple(cells.ravel().tolist()))

    def _publish_map(self) -> Any:
        try:
            publisher = self.node.publisher(names.MAP, OccupancyGrid, latch=True)
        except MessageError as exc:  # ROS 1 without python3-nav-msgs
            self.node.log.warning("no %s: %s", names.MAP, exc)
            return None
        publisher.publish(self.map_message())
        return publisher

    def _pose_with_covariance(self) -> PoseWithCovariance:
        """The pose as a message, made again only when the robot moved (messages are
        immutable; a robot standing still publishes the same one every tick)."""
        cached = self._pose_msg
        if cached is None or cached[0] != self.pose:
            x, y, yaw = self.pose
            cached = self._pose_msg = (
                self.pose,
                PoseWithCovariance(Pose.from_xy_yaw(x, y, yaw), _COVARIANCE),
            )
        return cached[1]

    def _publish_battery(self) -> None:
        self._battery_pub.publish(Float64(round(self.battery, 2)))

    # -- goals -----------------------------------------------------------------
    def _end_goal(self, ok: bool, reason: str) -> None:
        goal = self._goal
        if goal is None:
            return
        self._goal = None
        if self.mode == "goal":
            self.mode = "idle"
        if ok:
            self.stats.goals_succeeded += 1
        else:
            self.stats.goals_failed += 1
        if not goal.done.done():
            goal.done.set_result((ok, reason))

    async def drive_to(
        self, x: float, y: float, yaw: float | None, name: str = "", feedback: Any = None
    ) -> tuple[bool, str]:
        """Plan and drive to (x, y) (metres), then turn to `yaw` if given. Returns
        (succeeded, reason). A newer goal, wander or stop ends this one (False)."""
        if self._goal is not None:
            self._end_goal(False, "replaced by a new goal")
        finite = math.isfinite(x) and math.isfinite(y) and (yaw is None or math.isfinite(yaw))
        if not finite:
            self._set_path_state(FAILED_PLAN)
            return False, "invalid goal pose (not a finite number)"
        goal = _GoalRun(x, y, yaw, name, self.node.loop.create_future(), feedback=feedback)
        self._goal = goal
        self.mode = "goal"
        self._goal_pub.publish(Pose.from_xy_yaw(x, y, yaw or 0.0))
        self._set_path_state(PLANNING_PATH)
        try:
            goal.route = plan_route(self.grid, (self.pose[0], self.pose[1]), (x, y))
        except PlanningError as exc:
            self._fail_plan(goal, exc)
        else:
            goal.follower = PathFollower(goal.route.waypoints, self.limits)
            self._set_path_state(MOVING_TO_GOAL)
            self._ticks.wake()
        try:
            return await asyncio.shield(goal.done)
        except asyncio.CancelledError:
            if self._goal is goal:
                self._end_goal(False, "cancelled")
                self._set_path_state(ABORTED_PATHPLAN)
            raise

    def _fail_plan(self, goal: _GoalRun, exc: PlanningError) -> None:
        if exc.reason.startswith("start"):
            self._set_path_state(FAILED_MOVE)
            self._end_goal(False, f"robot stuck: {exc.reason}")
        else:
            self._set_path_state(FAILED_PLAN)
            self._end_goal(False, f"no plan: {exc.reason}")

    def _replan(self, goal: _GoalRun) -> None:
        try:
            goal.route = plan_route(self.grid, (self.pose[0], self.pose[1]), (goal.x, goal.y))
        except PlanningError as exc:
            self._fail_plan(goal, exc)
            return
        goal.follower = PathFollower(goal.route.waypoints, self.limits)

    async def _execute(self, handle: ServerGoal[Any, Any, Any]) -> MoveBaseResult | None:
        target = handle.goal.target_pose
        frame = target.header.frame_id.lstrip("/")
        if frame not in ("", "map"):
            self._set_path_state(FAILED_PLAN)
            handle.abort(MoveBaseResult(), f"Goal failed: unsupported frame {frame!r}")
            return None
        pos, q = target.pose.position, target.pose.orientation
        norm2 = q.x**2 + q.y**2 + q.z**2 + q.w**2
        quat_ok = math.isfinite(norm2) and norm2 > 1e-9
        yaw = target.pose.orientation.yaw() if quat_ok else None
        ok, reason = await self.drive_to(pos.x, pos.y, yaw, feedback=handle)
        if ok:
            handle.succeed(MoveBaseResult(), "Goal succeeded")
        else:
            handle.abort(MoveBaseResult(), f"Goal failed: {reason}")
        return None

    def _on_goalname(self, msg: String, _info: Any) -> None:
        try:
            cairn: Cairn = self.map.goal(msg.data)
        except MapError:
            self.node.log.warning("goalname: no goal named %r on the map", msg.data)
            self._set_path_state(FAILED_PLAN)
            return
        yaw = None if cairn.type == "Goal" else math.radians(cairn.theta)
        self.node.spawn(self.drive_to(cairn.x / 1000, cairn.y / 1000, yaw, cairn.label))

    def _on_wander(self, _req: Any) -> EmptyResponse:
        self._end_goal(False, "interrupted by wander")
        self.mode = "wander"
        self._ticks.wake()
        return EmptyResponse()

    def _on_stop(self, _req: Any) -> EmptyResponse:
        self._end_goal(False, "stopped")
        self.mode = "idle"
        return EmptyResponse()

    # -- the control loop --------------------------------------------------------
    @property
    def resting(self) -> bool:
        """Standing still with nothing to do: a tick would change nothing but the battery."""
        return self.mode == "idle" and self._goal is None and self.v == 0.0 and self.w == 0.0

    def _tick(self, index: int) -> bool:
        """One control step (`index` on the 10 Hz grid); True when the base is at rest."""
        dt = self.dt
        v_cmd, w_cmd = 0.0, 0.0
        goal = self._goal
        if self.mode == "goal" and goal is not None and goal.follower is not None:
            v_cmd, w_cmd = self._goal_command(goal)
        elif self.mode == "wander":
            v_cmd, w_cmd = self._wander.command(self.pose, self.v, dt)
        v, w = apply_limits(self.v, self.w, v_cmd, w_cmd, self.limits, dt)
        candidate = integrate(self.pose, v, w, dt)
        if self._step_allowed(candidate):
            self.stats.distance_m += math.dist(candidate[:2], self.pose[:2])
            self.pose, self.v, self.w = candidate, v, w
            if goal is not None and self._goal is goal:
                goal.blocked_since = None
        else:
            self.stats.blocked_steps += 1
            self.v, self.w = 0.0, 0.0
            if self._goal is goal and goal is not None:
                self._on_blocked(goal)
        self._tick_count = index
        if self.record_trace:
            self.stats.trace.append(self.pose)
        resting = self.resting
        if index % 2 == 0 or self.mode == "goal" or (resting and self.pose != self._published):
            self._publish_pose()
        if index % round(10 / dt) == 0:
            moving = 1.0 if (self.v or self.w) else 0.2
            self.battery = max(0.0, self.battery - moving * 10.0 / 360.0)
            self._publish_battery()
        return resting

    def _step_allowed(self, candidate: Pose2D) -> bool:
        if candidate == self.pose:
            return True
        if self.mode == "wander":
            # never leave free space; a robot already outside it may only move outwards
            here = self.grid.clearance_at(self.pose[0], self.pose[1])
            there = self.grid.clearance_at(candidate[0], candidate[1])
            free_there = self.grid.is_clear(candidate[0], candidate[1])
            if not (free_there or there >= here):
                return False
        return not footprint_collides(self.grid, candidate)

    def _goal_command(self, goal: _GoalRun) -> tuple[float, float]:
        assert goal.follower is not None
        x, y, yaw = self.pose
        if math.hypot(goal.x - x, goal.y - y) <= self.limits.goal_tolerance and abs(self.v) < 0.2:
            if goal.yaw is None:
                self._arrive(goal)
                return 0.0, 0.0
            error = wrap_angle(goal.yaw - yaw)
            if abs(error) <= self.limits.heading_tolerance:
                self._arrive(goal)
                return 0.0, 0.0
            w = max(-self.limits.path_rot_speed, min(self.limits.path_rot_speed, 2.0 * error))
            return 0.0, math.copysign(max(abs(w), math.radians(15)), error)
        return goal.follower.command(self.pose)

    def _arrive(self, goal: _GoalRun) -> None:
        self._set_path_state(REACHED_GOAL)
        self._end_goal(True, "")

    def _on_blocked(self, goal: _GoalRun) -> None:
        now = self.node.now()
        if goal.blocked_since is None:
            goal.blocked_since = now
        elif now - goal.blocked_since >= STUCK_AFTER:
            self._set_path_state(FAILED_MOVE)
            self._end_goal(False, "robot stuck: cannot move without touching an obstacle")
            return
        self._replan(goal)
