"""The topic and services an `echo` peer serves on either ROS (tests/ros*/peers.py).

`/peer/in` is republished on `/peer/out` as "<sender>|<data>"; `/peer/srv` answers
"echo:<nothing>" (raises when asked to "fail"); `/peer/now` answers node.now().
"""

from __future__ import annotations

from cyborg.msgs.cyborg_controller import EmotionalStateService, EmotionalStateServiceResponse
from cyborg.msgs.std_msgs import String
from cyborg.node.api import Node


def serve_echo(node: Node) -> None:
    out = node.publisher("/peer/out", String)
    node.subscribe("/peer/in", String, lambda m, i: out.publish(String(f"{i.sender}|{m.data}")))

    def answer(request: EmotionalStateService.Request) -> EmotionalStateServiceResponse:
        if request.nothing == "fail":
            raise ValueError("asked to fail")
        return EmotionalStateServiceResponse(f"echo:{request.nothing}", 0.25, -0.5, 0.0)

    node.serve("/peer/srv", EmotionalStateService, answer)
    node.serve(
        "/peer/now",
        EmotionalStateService,
        lambda r: EmotionalStateServiceResponse(repr(node.now()), 0.0, 0.0, 0.0),
    )
