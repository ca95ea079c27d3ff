"""A place question asked while the robot cannot answer (it asks its own question, or
plays music) is answered once the conversation resumes, not lost."""

from __future__ import annotations

from pathlib import Path

from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.scenarios.embedded_handle import EmbeddedHandle


def test_where_is_during_the_robots_own_question_is_answered_after_it(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.run_until(lambda: handle.state == "idle", timeout=10)
        handle.say("hello")
        assert handle.run_until(lambda: handle.state == "conversation", timeout=5)
        launcher.send_event("joke_tell")  # the motivator's choice, made at once
        assert handle.run_until(lambda: handle.state == "joke", timeout=5)
        handle.say("where is the cafeteria?")  # while the robot asks for a joke
        assert handle.run_until(lambda: handle.state == "navigation_talking", timeout=20)
        path = [(t.from_state, t.event, t.to_state) for t in launcher.recorder.transitions[-2:]]
        assert path == [
            ("joke", "succeeded", "conversation"),
            ("conversation", "navigation_information", "navigation_talking"),
        ]


def test_where_is_during_music_leads_to_the_answer(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.run_until(lambda: handle.state == "idle", timeout=10)
        launcher.send_event("music_play")
        assert handle.run_until(lambda: handle.state == "music", timeout=5)
        handle.say("where is the cafeteria?")
        assert handle.run_until(lambda: handle.state == "navigation_talking", timeout=10)
        path = [(t.from_state, t.event, t.to_state) for t in launcher.recorder.transitions[-2:]]
        assert path == [
            ("music", "conversation_detected", "conversation"),
            ("conversation", "navigation_information", "navigation_talking"),
        ]


def test_other_words_during_a_question_are_not_kept(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0)) as launcher:
        handle = EmbeddedHandle(launcher)
        assert handle.run_until(lambda: handle.state == "idle", timeout=10)
        handle.say("hello")
        assert handle.run_until(lambda: handle.state == "conversation", timeout=5)
        launcher.send_event("weather_tell")
        assert handle.run_until(lambda: handle.state == "weather", timeout=5)
        handle.say("I like turtles")
        assert handle.run_until(lambda: handle.state == "conversation", timeout=20)
        handle.run_for(5)
        assert not any(t.to_state.startswith("navigation") for t in launcher.recorder.transitions)
