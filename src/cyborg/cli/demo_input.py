"""What a demo user types: a line of speech, or a command starting with '/'.

`apply_line` turns one line into an action on the launcher and returns a
message to show (or None); it never raises for bad input: a mistake gives a
one-line message. `/wait` and `/until` are for scripts (and work typed too).
"""

from __future__ import annotations

import datetime as dt
import math
import re
from dataclasses import dataclass
from typing import Any

from cyborg.behaviour.model import OUTCOME_EVENTS
from cyborg.launch.embedded import EmbeddedLauncher

EVENT_NAME = re.compile(r"^[a-z][a-z0-9_]{0,127}$")
MAX_SPEED = 1000.0

HELP = """\
Type a sentence to say it to the robot (speech input), or a command:
  /event NAME        send an event to the controller (e.g. /event music_play)
  /stop              stop the robot now (as if a user said "stop")
  /emotion NAME      set the emotion (neutral angry bored curious dignified elated
                     inhibited puzzled loved unconcerned)
  /pad P A D         set pleasure, arousal, dominance (each -1..1)
  /emotions on|off   switch the emotion system on or off
  /time HH:MM        set the time of day (schedules use it)
  /speed N           simulated seconds per real second (e.g. 1, 10)
  /wait SECONDS      let the robot run (scripts)
  /until STATE [S]   run until the robot is in STATE (at most S seconds, default 600)
  /help              this help
  /quit              stop the demo
Try: hello / what do you think of el6? / where is the cafeteria? / yes / go to entrance 2"""


@dataclass
class Action:
    """What the session must do after a line: wait, quit, or nothing."""

    message: str | None = None
    wait: float = 0.0
    until_state: str | None = None
    quit: bool = False


def _number(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise ValueError(text)
    return value


def apply_line(line: str, launcher: EmbeddedLauncher, emotions: tuple[str, ...]) -> Action:
    text = line.strip()
    if not text or text.startswith("#"):
        return Action()
    if not text.startswith("/"):
        launcher.say(text)
        return Action()
    name, _, rest = text[1:].partition(" ")
    args = rest.split()
    name = name.lower()
    try:
        return _command(name, args, launcher, emotions)
    except (ValueError, IndexError):
        usage = USAGE.get(name)
        return Action(f"usage: {usage}" if usage else f"bad arguments for /{name} (type /help)")


USAGE = {
    "pad": "/pad P A D, each a number from -1 to 1",
    "time": "/time HH:MM",
    "speed": "/speed N (simulated seconds per real second)",
    "wait": "/wait SECONDS (0 to 86400)",
    "until": "/until STATE [SECONDS] (SECONDS above 0, at most 86400)",
}
"""Commands whose arguments are numbers or times: the usage line answers a bad one."""


def _behaviour(launcher: EmbeddedLauncher) -> Any:
    """The running controller's behaviour, or None (a system without a controller)."""
    modules = getattr(launcher, "modules", None)
    if not isinstance(modules, dict):
        return None
    return getattr(modules.get("controller"), "behaviour", None)


def _command(
    name: str, args: list[str], launcher: EmbeddedLauncher, emotions: tuple[str, ...]
) -> Action:
    if name in ("quit", "exit", "q"):
        return Action(quit=True)
    if name in ("help", "h", "?"):
        return Action(HELP)
    if name == "event":
        if len(args) != 1 or not EVENT_NAME.match(args[0]):
            return Action("usage: /event NAME (lower case letters, digits and _)")
        if args[0] in OUTCOME_EVENTS:
            return Action(f"{args[0]} is raised by the controller when a module ends: not sent")
        launcher.send_event(args[0])  # a drop comes back from the controller, with its reason
        return Action(f"sent event {args[0]}")
    if name == "stop":
        if args:
            return Action("usage: /stop (no arguments)")
        launcher.send_event("stop")
        return Action("sent event stop")
    if name == "emotion":
        if len(args) != 1 or args[0].lower() not in emotions:
            return Action(f"usage: /emotion NAME, one of: {' '.join(emotions)}")
        launcher.set_emotion(args[0].lower())
        return Action(f"emotion set to {args[0].lower()}")
    if name == "pad":
        values = [_number(a) for a in args]
        if len(values) != 3 or any(abs(v) > 1 for v in values):
            return Action("usage: /pad P A D, each a number from -1 to 1")
        launcher.set_pad(*values)
        return Action(f"PAD set to ({values[0]:+.2f}, {values[1]:+.2f}, {values[2]:+.2f})")
    if name == "emotions":
        if len(args) != 1 or args[0].lower() not in ("on", "off"):
            return Action("usage: /emotions on|off")
        launcher.set_emotions_enabled(args[0].lower() == "on")
        return Action(f"emotion system {args[0].lower()}")
    if name == "time":
        if len(args) != 1:
            return Action("usage: /time HH:MM")
        when = dt.datetime.strptime(args[0], "%H:%M")
        today = launcher.system.clock.datetime()
        launcher.set_time(today.replace(hour=when.hour, minute=when.minute, second=0))
        return Action(f"time set to {when:%H:%M}")
    if name == "speed":
        if len(args) != 1:
            return Action("usage: /speed N (simulated seconds per real second)")
        speed = _number(args[0])
        if not 0 < speed <= MAX_SPEED:
            return Action(f"speed must be above 0 and at most {MAX_SPEED:g}")
        launcher.set_speed(speed)
        return Action(f"speed {speed:g}x")
    if name == "wait":
        seconds = _number(args[0])
        if len(args) != 1 or not 0 <= seconds <= 86400:
            return Action(f"usage: {USAGE['wait']}")
        return Action(wait=seconds)
    if name == "until":
        timeout = _number(args[1]) if len(args) > 1 else 600.0
        if not args or len(args) > 2 or not 0 < timeout <= 86400:
            return Action(f"usage: {USAGE['until']}")
        behaviour = _behaviour(launcher)
        if behaviour is not None and args[0] not in behaviour.states:
            known = " ".join(s.name for s in behaviour.leaves())
            return Action(f"no state {args[0]} in the behaviour (states: {known})")
        return Action(until_state=args[0], wait=timeout)
    return Action(f"unknown command /{name} (type /help)")
