"""Live behaviour changes on the wire: the request a tool sends and the answer it gets.

Both are JSON on String topics (`topics.CHANGE_BEHAVIOUR`, `topics.BEHAVIOUR_CHANGED`), so
the same few lines work on every middleware without a new interface type. A request
carries the whole new behaviour as one self-contained YAML text (the tool resolves
includes and fragments where the files are, and reports their problems with file:line
before anything is sent); the controller validates it again, since anything on the graph
may publish.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

from cyborg.errors import CyborgError

APPLY = "apply"
UNDO = "undo"
MAX_REQUEST_CHARS = 2_000_000
"""Longer requests are refused unread (a 1,000-state behaviour is about 0.3 MB)."""


class BadRequest(CyborgError):
    """A change request that is not JSON of the expected shape."""


@dataclass(frozen=True, slots=True)
class ChangeRequest:
    """Apply `text` (named `name` in problems), or undo the last change. `go_to`: when the
    active state is not in the new behaviour, enter this state instead of refusing."""

    id: str
    op: str
    text: str = ""
    name: str = "<behaviour>"
    go_to: str | None = None

    def to_json(self) -> str:
        """The request as sent on `CHANGE_BEHAVIOUR`; `parse_request` reads it back."""
        return json.dumps(
            {"id": self.id, "op": self.op, "text": self.text, "name": self.name,
             "go_to": self.go_to}
        )  # fmt: skip


@dataclass(frozen=True, slots=True)
class ChangeResult:
    """What became of a request: `applied`, else `reason` (and `problems`, file:line each)."""

    id: str
    op: str
    applied: bool
    reason: str = ""
    problems: list[str] = field(default_factory=list)
    changes: dict[str, Any] = field(default_factory=dict)
    lines: list[str] = field(default_factory=list)
    active: list[str] = field(default_factory=list)
    revision: int = 0
    stamp: float = 0.0
    sender: str = ""

    def to_json(self) -> str:
        """The answer as sent on `BEHAVIOUR_CHANGED`; `from_json` reads it back."""
        return json.dumps(
            {"id": self.id, "op": self.op, "applied": self.applied, "reason": self.reason,
             "problems": self.problems, "changes": self.changes, "lines": self.lines,
             "active": self.active, "revision": self.revision, "stamp": self.stamp,
             "sender": self.sender}
        )  # fmt: skip

    @classmethod
    def from_json(cls, text: str) -> ChangeResult:
        """Read `to_json`'s text; unknown keys are ignored. ValueError on bad JSON, TypeError
        when it is not an object or lacks `id`, `op` or `applied`."""
        data = json.loads(text)
        return cls(**{k: data[k] for k in cls.__dataclass_fields__ if k in data})


def parse_request(text: str) -> ChangeRequest:
    """The request in `text`; raises BadRequest saying what is wrong with it."""
    if len(text) > MAX_REQUEST_CHARS:
        raise BadRequest(f"request of {len(text)} characters (at most {MAX_REQUEST_CHARS})")
    try:
        data = json.loads(text)
    except ValueError as exc:
        raise BadRequest(f"not JSON: {exc}") from None
    if not isinstance(data, dict):
        raise BadRequest("not a JSON object")
    ident, op = data.get("id", ""), data.get("op")
    if not isinstance(ident, str) or len(ident) > 200:
        raise BadRequest("'id' must be a short string")
    if op not in (APPLY, UNDO):
        raise BadRequest(f"'op' must be {APPLY!r} or {UNDO!r}, got {op!r}")
    body, name, go_to = data.get("text", ""), data.get("name", "<behaviour>"), data.get("go_to")
    if not isinstance(body, str) or not isinstance(name, str) or len(name) > 500:
        raise BadRequest("'text' and 'name' must be strings")
    if go_to is not None and not isinstance(go_to, str):
        raise BadRequest("'go_to' must be a state name or null")
    if op == APPLY and not body.strip():
        raise BadRequest("'apply' needs the behaviour's text")
    return ChangeRequest(ident, op, body, name, go_to or None)


def running_behaviour(text: str) -> Any:
    """The Behaviour in a message of `topics.BEHAVIOUR`, or None for revision 0 (the one a
    follower was started with); raises ValueError (or BehaviourError) when unreadable."""
    from cyborg.behaviour.loader import load_behaviour_text

    data = json.loads(text)
    if not isinstance(data, dict):
        raise ValueError("not a JSON object")
    if not data.get("revision"):
        return None
    return load_behaviour_text(str(data["text"]), "<the controller's behaviour>")


def change_log_line(
    op: str, applied: bool, revision: Any, reason: str, lines: list[str]
) -> tuple[str, str]:
    """(text, level) of one answer in an event log: the dashboard's and replay's."""
    if applied:
        what = "; ".join(str(line) for line in lines[:20]) or "no change to states or transitions"
        return f"behaviour {op or 'apply'} (revision {revision}): {what}"[:2000], "info"
    return f"behaviour change refused: {reason[:300]}", "warning"
