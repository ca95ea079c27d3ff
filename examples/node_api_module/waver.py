"""An example module of your own, written once against cyborg's node API.

It waves when someone asks it to ("can you wave?"): it asks the controller for
its state with the event `waver_wave`, and when it gets the goal it says its
line through text-to-speech, waits until the line is spoken, and succeeds.
`waver.yaml` plugs it into the default behaviour. Run it with

    cyborg demo --add examples/node_api_module/waver.yaml \\
        --plugin cyborg_waver=examples/node_api_module/waver.py:start

and type "can you wave?". The same file runs as its own ROS node with
`cyborg ros up --add ... --plugin ...` (see docs/writing-a-module.md).
"""

from __future__ import annotations

import re
from typing import Any

from cyborg import names
from cyborg.modules.speech import Speaker
from cyborg.msgs.cyborg_controller import StateMachineAction, StateMachineResult
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo, Node

ASKED_TO_WAVE = re.compile(r"\bwave\b", re.IGNORECASE)


class Waver:
    def __init__(self, node: Node) -> None:
        self.node = node
        self.speaker = Speaker(node)
        self.waves = 0
        self._events = node.publisher(names.REGISTER_EVENT, String)
        node.subscribe(names.TEXT_FROM_SPEECH, String, self._on_speech)
        self._server = node.action_server("/cyborg_waver/wave", StateMachineAction, self.execute)

    def _on_speech(self, msg: String, info: MessageInfo) -> None:
        if ASKED_TO_WAVE.search(msg.data):
            # valid only where waver.yaml says; elsewhere the controller drops it
            self._events.publish(String("waver_wave"))

    async def execute(self, goal: Any) -> StateMachineResult:
        self.waves += 1
        spoken = await self.speaker.say_and_wait("*waves* Hello there!")
        return StateMachineResult("succeeded", "waved" if spoken else "waved, not heard")


def start(node: Node) -> Waver:
    """What `--plugin cyborg_waver=waver.py:start` calls, with the module's node."""
    return Waver(node)
