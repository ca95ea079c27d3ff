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
        kind = message.get("type")
        if kind == "snapshot":
            data = message.get("data") or {}
            self.log.clear()
            self.utterances.clear()
            self.log.extend(data.get("log") or [])
            self.utterances.extend(data.get("utterances") or [])
            self.emotion_names = list(data.get("emotion_names") or [])
            self._state(data.get("state") or {})
            self._emotion(data.get("emotion") or {})
            self.emotions_enabled = data.get("emotions_enabled")
            return Changes(fields=True, reset=True)
        changes = Changes()
        if kind != "delta":
            return changes
        for name, data in message.get("items") or []:
            if name == "state":
                self._state(data)
                changes.fields = True
            elif name == "emotion":
                self._emotion(data)
                changes.fields = True
            elif name == "emotions_enabled":
                self.emotions_enabled = data
                changes.fields = True
            elif name == "log":
                self.log.append(data)
                changes.log.append(data)
            elif name == "utterance":
                self.utterances.append(data)
                changes.utterances.append(data)
        return changes

    def _state(self, data: dict[str, Any]) -> None:
        self.previous = data.get("previous", "")
        self.event = data.get("event", "")
        self.current = data.get("current", "")
        self.valid_events = list(data.get("valid") or [])

    def _emotion(self, data: dict[str, Any]) -> None:
        self.emotion = data.get("current", "")
        pad = data.get("pad") or [0.0, 0.0, 0.0]
        self.pad = (float(pad[0] or 0.0), float(pad[1] or 0.0), float(pad[2] or 0.0))


def parse_pad(text: str) -> dict[str, Any]:
    """'0.2 -0.1 0.3' (or comma separated) as a `pad` command; the bridge checks the values."""
    parts = text.replace(",", " ").split()
    if len(parts) != 3:
        raise ValueError("PAD needs three numbers: pleasure arousal dominance, e.g. 0.2 -0.1 0.3")
    return {"cmd": "pad", "pleasure": parts[0], "arousal": parts[1], "dominance": parts[2]}
