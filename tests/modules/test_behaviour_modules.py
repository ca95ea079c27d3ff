"""Idle, music, the questions and the conversation, each on its own action server."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from cyborg import names
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.modules.conversation import ConversationModule
from cyborg.modules.idle import IdleModule
from cyborg.modules.music import MusicModule, write_clip
from cyborg.modules.questions import QUESTIONS, QuestionModule
from cyborg.modules.self_talk import LINES
from cyborg.msgs.actionlib_msgs import GoalStatus
from cyborg.msgs.cyborg_controller import (
    EmotionalFeedback,
    StateMachineAction,
    StateMachineGoal,
    SystemState,
)
from cyborg.msgs.std_msgs import String
from cyborg.names import TEXT_TO_SPEECH
from tests.modules.helpers import Probe, speech_rig


def _goal(system: EmbeddedSystem, action: str, event: str = "") -> Any:
    client = system.node("tester").action_client(action, StateMachineAction)
    system.run_for(0.01)
    return client.send_goal(StateMachineGoal(event=event, current_state=action.split("/")[-1]))


def _feedback(system: EmbeddedSystem) -> list[EmotionalFeedback]:
    seen: list[EmotionalFeedback] = []
    system.node("listener").subscribe(
        names.EMOTIONAL_FEEDBACK, EmotionalFeedback, lambda m, i: seen.append(m)
    )
    return seen


def test_idle_lowers_the_mood_only_while_active(system: EmbeddedSystem) -> None:
    seen = _feedback(system)
    idle = IdleModule(system.node("cyborg_idle"), delta=(-0.01, -0.02, 0.0), period=1.0)
    system.run_for(3)
    assert seen == []  # not active yet
    goal = _goal(system, "/cyborg_idle/idle")
    system.run_for(5.05)
    assert len(seen) == 5 and all(f.delta_arousal == pytest.approx(-0.02) for f in seen)
    goal.cancel()
    system.run_for(0.1)
    assert goal.status is GoalStatus.PREEMPTED
    system.run_for(5)
    assert len(seen) == 5 and idle.updates == 5


@pytest.mark.parametrize("delta", [(float("nan"), 0, 0), (0, 0), (2.0, 0, 0)])
def test_idle_refuses_bad_options(system: EmbeddedSystem, delta: Any) -> None:
    with pytest.raises(ValueError):
        IdleModule(system.node("cyborg_idle"), delta=delta)


def test_music_plays_its_duration_then_succeeds(system: EmbeddedSystem, tmp_path: Path) -> None:
    seen = _feedback(system)
    music = MusicModule(system.node("cyborg_music"), tmp_path, duration=12.0, feedback_period=5)
    assert music.audio is False  # simulated time never plays audio
    goal = _goal(system, "/cyborg_music/music")
    system.run_for(11.9)
    assert not goal.done
    system.run_for(0.2)
    assert goal.status is GoalStatus.SUCCEEDED
    assert len(seen) == 2  # cheered up at 5 s and 10 s


def test_music_says_a_short_line_as_it_starts(system: EmbeddedSystem, tmp_path: Path) -> None:
    """'play some music' got no reply: the music state holds the speaker, so it says one
    of its `music` lines (the sentences database's, else the defaults) as it starts."""
    said: list[str] = []
    system.node("ear").subscribe(TEXT_TO_SPEECH, String, lambda m, i: said.append(m.data))
    MusicModule(system.node("cyborg_music"), tmp_path, duration=5.0)
    _goal(system, "/cyborg_music/music")
    system.run_for(0.5)
    assert len(said) == 1 and said[0] in LINES["music"]


def test_music_stops_at_once_when_preempted(system: EmbeddedSystem, tmp_path: Path) -> None:
    music = MusicModule(system.node("cyborg_music"), tmp_path, duration=60.0)
    goal = _goal(system, "/cyborg_music/music")
    system.run_for(3)
    asked = system.clock.now()
    goal.cancel()
    system.run_until(lambda: goal.done, 1.0)
    assert goal.status is GoalStatus.PREEMPTED
    assert system.clock.now() - asked < 0.05
    assert music.stopped == 1


def test_the_music_clip_is_a_playable_wav(tmp_path: Path) -> None:
    import wave

    path = write_clip(tmp_path / "clip.wav", 2.0)
    with wave.open(str(path)) as clip:
        assert clip.getnchannels() == 1 and clip.getframerate() == 16000
        assert abs(clip.getnframes() / clip.getframerate() - 2.0) < 0.01


@pytest.mark.parametrize("name", sorted(QUESTIONS))
def test_each_question_is_said_then_succeeds(
    system: EmbeddedSystem, tmp_path: Path, name: str
) -> None:
    probe = Probe(system)
    system.params[names.STATE_RESOURCES] = {"speaker": [f"cyborg_{name}"]}
    speech_rig(system, tmp_path)
    QuestionModule(system.node(f"cyborg_{name}"), name)
    goal = _goal(system, f"/cyborg_{name}/{name}")
    system.run_until(lambda: goal.done, 30)
    assert goal.status is GoalStatus.SUCCEEDED
    assert [text for _, text in probe.spoken] == [QUESTIONS[name]]
    assert probe.spoken[0][0] <= system.clock.now()  # succeeded only after it was spoken


def test_an_unknown_question_is_refused(system: EmbeddedSystem) -> None:
    with pytest.raises(ValueError, match="unknown question"):
        QuestionModule(system.node("cyborg_quiz"), "quiz")


class _States:
    def __init__(self, system: EmbeddedSystem) -> None:
        self.pub = system.node("fake_controller").publisher(
            names.STATE_CHANGE, SystemState, latch=True
        )

    def enter(self, state: str) -> None:
        self.pub.publish(SystemState("x", "", state))


def test_speech_in_idle_or_music_starts_a_conversation(system: EmbeddedSystem) -> None:
    probe = Probe(system)
    events: list[str] = []
    system.node("ctl").subscribe(names.REGISTER_EVENT, String, lambda m, i: events.append(m.data))
    states = _States(system)
    ConversationModule(system.node("cyborg_conversation"), cue_delay=0.2)
    for state in ("idle", "music"):
        states.enter(state)
        system.run_for(0.1)
        probe.text.publish(String("hello there"))
        system.run_for(0.5)
    assert events.count("conversation_detected") == 2
    states.enter("navigation_moving")
    system.run_for(0.1)
    probe.text.publish(String("hello"))
    system.run_for(1)
    assert events.count("conversation_detected") == 2  # not in other states


def test_words_another_module_acted_on_do_not_start_a_conversation(
    system: EmbeddedSystem,
) -> None:
    probe = Probe(system)
    events: list[str] = []
    system.node("ctl").subscribe(names.REGISTER_EVENT, String, lambda m, i: events.append(m.data))
    states = _States(system)
    ConversationModule(system.node("cyborg_conversation"), cue_delay=0.2)
    states.enter("idle")
    system.run_for(0.1)
    probe.text.publish(String("go to entrance 2"))
    system.run_for(0.05)
    states.enter("navigation_planning")  # the navigation module took it
    system.run_for(1)
    assert "conversation_detected" not in events


def test_the_conversation_lasts_while_the_user_talks_then_ends_after_silence(
    system: EmbeddedSystem,
) -> None:
    probe = Probe(system)
    states = _States(system)
    ConversationModule(system.node("cyborg_conversation"), silence=10.0)
    states.enter("conversation")
    goal = _goal(system, "/cyborg_conversation/conversation", "conversation_detected")
    started = system.clock.now()
    for _ in range(4):  # the user says something every 6 s
        system.run_for(6)
        probe.text.publish(String("and another thing"))
    system.run_for(0.1)
    assert not goal.done
    system.run_until(lambda: goal.done, 30)
    assert goal.status is GoalStatus.SUCCEEDED
    assert system.clock.now() - started == pytest.approx(24 + 10, abs=0.2)


def test_questions_to_nobody_end_the_conversation_after_give_up(system: EmbeddedSystem) -> None:
    """Each question returns to the conversation (`succeeded`), which restarts the silence;
    without an answer for `give_up` seconds across them, the conversation ends."""
    probe = Probe(system)
    ConversationModule(system.node("cyborg_conversation"), silence=10.0, give_up=25.0)
    probe.text.publish(String("hello"))
    started = system.clock.now()
    goal = _goal(system, "/cyborg_conversation/conversation", "conversation_detected")
    for _ in range(10):  # 70 s at most
        # a question every 5 s, before the 10 s silence
        if system.run_until(lambda g=goal: g.done, 5, poll=0.001):
            break
        goal.cancel()
        system.run_until(lambda g=goal: g.done, 5)
        system.run_for(2)  # the question is asked
        goal = _goal(system, "/cyborg_conversation/conversation", "succeeded")
    assert goal.status is GoalStatus.SUCCEEDED
    assert "no answer for 25 s" in goal.status_text or "no answer for 25 s" in str(goal.result)
    assert system.clock.now() - started == pytest.approx(25, abs=0.5)


def test_an_answer_keeps_the_questioned_conversation_going(system: EmbeddedSystem) -> None:
    probe = Probe(system)
    module = ConversationModule(system.node("cyborg_conversation"), silence=10.0, give_up=25.0)
    goal = _goal(system, "/cyborg_conversation/conversation", "conversation_detected")
    system.run_for(5)
    goal.cancel()
    system.run_for(20)  # a long question
    probe.text.publish(String("yes, I know a joke"))  # the user answers
    goal = _goal(system, "/cyborg_conversation/conversation", "succeeded")
    system.run_for(9)
    assert not goal.done  # 29 s since the start, but only 9 s since the answer
    system.run_until(lambda: goal.done, 10)
    assert goal.status is GoalStatus.SUCCEEDED
    assert module.last_text == "yes, I know a joke"


def test_silence_must_be_positive(system: EmbeddedSystem) -> None:
    with pytest.raises(ValueError):
        ConversationModule(system.node("cyborg_conversation"), silence=0)


def test_speech_while_wandering_starts_a_conversation(system: EmbeddedSystem) -> None:
    probe = Probe(system)
    events: list[str] = []
    system.node("ctl").subscribe(names.REGISTER_EVENT, String, lambda m, i: events.append(m.data))
    states = _States(system)
    ConversationModule(system.node("cyborg_conversation"), cue_delay=0.2)
    states.enter("navigation_moving")
    system.node("cyborg_navigation").set_param("/cyborg_navigation/wandering", True)
    system.run_for(0.1)
    probe.text.publish(String("hello"))
    system.run_for(0.5)
    assert events == ["conversation_detected"]
    system.node("cyborg_navigation").set_param("/cyborg_navigation/wandering", False)
    probe.text.publish(String("hello again"))  # on the way somewhere: not interrupted
    system.run_for(1)
    assert events == ["conversation_detected"]


def test_with_the_thesis_profile_speech_starts_a_conversation_with_conversation_interest(
    system: EmbeddedSystem,
) -> None:
    from cyborg.launch.profiles import get_profile

    probe = Probe(system)
    events: list[str] = []
    system.node("ctl").subscribe(names.REGISTER_EVENT, String, lambda m, i: events.append(m.data))
    options = get_profile("thesis").options["conversation"]
    ConversationModule(system.node("cyborg_conversation"), cue_delay=0.2, **options)
    _States(system).enter("idle")
    system.run_for(0.1)
    probe.text.publish(String("hello there"))
    system.run_for(0.5)
    assert events == ["conversation_interest"]  # the original's idle knows only this one


@pytest.mark.parametrize(
    ("line", "sign"),
    [("you are wonderful", 1), ("you are stupid", -1), ("the door is open", 0)],
)
def test_praise_raises_pleasure_insults_lower_it_neutral_words_leave_it(
    system: EmbeddedSystem, line: str, sign: int
) -> None:
    from cyborg.emotion.node import EmotionSystem

    probe = Probe(system)
    emotion = EmotionSystem(system.node("cyborg_emotion"))
    states = _States(system)
    module = ConversationModule(
        system.node("cyborg_conversation"), cue_delay=0.2, heard_feedback=(0.0, 0.3, 0.0)
    )
    states.enter("conversation")
    system.run_for(0.1)
    start = emotion.pad
    probe.text.publish(String(line))
    system.run_until(lambda: emotion.pad.arousal > start.arousal, 5)  # the feedback arrived
    moved = emotion.pad.pleasure - start.pleasure
    if sign == 0:
        assert moved == 0.0
        assert "neutral" in module.last_sentiment
    else:
        assert moved * sign > 0.05
        assert ("praise" if sign > 0 else "an insult") in module.last_sentiment
    assert repr(line) in module.last_sentiment
