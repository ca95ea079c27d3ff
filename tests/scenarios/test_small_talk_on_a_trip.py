"""A visitor talks to the guide while it takes them somewhere: the whole robot embedded on
simulated time. Small talk is answered walking, a request for another activity is
promised for the arrival and started there, and a stop forgets it."""

from __future__ import annotations

from pathlib import Path

from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.modules.self_talk import LINES
from cyborg.navigation.defaults import SENTENCES
from cyborg.navigation.speech import fill
from cyborg.scenarios.embedded_handle import EmbeddedHandle
from cyborg.scenarios.handle import TransitionRecord
from tests.scenarios.visitor import greeted


def _lines(purpose: str) -> set[str]:
    return {text for text, p, _ in SENTENCES if p == purpose}


def _reply_to(handle: EmbeddedHandle, text: str) -> str:
    since = len(handle.utterances)
    handle.say(text)
    assert handle.run_until(lambda: len(handle.utterances) > since, timeout=2.0), text
    return handle.utterances[since].text


def _on_a_trip(tmp_path: Path) -> tuple[EmbeddedLauncher, EmbeddedHandle]:
    """The robot, greeted, taking its visitor to the cafeteria (its "Follow me" said)."""
    launcher, handle = greeted(tmp_path)
    handle.say("take me to the cafeteria")
    assert handle.wait_state("navigation_moving", 10)
    handle.run_for(4.0)
    return launcher, handle


def test_small_talk_on_the_way_is_answered_without_leaving_the_trip(tmp_path: Path) -> None:
    launcher, handle = _on_a_trip(tmp_path)
    with launcher:
        assert _reply_to(handle, "what is your name?") in LINES["name"]
        assert _reply_to(handle, "thank you so much") in LINES["thanks"]
        handle.set_emotion("elated")
        handle.run_for(0.5)
        assert "elated" in _reply_to(handle, "how are you?")
        hello = _reply_to(handle, "hello")
        assert "on our way to the cafeteria" in hello, hello
        assert handle.state == "navigation_moving"  # nothing of it stopped the trip


def test_a_joke_asked_for_on_the_way_is_promised_and_offered_on_arrival(
    tmp_path: Path,
) -> None:
    launcher, handle = _on_a_trip(tmp_path)
    with launcher:
        promise = _reply_to(handle, "tell me a joke")
        assert promise in {t.replace("LOCATION", "cafeteria") for t in _lines("trip_later")}
        assert handle.state == "navigation_moving"
        assert handle.run_until(lambda: _joke_visits(handle) != [], 120)
        arrival, joke = handle.transitions[-2:]
        assert (arrival.from_state, arrival.to_state) == ("navigation_talking", "idle")
        assert (joke.event, joke.from_state, joke.sender) == (
            "joke_tell",
            "idle",
            "cyborg_navigation",
        ), joke
        handle.run_for(60.0)
        by_navigation = [t for t in _joke_visits(handle) if t.sender == "cyborg_navigation"]
        assert len(by_navigation) == 1  # sent once, not again after the joke's question


def _joke_visits(handle: EmbeddedHandle) -> list[TransitionRecord]:
    return [t for t in handle.transitions if t.to_state == "joke"]


def test_a_stop_on_the_way_forgets_the_promised_joke(tmp_path: Path) -> None:
    launcher, handle = _on_a_trip(tmp_path)
    with launcher:
        _reply_to(handle, "tell me a joke")
        handle.say("stop")
        assert handle.wait_state("conversation", 5)
        handle.run_for(5.0)
        assert _joke_visits(handle) == []


def test_a_place_it_does_not_know_on_the_way_names_the_information_desk(
    tmp_path: Path,
) -> None:
    launcher, handle = _on_a_trip(tmp_path)
    with launcher:
        said = _reply_to(handle, "where is the swimming pool?")
        assert "information desk" in said, said
        assert handle.state == "navigation_moving"


def test_on_the_way_it_tells_its_favourite_place_and_where_it_lives(tmp_path: Path) -> None:
    launcher, handle = _on_a_trip(tmp_path)
    with launcher:
        favourite = {fill(t, "cafeteria") for t in _lines("favourite")}
        assert _reply_to(handle, "what is your favourite place here?") in favourite
        assert _reply_to(handle, "where do you live?") in LINES["home"]
        assert _reply_to(handle, "do you like your job?") in _lines("no_opinion")
        assert handle.state == "navigation_moving"


def test_lines_the_way_offer_took_are_not_answered_again_after_the_trip(
    tmp_path: Path,
) -> None:
    """'How far is it?' and 'yes please' to the way offer led to a trip: back in the
    conversation after it, nothing answers them again (it said "Sorry? I can tell you a
    joke." to the old lines)."""
    launcher, handle = greeted(tmp_path)
    with launcher:
        handle.say("where can I get a coffee?")
        assert handle.wait_state("navigation_talking", 5)
        handle.run_for(1.0)
        handle.say("how far is it?")
        handle.run_for(1.0)
        handle.say("yes please")
        assert handle.wait_state("navigation_moving", 5)
        handle.run_for(3.0)
        handle.say("tell me a joke")  # offered on arrival: the conversation follows it
        assert handle.run_until(lambda: _joke_visits(handle) != [], 120)  # arrived
        joke = _joke_visits(handle)[0]
        handle.run_for(30.0)  # the joke's question, unanswered, and back to the conversation
        assert any(
            t.to_state == "conversation" and t.stamp > joke.stamp for t in handle.transitions
        )
        later = [u.text for u in handle.utterances if u.stamp > joke.stamp]
        assert not [t for t in later if t.startswith(FALLBACK_STARTS)], later


FALLBACK_STARTS = tuple(f.split("ABILITY")[0].strip() for f in LINES["fallback"] if f[0] != "I")
