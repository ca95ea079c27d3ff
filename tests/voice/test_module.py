"""The speech recognition node on the embedded middleware: it publishes what it hears on
/text_from_speech, and nothing of what the robot itself says while it says it."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cyborg import names
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.msgs.std_msgs import String
from cyborg.names import CUT, SPEAK, SPEAKING
from cyborg.node.api import MessageInfo
from cyborg.voice.audio import FRAME_SAMPLES, RATE, frames, speech_bounds
from cyborg.voice.module import SpeechRecognition
from tests.modules.helpers import speech_rig
from tests.voice.speech import spoken
from tests.voice.test_vocabulary import Place

PLACES = [Place("cafeteria"), Place("elevator")]
LINE = "where is the cafeteria"


def _speech_only(text: str) -> np.ndarray:
    samples = spoken(text)
    start, end = speech_bounds(samples)
    return samples[int(start * RATE) : int(end * RATE)]


def _play(system: EmbeddedSystem, hearing: SpeechRecognition, samples: np.ndarray) -> None:
    """Sound into the microphone at its own pace, on the node clock."""

    async def play() -> None:
        for frame in frames(samples):
            hearing.feed(frame)
            await hearing.node.sleep(FRAME_SAMPLES / RATE)

    hearing.node.spawn(play())


def _rig(system: EmbeddedSystem, home: Path) -> tuple[SpeechRecognition, list[str]]:
    """The real text-to-speech node and gatekeeper, the hearing node, and a probe that
    records /text_from_speech."""
    speech_rig(system, home)
    hearing = SpeechRecognition(system.node("cyborg_speech_recognition"), places=lambda: PLACES)
    heard: list[str] = []
    probe = system.node("probe")
    probe.subscribe(names.TEXT_FROM_SPEECH, String, lambda m, i: heard.append(m.data))
    return hearing, heard


def test_what_a_user_says_is_published_as_text(system: EmbeddedSystem, tmp_path: Path) -> None:
    hearing, heard = _rig(system, tmp_path)
    silence = np.zeros(RATE, np.int16)
    _play(system, hearing, np.concatenate([silence, _speech_only(LINE), silence]))
    assert system.run_until(lambda: bool(heard), 10)
    assert heard == [LINE]
    assert hearing.heard[0].heard.place == "cafeteria"


def test_the_robots_own_speech_in_the_microphone_is_not_heard(
    system: EmbeddedSystem, tmp_path: Path
) -> None:
    hearing, heard = _rig(system, tmp_path)
    probe = system.nodes["/probe"]

    def loopback(msg: String, info: MessageInfo) -> None:  # the speaker is next to the mic
        _play(system, hearing, _speech_only(msg.data))

    probe.subscribe(SPEAKING, String, loopback)
    say = system.node("fake_gatekeeper").publisher(SPEAK, String)
    system.run_for(0.5)
    say.publish(String(LINE))
    system.run_for(1.0)
    say.publish(String("take me to the elevator"))
    system.run_for(8.0)
    assert hearing.dropped_while_speaking > 50  # it did reach the microphone
    assert heard == []
    # and the gate opens again: a user heard right after the robot spoke
    _play(system, hearing, np.concatenate([_speech_only(LINE), np.zeros(RATE, np.int16)]))
    assert system.run_until(lambda: bool(heard), 10)
    assert heard == [LINE]


def test_with_barge_in_a_user_speaking_over_the_robot_cuts_its_line(
    system: EmbeddedSystem, tmp_path: Path
) -> None:
    speech_rig(system, tmp_path)
    hearing = SpeechRecognition(
        system.node("cyborg_speech_recognition"), places=lambda: PLACES, barge_in=True
    )
    probe = system.node("probe")
    cut: list[str] = []
    heard: list[str] = []
    probe.subscribe(CUT, String, lambda m, i: cut.append(m.data))
    probe.subscribe(names.TEXT_FROM_SPEECH, String, lambda m, i: heard.append(m.data))
    say = system.node("fake_gatekeeper").publisher(SPEAK, String)
    long_line = "I can tell you where a place is, tell you a joke or play some music for you."
    system.run_for(0.5)
    say.publish(String(long_line))
    system.run_for(1.0)
    _play(system, hearing, np.concatenate([_speech_only(LINE), np.zeros(RATE, np.int16)]))
    assert system.run_until(lambda: bool(heard), 10)
    assert cut == [long_line]
    assert heard == [LINE]  # and what the user said is heard
