"""Profiles: the names a system's modules answer to (`cyborg ros up --profile NAME`).

- `default`: cyborg's names (`cyborg/data/behaviours/default.yaml`).
- `thesis`: the robot's original controller's names (thomas1814/cyborg_controller), so
  that the original controller can drive cyborg's modules and cyborg's controller can
  drive modules written for the original: the behaviour `thesis.yaml` (the original graph,
  its spellings `succeded` and `navigation_schedualer`, the speaker resource `trollface`),
  the question modules serving `/cyborg_conversation/<name>`, navigation serving
  `cyborg_navigation/planing` and sending `navigation_schedualer`, and the conversation
  module sending `conversation_interest` when speech starts a conversation.

A profile only sets defaults: `--behaviour` and a module's own options still win.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cyborg.errors import CyborgError


@dataclass(frozen=True, slots=True)
class Profile:
    name: str
    description: str
    behaviour: str = "default.yaml"
    """A file of cyborg/data/behaviours."""
    options: dict[str, dict[str, Any]] = field(default_factory=dict)
    """Per-module keyword options, by module name (as SystemConfig.options)."""

    def behaviour_path(self) -> Path:
        from cyborg.behaviour.loader import default_behaviour_path

        return default_behaviour_path().with_name(self.behaviour)


QUESTIONS = ("joke", "weather", "selfie", "simon_says", "follower")

PROFILES: dict[str, Profile] = {
    p.name: p
    for p in (
        Profile("default", "cyborg's own names"),
        Profile(
            "thesis",
            "the robot's original controller's names (action servers, spellings, trollface)",
            behaviour="thesis.yaml",
            options={
                **{q: {"action": f"/cyborg_conversation/{q}"} for q in QUESTIONS},
                "navigation": {
                    "planning_action": "planing",
                    "scheduler_event": "navigation_schedualer",
                },
                "conversation": {"detected_event": "conversation_interest"},
            },
        ),
    )
}


def get_profile(name: str) -> Profile:
    profile = PROFILES.get(name)
    if profile is None:
        raise CyborgError(f"unknown profile {name!r} (known: {', '.join(PROFILES)})")
    return profile
