"""Only promises it can keep (issue 15): the servers plan on the real default map
before they offer, confirm or choose a trip (the fake base stands in for driving)."""

from __future__ import annotations

import random
from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.maps.default_map import DEFAULT_MAP_PATH
from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.navigation.defaults import SENTENCES
from cyborg.navigation.models import Location
from cyborg.navigation.planning import plan
from cyborg.navigation.reach import RouteCheck

from .harness import Harness

CANNOT = "I know where the roof garden is, but I cannot get there from here."

OFFERS = tuple(t for t, p, _ in SENTENCES if p == "ask_show_way")
"""The offers to lead: said after where the place is."""


@pytest.fixture(scope="module")
def check() -> RouteCheck:
    return RouteCheck.from_map_file(DEFAULT_MAP_PATH)


@pytest.fixture
def h(tmp_path: Path, check: RouteCheck) -> Iterator[Harness]:
    harness = Harness(tmp_path, route_check=check)
    harness.base.put(10.0, 9.5)  # at the information desk
    harness.db.add_location("roof garden", 25.0, 15.0)  # outside the walls
    harness.system.run_for(0.1)
    yield harness
    harness.close()


def test_no_offer_for_a_place_without_a_route(h: Harness) -> None:
    h.ctx.topic = h.place("roof garden")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    assert h.wait_event("navigation_feedback_completed")
    assert h.rec.speech == [CANNOT]
    assert "navigation_command" not in h.rec.events


def test_the_offer_stands_for_a_place_with_a_route(h: Harness) -> None:
    h.ctx.topic = h.place("cafeteria")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    (offer,) = h.rec.speech
    assert "the cafeteria" in offer and offer.endswith(OFFERS), offer


def test_an_answer_naming_a_place_without_a_route_is_not_confirmed(h: Harness) -> None:
    h.ctx.topic = h.place("cafeteria")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    h.say("take me to the roof garden instead")
    assert h.wait_event("navigation_feedback_completed")
    assert h.rec.speech[-1] == CANNOT and "At once." not in h.rec.speech
    assert "navigation_command" not in h.rec.events


@pytest.mark.parametrize("previous", ["conversation", "idle"])
def test_a_command_in_talking_to_a_place_without_a_route(h: Harness, previous: str) -> None:
    h.ctx.commanded = h.place("roof garden")
    handle = h.goal("talking", "navigation_command", previous)
    if previous == "conversation":
        assert h.wait_event("navigation_feedback_completed")
    else:
        assert h.wait_done(handle) and handle.status is GoalStatus.SUCCEEDED
        assert h.rec.events == []
    assert h.rec.speech == [CANNOT]


def test_planning_a_command_without_a_route_says_so_and_aborts(h: Harness) -> None:
    h.ctx.commanded = h.place("roof garden")
    handle = h.goal("planning", "navigation_command")
    assert h.wait_done(handle) and handle.status is GoalStatus.ABORTED
    assert "no route to roof garden" in handle.status_text
    assert h.rec.speech == [CANNOT]
    assert h.rec.events == [] and h.base.goals == []


def test_the_check_plans_from_where_the_robot_is(h: Harness) -> None:
    h.base.put(0.0, 0.0)  # in the atrium's corner wall: stuck, nothing is reachable
    h.system.run_for(0.1)
    h.ctx.commanded = h.place("cafeteria")
    handle = h.goal("planning", "navigation_command")
    assert h.wait_done(handle) and handle.status is GoalStatus.ABORTED
    assert h.base.goals == []


def test_a_place_chosen_by_mood_has_a_route() -> None:
    near = Location(1, "near", 0.0, 0.0, crowded=True)
    far = Location(2, "far", 50.0, 0.0, crowded=True)
    chosen = {
        plan(
            "navigation_emotional",
            "elated",
            commanded=None,
            scheduled=None,
            places=[near, far],
            here=(10.0, 10.0),
            rng=random.Random(seed),
            reachable=lambda p: p is not far,
        ).place
        for seed in range(30)
    }
    assert chosen == {near}
