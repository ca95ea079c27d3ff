"""Fault: an unreachable goal and a stuck base during a navigation.

Injected: (1) an operator adds a place inside a forbidden area to the running
robot's database and a user sends the robot there; (2) on the way to a real
place, obstacles close in around the robot so that it cannot move.
Expected: (1) the robot plans before it promises: it says it knows the place
but cannot get there and makes no trip; (2) the base aborts the goal, the robot
says it is stuck (`navigation_moving --aborted--> navigation_talking`). In both
it returns to idle, the base is not left driving, and the system takes the next
command.
"""

from __future__ import annotations

import math

from cyborg.navigation.database import NavigationDatabase
from tests.faults.world import World

STUCK = "I am stuck"
UNREACHABLE = "but I cannot get there from here"


def assert_recovered(world: World, said_from: int) -> None:
    assert world.wait_said(STUCK, 120)
    assert any(STUCK in line for line in world.said_since(said_from))
    assert world.wait_state("idle", 60)
    path = [(t.event, t.from_states, t.to_states) for t in world.watch.transitions]
    assert ("aborted", ("navigation_moving",), ("navigation_talking",)) in path
    assert_idle_and_responsive(world)


def assert_idle_and_responsive(world: World) -> None:
    base = world.module("base")
    assert base.mode != "goal"
    world.launcher.send_event("music_play")  # and it takes the next command
    assert world.wait_state("music", 2)
    world.assert_healthy()


def test_an_unreachable_place_added_while_running(world: World) -> None:
    with NavigationDatabase(world.config.home / "navigation.db") as db:
        db.add_location("basement stairs", 2.5, 14.5)  # inside the staircase's forbidden area
    said = len(world.recorder.utterances)
    seen = len(world.watch.transitions)
    world.launcher.say("go to the basement stairs")  # no route: it says so, no trip
    assert world.wait_said(UNREACHABLE, 60)
    assert any("basement stairs" in line for line in world.said_since(said))
    assert not any(STUCK in line for line in world.said_since(said))
    assert world.wait_state("idle", 60)
    entered = [t.to_states for t in world.watch.transitions[seen:]]
    assert ("navigation_moving",) not in entered
    assert_idle_and_responsive(world)


def test_a_base_stuck_between_obstacles(world: World) -> None:
    said = len(world.recorder.utterances)
    base = world.module("base")
    world.launcher.say("go to the cafeteria")
    assert world.wait_state("navigation_moving", 10)
    start = base.pose
    assert world.launcher.run_until(lambda: math.dist(base.pose[:2], start[:2]) > 1.0, 60)
    x, y, _ = base.pose
    for angle in range(0, 360, 30):  # a ring of obstacles just around the robot
        a = math.radians(angle)
        base.add_obstacle(x + 0.75 * math.cos(a), y + 0.75 * math.sin(a), 0.3)
    assert_recovered(world, said)
    assert math.dist(base.pose[:2], (x, y)) < 0.75
