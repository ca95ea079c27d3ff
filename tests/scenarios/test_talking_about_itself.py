"""A visitor asks the robot about itself (issue 28), embedded, simulated time."""

from __future__ import annotations

from pathlib import Path

from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.modules.self_talk import FALLBACK_WORDS, GREETINGS, LINES
from cyborg.navigation.database import NavigationDatabase
from cyborg.navigation.defaults import SENTENCES
from cyborg.navigation.speech import fill
from cyborg.scenarios.embedded_handle import EmbeddedHandle
from tests.scenarios.visitor import greeted


def _reply_to(handle: EmbeddedHandle, text: str, within: float = 2.0) -> str:
    since = len(handle.utterances)
    handle.say(text)
    assert handle.run_until(lambda: len(handle.utterances) > since, timeout=within), text
    return handle.utterances[since].text


def test_what_it_is_doing_names_the_wandering_it_was_interrupted_in_and_why(
    tmp_path: Path,
) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.wait_state("navigation_moving", 10)  # the motivator sent it wandering
        handle.run_for(2.0)
        handle.say("hello")
        assert handle.wait_state("conversation", 5)
        handle.run_for(3.0)
        line = _reply_to(handle, "what are you doing right now")
        assert "talking with you" in line and "while I was wandering around" in line, line
        assert "wander around" in line, line  # the motivator's choice, from its decision


def test_how_it_feels_follows_the_emotion_system(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.wait_state("idle", 10)
        handle.say("hello")
        assert handle.wait_state("conversation", 5)
        handle.run_for(3.0)
        handle.set_emotion("angry")
        handle.run_for(0.5)
        assert "cross" in _reply_to(handle, "how are you feeling")
        handle.set_emotion("elated")
        handle.run_for(0.5)
        assert "elated" in _reply_to(handle, "how are you")


def test_an_unknown_line_gets_a_short_reply_and_the_next_line_its_answer(
    tmp_path: Path,
) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.wait_state("idle", 10)
        handle.say("hello")
        assert handle.wait_state("conversation", 5)
        handle.run_for(3.0)
        line = _reply_to(handle, "purple monkey dishwasher")
        assert len(line.split()) <= FALLBACK_WORDS, line
        assert any(a in line for a in ("joke", "music", "where a place is")), line
        handle.run_for(0.5)
        assert "Cyborg" in _reply_to(handle, "what is your name")


def test_an_operator_edits_the_greeting_and_the_fallback_in_the_sentences_database(
    tmp_path: Path,
) -> None:
    with NavigationDatabase(tmp_path / "navigation.db") as db:
        for purpose in ("welcome", "fallback"):
            for sentence in db.sentences(purpose):
                db.remove_sentence(sentence.id)
        db.add_sentence("Ahoy, welcome aboard!", "welcome")
        db.add_sentence("Eh? Let me ABILITY.", "fallback")
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.wait_state("idle", 10)
        handle.say("hello")
        assert handle.wait_said("ahoy, welcome aboard!", 3)
        handle.run_for(3.0)
        assert _reply_to(handle, "purple monkey dishwasher").startswith("Eh? Let me ")


def test_a_new_sentences_database_holds_the_conversations_lines() -> None:
    assert {"welcome", "fallback", "name", "age", "thanks"} <= {p for _, p, _ in SENTENCES}
    assert set(GREETINGS) <= {t for t, p, _ in SENTENCES if p == "welcome"}


def test_a_laugh_and_an_insult_get_a_feeling_not_a_fallback(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.wait_state("idle", 10)
        handle.say("hello")
        assert handle.wait_state("conversation", 5)
        handle.run_for(3.0)
        assert _reply_to(handle, "haha") in LINES["pleased"]
        handle.run_for(0.5)
        assert _reply_to(handle, "you are useless") in LINES["hurt"]


def _said_for(purpose: str, place: str | None = None) -> set[str]:
    texts = {t for t, p, _ in SENTENCES if p == purpose}
    return {fill(t, place) for t in texts} if place else texts


def test_its_favourite_place_is_the_pleasantest_on_its_map(tmp_path: Path) -> None:
    launcher, handle = greeted(tmp_path)
    with launcher:
        with NavigationDatabase(tmp_path / "navigation.db") as db:
            best = max(db.locations(), key=lambda p: p.pleasantness).name
            el5 = db.location("el5")
            assert el5 is not None
            db.add_location("el5", el5.x, el5.y, pleasantness=0.9, replace=True)  # liked now
        assert best == "cafeteria"
        assert _reply_to(handle, "which place do you like best?") in _said_for("favourite", "el5")
        assert handle.state == "conversation"  # told at once, no trip and no offer


def test_where_it_lives_and_what_it_thinks_of_its_job_are_not_places(
    tmp_path: Path,
) -> None:
    launcher, handle = greeted(tmp_path)
    with launcher:
        assert _reply_to(handle, "where do you live?") in LINES["home"]
        handle.run_for(3.0)
        assert _reply_to(handle, "do you like your job?") in _said_for("no_opinion")
        handle.run_for(3.0)
        assert [t.to_state for t in handle.transitions][-1] == "conversation"
        assert all(t.to_state != "navigation_talking" for t in handle.transitions)


def test_who_made_it_and_where_it_comes_from_are_told_not_taken_for_places(
    tmp_path: Path,
) -> None:
    """'Where do you come from?' was a question about a place called 'come from': the
    robot said it did not know that place and offered the information desk."""
    launcher, handle = greeted(tmp_path)
    with launcher:
        assert _reply_to(handle, "who made you?") in LINES["origin"]
        handle.run_for(3.0)
        assert _reply_to(handle, "where do you come from?") in LINES["origin"]
        handle.run_for(3.0)
        assert all(t.to_state != "navigation_talking" for t in handle.transitions)


def test_what_it_is_made_of_is_told_not_its_age(tmp_path: Path) -> None:
    """'What are you made of?' was its age ('Old enough to know my way around.'): the
    example 'what is your age' matched it fuzzily."""
    launcher, handle = greeted(tmp_path)
    with launcher:
        assert _reply_to(handle, "what are you made of?") in LINES["body"]


def test_when_a_place_is_open_is_answered_with_what_it_knows_and_the_way(
    tmp_path: Path,
) -> None:
    """'Is the cafeteria open?' got the fallback ('Sorry? I can tell you a joke.'). The
    robot keeps no opening hours: it says so, then the way, and offers to lead."""
    launcher, handle = greeted(tmp_path)
    with launcher:
        line = _reply_to(handle, "is the cafeteria open?")
        no_hours = [fill(t, "cafeteria") for t, purpose, _ in SENTENCES if purpose == "no_hours"]
        assert any(line.startswith(t) for t in no_hours), line
        assert "metres" in line and line.rstrip().endswith("?"), line  # the way, the offer
        assert handle.wait_state("navigation_talking", 2)


def test_where_is_it_asks_about_the_place_the_robot_just_spoke_of(tmp_path: Path) -> None:
    """'What is your favourite place?' ... 'Where is it?' got the favourite place again
    ('where', once its filler words went, was the example 'where do you like to be')."""
    launcher, handle = greeted(tmp_path)
    with launcher:
        favourite = _reply_to(handle, "what is your favourite place?")
        assert "cafeteria" in favourite, favourite
        handle.run_for(1.0)
        way = _reply_to(handle, "where is it?")
        assert "cafeteria" in way and "metres" in way and way.rstrip().endswith("?"), way
        assert way != favourite
        assert handle.wait_state("navigation_talking", 2)
