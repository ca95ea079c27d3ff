"""End to end on simulated time: the real controller with the default behaviour, the
emotion system, the simulated base on the default map, and the navigation module.

The idle and conversation modules belong to other parts; two stand-ins that
stay active keep those states (the test sends `conversation_detected` as the
conversation module would on "hello").
"""

from __future__ import annotations

import asyncio
import datetime as dt
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from cyborg.base.simulator import BaseSimulator
from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.controller.node import ControllerNode
from cyborg.emotion.node import EmotionSystem
from cyborg.maps.default_map import DEFAULT_MAP_PATH, load_default_map
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.msgs.cyborg_controller import EmotionalState, StateMachineAction, SystemState
from cyborg.msgs.std_msgs import String
from cyborg.names import EMOTIONAL_STATE
from cyborg.navigation.database import NavigationDatabase
from cyborg.navigation.node import NavigationModule
from cyborg.navigation.reach import RouteCheck
from cyborg.node.actions import ServerGoal
from cyborg.node.api import MessageInfo

TOLERANCE = 0.3  # metres: ARNL's goal tolerance is 0.2 m


class World:
    def __init__(self, system: EmbeddedSystem, db: NavigationDatabase) -> None:
        self.system = system
        self.db = db
        self.emotion = EmotionSystem(system.node("cyborg_emotion"))
        self.controller = ControllerNode(
            system.node("cyborg_controller"), load_behaviour(default_behaviour_path())
        )
        self.base = BaseSimulator(system.node("rosarnl_node"), load_default_map())
        self.navigation = NavigationModule(
            system.node("cyborg_navigation"),
            db,
            route_check=RouteCheck.from_map_file(DEFAULT_MAP_PATH),
        )
        stand_in = system.node("stand_ins")
        for name in ("/cyborg_idle/idle", "/cyborg_conversation/conversation"):
            stand_in.action_server(name, StateMachineAction, self._stay)
        self.user = system.node("user")
        self.speech: list[str] = []
        self.states: list[SystemState] = []
        self._text = self.user.publisher("/text_from_speech", String)
        self._events = self.user.publisher("/cyborg_controller/register_event", String)
        self.user.subscribe("/cyborg_text_to_speech/text_to_speech", String, self._heard)
        self.user.subscribe("/cyborg_controller/state_change", SystemState, self._state)
        self.controller.start()
        system.run_for(1.0)

    async def _stay(self, goal: ServerGoal[Any, Any, Any]) -> None:
        await asyncio.sleep(1e9)

    def _heard(self, msg: String, info: MessageInfo) -> None:
        self.speech.append(msg.data)

    def _state(self, msg: SystemState, info: MessageInfo) -> None:
        self.states.append(msg)

    @property
    def state(self) -> str:
        return self.states[-1].to_system_state if self.states else ""

    def say(self, text: str) -> None:
        self._text.publish(String(text))
        self.system.run_for(0.5)

    def event(self, name: str) -> None:
        self._events.publish(String(name))
        self.system.run_for(0.5)

    def wait_state(self, state: str, timeout: float) -> bool:
        return self.system.run_until(lambda: self.state == state, timeout)

    def wait_said(self, text: str, timeout: float) -> bool:
        return self.system.run_until(lambda: any(text in s for s in self.speech), timeout)

    def distance_to(self, name: str) -> float:
        place = self.db.location(name)
        assert place is not None
        x, y, _ = self.base.pose
        return math.hypot(x - place.x, y - place.y)

    def path(self) -> list[tuple[str, str, str]]:
        return [(s.from_system_state, s.event, s.to_system_state) for s in self.states]


@pytest.fixture
def world(tmp_path: Path) -> Iterator[World]:
    with EmbeddedSystem(seed=11) as system, NavigationDatabase(tmp_path / "nav.db") as db:
        yield World(system, db)


def test_scenario_c_the_schedule_brings_the_robot_back(tmp_path: Path) -> None:
    start = dt.datetime(2026, 12, 14, 15, 29)
    with (
        EmbeddedSystem(seed=3, start=start) as system,
        NavigationDatabase(tmp_path / "nav.db") as db,
    ):
        db.add_event("cafeteria", "2026-12-14T15:00", "2026-12-14T15:59", "weekdays")
        world = World(system, db)
        assert system.run_until(lambda: world.distance_to("cafeteria") <= TOLERANCE, 300)
        assert world.wait_state("idle", 10)
        assert ("idle", "navigation_scheduler", "navigation_planning") in world.path()
        world.say("go to el6")
        assert system.run_until(lambda: world.distance_to("el6") <= TOLERANCE, 300)
        assert world.wait_state("idle", 10)
        assert system.run_until(lambda: world.distance_to("cafeteria") <= TOLERANCE, 300)
        schedule = [s for s in world.path() if s[1] == "navigation_scheduler"]
        assert len(schedule) == 2


def test_where_is_the_cafeteria_then_yes_shows_the_way(world: World) -> None:
    assert world.state == "idle"
    world.event("conversation_detected")  # the user said "hello"
    assert world.wait_state("conversation", 5)
    world.say("Where is the cafeteria?")
    assert world.wait_said("metres away", 10)  # the way told, then the offer
    assert world.state == "navigation_talking"
    world.say("yes")
    assert world.wait_said("At once.", 5)
    assert world.wait_said("Here we are, this is the cafeteria.", 300)
    assert world.distance_to("cafeteria") <= TOLERANCE
    assert world.wait_state("idle", 10)
    assert ("navigation_moving", "succeeded", "navigation_talking") in world.path()


def test_a_place_it_does_not_know_is_asked_at_the_information_desk(world: World) -> None:
    """Away from the desk, 'where is the toilet?' (not on the map) gets the truth and a
    way to an answer: the robot does not know it, they can tell at the information desk,
    the way there and an offer to lead; a 'yes' takes the visitor there."""
    world.say("go to the cafeteria")
    assert world.system.run_until(lambda: world.distance_to("cafeteria") <= TOLERANCE, 300)
    assert world.wait_state("idle", 10)
    world.event("conversation_detected")
    assert world.wait_state("conversation", 5)
    since = len(world.speech)
    world.say("where is the toilet?")
    assert world.wait_said("Shall I show you the way?", 10) or world.wait_said(
        "Would you like me to show you the way?", 1
    )
    (said,) = world.speech[since:]
    assert said.startswith(
        "I do not know that place, but they can tell you at the information desk."
    ), said
    assert "metres away" in said, said
    world.say("yes")
    assert world.wait_said("Here we are, this is the information desk.", 300)
    assert world.distance_to("information desk") <= TOLERANCE


def test_go_to_entrance_2_from_idle(world: World) -> None:
    world.say("go to entrance 2")
    assert world.wait_state("navigation_moving", 10)
    assert world.wait_state("idle", 300)
    assert world.distance_to("entrance 2") <= TOLERANCE
    assert world.speech  # an opinion about the place
    assert world.path()[-4:] == [
        ("idle", "navigation_command", "navigation_planning"),
        ("navigation_planning", "navigation_start_moving", "navigation_moving"),
        ("navigation_moving", "succeeded", "navigation_talking"),
        ("navigation_talking", "succeeded", "idle"),
    ]


CANNOT = "cannot get there"


def test_a_command_to_a_place_without_a_route_says_so_and_makes_no_trip(world: World) -> None:
    # inside the staircase's forbidden area of the default map (kept as with --force)
    world.db.add_location("basement stairs", 2.5, 14.5)
    world.say("go to the basement stairs")
    assert world.wait_said(CANNOT, 10)
    assert world.wait_state("idle", 10)
    world.system.run_for(5.0)
    assert ("navigation_planning", "aborted", "idle") in world.path()
    assert not any(s.to_system_state == "navigation_moving" for s in world.states)
    assert world.base.stats.goals_succeeded + world.base.stats.goals_failed == 0
    assert not any("stuck" in s or "At once" in s for s in world.speech)


def test_no_offer_to_show_the_way_to_a_place_without_a_route(world: World) -> None:
    world.db.add_location("roof garden", 25.0, 15.0)  # outside the walls
    world.event("conversation_detected")
    assert world.wait_state("conversation", 5)
    world.say("Where is the roof garden?")
    assert world.wait_said("I know where the roof garden is, but I " + CANNOT, 10)
    assert world.wait_state("conversation", 10)
    world.say("take me to the roof garden")
    assert world.system.run_until(lambda: sum(CANNOT in s for s in world.speech) == 2, 10)
    assert world.wait_state("conversation", 10)
    world.system.run_for(5.0)
    assert not any("show you" in s or "At once" in s for s in world.speech)
    assert not any(s.to_system_state == "navigation_moving" for s in world.states)


def test_a_trip_that_fails_on_the_way_says_so_once_after_the_confirmation(
    world: World,
) -> None:
    world.event("conversation_detected")
    assert world.wait_state("conversation", 5)
    world.say("Where is the cafeteria?")
    assert world.wait_said("metres away", 10)  # the way told, then the offer
    world.say("yes")
    assert world.wait_state("navigation_moving", 10)
    world.system.run_for(2.0)
    x, y, _ = world.base.pose
    for k in range(16):  # a ring of obstacles closes around the robot
        a = 2 * math.pi * k / 16
        world.base.add_obstacle(x + 1.0 * math.cos(a), y + 1.0 * math.sin(a), 0.3)
    assert world.wait_state("idle", 60)
    world.system.run_for(5.0)
    assert ("navigation_moving", "aborted", "navigation_talking") in world.path()
    stuck = [i for i, s in enumerate(world.speech) if "I am stuck" in s]
    confirmed = [i for i, s in enumerate(world.speech) if "At once." in s]
    assert len(stuck) == 1 and len(confirmed) == 1 and confirmed[0] < stuck[0]
    assert not any(CANNOT in s for s in world.speech)


def test_an_appointment_ends_a_wander_through_the_controller(tmp_path: Path) -> None:
    """The wander ends and the schedule's event follows it: the real controller takes
    both in order (moving -> idle -> planning) and the robot goes to its appointment."""
    start = dt.datetime(2026, 12, 14, 15, 29, 50)
    with (
        EmbeddedSystem(seed=3, start=start) as system,
        NavigationDatabase(tmp_path / "nav.db") as db,
    ):
        db.add_event("cafeteria", "2026-12-14T15:30", "2026-12-14T15:59")
        world = World(system, db)
        mood = world.user.publisher(EMOTIONAL_STATE, EmotionalState, latch=True)
        mood.publish(EmotionalState("neutral", "curious", 0.0, 0.0, 0.0))  # it wanders
        world.event("navigation_emotional")
        assert world.wait_state("navigation_moving", 5)
        assert world.navigation.ctx.wander
        wandered = ("navigation_moving", "navigation_wandering_completed", "idle")
        assert system.run_until(lambda: wandered in world.path(), 30)
        # ended by the appointment (a check every 5 s, a wander's poll every 0.5 s), not
        # by itself: begun at 15:29:51.5, it would last MIN_WANDER, until 15:30:06.5
        assert world.user.datetime() < start + dt.timedelta(seconds=13)
        assert system.run_until(lambda: world.distance_to("cafeteria") <= TOLERANCE, 300)
        path = world.path()
        ended = path.index(wandered)
        assert path[ended + 1] == ("idle", "navigation_scheduler", "navigation_planning")
