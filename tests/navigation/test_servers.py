"""The three action servers and the node's listening, on the embedded middleware
against a small fake base (a unit test: the real base is in test_e2e)."""

from __future__ import annotations

import datetime as dt
import math
import random
from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.modules.self_talk import LINES
from cyborg.motivator.courtesy import STAY
from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.navigation.defaults import SENTENCES
from cyborg.navigation.models import Sentence
from cyborg.navigation.moving import MIN_WANDER
from cyborg.navigation.planning import D_MINUS_MINUS, D_PLUS, GOODBYE_WINDOW
from cyborg.navigation.speech import choose, fill

from .harness import Harness, distance

OFFERS = tuple(t for t, p, _ in SENTENCES if p == "ask_show_way")
"""The offers to lead: said after where the place is."""


@pytest.fixture
def h(tmp_path: Path) -> Iterator[Harness]:
    harness = Harness(tmp_path)
    yield harness
    harness.close()


def opinions(emotion: str, place: str) -> set[str]:
    return {fill(t, place) for t, p, e in SENTENCES if p == "opinion" and e == emotion}


# -- planning ------------------------------------------------------------------
def test_planning_a_command_hands_over_and_waits_to_be_preempted(h: Harness) -> None:
    h.ctx.commanded = h.place("cafeteria")
    handle = h.goal("planning", "navigation_command")
    assert h.wait_event("navigation_start_moving")
    assert h.rec.feedback[-1].delta_dominance == pytest.approx(D_MINUS_MINUS)
    assert h.ctx.target == h.place("cafeteria") and not h.ctx.wander
    h.system.run_for(1.0)
    assert not handle.done  # the controller preempts it when it takes the event
    handle.cancel()
    assert h.wait_done(handle) and handle.status is GoalStatus.PREEMPTED


@pytest.mark.parametrize("previous", ["idle", "music"])
def test_planning_confirms_a_command_no_one_else_answered(h: Harness, previous: str) -> None:
    """'take me to el6' said in idle goes straight to planning: without this the visitor
    heard nothing until the robot arrived (talking and the way confirm their own)."""
    h.ctx.commanded = h.place("el6")
    h.goal("planning", "navigation_command", previous)
    assert h.wait_event("navigation_start_moving")
    assert h.rec.speech in CONFIRMS_EL6


@pytest.mark.parametrize("previous", ["navigation_talking", "navigation_moving"])
def test_planning_does_not_confirm_twice(h: Harness, previous: str) -> None:
    h.ctx.commanded = h.place("el6")
    h.goal("planning", "navigation_command", previous)
    assert h.wait_event("navigation_start_moving")
    assert h.rec.speech == []


LEAVING = set(LINES["leaving"])
CONFIRMS_EL6 = [[fill(t, "el6")] for t, p, _ in SENTENCES if p == "confirm"]
"""A command's confirmation names the place (issue 28: which place it understood)."""


@pytest.mark.parametrize("event", ["navigation_emotional", "navigation_scheduler"])
def test_leaving_a_visitor_says_goodbye_once(h: Harness, event: str) -> None:
    """Issue 28: it says goodbye when it leaves its visitor (a trip or wander of its own
    soon after it heard them); one goodbye, not one per trip."""
    h.emotion("bored")
    h.ctx.scheduled = h.place("cafeteria")
    h.state("idle")
    h.say("thank you")
    h.system.run_for(25.0)
    h.goal("planning", event)
    assert h.system.run_until(lambda: len(h.rec.events) >= 1, 5.0)
    assert len(h.rec.speech) == 1 and h.rec.speech[0] in LEAVING
    h.goal("planning", event)
    h.system.run_for(0.5)
    assert len(h.rec.speech) == 1


def test_a_guided_arrival_counts_as_a_visitor(h: Harness) -> None:
    h.emotion("bored")
    h.ctx.target, h.ctx.guiding = h.place("el6"), True
    h.goal("talking", "succeeded", "navigation_moving")
    h.system.run_for(30.0)
    h.goal("planning", "navigation_emotional")
    h.system.run_for(0.5)
    assert h.rec.speech[-1] in LEAVING


def test_no_second_goodbye_after_the_conversation_said_one(h: Harness) -> None:
    """A conversation that ends says its own goodbye ('leaving'): not twice."""
    h.emotion("bored")
    h.state("conversation", "conversation_detected")
    h.say("hello")
    h.state("idle", "succeeded", "conversation")
    h.goal("planning", "navigation_emotional")
    assert h.wait_event("navigation_start_wandering")
    assert h.rec.speech == []


def test_no_goodbye_when_no_visitor_was_there_lately(h: Harness) -> None:
    h.emotion("bored")
    h.say("thank you")
    h.system.run_for(GOODBYE_WINDOW + 5.0)
    h.goal("planning", "navigation_emotional")
    assert h.wait_event("navigation_start_wandering")
    assert h.rec.speech == []


def test_planning_by_emotion_wanders_when_bored(h: Harness) -> None:
    h.emotion("bored")
    h.goal("planning", "navigation_emotional")
    assert h.wait_event("navigation_start_wandering")
    assert h.ctx.wander and h.rec.feedback[-1].delta_dominance == pytest.approx(D_PLUS)


def test_planning_without_a_place_aborts(h: Harness) -> None:
    handle = h.goal("planning", "navigation_command")
    assert h.wait_done(handle) and handle.status is GoalStatus.ABORTED
    assert h.rec.events == []


def test_planning_gives_up_when_the_controller_never_takes_the_plan(h: Harness) -> None:
    h.ctx.commanded = h.place("el6")
    handle = h.goal("planning", "navigation_command")
    assert h.wait_done(handle, 10) and handle.status is GoalStatus.ABORTED


# -- moving --------------------------------------------------------------------
def test_moving_drives_the_base_to_the_place(h: Harness) -> None:
    cafe = h.place("cafeteria")
    h.ctx.target, h.ctx.wander = cafe, False
    h.base.travel = 12.0
    handle = h.goal("moving", "navigation_start_moving", "navigation_planning")
    assert h.wait_done(handle, 30) and handle.status is GoalStatus.SUCCEEDED
    (sent,) = h.base.goals
    assert distance(sent, cafe.x, cafe.y) < 1e-9
    assert sent.target_pose.header.frame_id == "map"
    assert sent.target_pose.pose.orientation.yaw() == pytest.approx(math.radians(cafe.heading))
    pleasure = [f.delta_pleasure for f in h.rec.feedback]
    assert pleasure and all(p == pytest.approx(0.03 * cafe.pleasantness) for p in pleasure)


def test_moving_to_an_unreachable_place_aborts_with_the_reason(h: Harness) -> None:
    el6 = h.place("el6")
    h.base.unreachable.add((el6.x, el6.y))
    h.ctx.target, h.ctx.wander = el6, False
    handle = h.goal("moving", "navigation_start_moving", "navigation_planning")
    assert h.wait_done(handle) and handle.status is GoalStatus.ABORTED
    assert "no path" in handle.status_text


def test_moving_preempted_cancels_the_base(h: Harness) -> None:
    h.ctx.target, h.ctx.wander = h.place("el6"), False
    h.base.travel = 100.0
    handle = h.goal("moving", "navigation_start_moving", "navigation_planning")
    h.system.run_for(2.0)
    handle.cancel()
    assert h.wait_done(handle) and handle.status is GoalStatus.PREEMPTED
    h.system.run_for(0.5)
    assert h.base.cancelled == 1


def test_moving_without_a_base_aborts(tmp_path: Path) -> None:
    harness = Harness(tmp_path)
    try:
        harness.base.node.shutdown()
        harness.ctx.target, harness.ctx.wander = harness.place("el6"), False
        handle = harness.goal("moving", "navigation_start_moving")
        assert harness.wait_done(handle, 20) and handle.status is GoalStatus.ABORTED
        assert "not available" in handle.status_text
    finally:
        harness.close()


def test_wandering_ends_when_the_emotion_leaves_the_wandering_moods(h: Harness) -> None:
    h.emotion("unconcerned")
    h.ctx.wander, h.ctx.target = True, None
    handle = h.goal("moving", "navigation_start_wandering", "navigation_planning")
    h.system.run_for(10.0)
    assert h.base.calls == ["wander"] and h.base.wandering
    h.emotion("curious")  # still a wandering mood
    h.system.run_for(5.0)
    assert "navigation_wandering_completed" not in h.rec.events
    h.emotion("elated")
    assert h.wait_event("navigation_wandering_completed")
    assert h.base.calls == ["wander", "stop"] and not h.base.wandering
    handle.cancel()
    assert h.wait_done(handle) and handle.status is GoalStatus.PREEMPTED


def test_a_wander_lasts_its_minimum_even_when_the_mood_lifts_at_once(h: Harness) -> None:
    """The reward of choosing to wander can lift the mood out of the wandering moods
    within a second; the robot must not set off and stop again at once."""
    h.emotion("unconcerned")
    h.ctx.wander, h.ctx.target = True, None
    began = h.system.clock.now()
    handle = h.goal("moving", "navigation_start_wandering", "navigation_planning")
    h.system.run_for(1.0)
    h.emotion("neutral")
    h.system.run_for(MIN_WANDER - 3.0)
    assert "navigation_wandering_completed" not in h.rec.events and h.base.wandering
    assert h.wait_event("navigation_wandering_completed")
    assert h.system.clock.now() - began >= MIN_WANDER
    handle.cancel()
    assert h.wait_done(handle)


def test_wandering_preempted_stops_the_base(h: Harness) -> None:
    h.emotion("bored")
    h.ctx.wander = True
    handle = h.goal("moving", "navigation_start_wandering", "navigation_planning")
    h.system.run_for(3.0)
    handle.cancel()
    assert h.wait_done(handle)
    h.system.run_for(0.5)
    assert h.base.calls == ["wander", "stop"]


# -- talking -------------------------------------------------------------------
@pytest.mark.parametrize("outcome", ["succeeded", "succeded"])  # the original controller's too
def test_arriving_to_show_the_way_names_the_place(h: Harness, outcome: str) -> None:
    h.ctx.target, h.ctx.guiding = h.place("cafeteria"), True
    handle = h.goal("talking", outcome, "navigation_moving")
    assert h.wait_done(handle) and handle.status is GoalStatus.SUCCEEDED
    assert h.rec.speech == ["Here we are, this is the cafeteria."]
    assert not h.ctx.guiding


@pytest.mark.parametrize("emotion", ["elated", "angry", "curious", "bored", "neutral"])
def test_arriving_otherwise_gives_an_opinion_by_emotion(h: Harness, emotion: str) -> None:
    h.emotion(emotion)
    h.ctx.target, h.ctx.guiding = h.place("entrance 2"), False
    handle = h.goal("talking", "succeeded", "navigation_moving")
    assert h.wait_done(handle) and handle.status is GoalStatus.SUCCEEDED
    assert h.rec.speech and h.rec.speech[0] in opinions(emotion, "entrance 2")


def test_stuck_after_aborted(h: Harness) -> None:
    h.ctx.target = h.place("el6")
    handle = h.goal("talking", "aborted", "navigation_moving")
    assert h.wait_done(handle) and handle.status is GoalStatus.SUCCEEDED
    assert h.rec.speech == ["I am stuck, I cannot get to el6."]


def test_feedback_gives_an_opinion_then_returns_to_the_conversation(h: Harness) -> None:
    h.emotion("curious")
    h.ctx.topic = h.place("el6")
    h.goal("talking", "navigation_feedback", "conversation")
    assert h.wait_event("navigation_feedback_completed")
    assert h.rec.speech[0] in opinions("curious", "el6")


def test_information_then_yes_shows_the_way(h: Harness) -> None:
    h.ctx.topic = h.place("cafeteria")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    (offer,) = h.rec.speech
    assert "the cafeteria" in offer and offer.endswith(OFFERS), offer
    h.say("yes please")
    assert h.wait_event("navigation_command")
    assert h.rec.speech[-1].startswith("At once.") and "the cafeteria" in h.rec.speech[-1]
    assert h.ctx.commanded == h.place("cafeteria") and h.ctx.show_way
    # and planning then takes it as a guided trip
    h.goal("planning", "navigation_command", "navigation_talking")
    assert h.wait_event("navigation_start_moving")
    assert h.ctx.target == h.place("cafeteria") and h.ctx.guiding


@pytest.mark.parametrize("answer", ["no thanks", None])
def test_information_then_no_or_silence_returns_to_the_conversation(
    h: Harness, answer: str | None
) -> None:
    h.ctx.topic = h.place("cafeteria")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    if answer is not None:
        h.say(answer)
    assert h.wait_event("navigation_feedback_completed", 15)
    assert "navigation_command" not in h.rec.events
    assert h.rec.speech[-1] == "Okay, maybe another time."


def test_information_answered_with_another_place(h: Harness) -> None:
    h.ctx.topic = h.place("cafeteria")
    h.state("navigation_talking", "navigation_information", "conversation")
    h.goal("talking", "navigation_information", "conversation")
    h.say("where is el6 then?")
    assert len(h.rec.speech) == 2  # asked again, about el6
    h.say("yes")
    assert h.wait_event("navigation_command")
    assert h.ctx.commanded == h.place("el6")


def test_a_command_is_refused_when_angry(h: Harness) -> None:
    h.emotion("angry")
    h.ctx.commanded = h.place("el6")
    handle = h.goal("talking", "navigation_command", "idle")
    assert h.wait_done(handle) and handle.status is GoalStatus.SUCCEEDED
    assert h.rec.speech == ["No. I do not feel like going to el6."]
    assert h.rec.events == []


def test_a_command_refused_in_conversation_returns_there(h: Harness) -> None:
    h.emotion("angry")
    h.ctx.commanded = h.place("el6")
    h.goal("talking", "navigation_command", "conversation")
    assert h.wait_event("navigation_feedback_completed")


def test_a_command_is_confirmed_otherwise(h: Harness) -> None:
    h.emotion("elated")
    h.ctx.commanded = h.place("el6")
    h.goal("talking", "navigation_command", "conversation")
    assert h.wait_event("navigation_command")
    assert h.rec.speech in CONFIRMS_EL6


def test_talking_after_an_unexpected_event_aborts(h: Harness) -> None:
    handle = h.goal("talking", "music_play")
    assert h.wait_done(handle) and handle.status is GoalStatus.ABORTED


def test_every_matching_sentence_can_be_chosen_the_last_included() -> None:
    sentences = [
        Sentence(1, "a", "opinion", "elated"),
        Sentence(2, "b", "opinion", "angry"),
        Sentence(3, "c", "opinion", "elated"),
        Sentence(4, "d", "opinion", None),
    ]
    rng = random.Random(0)
    assert {choose(sentences, "opinion", "elated", rng) for _ in range(50)} == {"a", "c"}
    assert {choose(sentences, "opinion", "bored", rng) for _ in range(50)} == {"d"}
    assert choose([], "stuck", "angry", rng).startswith("I am stuck")  # built-in fallback


# -- listening -----------------------------------------------------------------
def test_a_command_in_idle(h: Harness) -> None:
    h.state("idle")
    h.say("go to entrance 2")
    assert h.rec.events == ["navigation_command"]
    assert h.ctx.commanded == h.place("entrance 2") and not h.ctx.show_way


def test_questions_in_conversation(h: Harness) -> None:
    h.state("conversation", "conversation_detected")
    h.say("Where is the cafeteria?")
    h.say("what do you think of el6")
    assert h.rec.events == ["navigation_information", "navigation_feedback"]
    assert h.ctx.topic == h.place("el6")


def test_a_question_heard_in_idle_is_passed_on_in_the_conversation(h: Harness) -> None:
    h.state("idle")
    h.say("where is the cafeteria")
    assert h.rec.events == []
    h.state("conversation", "conversation_detected")
    assert h.rec.events == ["navigation_information"]
    assert h.ctx.topic == h.place("cafeteria")


def test_a_held_question_survives_a_repeated_state(h: Harness) -> None:
    """The visitor's first line ('where is the cafeteria') came with the start's `-> idle`
    notification, which dropped the held question: the robot never answered it."""
    h.state("idle")
    h.say("where is the cafeteria")
    h.state("idle", "start", "(start)")
    h.state("conversation", "conversation_detected")
    assert h.rec.events == ["navigation_information"]


def test_an_unknown_place_in_conversation_leads_to_the_help_desk(h: Harness) -> None:
    """'Where is the library?' on a map without one: the robot says it does not know
    the place and talks about the information desk, where they can tell (talking then
    says so and offers the way: tests/navigation/test_e2e.py)."""
    h.state("conversation", "conversation_detected")
    h.say("where is the library")
    assert h.wait_event("navigation_information")
    assert h.ctx.topic == h.place("information desk") and h.ctx.asked_unknown
    h.say("go to the moon")
    assert h.rec.events == ["navigation_information"] * 2 and h.rec.speech == []


def test_an_unknown_place_on_a_map_without_a_help_desk_gets_a_polite_answer(
    h: Harness,
) -> None:
    h.db.remove_location("information desk", force=True)
    h.state("conversation", "conversation_detected")
    h.say("where is the library")
    h.say("go to the moon")
    assert h.rec.events == []
    assert h.rec.speech == ["Sorry, I do not know that place yet."] * 2


def test_nothing_is_heard_in_other_states(h: Harness) -> None:
    h.state("joke", "joke_tell")
    h.say("go to entrance 2")
    h.say("where is the cafeteria")
    assert h.rec.events == [] and h.rec.speech == []


def test_a_command_during_music_is_sent_at_once(h: Harness) -> None:
    # issue 14: a command said while music plays is carried out (the behaviour has it)
    h.state("music", "music_play")
    h.say("where is the cafeteria")
    assert h.rec.events == []  # a question waits for the conversation
    h.say("go to entrance 2")
    assert h.wait_event("navigation_command")


def test_the_scheduler_sends_the_robot(tmp_path: Path) -> None:
    start = dt.datetime(2026, 12, 14, 15, 29)
    harness = Harness(tmp_path, start=start, check_period=1.0)
    try:
        harness.db.add_event("cafeteria", "2026-12-14T15:00", "2026-12-14T15:59")
        harness.state("idle")
        assert harness.wait_event("navigation_scheduler")
        assert harness.ctx.scheduled == harness.place("cafeteria")
    finally:
        harness.close()


@pytest.mark.parametrize(
    ("check_period", "within"),
    [(1.0, STAY + 5.0), (60.0, STAY + 1.0)],
    ids=["the stay holds", "checked as the stay ends"],
)
def test_the_scheduler_stays_with_the_visitor_after_a_trip(
    tmp_path: Path, check_period: float, within: float
) -> None:
    """Scenario C set off 0.6 s after "Here we are": a trip's end starts the stay. And the
    appointment comes before the robot's own ideas as the stay ends: the motivator decides
    at its period once the same stay is over, so a check only at the scheduler's period
    (a minute here) would let a wander of its own go first."""
    start = dt.datetime(2026, 12, 14, 15, 29)
    harness = Harness(tmp_path, start=start, check_period=check_period)
    try:
        harness.db.add_event("cafeteria", "2026-12-14T15:00", "2026-12-14T15:59")
        harness.state("idle", "succeeded", "navigation_talking")
        arrived = harness.test.now()
        assert harness.wait_event("navigation_scheduler", within)
        assert harness.test.now() - arrived >= STAY
    finally:
        harness.close()


@pytest.mark.parametrize("wander", [True, False], ids=["a wander ends", "a trip does not"])
def test_an_appointment_that_starts_on_the_way(tmp_path: Path, wander: bool) -> None:
    """Wandering is passing time: the calendar ends it, and the scheduler's event follows
    the wander's end, so the controller takes it from idle (the thesis's behaviour has no
    other way out of moving for it). A trip someone asked for is kept."""
    start = dt.datetime(2026, 12, 14, 15, 29, 50)
    harness = Harness(tmp_path, start=start, check_period=1.0)
    try:
        harness.db.add_event("cafeteria", "2026-12-14T15:30", "2026-12-14T15:59")
        harness.emotion("curious")  # a wander goes on while curious
        harness.ctx.wander = wander
        harness.ctx.target = None if wander else harness.place("el6")
        harness.base.travel = 60.0
        handle = harness.goal("moving", "navigation_start_moving", "navigation_planning")
        harness.state("navigation_moving", "navigation_start_moving", "navigation_planning")
        assert harness.wait_event("navigation_scheduler", 20.0) == wander
        if wander:  # in that order, one of each
            assert harness.rec.events == ["navigation_wandering_completed", "navigation_scheduler"]
            assert "stop" in harness.base.calls
        else:
            assert not handle.done
    finally:
        harness.close()


def test_a_broken_database_is_survived(h: Harness) -> None:
    h.state("idle")
    h.db.close()  # every read now fails
    h.say("go to entrance 2")
    h.module.check_schedule()
    assert h.rec.events == []


def test_with_the_thesis_profile_it_serves_planing_and_sends_navigation_schedualer(
    tmp_path: Path,
) -> None:
    from cyborg.launch.profiles import get_profile

    start = dt.datetime(2026, 12, 14, 15, 29)
    options = get_profile("thesis").options["navigation"]
    harness = Harness(tmp_path, start=start, check_period=1.0, **options)
    try:
        servers = harness.system.action_servers
        assert (
            "/cyborg_navigation/planing" in servers and "/cyborg_navigation/planning" not in servers
        )
        harness.db.add_event("cafeteria", "2026-12-14T15:00", "2026-12-14T15:59")
        harness.state("idle")
        assert harness.wait_event("navigation_schedualer")
        assert "navigation_scheduler" not in harness.rec.events
    finally:
        harness.close()


def test_where_we_are_is_told_from_the_pose_and_the_places(h: Harness) -> None:
    """'Where am I?' names the place the robot stands at, else the nearest one and which
    way it lies; 'where are we going' stays a question about the trip."""
    cafeteria = h.place("cafeteria")
    h.state("conversation", "conversation_detected")
    h.base.put(cafeteria.x, cafeteria.y)
    h.system.run_for(0.2)
    h.say("where am i?")
    assert h.system.run_until(lambda: len(h.rec.speech) == 1, 2.0)
    assert h.rec.speech[-1] == fill("This is the LOCATION, right here.", "cafeteria")
    h.base.put(cafeteria.x, cafeteria.y + 12.0, yaw=0.0)  # facing +x: it lies to the right
    h.system.run_for(0.2)
    h.say("what is this place?")
    assert h.system.run_until(lambda: len(h.rec.speech) == 2, 2.0)
    others = [p for p in h.db.locations() if p.name not in ("home", "cafeteria")]
    assert all(math.dist((p.x, p.y), (cafeteria.x, cafeteria.y + 12.0)) > 12.0 for p in others)
    told = h.rec.speech[-1]
    assert "cafeteria" in told and "about 10 metres away, to my right" in told, told
    assert h.rec.events == []  # told at once: no trip, no state change


def test_where_we_are_without_a_pose_or_places_says_it_does_not_know(tmp_path: Path) -> None:
    harness = Harness(tmp_path)
    try:
        for place in harness.db.locations():
            harness.db.remove_location(place.name, force=True)
        harness.state("conversation", "conversation_detected")
        harness.say("where are we?")
        assert harness.system.run_until(lambda: len(harness.rec.speech) == 1, 2.0)
        assert harness.rec.speech[-1] == "I am not sure where we are just now, sorry."
    finally:
        harness.close()
