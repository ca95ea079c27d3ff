"""The robot answers what people say and acts on their answers (issue 14), embedded."""

from __future__ import annotations

from pathlib import Path

import pytest

from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.modules.self_talk import GREETINGS
from cyborg.scenarios.embedded_handle import EmbeddedHandle
from cyborg.scenarios.runner import run_scenario


@pytest.mark.parametrize("name", ["LISTEN", "SELFIE"])
def test_listening_scenarios_pass(name: str) -> None:
    result = run_scenario(name, seed=0)
    assert [c.name for c in result.checks if not c.passed] == []
    assert result.passed


def _talking(tmp_path: Path) -> tuple[EmbeddedLauncher, EmbeddedHandle]:
    launcher = EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0))
    handle = EmbeddedHandle(launcher)
    assert handle.run_until(lambda: handle.state == "idle", timeout=10)
    handle.say("hello")
    assert handle.run_until(lambda: handle.state == "conversation", timeout=5)
    handle.run_for(3.0)
    return launcher, handle


@pytest.mark.parametrize(
    ("text", "state"),
    [("play some music", "music"), ("let's play Simon says", "simon_says"),
     ("follow me", "follower")],
)  # fmt: skip
def test_a_request_in_the_conversation_starts_its_state(
    text: str, state: str, tmp_path: Path
) -> None:
    launcher, handle = _talking(tmp_path)
    with launcher:
        handle.say(text)
        assert handle.run_until(lambda: handle.state == state, timeout=2)


def test_tell_me_a_joke_in_idle_tells_one_at_once(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.run_until(lambda: handle.state == "idle", timeout=10)
        handle.say("tell me a joke")
        assert handle.run_until(lambda: handle.state == "joke", timeout=2)
        assert handle.wait_state("conversation", 30)
        told = [u.text for u in handle.utterances if u.state == "joke"]
        assert told and not told[0].endswith("?")  # a joke, not a question


def test_what_can_you_do_names_a_few_declared_abilities(tmp_path: Path) -> None:
    launcher, handle = _talking(tmp_path)
    with launcher:
        since = len(handle.utterances)
        handle.say("what can you do?")
        assert handle.wait_said("i can", 20, since=since)
        line = next(u.text for u in handle.utterances[since:] if "I can" in u.text)
        # short (issue 28: not a 45-word list): the guide's two abilities and one other
        assert "take you to a place" in line and "tell you where a place is" in line
        others = ("tell you a joke", "play some music", "take a selfie", "play Simon says",
                  "chat about the weather", "follow you", "what I think of a place")  # fmt: skip
        assert sum(a in line for a in others) == 1
        assert len(line.split()) <= 25


def test_the_joke_module_does_not_repeat_a_joke_within_a_day(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        joke = launcher.modules["joke"]
        told = [joke.choose_joke() for _ in range(6)]
        assert len(set(told)) == 6  # the six default jokes, none twice
        assert all("?" in j for j in told)  # from the sentences database: question, answer


def test_no_to_the_question_is_taken_kindly(tmp_path: Path) -> None:
    launcher, handle = _talking(tmp_path)
    with launcher:
        since = len(handle.utterances)
        launcher.send_event("joke_tell")
        assert handle.wait_said("hear a joke", 10, since=since)
        handle.say("no thanks")
        assert handle.wait_said("maybe later", 15, since=since)
        assert launcher.modules["joke"].answers == ["no"]
        assert handle.wait_state("conversation", 10)


def test_follower_says_why_it_cannot_follow(tmp_path: Path) -> None:
    launcher, handle = _talking(tmp_path)
    with launcher:
        since = len(handle.utterances)
        handle.say("follow me please")
        assert handle.wait_said("no camera", 15, since=since)


@pytest.mark.parametrize("name", ["WANDER_END", "MUSIC_CMD"])
def test_nothing_said_is_lost_scenarios_pass(name: str) -> None:
    result = run_scenario(name, seed=0)
    assert [c.name for c in result.checks if not c.passed] == []
    assert result.passed


def test_a_greeting_as_the_very_first_input_starts_a_conversation(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        launcher.say("hello")  # before the controller's first state change
        assert handle.run_until(lambda: handle.state == "conversation", timeout=3)
        assert handle.run_until(lambda: any(u.text in GREETINGS for u in handle.utterances), 5)


def test_a_greeting_heard_just_before_wandering_ends_is_not_lost(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.run_until(
            lambda: launcher.system.params.get("/cyborg_navigation/wandering", False), 60
        )
        handle.say("hello")
        launcher.send_event("navigation_wandering_completed")  # ends within the cue delay
        assert handle.run_until(lambda: handle.state == "idle", timeout=0.15)
        assert handle.run_until(lambda: handle.state == "conversation", timeout=3)


def test_a_command_during_the_robots_own_question_is_carried_out_after_it(
    tmp_path: Path,
) -> None:
    launcher, handle = _talking(tmp_path)
    with launcher:
        launcher.send_event("weather_tell")
        assert handle.run_until(lambda: handle.state == "weather", timeout=5)
        handle.say("take me to the cafeteria")
        assert handle.run_until(lambda: handle.state == "navigation_moving", timeout=40)
