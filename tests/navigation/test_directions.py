"""Telling the way: distance, side and landmarks checked against the map and the planner.

The expectations are worked out here from the map's geometry (a dot and a cross
product for the side, the base planner's own route for the distance), not from
the code under test.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.maps.default_map import DEFAULT_MAP_PATH
from cyborg.maps.planner import plan_route
from cyborg.navigation.database import NavigationDatabase
from cyborg.navigation.directions import direction, find_way, spoken_distance, where
from cyborg.navigation.models import Location
from cyborg.navigation.reach import RouteCheck

from .harness import Harness

DESK = (10.0, 9.5)
NORTH = math.pi / 2


@pytest.fixture(scope="module")
def check() -> RouteCheck:
    return RouteCheck.from_map_file(DEFAULT_MAP_PATH)


@pytest.fixture
def places(db: NavigationDatabase) -> list[Location]:
    return db.locations()


def side(here: tuple[float, float], heading: float, there: tuple[float, float]) -> str:
    """The side by vectors: forward . to-place and forward x to-place."""
    fx, fy = math.cos(heading), math.sin(heading)
    tx, ty = there[0] - here[0], there[1] - here[1]
    dot, cross = fx * tx + fy * ty, fx * ty - fy * tx
    norm = math.hypot(tx, ty)
    if dot >= norm * math.cos(math.radians(45)):
        return "ahead"
    if dot <= -norm * math.cos(math.radians(45)):
        return "behind"
    return "left" if cross > 0 else "right"


@pytest.mark.parametrize(
    ("there", "heading", "expected"),
    [
        ((5.0, 0.0), 0.0, "ahead"),
        ((0.0, 5.0), 0.0, "left"),
        ((0.0, -5.0), 0.0, "right"),
        ((-5.0, 0.1), 0.0, "behind"),
        ((-5.0, 0.0), math.pi, "ahead"),
        ((5.0, 0.0), NORTH, "right"),
        ((-5.0, 1.0), NORTH, "left"),
    ],
)
def test_the_side_is_relative_to_the_robots_heading(
    there: tuple[float, float], heading: float, expected: str
) -> None:
    assert direction((0.0, 0.0), heading, there) == expected


@pytest.mark.parametrize(
    ("metres", "said"),
    [(0.6, "1 metre"), (7.4, "7 metres"), (12.4, "about 10 metres"), (28.0, "about 30 metres")],
)
def test_distances_are_said_as_a_person_says_them(metres: float, said: str) -> None:
    assert spoken_distance(metres) == said


def test_every_default_place_is_told_right_from_the_information_desk(
    check: RouteCheck, places: list[Location]
) -> None:
    for place in places:
        route = check.route(DESK, place.x, place.y)
        way = find_way(place, DESK, NORTH, places, route)
        if math.dist(DESK, (place.x, place.y)) < 2:
            assert way.here, place.name
            continue
        length = plan_route(check.grid, DESK, (place.x, place.y)).length_m
        assert way.routed and way.distance_m == pytest.approx(length), place.name
        assert way.distance_m >= math.dist(DESK, (place.x, place.y)) - 1e-6
        assert way.direction == side(DESK, NORTH, (place.x, place.y)), place.name
        said = re.match(r"(about )?(\d+) metres? away", where(way))
        assert said is not None, where(way)
        step = 5 if said.group(1) else 1
        assert abs(int(said.group(2)) - length) <= step / 2 + 1e-6, (place.name, where(way))


def test_the_route_names_the_places_it_passes_in_order(
    check: RouteCheck, places: list[Location]
) -> None:
    cafeteria = next(p for p in places if p.name == "cafeteria")
    el6 = next(p for p in places if p.name == "el6")
    away = find_way(
        el6,
        (cafeteria.x, cafeteria.y),
        NORTH,
        places,
        check.route((cafeteria.x, cafeteria.y), el6.x, el6.y),
    )
    assert away.landmarks == ("information desk", "waiting area")
    assert where(away).endswith("past the information desk and the waiting area")
    near = find_way(cafeteria, DESK, NORTH, places, check.route(DESK, cafeteria.x, cafeteria.y))
    assert "home" not in near.landmarks  # the robot's dock is nothing a visitor looks for


@pytest.fixture
def h(tmp_path: Path, check: RouteCheck) -> Iterator[Harness]:
    harness = Harness(tmp_path, route_check=check)
    harness.base.put(*DESK, NORTH)  # at the information desk, facing north
    harness.system.run_for(0.1)
    yield harness
    harness.close()


def test_where_is_tells_the_way_then_offers_to_lead(h: Harness) -> None:
    h.ctx.topic = h.place("el6")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    (said,) = h.rec.speech
    assert "El6 is about 30 metres away, to my right, past the waiting area." in said or (
        "You will find el6 about 30 metres away, to my right, past the waiting area." in said
    ), said
    assert said.endswith(("Would you like me to show you the way?", "Shall I show you the way?"))
    h.say("yes")
    assert h.wait_event("navigation_command") and h.ctx.commanded == h.place("el6")


def test_the_side_follows_the_robots_heading(h: Harness) -> None:
    h.base.put(*DESK, -NORTH)  # turned round: el6 is now on its left
    h.system.run_for(0.1)
    h.ctx.topic = h.place("el6")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    assert "to my left" in h.rec.speech[0], h.rec.speech


def test_where_is_the_place_it_stands_at_says_here_and_offers_nothing(h: Harness) -> None:
    h.ctx.topic = h.place("information desk")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    assert h.wait_event("navigation_feedback_completed")
    assert h.rec.speech == ["This is the information desk, right here."]
    assert "navigation_command" not in h.rec.events
