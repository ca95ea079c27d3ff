"""The demo's live view: one readable line per thing that happened, and a status line.

Lines: state changes with their event and who sent it (an abort with its reason), events
the user sent that the controller dropped (with the reason), what the robot says,
what the user said, motivator choices, emotion label changes (debounced: a
label must hold `settle` simulated seconds, so a mood sitting on the border of
two emotions does not scroll the screen). Poses are not printed; the status
line shows where the robot is. In a terminal the status line stays at the
bottom and is redrawn in place, with what the user is typing after it.
"""

from __future__ import annotations

import contextlib
import math
import os
import shutil
import sys
import time
from collections.abc import Callable
from typing import Any, TextIO

from cyborg.terminal import safe

USER_NODE = "cyborg_user"
"""The node the demo's typed input comes from: its dropped events are shown with the reason."""
SHORT_SENDERS = {
    "cyborg_motivator": "motivator",
    "cyborg_controller": "",
    "cyborg_user": "you",
    "cyborg_navigation": "navigation",
    "cyborg_conversation": "conversation",
}


def clock_of(record: dict[str, Any]) -> str:
    stamp = str(record.get("time", ""))
    return stamp[11:19] if len(stamp) >= 19 else stamp


def format_record(record: dict[str, Any]) -> str | None:
    """The line for a record, or None for records the view does not print."""
    kind = record.get("kind")
    at = clock_of(record)
    if kind == "state":
        event = record.get("event") or "start"
        sender = SHORT_SENDERS.get(str(record.get("sender", "")), str(record.get("sender", "")))
        by = f"  (by {sender})" if sender and event != "start" else ""
        source = record.get("from_state") or "(start)"
        why = f"  ({record['note']})" if event == "aborted" and record.get("note") else ""
        return f"{at}  {source} --{event}--> {record.get('to_state')}{by}{why}"
    if kind == "dropped" and record.get("sender") == USER_NODE:
        return f"{at}  dropped: {record.get('reason')}"
    if kind == "say":
        return f'{at}  robot says: "{record.get("text")}"'
    if kind == "heard":
        return f'{at}  you said: "{record.get("text")}"'
    if kind == "cut":
        return f'{at}  (speech cut off: "{record.get("text")}")'
    if kind == "decision" and record.get("chosen"):
        return f"{at}  motivator chose {record['chosen']} in {record.get('state')}"
    return None


def format_emotion(record: dict[str, Any], clock: str = "") -> str:
    """The emotion line, printed once the label has settled (at `clock`, if given)."""
    p, a, d = (float(v) for v in record.get("pad", (0.0, 0.0, 0.0)))
    at = clock or clock_of(record)
    return f"{at}  emotion: {record.get('emotion')}  (P {p:+.2f} A {a:+.2f} D {d:+.2f})"


class LiveView:
    def __init__(
        self,
        out: TextIO = sys.stdout,
        *,
        status: Callable[[], str] | None = None,
        interactive_tty: bool = False,
        settle: float = 2.0,
    ) -> None:
        self.out = out
        self.status = status
        self.tty = interactive_tty
        self.settle = settle
        self.typed = ""
        self.lines = 0
        self._shown_emotion = "neutral"
        self._pending_emotion: dict[str, Any] | None = None
        self._status_drawn = False
        self._last_draw = 0.0
        self.gone = False
        """The reader of the output went away (a closed pipe)."""

    # -- records ---------------------------------------------------------------
    def on_record(self, record: dict[str, Any]) -> None:
        if record.get("kind") == "emotion":
            self._pending_emotion = record if record.get("emotion") != self._shown_emotion else None
            return
        line = format_record(record)
        if line is not None:
            self.print(line)

    def tick(self, now_t: float, clock: str = "") -> None:
        """Called periodically with the record clock (`t`) and the time of day
        (HH:MM:SS): settle emotions, redraw the status line."""
        pending = self._pending_emotion
        if pending is not None and now_t - float(pending.get("t", 0.0)) >= self.settle:
            self._pending_emotion = None
            self._shown_emotion = str(pending.get("emotion"))
            self.print(format_emotion(pending, clock))
        if self.tty and time.monotonic() - self._last_draw >= 0.2:
            self.draw_status()

    # -- output ----------------------------------------------------------------
    def print(self, line: str) -> None:
        line = safe(line)  # speech from anyone (a web page too) must not steer the terminal
        if self.tty:
            self._write("\r\x1b[K" + line + "\n")
            self._status_drawn = False
            self.draw_status()
        else:
            self._write(line + "\n")
        self.lines += 1

    def _write(self, text: str) -> None:
        """Write and flush; a reader that went away (`cyborg demo | head`) ends the output,
        not the demo, and leaves no traceback."""
        if self.gone:
            return
        try:
            self.out.write(text)
            self.out.flush()
        except BrokenPipeError:
            self.gone = True
            with contextlib.suppress(OSError, ValueError, AttributeError):
                devnull = os.open(os.devnull, os.O_WRONLY)
                os.dup2(devnull, self.out.fileno())  # Python's final flush must not fail
                os.close(devnull)

    def draw_status(self) -> None:
        if not self.tty or self.status is None:
            return
        self._last_draw = time.monotonic()
        text = safe(self.status())
        try:
            width = shutil.get_terminal_size((100, 24)).columns
        except (OSError, ValueError):
            width = 100
        room = max(20, width - 1)
        typed = safe(self.typed)[-max(10, room // 2) :]  # the end of a long line
        status = text[: max(0, room - len(typed) - 3)]
        self._write("\r\x1b[K\x1b[7m" + status + "\x1b[0m > " + typed)
        self._status_drawn = True

    def close(self) -> None:
        if self.tty:
            self._write("\r\x1b[K")


def describe_position(pose: tuple[float, float, float] | None, places: list[Any]) -> str:
    """'(x, y) near cafeteria' from the pose and the known places."""
    if pose is None:
        return "position unknown"
    x, y, _ = pose
    where = f"({x:+.1f}, {y:+.1f}) m"
    best, distance = None, math.inf
    for place in places:
        d = math.hypot(place.x - x, place.y - y)
        if d < distance:
            best, distance = place, d
    if best is not None and distance <= 3.0:
        return f"{where} {'at' if distance < 0.5 else 'near'} {best.name}"
    return where
