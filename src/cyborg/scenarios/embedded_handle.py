"""`ScenarioHandle` over the embedded launcher: the whole system on one simulated-time loop."""

from __future__ import annotations

import datetime as dt
from collections.abc import Callable

from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.scenarios.handle import ScenarioHandle


class EmbeddedHandle(ScenarioHandle):
    def __init__(self, launcher: EmbeddedLauncher) -> None:
        self.launcher = launcher
        recorder = launcher.recorder
        self.transitions = recorder.transitions
        self.utterances = recorder.utterances
        self.emotions = recorder.emotions
        self.poses = recorder.poses

    def say(self, text: str) -> None:
        self.launcher.say(text)

    def send_event(self, name: str) -> None:
        self.launcher.send_event(name)

    def set_time(self, when: dt.datetime) -> None:
        self.launcher.set_time(when)

    def set_emotion(self, name: str) -> None:
        self.launcher.set_emotion(name)

    def run_for(self, seconds: float) -> None:
        self.launcher.run_for(seconds)

    def run_until(self, predicate: Callable[[], bool], timeout: float) -> bool:
        return self.launcher.run_until(predicate, timeout)

    @property
    def state(self) -> str:
        return self.launcher.recorder.state

    @property
    def emotion(self) -> str:
        return self.launcher.recorder.emotion

    def now(self) -> float:
        return self.launcher.now()
