"""Scenarios of listening on the way: the visitor talks to the robot while it drives.

A change of mind mid-trip (`CHANGE_OF_MIND`), "never mind" mid-trip
(`NEVER_MIND`) and questions on the way (`ON_THE_WAY`). The scripts and checks
use only what every middleware's handle records (transitions, utterances,
poses), so the same scenarios run embedded, over ROS 1 and over ROS 2.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from itertools import pairwise

from cyborg.navigation.defaults import default_places
from cyborg.scenarios.handle import PoseRecord, ScenarioHandle, UtteranceRecord
from cyborg.scenarios.steps import say_in

ANSWER_WITHIN = 2.0
"""Simulated seconds from a visitor's line on the way to the robot's answer."""
ARRIVED_WITHIN = 0.3
"""Metres from a place that count as being there (ARNL's goal tolerance is 0.2 m)."""
MOVING_GAP = 2.5
"""Seconds without a pose record (one per second while it moves) that would mean
the base stood still."""
STILL_AFTER = 2.0
"""Seconds the base may take to brake after "never mind"."""
WAITS_FOR = 15.0
"""Seconds after "never mind" in which it must stay where it stopped."""


def place_xy(name: str) -> tuple[float, float]:
    """Where a default place is on the default map (the scenarios' map)."""
    places, _ = default_places()
    place = next(p for p in places if p.name == name)
    return place.x, place.y


def _start_trip(handle: ScenarioHandle, text: str) -> bool:
    if not say_in(handle, text, ("idle",), "navigation_command"):
        return False
    return handle.wait_state("navigation_moving", 30)


def _arrival_stamp(handle: ScenarioHandle, after: float) -> float | None:
    for t in handle.transitions:
        if t.stamp > after and t.from_state == "navigation_moving" and t.event == "succeeded":
            return t.stamp
    return None


def _answer_after(handle: ScenarioHandle, mark: str) -> UtteranceRecord | None:
    """The robot's first utterance within `ANSWER_WITHIN` s after the mark."""
    said = handle.marked(mark)
    if said is None:
        return None
    for u in handle.utterances:
        if said <= u.stamp <= said + ANSWER_WITHIN:
            return u
    return None


def answered(mark: str, *words: str) -> Callable[[ScenarioHandle], bool]:
    """A check: the line said at `mark` got an answer in time, containing `words`."""

    def check(handle: ScenarioHandle) -> bool:
        answer = _answer_after(handle, mark)
        return answer is not None and all(w in answer.text.lower() for w in words)

    return check


# -- a change of mind -----------------------------------------------------------
def script_change_of_mind(handle: ScenarioHandle) -> None:
    """A trip to the cafeteria; 10 s into it the visitor wants el6 instead."""
    if not _start_trip(handle, "take me to the cafeteria"):
        return
    handle.run_for(10.0)
    if handle.state != "navigation_moving":
        return
    handle.mark("change")
    handle.say("no wait, I want to go to el6 instead")
    said = handle.marked("change") or 0.0
    handle.run_until(lambda: _arrival_stamp(handle, said) is not None, 200)
    handle.run_for(2.0)
    handle.mark("end")


def _poses_between(handle: ScenarioHandle, start: str) -> list[PoseRecord]:
    said = handle.marked(start)
    if said is None:
        return []
    arrived = _arrival_stamp(handle, said)
    if arrived is None:
        return []
    return [p for p in handle.poses if said <= p.stamp <= arrived]


def arrived_at(name: str, start: str) -> Callable[[ScenarioHandle], bool]:
    """A check: the trip under way at `start` ended within `ARRIVED_WITHIN` of `name`."""

    def check(handle: ScenarioHandle) -> bool:
        said = handle.marked(start)
        arrived = None if said is None else _arrival_stamp(handle, said)
        if arrived is None:
            return False
        poses = [p for p in handle.poses if p.stamp <= arrived + 1.0]
        x, y = place_xy(name)
        return bool(poses) and math.dist((poses[-1].x, poses[-1].y), (x, y)) <= ARRIVED_WITHIN

    return check


def _kept_moving(handle: ScenarioHandle) -> bool:
    poses = _poses_between(handle, "change")
    if len(poses) < 2:
        return False
    return all(b.stamp - a.stamp <= MOVING_GAP for a, b in pairwise(poses))


def _never_at_the_old_place(handle: ScenarioHandle) -> bool:
    x, y = place_xy("cafeteria")
    return all(math.dist((p.x, p.y), (x, y)) > 2.0 for p in handle.poses)


# -- never mind -------------------------------------------------------------------
def script_never_mind(handle: ScenarioHandle) -> None:
    """A trip to the elevator; 8 s into it the visitor says never mind."""
    if not _start_trip(handle, "take me to the elevator"):
        return
    handle.run_for(8.0)
    if handle.state != "navigation_moving":
        return
    handle.mark("never mind")
    handle.say("oh never mind, I will find it myself")
    handle.run_for(WAITS_FOR)
    handle.mark("end")


def _stays_where_it_stopped(handle: ScenarioHandle) -> bool:
    said, end = handle.marked("never mind"), handle.marked("end")
    if said is None or end is None:
        return False
    moving_before = any(said - 3.5 <= p.stamp < said for p in handle.poses)
    after = [p for p in handle.poses if said + STILL_AFTER < p.stamp <= end]
    x, y = place_xy("elevator")
    far = all(math.dist((p.x, p.y), (x, y)) > 2.0 for p in handle.poses)
    return moving_before and not after and far


def _no_trip_after(mark: str) -> Callable[[ScenarioHandle], bool]:
    def check(handle: ScenarioHandle) -> bool:
        said, end = handle.marked(mark), handle.marked("end")
        if said is None or end is None:
            return False
        return not any(
            said < t.stamp <= end and t.to_state == "navigation_planning"
            for t in handle.transitions
        )

    return check


# -- questions on the way --------------------------------------------------------
QUESTIONS = (
    ("how long", "excuse me, how long will it take"),
    ("how far", "how far is it"),
    ("where to", "where are we going"),
)


def script_on_the_way(handle: ScenarioHandle) -> None:
    """A trip to el6 with three questions on the way, 6 s apart."""
    if not _start_trip(handle, "take me to el6"):
        return
    handle.run_for(4.0)
    for mark, text in QUESTIONS:
        if handle.state != "navigation_moving":
            return
        handle.mark(mark)
        handle.say(text)
        handle.run_for(6.0)
    first = handle.marked("how long") or 0.0
    handle.run_until(lambda: _arrival_stamp(handle, first) is not None, 200)
    handle.run_for(2.0)
    handle.mark("end")


def _number_before(text: str, unit: str) -> float | None:
    found = re.search(rf"(\d+) {unit}", text)
    return float(found.group(1)) if found else None


def _seconds_said(text: str) -> float | None:
    if "a few seconds" in text:
        return 5.0
    if "about a minute" in text:
        return 60.0
    seconds = _number_before(text, "seconds")
    minutes = _number_before(text, "minutes")
    return seconds if seconds is not None else (minutes * 60 if minutes else None)


def _driven_from(handle: ScenarioHandle, said: float, arrived: float) -> float:
    poses = [p for p in handle.poses if said - 1.0 <= p.stamp <= arrived + 1.0]
    return sum(math.dist((a.x, a.y), (b.x, b.y)) for a, b in pairwise(poses))


def _time_is_right(handle: ScenarioHandle) -> bool:
    """'How long' names the time the rest of the trip then took, within a quarter."""
    answer, said = _answer_after(handle, "how long"), handle.marked("how long")
    arrived = None if said is None else _arrival_stamp(handle, said)
    if answer is None or said is None or arrived is None:
        return False
    seconds = _seconds_said(answer.text)
    took = arrived - said
    return seconds is not None and abs(seconds - took) <= max(8.0, 0.25 * took)


def _distance_is_right(handle: ScenarioHandle) -> bool:
    """'How far' names the distance the robot then drove, within a fifth (or 3 m)."""
    answer, said = _answer_after(handle, "how far"), handle.marked("how far")
    arrived = None if said is None else _arrival_stamp(handle, said)
    if answer is None or said is None or arrived is None:
        return False
    metres = _number_before(answer.text, "metres")
    driven = _driven_from(handle, said, arrived)
    return metres is not None and abs(metres - driven) <= max(3.0, 0.2 * driven)


def _no_stop_for_questions(handle: ScenarioHandle) -> bool:
    """From the first question to the arrival it never leaves navigation_moving."""
    said = handle.marked("how long")
    arrived = None if said is None else _arrival_stamp(handle, said)
    if said is None or arrived is None:
        return False
    return not any(
        said <= t.stamp < arrived and t.from_state == "navigation_moving"
        for t in handle.transitions
    )
