"""What a module understands: its intents, declared next to its code.

An `Intent` names what a user may ask for, the event the robot sends when it
hears it (or None when a module answers by itself, like a greeting), example
phrases the parser learns from, the slots it fills (`place`) and a short
ability for "what can you do?". `cyborg.modules.understanding` gathers every
module's intents into one parser for the whole robot.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Intent:
    name: str
    """The intent's name; navigation's are their event names ('navigation_command')."""
    event: str | None
    """The event sent when it is heard; None when the module answers it by itself."""
    examples: tuple[str, ...]
    """Phrases as people say them (the parser's vocabulary for this intent)."""
    ability: str = ""
    """What the robot can do, for 'what can you do?' ('tell you a joke'); '' for none."""
    slots: tuple[str, ...] = ()
    """Slots it fills, e.g. ('place',)."""
    cues: tuple[str, ...] = ()
    """Words that are enough on their own to mean this intent ('joke', 'selfie')."""
