"""The five question modules of the test system: each says its line and succeeds.

joke, weather, selfie, simon_says, follower (thesis 10.1): placeholders for
real features. One class; the catalog starts one node per question.
"""

from __future__ import annotations

from typing import Any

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
