"""What the navigation node and its three action servers share."""

from __future__ import annotations

import asyncio
from dataclasses import dataclass, field
from typing import Protocol

from cyborg.navigation.models import Location
from cyborg.navigation.understanding import Understanding


class Outputs(Protocol):
    """How the servers act on the world: events, speech and emotional feedback."""

    def emit(self, event: str) -> None: ...

    def say(self, text: str) -> None: ...

    def feedback(self, pleasure: float, arousal: float, dominance: float) -> None: ...


@dataclass
class NavigationContext:
    """The navigation node's memory of the robot and the conversation, shared by the
    three servers so that each state continues where the previous one left off."""

    emotion: str = "neutral"
    pad: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """the emotion system's last PAD point (pleasure, arousal, dominance)"""
    state: str = "idle"
    position: tuple[float, float] | None = None
    """the robot's last known position (metres, map frame)"""
    heading: float | None = None
    """the robot's last known heading (radians, map frame): 'to my left' is told from it"""
    commanded: Location | None = None
    """the place of the last command (speech, or a 'yes' to 'show you the way?')"""
    scheduled: Location | None = None
    """the place of the last scheduler emission"""
    topic: Location | None = None
    """the place of the last information / feedback question"""
    asked_unknown: bool = False
    """the question was about a place the robot does not know: `topic` is the help desk,
    and talking says so before the way there"""
    spoken_of: tuple[float, Location] | None = None
    """when (node time) and of which place the robot last spoke to a visitor (the way, an
    opinion, its favourite, the nearest place): 'where is it?' asks about it"""
    asked_hours: bool = False
    """the question was when `topic` is open: talking says it keeps no opening hours
    before the way there"""
    show_way: bool = False
    """the command asks to show a user the way (arrival names the place)"""
    target: Location | None = None
    """where planning decided to go (None with `wander`)"""
    wander: bool = False
    guiding: bool = False
    """the current trip shows a user the way"""
    retargeting: bool = False
    """a new destination was asked for on the way: the trip's base goal is left running
    until the next trip's goal replaces it (no stop in between)"""
    visitor_at: float | None = None
    """node time the robot last dealt with a visitor (a line heard, a guided arrival);
    None once it said goodbye: a trip of its own soon after starts with a goodbye"""
    kept_request: str | None = None
    """an event a visitor asked for on a trip ('tell me a joke'), sent as the trip ends"""
    awaiting_answer: bool = False
    answers: asyncio.Queue[Understanding] = field(default_factory=asyncio.Queue)

    @property
    def wandering(self) -> bool:
        """The robot is passing time on a wander of its own (not on a trip): it listens and
        keeps its schedule there as in idle."""
        return self.state == "navigation_moving" and self.wander
