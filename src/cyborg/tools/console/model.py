"""What the console shows, kept from the bridge's snapshot and deltas (no UI code here)."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Any


@dataclass
class Changes:
    """What one message changed: the fields, everything (a snapshot), new log lines."""

    fields: bool = False
    reset: bool = False
    log: list[dict[str, Any]] = field(default_factory=list)
    utterances: list[dict[str, Any]] = field(default_factory=list)


@dataclass
class ConsoleModel:
    previous: str = ""
    event: str = ""
    current: str = ""
    emotion: str = ""
    pad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    emotions_enabled: bool | None = None
    emotion_names: list[str] = field(default_factory=list)
    valid_events: list[str] = field(default_factory=list)
    log: deque[dict[str, Any]] = field(default_factory=lambda: deque(maxlen=500))
    utterances: deque[dict[str, Any]] = field(default_factory=lambda: deque(maxlen=500))

    def apply(self, message: dict[str, Any]) -> Changes:
        """Take one websocket message (snapshot or delta) and say what changed."""
        if not isinstance(message, dict):
            return Changes()
        kind = message.get("type")
        if kind == "snapshot":
            data = _dict(message.get("data"))
            self.log.clear()
            self.utterances.clear()
            self.log.extend(_entries(data.get("log")))
            self.utterances.extend(_entries(data.get("utterances")))
            self.emotion_names = [str(n) for n in _list(data.get("emotion_names"))]
            self._state(data.get("state"))
            self._emotion(data.get("emotion"))
            enabled = data.get("emotions_enabled")
            self.emotions_enabled = enabled if isinstance(enabled, bool) else None
            return Changes(fields=True, reset=True)
        changes = Changes()
        if kind != "delta":
            return changes
        for item in _list(message.get("items")):
            if not isinstance(item, list) or len(item) != 2:
                continue  # a malformed item: skipped, the rest still applies
            name, data = item
            if name in ("log", "utterance") and not isinstance(data, dict):
                continue
            if name == "state":
                self._state(data)
                changes.fields = True
            elif name == "emotion":
                self._emotion(data)
                changes.fields = True
            elif name == "emotions_enabled":
                self.emotions_enabled = data if isinstance(data, bool) else None
                changes.fields = True
            elif name == "log":
                self.log.append(data)
                changes.log.append(data)
            elif name == "utterance":
                self.utterances.append(data)
                changes.utterances.append(data)
        return changes

    def _state(self, value: Any) -> None:
        data = _dict(value)
        self.previous = _text(data.get("previous"))
        self.event = _text(data.get("event"))
        self.current = _text(data.get("current"))
        self.valid_events = [str(e) for e in _list(data.get("valid"))]

    def _emotion(self, value: Any) -> None:
        data = _dict(value)
        self.emotion = _text(data.get("current"))
        pad = _list(data.get("pad"))
        if len(pad) == 3 and all(isinstance(v, int | float) or v is None for v in pad):
            self.pad = (float(pad[0] or 0.0), float(pad[1] or 0.0), float(pad[2] or 0.0))


def _dict(value: Any) -> dict[str, Any]:
    return value if isinstance(value, dict) else {}


def _list(value: Any) -> list[Any]:
    return value if isinstance(value, list) else []


def _entries(value: Any) -> list[dict[str, Any]]:
    return [entry for entry in _list(value) if isinstance(entry, dict)]


def _text(value: Any) -> str:
    return "" if value is None else str(value)


def parse_pad(text: str) -> dict[str, Any]:
    """'0.2 -0.1 0.3' (or comma separated) as a `pad` command; the bridge checks the values."""
    parts = text.replace(",", " ").split()
    if len(parts) != 3:
        raise ValueError("PAD needs three numbers: pleasure arousal dominance, e.g. 0.2 -0.1 0.3")
    return {"cmd": "pad", "pleasure": parts[0], "arousal": parts[1], "dominance": parts[2]}
