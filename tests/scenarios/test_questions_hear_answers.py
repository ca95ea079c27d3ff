"""The robot's own questions hear their answers (issue 28), embedded, simulated time."""

from __future__ import annotations

from pathlib import Path

from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.scenarios.embedded_handle import EmbeddedHandle
from tests.scenarios.visitor import greeted


def _asked(tmp_path: Path, event: str, question: str) -> tuple[EmbeddedLauncher, EmbeddedHandle]:
    launcher, handle = greeted(tmp_path)
    since = len(handle.utterances)
    launcher.send_event(event)
    assert handle.wait_said(question, 10, since=since)
    return launcher, handle


def test_a_request_for_the_offer_counts_as_yes(tmp_path: Path) -> None:
    launcher, handle = _asked(tmp_path, "joke_tell", "hear a joke")
    with launcher:
        handle.say("tell me a joke")
        assert handle.wait_state("conversation", 30)
        assert launcher.modules["joke"].answers == ["yes"]
        told = [u.text for u in handle.utterances if u.state == "joke"]
        assert len(told) == 2 and not told[1].endswith("?"), told  # the question, a joke


def test_a_question_to_the_robot_during_its_question_is_answered(tmp_path: Path) -> None:
    launcher, handle = _asked(tmp_path, "simon_says_play", "simon says")
    with launcher:
        since = len(handle.utterances)
        said = handle.now()
        handle.say("what is your name")
        assert handle.wait_said("cyborg", 3, since=since)
        answer = next(u for u in handle.utterances[since:] if "Cyborg" in u.text)
        assert answer.stamp - said <= 2.0 and answer.state == "conversation"
        assert launcher.modules["simon_says"].answers == ["other"]


def test_a_request_for_something_else_during_a_question_is_carried_out(
    tmp_path: Path,
) -> None:
    launcher, handle = _asked(tmp_path, "follower_follow", "follow you")
    with launcher:
        handle.say("play some music")
        assert handle.wait_state("music", 3)


def test_an_answer_said_over_the_question_cuts_it_and_is_taken(tmp_path: Path) -> None:
    launcher, handle = greeted(tmp_path)
    with launcher:
        launcher.send_event("selfie_take")
        assert handle.wait_state("selfie", 3)
        handle.run_for(0.8)  # mid-question
        handle.say("yes")
        assert handle.wait_said("click", 20)
        assert "Do you want to take a selfie with me?" in launcher.recorder.cut
