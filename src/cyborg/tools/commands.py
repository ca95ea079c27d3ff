"""Operator commands as JSON: validation shared by the bridge, the dashboard and the console.

A command is a JSON object with a `cmd` field; `parse_command` checks it and
returns a typed command or raises `CommandError` with a sentence an operator
can act on, so bad input from a page or a terminal never reaches a topic.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from cyborg.errors import CyborgError

EVENT_NAME = re.compile(r"^[a-z][a-z0-9_]{0,127}$")
MAX_SPEECH_CHARS = 1000


class CommandError(CyborgError):
    """A command an operator sent is malformed or names something unknown."""


@dataclass(frozen=True, slots=True)
class SendEvent:
    name: str


@dataclass(frozen=True, slots=True)
class SendSpeech:
    text: str


@dataclass(frozen=True, slots=True)
class SetEmotion:
    name: str


@dataclass(frozen=True, slots=True)
class SetPad:
    pleasure: float
    arousal: float
    dominance: float


@dataclass(frozen=True, slots=True)
class SwitchEmotions:
    on: bool


@dataclass(frozen=True, slots=True)
class SteerClock:
    """pause, resume, step (`value` simulated seconds) or speed (`value`x, None: flat out)."""

    action: str
    value: float | None = None


@dataclass(frozen=True, slots=True)
class ChangeBehaviour:
    """`check` (what adding `text`, a fragment, to the running behaviour would change),
    `apply` it, or `undo` the last change; `go_to`: where to go when the active state
    would be gone."""

    action: str
    text: str = ""
    name: str = "fragment.yaml"
    go_to: str | None = None
    state: str = ""
    event: str = ""
    """`remove`: the transition `event` of `state` (a fragment can only add)."""


@dataclass(frozen=True, slots=True)
class GoToPlace:
    """The map's click on a place: the navigation module takes the robot there through
    the controller (its `navigation_command`), as a spoken command would."""

    place: str


@dataclass(frozen=True, slots=True)
class BaseGoal:
    """The map's click on a point, confirmed, in the direct mode: a goal straight to the
    base (metres, map frame), past the controller."""

    x: float
    y: float


@dataclass(frozen=True, slots=True)
class StopBase:
    """The base stops now (whoever's goal it was driving to)."""


Command = (
    SendEvent
    | SendSpeech
    | SetEmotion
    | SetPad
    | SwitchEmotions
    | SteerClock
    | GoToPlace
    | BaseGoal
    | StopBase
    | ChangeBehaviour
)
MAX_FRAGMENT_CHARS = 60_000
FRAGMENT_NAME = re.compile(r"^[A-Za-z0-9_.-]{1,64}$")
MAX_PLACE_CHARS = 100
MAX_COORDINATE_M = 10_000.0
MAX_STEP_S = 3600.0
MAX_SPEED = 1000.0


def _positive(data: dict[str, Any], key: str, limit: float) -> float:
    value = data.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise CommandError(f"'{key}' must be a number above 0 and at most {limit:g}")
    number = float(value)
    if not math.isfinite(number) or not 0 < number <= limit:
        raise CommandError(f"'{key}' must be a number above 0 and at most {limit:g}, got {value}")
    return number


def _clock(data: dict[str, Any]) -> SteerClock:
    action = data.get("action")
    if action in ("pause", "resume"):
        return SteerClock(str(action))
    if action == "step":
        return SteerClock("step", _positive(data, "seconds", MAX_STEP_S))
    if action == "speed":
        if data.get("speed") is None:
            return SteerClock("speed", None)
        return SteerClock("speed", _positive(data, "speed", MAX_SPEED))
    raise CommandError(f"unknown clock action {action!r:.30}; use pause, resume, step or speed")


def _coordinate(data: dict[str, Any], key: str) -> float:
    value = data.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise CommandError(f"'{key}' must be a number of metres")
    number = float(value)
    if not math.isfinite(number) or abs(number) > MAX_COORDINATE_M:
        raise CommandError(
            f"'{key}' must be a finite number of metres (at most {MAX_COORDINATE_M:g}), "
            f"got {value!r:.30}"
        )
    return number


def _unit(data: dict[str, Any], key: str) -> float:
    value = data.get(key)
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise CommandError(f"'{key}' must be a number in [-1, 1]")
    try:
        number = float(value)
    except ValueError:
        raise CommandError(f"'{key}' must be a number in [-1, 1], got {value!r:.30}") from None
    if not math.isfinite(number) or not -1.0 <= number <= 1.0:
        raise CommandError(f"'{key}' must be a number in [-1, 1], got {value!r:.30}")
    return number


def _text(data: dict[str, Any], key: str) -> str:
    value = data.get(key)
    if not isinstance(value, str) or not value.strip():
        raise CommandError(f"'{key}' must be a non-empty text")
    return value.strip()


def _behaviour(data: dict[str, Any]) -> ChangeBehaviour:
    action = data.get("action")
    if action == "undo":
        return ChangeBehaviour("undo")
    if action == "remove":
        state, event = _text(data, "state"), _text(data, "event")
        if not EVENT_NAME.match(state) or not EVENT_NAME.match(event):
            raise CommandError("'state' and 'event' must be names (lower case letters, digits, _)")
        return ChangeBehaviour("remove", state=state, event=event)
    if action not in ("check", "apply"):
        raise CommandError(
            f"unknown behaviour action {action!r:.30}; use check, apply, remove or undo"
        )
    text = data.get("text")
    if not isinstance(text, str) or not text.strip():
        raise CommandError("'text' must be the fragment's YAML")
    if len(text) > MAX_FRAGMENT_CHARS:
        raise CommandError(f"a fragment is limited to {MAX_FRAGMENT_CHARS} characters")
    name = data.get("name") or "fragment.yaml"
    if not isinstance(name, str) or not FRAGMENT_NAME.match(name):
        raise CommandError("'name' must be a file name (letters, digits, . _ -; at most 64)")
    go_to = data.get("go_to") or None
    if go_to is not None and (not isinstance(go_to, str) or not EVENT_NAME.match(go_to)):
        raise CommandError("'go_to' must be a state name")
    return ChangeBehaviour(str(action), text, name, go_to)


def parse_command(data: Any, emotions: tuple[str, ...] = ()) -> Command:
    """Check one command; `emotions` (if given) are the names `emotion` accepts."""
    if not isinstance(data, dict):
        raise CommandError("a command is a JSON object with a 'cmd' field")
    kind = data.get("cmd")
    if kind == "event":
        name = _text(data, "name")
        if not EVENT_NAME.match(name):
            raise CommandError(
                f"'{name[:40]}' is not an event name (lower case letters, digits and _)"
            )
        if name in ("succeeded", "aborted"):
            raise CommandError(f"'{name}' is an outcome: only the controller raises it")
        return SendEvent(name)
    if kind == "stop":  # the stop button / key: the event every state has
        return SendEvent("stop")
    if kind == "speech":
        text = _text(data, "text")
        if len(text) > MAX_SPEECH_CHARS:
            raise CommandError(f"speech text is limited to {MAX_SPEECH_CHARS} characters")
        return SendSpeech(text)
    if kind == "emotion":
        name = _text(data, "name").lower()
        if emotions and name not in emotions:
            raise CommandError(f"unknown emotion '{name[:40]}'; known: {', '.join(emotions)}")
        return SetEmotion(name)
    if kind == "pad":
        return SetPad(_unit(data, "pleasure"), _unit(data, "arousal"), _unit(data, "dominance"))
    if kind == "clock":
        return _clock(data)
    if kind == "behaviour":
        return _behaviour(data)
    if kind == "go":
        place = _text(data, "place")
        if len(place) > MAX_PLACE_CHARS:
            raise CommandError(f"a place name is limited to {MAX_PLACE_CHARS} characters")
        return GoToPlace(place)
    if kind == "base_goal":
        return BaseGoal(_coordinate(data, "x"), _coordinate(data, "y"))
    if kind == "base_stop":
        return StopBase()
    if kind == "emotions":
        on = data.get("on")
        if not isinstance(on, bool):
            raise CommandError("'on' must be true or false")
        return SwitchEmotions(on)
    raise CommandError(
        f"unknown command {kind!r:.40}; use event, stop, speech, emotion, pad, emotions, "
        "clock, go, base_goal or base_stop"
    )
