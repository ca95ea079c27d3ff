"""Every module of the system: its node name and how it starts on a node.

A start function takes `(node, config)` and returns the module object (kept
alive by the launcher). Adding a module to the system is one entry here plus
its states in the behaviour file.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from cyborg.errors import CyborgError
from cyborg.launch.config import SystemConfig
from cyborg.node.api import Node

StartFn = Callable[[Node, SystemConfig], Any]

RUNNING_DB_TIMEOUT = 0.1
"""Seconds a running module's database query waits for another program's lock. Short, so
that a person holding the file open cannot stall the robot (an embedded system shares one
loop); the module logs, keeps what it has in memory, and tries again on its next turn.
Command-line edits wait longer (2 s) for the robot's brief reads."""


@dataclass(frozen=True, slots=True)
class ModuleSpec:
    name: str
    """Short name used on the command line and in options ('controller', 'idle', ...)."""
    node_name: str
    """The node's name on the middleware ('cyborg_controller', 'rosarnl_node', ...)."""
    start: StartFn
    description: str = ""
    default: bool = True
    """Started when no module list is given; False for one that needs a device or an
    option (the microphone of `speech_recognition`)."""

    def start_on(self, node: Node, config: SystemConfig) -> Any:
        """Start the module; its own failure becomes a one-line CyborgError naming it."""
        try:
            return self.start(node, config)
        except CyborgError:
            raise
        except Exception as exc:
            raise CyborgError(f"module {self.name} failed to start: {exc}") from exc


def start_controller(node: Node, config: SystemConfig) -> Any:
    from cyborg.controller.node import ControllerNode

    controller = ControllerNode(
        node, config.load_behaviour(), **config.module_options("controller")
    )
    controller.start()
    return controller


def start_emotion(node: Node, config: SystemConfig) -> Any:
    from cyborg.emotion.node import EmotionSystem
    from cyborg.emotion.table import load_config

    options = config.module_options("emotion")
    return EmotionSystem(node, load_config(options.pop("config", None)), **options)


def start_motivator(node: Node, config: SystemConfig) -> Any:
    from cyborg.motivator.node import Motivator
    from cyborg.motivator.store import MotivatorStore

    options = config.module_options("motivator")
    store = MotivatorStore(
        options.pop("db", config.home / "motivator.db"),
        timeout=options.pop("db_timeout", RUNNING_DB_TIMEOUT),
    )
    return Motivator(node, store, behaviour=config.load_behaviour(), **options)


def start_base(node: Node, config: SystemConfig) -> Any:
    from cyborg.base.simulator import BaseSimulator
    from cyborg.maps.map_files import load_map

    arnl_map = load_map(config.map_path)
    for warning in arnl_map.warnings:  # skipped far points, a Latin-1 file, counts that differ
        node.log.warning("map %s: %s", config.map_path, warning)
    return BaseSimulator(node, arnl_map, **config.module_options("base"))


def start_navigation(node: Node, config: SystemConfig) -> Any:
    from cyborg.navigation.node import start

    options = config.module_options("navigation")
    options.setdefault("db_timeout", RUNNING_DB_TIMEOUT)
    options.setdefault("map_path", config.map_path)
    base = config.module_options("base")  # plan on the grid the base drives on
    options.setdefault(
        "map_options", {k: base[k] for k in ("resolution", "inflation") if k in base}
    )
    return start(node, options.pop("db", config.home / "navigation.db"), **options)


def start_idle(node: Node, config: SystemConfig) -> Any:
    from cyborg.modules.idle import IdleModule

    return IdleModule(node, **config.module_options("idle"))


def start_music(node: Node, config: SystemConfig) -> Any:
    from cyborg.modules.music import MusicModule

    return MusicModule(node, config.home, **config.module_options("music"))


def start_conversation(node: Node, config: SystemConfig) -> Any:
    from cyborg.modules.conversation import ConversationModule

    options = config.module_options("conversation")
    options.setdefault("home", config.home)
    return ConversationModule(node, **options)


def _question_starter(name: str) -> StartFn:
    def start_question(node: Node, config: SystemConfig) -> Any:
        from cyborg.modules.questions import QuestionModule

        options = config.module_options(name)
        options.setdefault("home", config.home)
        return QuestionModule(node, name, **options)

    return start_question


def start_text_to_speech(node: Node, config: SystemConfig) -> Any:
    from cyborg.modules.text_to_speech import TextToSpeech

    return TextToSpeech(node, config.home, **config.module_options("text_to_speech"))


def start_speaker_gatekeeper(node: Node, config: SystemConfig) -> Any:
    from cyborg.modules.speaker_gate import speaker_gatekeeper

    return speaker_gatekeeper(node)


def start_speech_recognition(node: Node, config: SystemConfig) -> Any:
    from cyborg.navigation.database import NavigationDatabase
    from cyborg.voice.module import SpeechRecognition

    options = config.module_options("speech_recognition")
    db_path = config.module_options("navigation").get("db", config.home / "navigation.db")

    db = NavigationDatabase(db_path, timeout=RUNNING_DB_TIMEOUT)
    return SpeechRecognition(node, places=db.locations, **options)


_QUESTION_LINES = {
    "joke": "asks for a joke",
    "weather": "talks about the weather",
    "selfie": "offers a selfie",
    "simon_says": "offers Simon says",
    "follower": "offers to follow",
}


MODULES: dict[str, ModuleSpec] = {
    spec.name: spec
    for spec in (
        ModuleSpec("controller", "cyborg_controller", start_controller, "the behaviour statechart"),
        ModuleSpec("emotion", "cyborg_emotion", start_emotion, "the PAD emotion system"),
        ModuleSpec("motivator", "cyborg_motivator", start_motivator, "reward-driven activities"),
        ModuleSpec("base", "rosarnl_node", start_base, "simulated Pioneer LX base (ARNL)"),
        ModuleSpec("navigation", "cyborg_navigation", start_navigation, "places and moving"),
        ModuleSpec("idle", "cyborg_idle", start_idle, "the initial state: slowly gets bored"),
        ModuleSpec("music", "cyborg_music", start_music, "plays a short clip"),
        ModuleSpec(
            "conversation", "cyborg_conversation", start_conversation, "talks while a user talks"
        ),
        *(
            ModuleSpec(name, f"cyborg_{name}", _question_starter(name), line)
            for name, line in _QUESTION_LINES.items()
        ),
        ModuleSpec(
            "text_to_speech", "cyborg_text_to_speech", start_text_to_speech, "speaks utterances"
        ),
        ModuleSpec(
            "gatekeeper_speaker",
            "cyborg_gatekeeper_speaker",
            start_speaker_gatekeeper,
            "lets through speech of the modules the state allows",
        ),
        ModuleSpec(
            "speech_recognition",
            "cyborg_speech_recognition",
            start_speech_recognition,
            "hears people (microphone or recording) on /text_from_speech",
            default=False,
        ),
    )
}
