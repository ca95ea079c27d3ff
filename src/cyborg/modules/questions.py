"""The five question modules of the test system: each says its line and succeeds.

joke, weather, selfie, simon_says, follower (thesis 10.1): placeholders for
real features. One class; the catalog starts one node per question.
"""

from __future__ import annotations

from typing import Any

from cyborg.modules.intents import Intent
from cyborg.modules.speech import Speaker
from cyborg.msgs.cyborg_controller import StateMachineAction, StateMachineResult
from cyborg.node.actions import ServerGoal
from cyborg.node.api import Node

QUESTIONS: dict[str, str] = {
    "joke": "Do you know any funny jokes?",
    "weather": "What do you think of the weather?",
    "selfie": "Do you want to take a selfie?",
    "simon_says": "Do you want to play Simon says?",
    "follower": "Can I follow you?",
}
"""Module name -> its line (node `cyborg_<name>`, action `/cyborg_<name>/<name>`)."""

INTENTS = (
    Intent(
        "joke_tell",
        "joke_tell",
        (
            "tell me a joke",
            "do you know any jokes",
            "make me laugh",
            "say something funny",
            "I want to hear a joke",
            "another joke",
        ),
        "tell you a joke",
        cues=("joke", "jokes", "funny", "laugh"),
    ),
    Intent(
        "weather_tell",
        "weather_tell",
        (
            "what is the weather like",
            "how is the weather",
            "is it going to rain",
            "talk about the weather",
            "what is the forecast",
        ),
        "chat about the weather",
        cues=("weather", "forecast", "rain", "raining", "sunny", "temperature"),
    ),
    Intent(
        "selfie_take",
        "selfie_take",
        (
            "take a selfie",
            "let us take a picture together",
            "can we take a photo",
            "take a picture of us",
        ),
        "take a selfie with you",
        cues=("selfie", "photo", "picture", "photograph"),
    ),
    Intent(
        "simon_says_play",
        "simon_says_play",
        ("let us play simon says", "play simon says", "I want to play a game", "play a game"),
        "play Simon says",
        cues=("simon", "game"),
    ),
    Intent(
        "follower_follow",
        "follower_follow",
        ("follow me", "come with me", "walk with me", "can you follow me"),
        "follow you",
        cues=("follow", "following"),
    ),
)
"""What the question modules understand: a request starts the state directly."""


class QuestionModule:
    def __init__(
        self, node: Node, name: str, line: str | None = None, action: str | None = None
    ) -> None:
        if line is None and name not in QUESTIONS:
            raise ValueError(f"unknown question module {name!r} (known: {', '.join(QUESTIONS)})")
        self.node = node
        self.name = name
        self.line = line if line is not None else QUESTIONS[name]
        self.asked = 0
        self.speaker = Speaker(node)
        self.action = action or f"/cyborg_{name}/{name}"
        """Its action server (the thesis profile: the original's `/cyborg_conversation/{name}`)."""
        self._server = node.action_server(self.action, StateMachineAction, self.execute)

    async def execute(self, goal: ServerGoal[Any, Any, Any]) -> StateMachineResult:
        self.asked += 1
        spoken = await self.speaker.say_and_wait(self.line)
        return StateMachineResult("succeeded", self.line if spoken else "not confirmed spoken")
