"""The interface a scenario script drives: one running system, observed.

`ScenarioHandle` is implemented in-process by
`cyborg.scenarios.embedded_handle.EmbeddedHandle` (every module on one
simulated-time loop) and can be implemented over ROS. A script only uses these
methods and the observed records, so the same script runs on both.

Times in records are seconds on the system's clock (`stamp`) plus the clock's
local time of day (`time`, ISO 8601), so traces read like the thesis's.
"""

from __future__ import annotations

import datetime as dt
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class TransitionRecord:
    stamp: float
    time: str
    event: str
    from_state: str
    to_state: str
    sender: str
    """The node that sent the event ('cyborg_controller' for succeeded/aborted)."""


@dataclass(frozen=True, slots=True)
class UtteranceRecord:
    stamp: float
    time: str
    text: str
    state: str
    """The state when the utterance started."""


@dataclass(frozen=True, slots=True)
class EmotionRecord:
    stamp: float
    time: str
    emotion: str
    previous: str
    pad: tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class PoseRecord:
    stamp: float
    time: str
    x: float
    y: float
    yaw: float
    """Metres and radians in the map frame."""


class ScenarioHandle(ABC):
    """A running system a scenario talks to and watches."""

    transitions: list[TransitionRecord]
    """Every state change, in order, from the start."""
    utterances: list[UtteranceRecord]
    """Every utterance the text-to-speech node started."""
    emotions: list[EmotionRecord]
    """Every change of the emotion label."""
    poses: list[PoseRecord]
    """Base poses, sampled when the robot moved (at most one per second)."""

    @abstractmethod
    def say(self, text: str) -> None:
        """Speech input: publish `text` on `/text_from_speech` as a user would."""

    @abstractmethod
    def send_event(self, name: str) -> None:
        """Publish an event on `/cyborg_controller/register_event`."""

    @abstractmethod
    def set_time(self, when: dt.datetime) -> None:
        """Set the clock's time of day (timers are not disturbed)."""

    @abstractmethod
    def set_emotion(self, name: str) -> None:
        """Set the emotion by name (`/cyborg_controller/set_emotional_state`)."""

    @abstractmethod
    def run_for(self, seconds: float) -> None:
        """Let the system run for `seconds` of its clock."""

    @abstractmethod
    def run_until(self, predicate: Callable[[], bool], timeout: float) -> bool:
        """Run until `predicate()` holds (True) or `timeout` clock seconds passed (False)."""

    @property
    @abstractmethod
    def state(self) -> str:
        """The current state ('' before the first state change)."""

    @property
    @abstractmethod
    def emotion(self) -> str:
        """The current emotion label."""

    @abstractmethod
    def now(self) -> float:
        """The system clock in seconds."""

    def mark(self, name: str) -> float:
        """Remember the clock now under `name` (a script marks when it acted; checks read
        it back with `marked`)."""
        marks: dict[str, float] = self.__dict__.setdefault("_marks", {})
        marks[name] = self.now()
        return marks[name]

    def marked(self, name: str) -> float | None:
        """When `mark(name)` was last called, or None."""
        marks: dict[str, float] = self.__dict__.get("_marks", {})
        return marks.get(name)

    def wait_state(self, state: str, timeout: float) -> bool:
        """Run until the current state is `state`."""
        return self.run_until(lambda: self.state == state, timeout)

    def wait_transition(
        self,
        event: str,
        to_state: str | None,
        timeout: float,
        since: int | None = None,
        from_state: str | None = None,
    ) -> bool:
        """Run until a transition on `event` (out of `from_state` and into `to_state`, when
        given) after now, or after the `since`-th transition of the run (0: from its start)."""
        seen = len(self.transitions) if since is None else since

        def happened() -> bool:
            return any(
                t.event == event
                and (to_state is None or t.to_state == to_state)
                and (from_state is None or t.from_state == from_state)
                for t in self.transitions[seen:]
            )

        return self.run_until(happened, timeout)

    def wait_said(self, fragment: str, timeout: float, since: int = 0) -> bool:
        """Run until an utterance (from index `since`) contains `fragment` (any case)."""
        wanted = fragment.lower()
        return self.run_until(
            lambda: any(wanted in u.text.lower() for u in self.utterances[since:]), timeout
        )

    def path(self) -> Sequence[tuple[str, str, str]]:
        """(from, event, to) of every transition."""
        return [(t.from_state, t.event, t.to_state) for t in self.transitions]
