"""Text to speech behind its gatekeeper: queue, timing, who may speak, cutting."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg import names
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.modules.speech import Speaker, speaking_time
from cyborg.msgs.cyborg_controller import SystemState, Transition
from cyborg.msgs.std_msgs import String
from cyborg.names import TEXT_TO_SPEECH
from tests.modules.helpers import Probe, speech_rig


def _enter(system: EmbeddedSystem, event: str, speaker: list[str]) -> None:
    """Act as the controller: new resources, then the transition."""
    ctl = system.nodes.get("/fake_controller") or system.node("fake_controller")
    system.params[names.STATE_RESOURCES] = {"speaker": speaker}
    ctl.publisher(names.TRANSITION, Transition).publish(Transition(event=event))
    ctl.publisher(names.STATE_CHANGE, SystemState).publish(SystemState(event=event))


def test_allowed_lines_are_spoken_in_order_and_take_their_time(
    system: EmbeddedSystem, tmp_path: Path
) -> None:
    probe = Probe(system)
    speech_rig(system, tmp_path)
    _enter(system, "joke_tell", ["cyborg_joke"])
    system.run_for(0.1)
    joke = system.node("cyborg_joke").publisher(TEXT_TO_SPEECH, String)
    start = system.clock.now()
    joke.publish(String("one two three four"))
    joke.publish(String("five six"))
    system.run_for(10)
    assert [text for _, text in probe.spoken] == ["one two three four", "five six"]
    first_done = probe.spoken[0][0] - start
    assert abs(first_done - speaking_time("one two three four")) < 0.05
    assert probe.spoken[1][0] - probe.spoken[0][0] >= speaking_time("five six") - 0.05


def test_a_node_the_state_does_not_allow_is_not_heard(
    system: EmbeddedSystem, tmp_path: Path
) -> None:
    probe = Probe(system)
    speech_rig(system, tmp_path)
    _enter(system, "joke_tell", ["cyborg_joke"])
    system.run_for(0.1)
    system.node("cyborg_music").publisher(TEXT_TO_SPEECH, String).publish(String("la la"))
    system.run_for(5)
    assert probe.speaking == [] and probe.spoken == []


def test_preempting_the_owner_cuts_its_utterance_at_once(
    system: EmbeddedSystem, tmp_path: Path
) -> None:
    probe = Probe(system)
    tts, _ = speech_rig(system, tmp_path)
    _enter(system, "conversation_detected", ["cyborg_conversation", "cyborg_navigation"])
    system.run_for(0.1)
    conversation = system.node("cyborg_conversation").publisher(TEXT_TO_SPEECH, String)
    conversation.publish(String("a long sentence that takes the robot a while to say"))
    conversation.publish(String("and another one queued after it"))
    system.run_for(1.0)
    assert probe.speaking == ["a long sentence that takes the robot a while to say"]
    _enter(system, "navigation_information", ["cyborg_navigation"])
    system.run_for(0.1)
    assert set(probe.cut) == {
        "a long sentence that takes the robot a while to say",
        "and another one queued after it",
    }
    assert tts.current is None and not tts.queue
    system.run_for(10)
    assert probe.spoken == []


def test_a_module_that_finished_by_itself_is_not_cut(
    system: EmbeddedSystem, tmp_path: Path
) -> None:
    probe = Probe(system)
    speech_rig(system, tmp_path)
    _enter(system, "navigation_command", ["cyborg_navigation"])
    system.run_for(0.1)
    system.node("cyborg_navigation").publisher(TEXT_TO_SPEECH, String).publish(
        String("Human, this is cafeteria.")
    )
    system.run_for(0.5)
    _enter(system, "succeeded", [])  # talking -> idle: no speaker in idle
    system.run_for(5)
    assert [t for _, t in probe.spoken] == ["Human, this is cafeteria."]
    assert probe.cut == []


def test_say_and_wait_reports_spoken_or_times_out(system: EmbeddedSystem, tmp_path: Path) -> None:
    speech_rig(system, tmp_path)
    _enter(system, "weather_tell", ["cyborg_weather"])
    system.run_for(0.1)
    allowed = Speaker(system.node("cyborg_weather"))
    blocked = Speaker(system.node("cyborg_selfie"))
    assert system.run(allowed.say_and_wait("What do you think of the weather?")) is True
    started = system.clock.now()
    assert system.run(blocked.say_and_wait("Do you want to take a selfie?", timeout=3.0)) is False
    assert abs(system.clock.now() - started - 3.0) < 0.05


@settings(max_examples=40, deadline=None)
@given(st.lists(st.text(alphabet="ab ", min_size=1, max_size=8), min_size=1, max_size=6))
def test_speaking_time_grows_with_the_words(words: list[str]) -> None:
    text = " ".join(words)
    assert speaking_time(text) > 0
    assert speaking_time(text + " more words") > speaking_time(text)


def test_a_visitor_line_cuts_the_sentence_being_said_and_keeps_the_queue(
    system: EmbeddedSystem, tmp_path: Path
) -> None:
    probe = Probe(system)
    _rig = speech_rig(system, tmp_path)
    _enter(system, "conversation_detected", ["cyborg_conversation"])
    system.run_for(0.1)
    talk = system.node("cyborg_conversation").publisher(TEXT_TO_SPEECH, String)
    talk.publish(String("a long sentence the visitor does not want to hear out"))
    talk.publish(String("the answer"))
    system.run_for(0.5)
    probe.text.publish(String("   "))  # nothing said: nothing cut
    system.run_for(0.2)
    assert probe.cut == []
    probe.text.publish(String("how are you"))
    system.run_for(0.1)
    assert probe.cut == ["a long sentence the visitor does not want to hear out"]
    system.run_for(5)
    assert [text for _, text in probe.spoken] == ["the answer"]
