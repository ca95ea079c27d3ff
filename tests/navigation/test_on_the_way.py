"""Listening on the way: the phrases, the spoken numbers, and the node's handling of a
visitor's words mid-trip, against the small fake base (the real base and the whole
robot are in tests/scenarios/test_on_the_way.py)."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.navigation.defaults import PLACES, SENTENCES
from cyborg.navigation.models import HELP_DESK
from cyborg.navigation.on_the_way import (
    ARRIVAL_S,
    SPEED_M_S,
    RouteLeft,
    distance_words,
    duration_words,
)
from cyborg.navigation.trip_talk import (
    CANCEL,
    DOING,
    HOW_FAR,
    HOW_LONG,
    WHERE_TO,
    hear_trip_talk,
)
from cyborg.navigation.understanding import COMMAND, understand

from .harness import Harness


@pytest.mark.parametrize(
    ("text", "kind"),
    [
        ("oh never mind, I will find it myself", CANCEL),
        ("Forget it.", CANCEL),
        ("forget about it, thanks", CANCEL),
        ("don't bother, I'll find my own way", CANCEL),
        ("cancel that please", CANCEL),
        ("I have changed my mind", CANCEL),
        ("excuse me, how long will it take", HOW_LONG),
        ("how much longer?", HOW_LONG),
        ("are we there yet", HOW_LONG),
        ("when will we get there?", HOW_LONG),
        ("how far is it", HOW_FAR),
        ("is it far?", HOW_FAR),
        ("is it much further?", HOW_FAR),
        ("where are we going?", WHERE_TO),
        ("Where are you taking me", WHERE_TO),
        ("what are you doing?", DOING),
    ],
)
def test_what_a_visitor_says_on_the_way_is_heard(text: str, kind: str) -> None:
    assert hear_trip_talk(text) == kind


@pytest.mark.parametrize(
    "text",
    [
        "don't forget it",
        "go to el6",
        "where is the cafeteria",
        "hello",
        "I like turtles",
        "",
        "stop",
    ],
)
def test_other_words_are_not_about_the_trip(text: str) -> None:
    assert hear_trip_talk(text) is None


@pytest.mark.parametrize(
    ("metres", "words"),
    [(1.2, "just a few metres"), (7.4, "about 7 metres"), (23.0, "about 25 metres"),
     (31.0, "about 30 metres"), (10.2, "about 10 metres")],
)  # fmt: skip
def test_distances_are_said_as_a_guide_says_them(metres: float, words: str) -> None:
    assert distance_words(metres) == words


@pytest.mark.parametrize(
    ("seconds", "words"),
    [(4.0, "a few seconds"), (38.0, "about 40 seconds"), (64.0, "about a minute"),
     (170.0, "about 3 minutes")],
)  # fmt: skip
def test_durations_are_said_as_a_guide_says_them(seconds: float, words: str) -> None:
    assert duration_words(seconds) == words


def test_the_time_left_is_the_route_at_path_speed_and_the_arrival() -> None:
    assert RouteLeft(30.0, planned=True).seconds == pytest.approx(30.0 / SPEED_M_S + ARRIVAL_S)


# -- the node, mid-trip ----------------------------------------------------------
@pytest.fixture
def h(tmp_path: Path) -> Iterator[Harness]:
    harness = Harness(tmp_path)
    yield harness
    harness.close()


ASK_AT_THE_DESK = "I do not know that place, but they can tell you at the information desk."


def _on_a_trip(h: Harness, place: str = "cafeteria") -> object:
    """A trip under way: the moving server drives the fake base to `place`."""
    h.ctx.target, h.ctx.wander = h.place(place), False
    h.base.travel = 100.0
    handle = h.goal("moving", "navigation_start_moving", "navigation_planning")
    h.state("navigation_moving", "navigation_start_moving", "navigation_planning")
    h.system.run_for(1.0)
    return handle


def test_a_new_destination_replaces_the_trip_without_stopping_the_base(h: Harness) -> None:
    trip = _on_a_trip(h)
    h.say("no wait, I want to go to el6 instead")
    assert h.rec.events == ["navigation_command"]
    assert h.ctx.commanded is not None and h.ctx.commanded.name == "el6"
    assert len(h.rec.speech) == 1 and "el6 instead" in h.rec.speech[0]
    # the controller preempts moving for planning, then moving again for el6
    trip.cancel()  # type: ignore[attr-defined]
    h.state("navigation_planning", "navigation_command", "navigation_moving")
    assert h.base.cancelled == 0 and "stop" not in h.base.calls  # the base drives on
    h.ctx.target = h.place("el6")
    h.goal("moving", "navigation_start_moving", "navigation_planning")
    h.state("navigation_moving", "navigation_start_moving", "navigation_planning")
    h.system.run_for(1.0)
    # the new goal replaced the old one at the base (which preempts it), never a stop
    assert len(h.base.goals) == 2 and "stop" not in h.base.calls
    assert not h.ctx.retargeting and h.module.moving.coasting is None


@pytest.mark.parametrize(
    ("text", "place"),
    [
        ("no no, I meant the front door", "entrance"),
        ("no sorry, el6 after all", "el6"),
        ("change of plan, I need the information desk", "information desk"),
    ],
)
def test_a_bare_place_with_a_change_of_mind_is_a_new_destination(
    h: Harness, text: str, place: str
) -> None:
    """Issue 28's labelled changes of mind name the place without 'take me to': the
    robot drove on in silence to where it was going."""
    _on_a_trip(h)
    h.say(text)
    assert h.rec.events == ["navigation_command"]
    assert h.ctx.commanded is not None and h.ctx.commanded.name == place
    assert len(h.rec.speech) == 1 and "instead" in h.rec.speech[0]


@pytest.mark.parametrize(
    "text", ["the cafeteria is nice", "el6 is where I work", "not the cafeteria, sorry"]
)
def test_a_bare_place_without_a_change_of_mind_changes_nothing(h: Harness, text: str) -> None:
    _on_a_trip(h, "el5")
    h.say(text)
    assert "navigation_command" not in h.rec.events


def test_what_time_is_it_on_the_way_is_answered_and_the_trip_goes_on(h: Harness) -> None:
    """Issue 28: 'what time is it' answered from the clock; on a trip it got silence."""
    _on_a_trip(h)
    h.say("what time is it by the way")
    assert h.rec.events == []
    assert len(h.rec.speech) == 1 and h.rec.speech[0].startswith("It is")
    assert h.base.cancelled == 0 and "stop" not in h.base.calls


def test_how_far_during_the_offer_to_lead_is_answered_and_the_offer_waits(
    h: Harness,
) -> None:
    """'Where is el6? ... Shall I show you the way?' 'How far is that?' got silence: the
    offer took only yes, no or a place."""
    h.ctx.topic = h.place("el6")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    h.say("how far is that")
    assert len(h.rec.speech) == 2 and "el6 is" in h.rec.speech[1].lower()
    assert "metres" in h.rec.speech[1] or "metre" in h.rec.speech[1]
    h.say("yes please")
    assert h.wait_event("navigation_command")
    assert h.ctx.commanded == h.place("el6")


def test_no_i_mean_another_place_during_the_offer_tells_the_way_there(h: Harness) -> None:
    """'Where is el6? ... Shall I show you the way?' 'No, I mean el5': it took the 'no'
    and dropped el5."""
    h.ctx.topic = h.place("el6")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    h.say("no, I mean el5")
    h.system.run_for(0.5)
    assert len(h.rec.speech) == 2 and "el5" in h.rec.speech[1].lower()
    assert h.ctx.topic == h.place("el5") and h.rec.events == []


def test_a_change_that_leads_to_no_new_trip_stops_the_base(h: Harness) -> None:
    trip = _on_a_trip(h)
    h.say("take me to el5 instead")
    trip.cancel()  # type: ignore[attr-defined]
    h.state("navigation_planning", "navigation_command", "navigation_moving")
    h.system.run_for(0.5)
    assert h.base.cancelled == 0
    h.state("idle", "aborted", "navigation_planning")  # planning failed
    h.system.run_for(0.5)
    assert h.base.cancelled == 1 and "stop" in h.base.calls


def test_a_stop_while_the_old_goal_coasts_stops_it(h: Harness) -> None:
    trip = _on_a_trip(h)
    h.say("take me to el5 instead")
    trip.cancel()  # type: ignore[attr-defined]
    h.state("navigation_planning", "navigation_command", "navigation_moving")
    h.say("stop")
    h.system.run_for(0.5)
    assert h.base.cancelled == 1 and "stop" in h.base.calls


def test_the_same_destination_is_acknowledged_and_the_trip_goes_on(h: Harness) -> None:
    trip = _on_a_trip(h)
    h.say("take me to the cafeteria")
    assert h.rec.events == []
    assert len(h.rec.speech) == 1 and "already on our way to the cafeteria" in h.rec.speech[0]
    assert not trip.done  # type: ignore[attr-defined]


def test_an_unknown_place_on_the_way_is_answered_and_the_trip_goes_on(h: Harness) -> None:
    trip = _on_a_trip(h)
    h.say("take me to the moon instead")
    assert h.rec.events == [] and h.rec.speech == [ASK_AT_THE_DESK]
    assert not trip.done  # type: ignore[attr-defined]


def test_an_unknown_place_on_the_way_without_a_desk_on_the_map_is_unknown(h: Harness) -> None:
    h.db.remove_location(HELP_DESK, force=True)
    trip = _on_a_trip(h)
    h.say("take me to the moon instead")
    assert h.rec.events == [] and h.rec.speech == ["Sorry, I do not know that place yet."]
    assert not trip.done  # type: ignore[attr-defined]


def test_never_mind_ends_the_trip_politely(h: Harness) -> None:
    trip = _on_a_trip(h)
    h.say("oh never mind, I will find it myself")
    assert h.rec.events == ["navigation_cancel"]
    assert len(h.rec.speech) == 1 and "here" in h.rec.speech[0]
    h.system.run_for(0.5)
    assert h.base.cancelled == 1 and "stop" in h.base.calls
    assert not trip.done  # type: ignore[attr-defined]  # until the controller preempts it
    trip.cancel()  # type: ignore[attr-defined]
    assert h.wait_done(trip) and trip.status is GoalStatus.PREEMPTED  # type: ignore[attr-defined]


@pytest.mark.parametrize(
    ("text", "expected"),
    [("how long will it take", "We will be there in"), ("how far is it", "from here"),
     ("where are we going", "We are going to el6"), ("what are you doing?", "We are going to el6")],
)  # fmt: skip
def test_questions_on_the_way_are_answered_from_the_route(
    h: Harness, text: str, expected: str
) -> None:
    trip = _on_a_trip(h, "el6")
    el6 = h.place("el6")
    metres = math.dist((0.0, 0.0), (el6.x, el6.y))  # no map here: the straight line
    h.say(text)
    assert h.rec.events == [] and len(h.rec.speech) == 1
    answer = h.rec.speech[0]
    assert expected in answer and distance_words(metres) in answer
    assert "DISTANCE" not in answer and "DURATION" not in answer
    if "how long" in text:
        assert duration_words(RouteLeft(metres, planned=False).seconds) in answer
    assert not trip.done  # type: ignore[attr-defined]


def test_while_wandering_it_says_it_goes_nowhere_in_particular(h: Harness) -> None:
    h.emotion("bored")
    h.ctx.wander, h.ctx.target = True, None
    h.goal("moving", "navigation_start_wandering", "navigation_planning")
    h.state("navigation_moving", "navigation_start_wandering", "navigation_planning")
    h.say("where are we going")
    h.say("how long will it take")
    assert h.rec.events == []
    assert len(h.rec.speech) == 2 and all("Nowhere in particular" in t for t in h.rec.speech)
    h.say("what are you doing?")  # the conversation's to answer: why it wanders
    assert len(h.rec.speech) == 2
    h.state("conversation", "conversation_detected", "navigation_moving")
    h.system.run_for(5.0)
    assert h.rec.speech[2:] == []  # not taken for a place called "going"
    h.state("navigation_moving", "navigation_start_wandering", "navigation_planning")
    h.say("never mind")
    assert h.rec.events == ["navigation_cancel"]
    h.system.run_for(0.5)
    assert "stop" in h.base.calls


def test_in_other_states_trip_words_are_not_navigations(h: Harness) -> None:
    h.state("conversation", "conversation_detected")
    h.say("never mind")
    h.say("how long will it take")
    assert h.rec.events == [] and h.rec.speech == []


def test_where_is_another_place_on_the_way_says_how_far_it_is_from_here(h: Harness) -> None:
    trip = _on_a_trip(h, "el6")
    lift = h.place("elevator")
    h.say("excuse me, where is the lift?")
    assert h.rec.events == [] and len(h.rec.speech) == 1
    answer = h.rec.speech[0]
    assert answer.startswith("The elevator is ")
    assert distance_words(math.dist((0.0, 0.0), (lift.x, lift.y))) in answer
    assert "take me to the elevator" in answer
    assert not trip.done  # type: ignore[attr-defined]


def test_where_is_the_destination_on_the_way_says_we_are_going_there(h: Harness) -> None:
    _on_a_trip(h, "el6")
    h.say("where is el6")
    assert h.rec.events == [] and len(h.rec.speech) == 1
    assert h.rec.speech[0].startswith("We are going to el6")


def test_an_opinion_on_the_way_and_an_unknown_place(h: Harness) -> None:
    trip = _on_a_trip(h, "el6")
    h.say("what do you think of the cafeteria")
    h.say("where is the moon")
    assert h.rec.events == []
    assert h.rec.speech[0] in {
        t.replace("LOCATION", "cafeteria")
        for t, p, e in SENTENCES
        if p == "opinion" and e == "neutral"
    }
    assert h.rec.speech[1] == ASK_AT_THE_DESK
    assert not trip.done  # type: ignore[attr-defined]


@pytest.mark.parametrize(
    ("text", "place"),
    [("no wait, take me to the cafeteria instead", "cafeteria"),
     ("no, take me to the lift", "elevator"), ("oh no wait, go to el5", "el5")],
)  # fmt: skip
def test_a_change_of_mind_opening_with_no_is_a_command(text: str, place: str) -> None:
    heard = understand(text, PLACES)
    assert (heard.event, heard.place) == (COMMAND, place)


@pytest.mark.parametrize("text", ["no do not go to the cafeteria", "never go to the cafeteria"])
def test_a_no_that_negates_the_verb_still_does(text: str) -> None:
    assert understand(text, PLACES).event is None


@pytest.mark.parametrize(
    ("text", "named"),
    [("how far is the cafeteria?", "cafeteria"), ("how far is it?", "el6")],
)
def test_how_far_on_the_way_is_told_of_the_place_asked_about(
    h: Harness, text: str, named: str
) -> None:
    """On the way to el6, 'how far is the cafeteria?' was told as 'the el6 is ... from
    here': the trip's own place, not the one asked about."""
    _on_a_trip(h, "el6")
    h.say(text)
    assert h.system.run_until(lambda: len(h.rec.speech) == 1, 2.0)
    told = h.rec.speech[0].lower()
    assert named in told and ({"el6", "cafeteria"} - {named}).pop() not in told, told
    assert h.rec.events == []  # drives on
