"""A base that skips its ticks at rest (issue 32) does what a base ticking at 10 Hz does.

The property: the same commands (goals, wander, stop, at times between two ticks) given
to a base that rests between keep-alive ticks and to one that runs every tick end in
the same pose, battery, distance, goal counts and path states; and the resting base
really skipped most of its ticks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.base.simulator import BaseSimulator
from cyborg.maps.default_map import load_default_map
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.geometry_msgs import Pose, PoseStamped, PoseWithCovarianceStamped
from cyborg.msgs.move_base_msgs import MoveBaseAction, MoveBaseGoal
from cyborg.msgs.std_msgs import Empty, EmptyRequest, Header, String

MAP = load_default_map()
GOALS = ("entrance", "cafeteria", "el5", "waiting area", "home")
Command = tuple[int, str]
"""(tenths of a second to wait before it, what to do). The commands come 0.05 s after a
tick: at a tick's own instant, whether the tick or the command comes first is not
defined, for a ticking base either."""


@dataclass
class Run:
    pose: tuple[float, float, float]
    battery: float
    distance: float
    succeeded: int
    failed: int
    states: list[str] = field(default_factory=list)
    poses: int = 0
    skipped: int = 0


def run(commands: list[Command], keepalive_s: float) -> Run:
    with EmbeddedSystem(seed=3) as system:
        sim = BaseSimulator(system.node("rosarnl_node"), MAP, keepalive_s=keepalive_s)
        tester = system.node("tester")
        client = tester.action_client("/rosarnl_node/move_base", MoveBaseAction)
        states: list[str] = []
        poses: list[Any] = []
        tester.subscribe(
            "/rosarnl_node/arnl_path_state", String, lambda m, _i: states.append(m.data)
        )
        tester.subscribe(
            "/rosarnl_node/amcl_pose", PoseWithCovarianceStamped, lambda m, _i: poses.append(m)
        )
        system.run_for(0.05)
        for tenths, what in commands:
            system.run_for(tenths / 10)
            if what in ("wander", "stop"):
                system.run(tester.call(f"/rosarnl_node/{what}", Empty, EmptyRequest()))
            else:
                c = MAP.goal(what)
                target = Pose.from_xy_yaw(c.x / 1000, c.y / 1000, math.radians(c.theta))
                client.send_goal(MoveBaseGoal(PoseStamped(Header(0, 0.0, "map"), target)))
        system.run_for(40.0)
        return Run(
            sim.pose,
            sim.battery,
            sim.stats.distance_m,
            sim.stats.goals_succeeded,
            sim.stats.goals_failed,
            states,
            len(poses),
            sim._ticks.skipped,
        )


commands = st.lists(
    st.tuples(st.integers(0, 300), st.sampled_from((*GOALS, "wander", "stop"))), max_size=5
)


@settings(max_examples=25, deadline=None)
@given(commands)
def test_a_base_skipping_its_resting_ticks_ends_where_a_ticking_one_does(
    given_commands: list[Command],
) -> None:
    resting = run(given_commands, keepalive_s=10.0)
    ticking = run(given_commands, keepalive_s=0.1)
    assert resting.pose == ticking.pose
    assert resting.battery == ticking.battery
    assert resting.distance == ticking.distance
    assert (resting.succeeded, resting.failed) == (ticking.succeeded, ticking.failed)
    assert resting.states == ticking.states
    assert ticking.skipped == 0


def test_a_base_at_rest_ticks_only_at_its_keepalive_and_still_publishes_its_pose() -> None:
    idle = run([], keepalive_s=10.0)
    assert idle.skipped > 390 - 5  # 40 s at 10 Hz, a tick every 10 s
    assert 4 <= idle.poses <= 6  # the first pose, then one a keep-alive
    assert idle.battery == run([], keepalive_s=0.1).battery < 100.0


def test_a_woken_base_drives_at_once_and_rests_again_on_arrival() -> None:
    woken = run([(0, "el5")], keepalive_s=10.0)
    assert woken.succeeded == 1 and woken.states[-1] == "REACHED_GOAL"
    assert woken.pose == run([(0, "el5")], keepalive_s=0.1).pose
    assert woken.skipped > 0
