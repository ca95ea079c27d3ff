"""A small rig for module tests: the real controller, TTS and speaker gatekeeper,
a probe node that records speech and states."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from cyborg import names
from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.controller.node import ControllerNode
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.modules.speaker_gate import speaker_gatekeeper
from cyborg.modules.text_to_speech import TextToSpeech
from cyborg.msgs.cyborg_controller import SystemState
from cyborg.msgs.std_msgs import String
from cyborg.names import CUT, SPEAKING, SPOKEN
from cyborg.node.api import MessageInfo


class Probe:
    def __init__(self, system: EmbeddedSystem) -> None:
        self.node = system.node("probe")
        self.speaking: list[str] = []
        self.spoken: list[tuple[float, str]] = []
        self.cut: list[str] = []
        self.states: list[SystemState] = []
        self.node.subscribe(SPEAKING, String, lambda m, i: self.speaking.append(m.data))
        self.node.subscribe(SPOKEN, String, self._spoken)
        self.node.subscribe(CUT, String, lambda m, i: self.cut.append(m.data))
        self.node.subscribe(names.STATE_CHANGE, SystemState, lambda m, i: self.states.append(m))
        self.text = self.node.publisher(names.TEXT_FROM_SPEECH, String)
        self.events = self.node.publisher(names.REGISTER_EVENT, String)

    def _spoken(self, msg: String, info: MessageInfo) -> None:
        self.spoken.append((self.node.now(), msg.data))

    @property
    def state(self) -> str:
        return self.states[-1].to_system_state if self.states else ""


def speech_rig(system: EmbeddedSystem, home: Path) -> tuple[TextToSpeech, Any]:
    tts = TextToSpeech(system.node("cyborg_text_to_speech"), home, voice="timed")
    gate = speaker_gatekeeper(system.node("cyborg_gatekeeper_speaker"))
    return tts, gate


def controller(system: EmbeddedSystem) -> ControllerNode:
    node = ControllerNode(
        system.node("cyborg_controller"), load_behaviour(default_behaviour_path())
    )
    node.start()
    return node
