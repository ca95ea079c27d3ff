"""Telling the way: where a place is from where the robot stands, in words.

"Where is the cafeteria?" is answered from the map and the planner's route, not
from a canned line: how far it is (along the route, rounded as a person would say
it), which way it lies as seen from the robot (ahead, to its left, to its right,
behind it; the straight-line bearing to the place relative to the robot's
heading), and the named places the route passes, in the order it passes them.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

from cyborg.navigation.models import Location
from cyborg.navigation.speech import the_place

WHERE = "WHERE"
"""In a 'directions' sentence, replaced by the way ('about 25 metres away, to my left')."""
HERE_M = 2.0
"""A place this close to the robot is 'right here'."""
PASSES_M = 4.5
"""A named place this close to the route is passed on the way (a landmark): the
corridors of a building are a few metres wide, and a room beside one is seen."""
MAX_LANDMARKS = 2
"""At most this many landmarks are named: more is a list, not directions."""
NOT_LANDMARKS = frozenset({"home"})
"""Places a visitor would not look out for on the way (the robot's own dock)."""
AHEAD_DEG = 45.0
"""Within this angle either side of the heading a place is 'ahead'; within this angle
either side of straight back it is 'behind'; otherwise left or right."""


@dataclass(frozen=True, slots=True)
class Way:
    """The way to a place, as the robot would tell it."""

    place: Location
    distance_m: float
    """along the route when there is one, else straight"""
    direction: str
    """'ahead', 'left', 'right' or 'behind', relative to the robot's heading"""
    landmarks: tuple[str, ...]
    """the named places the route passes, in order"""
    routed: bool
    """the distance and landmarks come from a planned route"""

    @property
    def here(self) -> bool:
        return self.distance_m < HERE_M


def direction(here: tuple[float, float], heading: float, there: tuple[float, float]) -> str:
    """Which way `there` lies for a robot at `here` facing `heading` (radians)."""
    bearing = math.atan2(there[1] - here[1], there[0] - here[0])
    relative = math.degrees(math.remainder(bearing - heading, math.tau))
    if abs(relative) <= AHEAD_DEG:
        return "ahead"
    if abs(relative) >= 180.0 - AHEAD_DEG:
        return "behind"
    return "left" if relative > 0 else "right"


def _distance_to_segment(
    p: tuple[float, float], a: tuple[float, float], b: tuple[float, float]
) -> tuple[float, float]:
    """The distance from `p` to segment a-b and how far along it (0..1) the nearest point is."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    t = (
        0.0
        if length2 == 0
        else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2))
    )
    return math.dist(p, (a[0] + t * dx, a[1] + t * dy)), t


def landmarks(
    route: Sequence[tuple[float, float]], places: Sequence[Location], target: Location
) -> tuple[str, ...]:
    """The places within PASSES_M of `route`, in the order passed, leaving out the target
    and any place at the route's start or end (the robot is there, or it is the goal)."""
    if len(route) < 2:
        return ()
    start, end = route[0], route[-1]
    passed: list[tuple[float, str]] = []
    for place in places:
        xy = (place.x, place.y)
        if place.id == target.id or place.name.casefold() in NOT_LANDMARKS:
            continue
        if min(math.dist(xy, start), math.dist(xy, end)) < PASSES_M:
            continue
        travelled = 0.0
        for a, b in itertools.pairwise(route):
            gap, t = _distance_to_segment(xy, a, b)
            if gap <= PASSES_M:
                passed.append((travelled + t * math.dist(a, b), place.name))
                break
            travelled += math.dist(a, b)
    return tuple(name for _, name in sorted(passed)[:MAX_LANDMARKS])


def find_way(
    place: Location,
    here: tuple[float, float],
    heading: float,
    places: Sequence[Location],
    route: Sequence[tuple[float, float]] | None,
) -> Way:
    """The way to `place` for a robot at `here` facing `heading` (radians), along `route`
    (metres, from here to the place) when the planner gave one."""
    there = (place.x, place.y)
    if route is not None and len(route) >= 2:
        length = sum(math.dist(a, b) for a, b in itertools.pairwise(route))
        passed = landmarks(route, places, place)
        return Way(place, length, direction(here, heading, there), passed, True)
    return Way(place, math.dist(here, there), direction(here, heading, there), (), False)


def spoken_distance(metres: float) -> str:
    """A distance as a person says it: '8 metres', 'about 25 metres' (to 5 m from 10 m)."""
    if metres < 10:
        rounded = max(1, round(metres))
        return f"{rounded} metre{'s' if rounded != 1 else ''}"
    return f"about {5 * round(metres / 5)} metres"


_SIDES = {
    "ahead": "ahead of me",
    "left": "to my left",
    "right": "to my right",
    "behind": "behind me",
}


def where(way: Way) -> str:
    """The words that replace WHERE in a 'directions' sentence: '25 metres away, to my
    left, past the waiting area and el5'."""
    text = f"{spoken_distance(way.distance_m)} away, {_SIDES[way.direction]}"
    if way.landmarks:
        named = [the_place(name) for name in way.landmarks]
        text += ", past " + (" and ".join(named) if len(named) <= 2 else ", ".join(named))
    return text
