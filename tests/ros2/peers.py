"""Peer nodes for the ROS 2 tests, each its own process: `peers.py KIND [ARGS]`.

- `echo [--sim-time]`: our adapter as `/cyborg_peer`; republishes `/peer/in` on `/peer/out`
  as "<sender>|<data>", serves `/peer/srv` and `/peer/now` (node.now()), the action
  `/peer/act` (succeeds after the goal's `event` seconds, with one feedback a second;
  honours cancel), `/peer/slow` (answers after the request's `nothing` seconds, awaited on
  the loop) and sets the parameter `/state_resources`.
- `talker NAME TOPIC TEXT`: our adapter as node NAME; publishes TEXT on TOPIC twice a second.
"""

from __future__ import annotations

import asyncio
import sys


def echo(*flags: str) -> None:
    from cyborg.middleware.ros2.node import Ros2Process
    from cyborg.msgs.cyborg_controller import (
        EmotionalStateService,
        EmotionalStateServiceRequest,
        EmotionalStateServiceResponse,
        StateMachineAction,
        StateMachineFeedback,
        StateMachineResult,
    )
    from tests.peer_echo import serve_echo

    process = Ros2Process("cyborg_peer", sim_time=True if "--sim-time" in flags else None)
    node = process.node
    serve_echo(node)

    async def execute(goal: object) -> StateMachineResult:
        seconds = float(goal.goal.event or 0)  # type: ignore[attr-defined]
        left = seconds
        while left > 0:
            goal.publish_feedback(StateMachineFeedback("running", f"{left:g}"))  # type: ignore[attr-defined]
            await asyncio.sleep(min(1.0, left))
            left -= 1.0
        return StateMachineResult("succeeded", f"after {seconds}")

    async def slow(request: EmotionalStateServiceRequest) -> EmotionalStateServiceResponse:
        await asyncio.sleep(float(request.nothing))
        return EmotionalStateServiceResponse("slept", 0.0, 0.0, 0.0)

    node.serve("/peer/slow", EmotionalStateService, slow)
    node.action_server("/peer/act", StateMachineAction, execute)
    node.set_param("/state_resources", {"speech": ["cyborg_peer"]})
    print("READY", flush=True)
    process.run_forever()


def talker(name: str, topic: str, text: str) -> None:
    from cyborg.middleware.ros2.node import Ros2Process
    from cyborg.msgs.std_msgs import String

    process = Ros2Process(name)
    node = process.node
    pub = node.publisher(topic, String)
    node.every(0.5, lambda: pub.publish(String(text)))
    print("READY", flush=True)
    process.run_forever()


if __name__ == "__main__":
    kind, *rest = sys.argv[1:]
    {"echo": echo, "talker": talker}[kind](*rest)
