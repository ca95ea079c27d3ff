"""The whole system in one process: every module of the catalog on one `EmbeddedSystem`.

`EmbeddedLauncher(config)` starts the modules (simulated time by default, paced
at `speed` simulated seconds per wall second, or flat out with None), a
`Recorder` of everything that happens, and a `cyborg_user` node through which
a person (the demo prompt, a scenario script) talks to the robot.
"""

from __future__ import annotations

import datetime as dt
from collections.abc import Callable, Iterable
from typing import Any

from cyborg import names
from cyborg.errors import CyborgError
from cyborg.launch.catalog import MODULES, ModuleSpec
from cyborg.launch.config import SystemConfig
from cyborg.launch.recorder import Recorder
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.msgs.cyborg_controller import EmotionalFeedback
from cyborg.msgs.std_msgs import String

START_ORDER: tuple[str, ...] = (
    "emotion",
    "text_to_speech",
    "gatekeeper_speaker",
    "base",
    "navigation",
    "speech_recognition",
    "idle",
    "music",
    "conversation",
    "joke",
    "weather",
    "selfie",
    "simon_says",
    "follower",
    "motivator",
    "controller",
)
"""Outputs first, the controller last, so its first goal finds its server."""


def ordered_modules(names: Iterable[str] | None = None) -> list[ModuleSpec]:
    wanted = [n for n, s in MODULES.items() if s.default] if names is None else list(names)
    unknown = [n for n in wanted if n not in MODULES]
    if unknown:
        raise CyborgError(f"unknown module(s) {', '.join(unknown)} (known: {', '.join(MODULES)})")
    rank = {name: i for i, name in enumerate(START_ORDER)}
    return sorted((MODULES[n] for n in wanted), key=lambda s: rank.get(s.name, len(rank)))


def with_plugins(specs: list[ModuleSpec], plugins: Iterable[ModuleSpec]) -> list[ModuleSpec]:
    """A user's modules start after the outputs and before the motivator and controller,
    so that the controller's first goal to them finds their server."""
    last = [s for s in specs if s.name in ("motivator", "controller")]
    return [s for s in specs if s not in last] + list(plugins) + last


class EmbeddedLauncher:
    def __init__(
        self,
        config: SystemConfig | None = None,
        *,
        speed: float | None = None,
        simulated: bool = True,
        start: dt.datetime | None = None,
        modules: Iterable[str] | None = None,
        plugins: Iterable[ModuleSpec] = (),
        reset_saturations: bool = True,
    ) -> None:
        self.config = config or SystemConfig()
        self.system = EmbeddedSystem(
            simulated=simulated, speed=speed, seed=self.config.seed, start=start
        )
        self.recorder = Recorder(self.system.node("cyborg_recorder"))
        self.recorder.start_clock()
        self.modules: dict[str, Any] = {}
        self._prepare_motivator(reset_saturations)
        for spec in with_plugins(ordered_modules(modules), plugins):
            try:
                self.modules[spec.name] = spec.start_on(
                    self.system.node(spec.node_name), self.config
                )
            except CyborgError:
                self.shutdown()
                raise
        user = self.system.node("cyborg_user")
        self._text = user.publisher(names.TEXT_FROM_SPEECH, String)
        self._event = user.publisher(names.REGISTER_EVENT, String)
        self._set_emotion = user.publisher(names.SET_EMOTIONAL_STATE, String)
        self._set_values = user.publisher(names.SET_EMOTIONAL_VALUES, EmotionalFeedback)
        self._switch = user.publisher(names.EMOTIONAL_CONTROLLER, String)
        self.user = user

    def _prepare_motivator(self, reset: bool) -> None:
        """Forget the saturations of an earlier run, so a seed gives the same run again."""
        if not reset or "db" in self.config.options.get("motivator", {}):
            return
        from cyborg.motivator.store import MotivatorStore

        with MotivatorStore(self.config.home / "motivator.db") as store:
            store.reset(saturations_only=True)

    # -- a person's inputs -----------------------------------------------------
    def say(self, text: str) -> None:
        self._text.publish(String(text))

    def send_event(self, name: str) -> None:
        self._event.publish(String(name))

    def set_emotion(self, name: str) -> None:
        self._set_emotion.publish(String(name))

    def set_pad(self, pleasure: float, arousal: float, dominance: float) -> None:
        self._set_values.publish(EmotionalFeedback(pleasure, arousal, dominance))

    def set_emotions_enabled(self, enabled: bool) -> None:
        self._switch.publish(String("on" if enabled else "off"))

    def set_time(self, when: dt.datetime) -> None:
        self.system.clock.set_datetime(when)

    def set_speed(self, speed: float | None) -> None:
        self.system.set_speed(speed)

    # -- running ---------------------------------------------------------------
    def run_for(self, seconds: float) -> None:
        self.system.run_for(seconds)

    def run_until(self, predicate: Callable[[], bool], timeout: float) -> bool:
        return self.system.run_until(predicate, timeout)

    def now(self) -> float:
        return self.system.clock.now()

    def shutdown(self) -> None:
        if not self.system.loop.is_closed():
            self.system.shutdown()

    def __enter__(self) -> EmbeddedLauncher:
        return self

    def __exit__(self, *exc: object) -> None:
        self.shutdown()
