"""Scenario WAY: a visitor asks where things are and what time it is.

The robot tells the way to a named place and to a place given by what it is for
("how do I get upstairs"), each with the distance along its route and the side
relative to its heading, checked here against the shipped map; it answers the time
from the (simulated) clock; a command corrected mid-sentence ("the cafeteria, no
wait, the lift") takes it to the lift.
"""

from __future__ import annotations

import datetime as dt
import math
import re

from cyborg.navigation.clock import spoken_time
from cyborg.navigation.defaults import default_places
from cyborg.navigation.speech import the_place
from cyborg.scenarios.checks import Check, Step, said
from cyborg.scenarios.handle import ScenarioHandle, UtteranceRecord
from cyborg.scenarios.steps import say_in, transition_after

ARRIVED_M = 0.5
"""How near the last sampled pose must be to the place (poses are sampled at most once
a second while moving)."""

_TOLD = re.compile(
    r"(?P<m>\d+) metres? away, (?P<side>ahead of me|to my left|to my right|behind me)"
)
_SIDES = {"ahead of me": "ahead", "to my left": "left", "to my right": "right"}


def _place(name: str) -> tuple[float, float]:
    place = next(p for p in default_places()[0] if p.name == name)
    return place.x, place.y


def _pose_before(handle: ScenarioHandle, stamp: float) -> tuple[float, float, float]:
    """Where the robot stood at `stamp`: the last sampled pose, else where it starts."""
    earlier = [p for p in handle.poses if p.stamp <= stamp]
    if earlier:
        return earlier[-1].x, earlier[-1].y, earlier[-1].yaw
    x, y = _place("information desk")
    return x, y, math.radians(90.0)  # docked at the desk, facing the map's north


def _side(x: float, y: float, yaw: float, there: tuple[float, float]) -> str:
    """The side by vectors (not by the code that says it)."""
    fx, fy = math.cos(yaw), math.sin(yaw)
    tx, ty = there[0] - x, there[1] - y
    dot, cross, norm = fx * tx + fy * ty, fx * ty - fy * tx, math.hypot(tx, ty)
    if dot >= norm * math.cos(math.radians(45)):
        return "ahead"
    if dot <= -norm * math.cos(math.radians(45)):
        return "behind"
    return "left" if cross > 0 else "right"


def _told(handle: ScenarioHandle, name: str) -> UtteranceRecord | None:
    return next(
        (u for u in handle.utterances if name in u.text.lower() and _TOLD.search(u.text)), None
    )


def told_right(name: str) -> Check:
    """The way to `name` was told with a side that matches the map and the robot's pose,
    and a distance no shorter than the straight line."""

    def check(handle: ScenarioHandle) -> bool:
        told = _told(handle, name)
        if told is None:
            return False
        found = _TOLD.search(told.text)
        assert found is not None
        x, y, yaw = _pose_before(handle, told.stamp)
        there = _place(name)
        side = _SIDES.get(found["side"], "behind")
        straight = math.dist((x, y), there)
        return side == _side(x, y, yaw, there) and int(found["m"]) >= straight - 3.0

    return Check(f"the way to {the_place(name)} is told right (side, distance; the map)", check)


def _time_right(handle: ScenarioHandle) -> bool:
    for u in handle.utterances:
        if "morning" in u.text:
            now = dt.datetime.fromisoformat(u.time)
            return any(spoken_time(now - dt.timedelta(minutes=back)) in u.text for back in (0, 1))
    return False


def _ended_at_the_lift(handle: ScenarioHandle) -> bool:
    """Where the trip ended (the pose when the base reported success), not where the
    robot went afterwards."""
    arrivals = [
        t
        for t in handle.transitions
        if (t.from_state, t.event) == ("navigation_moving", "succeeded")
    ]
    if not arrivals:
        return False
    x, y, _ = _pose_before(handle, arrivals[-1].stamp + 0.5)
    return math.dist((x, y), _place("elevator")) <= ARRIVED_M


def _ask_and_decline(handle: ScenarioHandle, text: str) -> bool:
    since, seen = len(handle.utterances), len(handle.transitions)
    if not say_in(handle, text, ("conversation",), "navigation_information"):
        return False
    if not handle.wait_said("metres away", 15, since=since):
        return False
    handle.run_for(4.0)  # let it finish the offer
    handle.say("no thanks")
    back = transition_after(handle, seen, event="navigation_feedback_completed")
    return handle.run_until(back, 15)


def script_way(handle: ScenarioHandle) -> None:
    """Hello; what time is it; where is el6 (no); how do I get upstairs (no); go to the
    cafeteria no wait the lift; wait for the arrival."""
    if not say_in(handle, "Hello", ("idle",), "conversation_detected"):
        return
    handle.run_for(3.0)
    handle.say("What time is it?")
    if not handle.wait_said("morning", 10):
        return
    handle.run_for(3.0)
    for question in ("Where is el6?", "How do I get upstairs?"):
        if not _ask_and_decline(handle, question):
            return
        handle.run_for(2.0)
    if not say_in(
        handle, "Go to the cafeteria, no wait, the lift", ("conversation",), "navigation_command"
    ):
        return
    handle.wait_transition("succeeded", "navigation_talking", 400)
    handle.run_for(3.0)


WAY_EXPECTED: list[Step] = [
    ("idle", "conversation_detected", "conversation"),
    ("conversation", "navigation_information", "navigation_talking"),
    ("navigation_talking", "navigation_feedback_completed", "conversation"),
    ("conversation", "navigation_information", "navigation_talking"),
    ("navigation_talking", "navigation_feedback_completed", "conversation"),
    ("conversation", "navigation_command", "navigation_talking"),
    ("navigation_talking", "navigation_command", "navigation_planning"),
    ("navigation_planning", "navigation_start_moving", "navigation_moving"),
    ("navigation_moving", "succeeded", "navigation_talking"),
]
WAY_CHECKS: list[Check] = [
    Check("it tells the time from the clock", _time_right),
    told_right("el6"),
    Check("'upstairs' is the elevator", said("the elevator")),
    told_right("elevator"),
    Check("it offers to lead", said("show you the way")),
    Check("it ends at the lift, not the cafeteria", _ended_at_the_lift),
]
