"""The rosarnl_node interface of the simulated base: action, services and topics."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import pytest

from cyborg.base.kinematics import footprint_collides
from cyborg.base.simulator import BaseSimulator
from cyborg.maps.arnl_map import ArnlMap
from cyborg.maps.default_map import load_default_map
from cyborg.maps.geometry import map_geometry
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.geometry_msgs import Pose, PoseStamped, PoseWithCovarianceStamped
from cyborg.msgs.move_base_msgs import MoveBaseAction, MoveBaseGoal
from cyborg.msgs.std_msgs import Empty, EmptyRequest, Float64, Header, String

MAP: ArnlMap = load_default_map()


@dataclass
class Rig:
    system: EmbeddedSystem
    sim: BaseSimulator
    node: Any
    client: Any
    states: list[str] = field(default_factory=list)
    poses: list[PoseWithCovarianceStamped] = field(default_factory=list)
    goals: list[Pose] = field(default_factory=list)

    def goal_to(self, name: str) -> MoveBaseGoal:
        c = MAP.goal(name)
        return goal_at(c.x / 1000, c.y / 1000, math.radians(c.theta))

    def send(self, goal: MoveBaseGoal, feedback: list[Any] | None = None) -> Any:
        on_fb = None if feedback is None else (lambda _h, fb: feedback.append(fb))
        return self.client.send_goal(goal, on_feedback=on_fb)

    def wait(self, handle: Any, timeout: float = 200.0) -> None:
        assert self.system.run_until(lambda: handle.done, timeout), "goal did not finish"

    def call(self, service: str) -> None:
        self.system.run(self.node.call(f"/rosarnl_node/{service}", Empty, EmptyRequest()))


def goal_at(x: float, y: float, yaw: float = 0.0, frame: str = "map") -> MoveBaseGoal:
    return MoveBaseGoal(PoseStamped(Header(0, 0.0, frame), Pose.from_xy_yaw(x, y, yaw)))


@pytest.fixture
def rig(system: EmbeddedSystem) -> Rig:
    sim = BaseSimulator(system.node("rosarnl_node"), MAP)
    node = system.node("tester")
    r = Rig(system, sim, node, node.action_client("/rosarnl_node/move_base", MoveBaseAction))
    node.subscribe("/rosarnl_node/arnl_path_state", String, lambda m, _i: r.states.append(m.data))
    node.subscribe(
        "/rosarnl_node/amcl_pose", PoseWithCovarianceStamped, lambda m, _i: r.poses.append(m)
    )
    node.subscribe("/rosarnl_node/current_goal", Pose, lambda m, _i: r.goals.append(m))
    system.run(r.client.wait_for_server(1.0))
    return r


def _dist_to(sim: BaseSimulator, name: str) -> float:
    c = MAP.goal(name)
    return math.hypot(sim.pose[0] - c.x / 1000, sim.pose[1] - c.y / 1000)


def test_robot_starts_at_the_information_desk(rig: Rig) -> None:
    assert _dist_to(rig.sim, "information desk") < 1e-9
    rig.system.run_for(1.0)
    assert rig.poses and rig.poses[-1].header.frame_id == "map"


def test_goal_succeeds_on_arrival_with_heading(rig: Rig) -> None:
    feedback: list[Any] = []
    began = rig.node.now()
    handle = rig.send(rig.goal_to("elevator"), feedback)
    rig.wait(handle)
    took = rig.node.now() - began
    assert handle.status is GoalStatus.SUCCEEDED
    assert handle.status_text == "Goal succeeded"
    assert _dist_to(rig.sim, "elevator") <= 0.2
    heading_error = math.remainder(rig.sim.pose[2] - math.radians(90), 2 * math.pi)
    assert abs(heading_error) <= math.radians(10)
    # 27 m of corridor at ARNL's 0.75 m/s: tens of seconds, not instantly
    assert 30.0 < took < 90.0
    assert rig.states[:2] == ["PLANNING_PATH", "MOVING_TO_GOAL"]
    assert rig.states[-1] == "REACHED_GOAL"
    assert len(feedback) > 100
    xs = [fb.base_position.pose.position.x for fb in feedback]
    assert xs[-1] > xs[0] + 20
    assert rig.goals[-1].position.x == pytest.approx(36.0)
    # speed limits: no two published poses further apart than 0.75 m/s allows
    stamps = [(p.header.stamp, p.pose.pose.position) for p in rig.poses]
    for (t1, p1), (t2, p2) in itertools.pairwise(stamps):
        if t2 > t1:
            assert math.hypot(p2.x - p1.x, p2.y - p1.y) / (t2 - t1) <= 0.76
    assert rig.sim.stats.blocked_steps == 0


def test_unreachable_goal_aborts_with_a_reason(rig: Rig) -> None:
    inside_wall = rig.send(goal_at(0.0, 3.0))  # on the atrium's west wall
    rig.wait(inside_wall)
    assert inside_wall.status is GoalStatus.ABORTED
    assert inside_wall.status_text.startswith("Goal failed")
    assert "free space" in inside_wall.status_text
    assert rig.states[-1] == "FAILED_PLAN"
    stairs = rig.send(goal_at(2.5, 14.5))  # the forbidden staircase
    rig.wait(stairs)
    assert stairs.status is GoalStatus.ABORTED


def test_goal_behind_a_closed_door_aborts_no_plan(rig: Rig) -> None:
    for x in (25.2, 25.7, 26.2, 26.7):  # block EL5's door
        rig.sim.add_obstacle(x, 6.0, 0.3)
    handle = rig.send(rig.goal_to("el5"))
    rig.wait(handle)
    assert handle.status is GoalStatus.ABORTED
    assert "no plan" in handle.status_text
    assert rig.states[-1] == "FAILED_PLAN"


def test_obstacle_appearing_mid_route_is_driven_around(rig: Rig) -> None:
    handle = rig.send(rig.goal_to("el6"))
    rig.system.run_for(5.0)
    x, y, _ = rig.sim.pose
    route_before = rig.sim.route
    yaw = rig.sim.pose[2]
    rig.sim.add_obstacle(x + 4.0 * math.cos(yaw), y + 4.0 * math.sin(yaw), 0.3)
    assert rig.sim.route != route_before  # replanned
    rig.wait(handle)
    assert handle.status is GoalStatus.SUCCEEDED


def test_boxed_in_robot_aborts_stuck(rig: Rig) -> None:
    handle = rig.send(rig.goal_to("el6"))
    rig.system.run_for(6.0)
    x, y, _yaw = rig.sim.pose
    for angle in range(0, 360, 30):  # a crowd closes in around the robot
        a = math.radians(angle)
        rig.sim.add_obstacle(x + 0.75 * math.cos(a), y + 0.75 * math.sin(a), 0.25)
    rig.wait(handle, 30.0)
    assert handle.status is GoalStatus.ABORTED
    assert "stuck" in handle.status_text
    assert rig.states[-1] == "FAILED_MOVE"
    assert not footprint_collides(rig.sim.grid, rig.sim.pose)


def test_cancel_preempts_and_the_robot_stops(rig: Rig) -> None:
    handle = rig.send(rig.goal_to("el6"))
    rig.system.run_for(6.0)
    assert rig.sim.v > 0.3
    handle.cancel()
    rig.wait(handle, 5.0)
    assert handle.status is GoalStatus.PREEMPTED
    rig.system.run_for(3.0)
    stopped_at = rig.sim.pose
    rig.system.run_for(3.0)
    assert rig.sim.pose == stopped_at and rig.sim.v == 0.0
    assert rig.sim.mode == "idle" and rig.sim.route == []


def test_new_goal_replaces_the_old(rig: Rig) -> None:
    first = rig.send(rig.goal_to("el6"))
    rig.system.run_for(4.0)
    second = rig.send(rig.goal_to("cafeteria"))
    rig.wait(second)
    assert first.status is GoalStatus.PREEMPTED
    assert second.status is GoalStatus.SUCCEEDED
    assert _dist_to(rig.sim, "cafeteria") <= 0.2


def test_wander_then_goal(rig: Rig) -> None:
    rig.call("wander")
    rig.system.run_for(30.0)
    assert rig.sim.mode == "wander"
    assert rig.sim.stats.distance_m > 5.0
    handle = rig.send(rig.goal_to("entrance"))
    rig.wait(handle)
    assert handle.status is GoalStatus.SUCCEEDED
    assert rig.sim.mode == "idle"  # a goal ends wandering
    rig.system.run_for(5.0)
    assert _dist_to(rig.sim, "entrance") <= 0.25


def test_wander_interrupts_a_goal(rig: Rig) -> None:
    handle = rig.send(rig.goal_to("el6"))
    rig.system.run_for(3.0)
    rig.call("wander")
    rig.wait(handle, 2.0)
    assert handle.status is GoalStatus.ABORTED
    assert "wander" in handle.status_text
    assert rig.sim.mode == "wander"


def test_stop_ends_wandering_and_goals(rig: Rig) -> None:
    rig.call("wander")
    rig.system.run_for(10.0)
    rig.call("stop")
    rig.system.run_for(2.0)
    here = rig.sim.pose
    rig.system.run_for(5.0)
    assert rig.sim.pose == here and rig.sim.mode == "idle"
    handle = rig.send(rig.goal_to("el6"))
    rig.system.run_for(3.0)
    rig.call("stop")
    rig.wait(handle, 2.0)
    assert handle.status is GoalStatus.ABORTED
    assert "stopped" in handle.status_text


def test_goalname_topic_drives_to_a_named_goal(rig: Rig) -> None:
    pub = rig.node.publisher("/rosarnl_node/goalname", String)
    rig.system.run_for(0.1)
    pub.publish(String("waiting area"))
    assert rig.system.run_until(lambda: rig.states[-1:] == ["REACHED_GOAL"], 120.0)
    assert _dist_to(rig.sim, "waiting area") <= 0.2
    pub.publish(String("the moon"))
    rig.system.run_for(0.5)
    assert rig.states[-1] == "FAILED_PLAN"
    assert rig.sim.mode == "idle"


@pytest.mark.parametrize(
    "goal",
    [goal_at(math.nan, 1.0), goal_at(5.0, 5.0, frame="odom")],
    ids=["nan", "wrong-frame"],
)
def test_bad_goals_are_refused_and_survived(rig: Rig, goal: MoveBaseGoal) -> None:
    handle = rig.send(goal)
    rig.wait(handle, 2.0)
    assert handle.status is GoalStatus.ABORTED
    ok = rig.send(rig.goal_to("home"))
    rig.wait(ok)
    assert ok.status is GoalStatus.SUCCEEDED


def test_battery_route_and_geometry_as_plain_data(rig: Rig) -> None:
    levels: list[float] = []
    rig.node.subscribe("/rosarnl_node/battery_status", Float64, lambda m, _i: levels.append(m.data))
    handle = rig.send(rig.goal_to("el6"))
    rig.system.run_for(2.0)
    route = rig.sim.route
    assert route[0] == pytest.approx(rig.sim.pose[:2])
    assert route[-1] == pytest.approx((33.25, 2.5))
    snap = rig.sim.snapshot()
    assert snap["mode"] == "goal" and snap["route"] and snap["path_state"] == "MOVING_TO_GOAL"
    rig.wait(handle)
    rig.system.run_for(30.0)
    assert levels and levels[-1] < 100.0
    geo = map_geometry(MAP)
    assert {g["name"] for g in geo["goals"]} >= {"information desk", "el5", "home"}
    assert len(geo["walls"]) == len(MAP.lines) and len(geo["forbidden_areas"]) == 2
    assert all(len(a["corners"]) == 4 for a in geo["forbidden_areas"])
