"""Changing a running robot's behaviour from a tool: build the request, send it, await the
answer. Written on the node API, so the CLI, the dashboard and tests use it on any
middleware.

The files are read here, where they are: a problem in them is reported with its
file:line and nothing is sent. What is sent is the resolved behaviour as one
self-contained text (includes and fragments inlined), which the controller validates
again before it changes anything.
"""

from __future__ import annotations

import asyncio
import tempfile
import uuid
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from cyborg import names
from cyborg.behaviour.change_request import APPLY, UNDO, ChangeRequest, ChangeResult
from cyborg.behaviour.dump import behaviour_to_text
from cyborg.behaviour.loader import load_behaviour
from cyborg.behaviour.model import Behaviour
from cyborg.behaviour.problems import BehaviourError
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo, Node

ANSWER_TIMEOUT = 10.0
"""Seconds a tool waits for the controller's answer (a change waits for its turn in the
event queue, and for a preemption when it names a state to go to)."""


def apply_request(
    path: str | Path, fragments: Sequence[str | Path] = (), go_to: str | None = None
) -> ChangeRequest:
    """A request to run `path` (with `fragments` added); raises BehaviourError (file:line
    per problem) when the files are not a valid behaviour."""
    behaviour = load_behaviour(path, fragments)
    name = " + ".join(str(p) for p in (path, *fragments))
    return ChangeRequest(uuid.uuid4().hex, APPLY, behaviour_to_text(behaviour), name, go_to)


def undo_request() -> ChangeRequest:
    """A request to go back to the behaviour before the last change."""
    return ChangeRequest(uuid.uuid4().hex, UNDO)


def with_fragment(behaviour: Behaviour, text: str, name: str) -> Behaviour:
    """`behaviour` with the fragment `text` (called `name`) added, as `--add` adds one;
    raises BehaviourError whose problems name `name` and its lines (and "the running
    behaviour" for a problem in the other file)."""
    with tempfile.TemporaryDirectory(prefix="cyborg-fragment-") as tmp:
        root, fragment = Path(tmp) / "running.yaml", Path(tmp) / Path(name).name
        root.write_text(behaviour_to_text(behaviour))
        fragment.write_text(text)
        try:
            return load_behaviour(root, [fragment])
        except BehaviourError as exc:
            shown = {fragment: Path(name), root: Path("the running behaviour")}
            problems = [replace(p, file=shown.get(p.file, p.file)) for p in exc.problems]
            raise BehaviourError(problems) from None


class NoAnswer(TimeoutError):
    """The controller did not answer: no controller on this graph, or it is stuck."""


async def send_change(
    node: Node, request: ChangeRequest, timeout: float = ANSWER_TIMEOUT
) -> ChangeResult:
    """Publish `request` and return the controller's answer to it; raises NoAnswer."""
    answered: asyncio.Future[ChangeResult] = node.loop.create_future()

    def on_answer(msg: String, _info: MessageInfo) -> None:
        try:
            result = ChangeResult.from_json(msg.data)
        except (ValueError, TypeError):
            return
        if result.id == request.id and not answered.done():
            answered.set_result(result)

    subscription = node.subscribe(names.BEHAVIOUR_CHANGED, String, on_answer)
    publisher = node.publisher(names.CHANGE_BEHAVIOUR, String)
    try:
        deadline = node.loop.time() + timeout
        while publisher.subscriber_count() == 0:  # the controller's subscription, on ROS
            if node.loop.time() > deadline:
                raise NoAnswer("no controller listens on " + names.CHANGE_BEHAVIOUR)
            await asyncio.sleep(0.05)
        publisher.publish(String(request.to_json()))
        try:
            return await asyncio.wait_for(answered, max(0.1, deadline - node.loop.time()))
        except TimeoutError:
            raise NoAnswer(f"the controller did not answer within {timeout:g} s") from None
    finally:
        subscription.close()
        publisher.close()
