"""The robot does not nag and stays with its visitor (issue 28): the whole system
embedded, on simulated time."""

from __future__ import annotations

from pathlib import Path

from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.modules.questions import QUESTIONS
from cyborg.modules.self_talk import LINES
from cyborg.modules.speech import speaking_time
from cyborg.motivator.courtesy import AFTER_SPEAKING, COOL_DOWN, STAY
from cyborg.navigation.database import NavigationDatabase
from cyborg.scenarios.embedded_handle import EmbeddedHandle


def _questions_after(handle: EmbeddedHandle, since: float) -> list[float]:
    return [
        t.stamp
        for t in handle.transitions
        if t.stamp > since and t.from_state == "conversation" and t.to_state in QUESTIONS
    ]


def test_after_stop_no_question_for_the_cool_down_and_its_words_are_not_cut(
    tmp_path: Path,
) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.wait_state("idle", 10)
        handle.say("hello")
        assert handle.wait_state("conversation", 5)
        handle.run_for(2.0)
        stopped = handle.now()
        handle.say("stop")
        assert handle.wait_said("i have stopped", 3)
        handle.run_for(COOL_DOWN - 1.0)
        assert _questions_after(handle, stopped) == []
        assert handle.state == "conversation"  # it listens, quietly
        assert not any("stopped" in text for text in launcher.recorder.cut)


LONG_THANKS = (
    "You are very welcome, it is always a pleasure to help a visitor find the way "
    "around this building, and I hope you enjoy the rest of your day here with us."
)
"""A sentence longer than the user's quiet ('what can you do?' was one, till it got short)."""


def test_no_question_within_n_seconds_of_the_robots_last_sentence(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.wait_state("idle", 10)
        handle.say("hello")
        assert handle.wait_state("conversation", 5)
        handle.run_for(2.0)
        with NavigationDatabase(tmp_path / "navigation.db") as db:  # an operator's long line
            for sentence in db.sentences("thanks"):
                db.remove_sentence(sentence.id)
            db.add_sentence(LONG_THANKS, "thanks")
        since = len(handle.utterances)
        handle.say("thank you")  # a long answer: it ends after the user's quiet
        assert handle.wait_said("you are very welcome", 2, since=since)
        handle.set_emotion("bored")  # calm: the questions pay off at once
        handle.run_for(60.0)
        answer = next(u for u in handle.utterances[since:] if u.text == LONG_THANKS)
        assert speaking_time(answer.text) > 10.0  # longer than the user's quiet
        assert answer.text not in launcher.recorder.cut
        asked = _questions_after(handle, answer.stamp)
        assert asked, "a question comes once the robot has finished"
        assert asked[0] - (answer.stamp + speaking_time(answer.text)) >= AFTER_SPEAKING - 0.05


def test_after_arriving_it_stays_with_its_visitor_before_it_wanders(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.wait_state("idle", 10)
        handle.say("take me to the cafeteria")
        assert handle.wait_state("navigation_moving", 10)
        assert handle.run_until(
            lambda: any(t.from_state == "navigation_talking" for t in handle.transitions), 400
        )
        assert handle.wait_state("idle", 30)
        arrived = handle.now()
        base = launcher.modules["base"]
        where = base.pose
        handle.run_for(STAY - 1.0)
        assert handle.state == "idle" and base.pose == where
        assert handle.run_until(lambda: handle.state != "idle", 60)
        left = next(t for t in handle.transitions if t.stamp > arrived)
        assert left.stamp - arrived >= STAY


def test_it_says_goodbye_when_it_leaves_a_conversation_that_fell_silent(
    tmp_path: Path,
) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.wait_state("idle", 10)
        handle.say("hello")
        assert handle.wait_state("conversation", 5)
        handle.say("stop")  # no questions for a while: the conversation falls silent
        assert handle.run_until(
            lambda: any(t.from_state == "conversation" and t.to_state == "idle"
                        for t in handle.transitions), 60)  # fmt: skip
        handle.run_for(5.0)
        leaving = set(LINES["leaving"])
        said = [u.text for u in handle.utterances if u.text in leaving]
        assert len(said) == 1
        assert said[0] in launcher.modules["text_to_speech"].spoken  # finished, not cut
