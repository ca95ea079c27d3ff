"""Gatekeepers: relays in front of output modules (thesis 6.1.1).

A gatekeeper forwards a message from its input topic to its output topic only
when the publishing node is listed for its resource in `/state_resources`,
which it re-reads on every state change. It counts what it blocks.

A message from a node not listed makes it re-read `/state_resources` once before
it blocks: the controller writes the parameter before it sends the new state's
goal, but the state change may reach the gatekeeper after the module's first
words do (separate connections over ROS), and those words must not be lost.
"""

from __future__ import annotations

import logging
from collections import Counter
from typing import Any

from cyborg.controller import topics
from cyborg.msgs.base import Message
from cyborg.msgs.cyborg_controller import SystemState
from cyborg.node.api import MessageInfo, Node
from cyborg.node.names import base_name
from cyborg.node.ratelimit import RateLimitedLog


def allowed_nodes(resources: Any, names: tuple[str, ...]) -> frozenset[str]:
    """The nodes `/state_resources` allows to use a resource known by any of `names`; each
    entry is one node's name or a list of them (see cyborg.controller.node.state_resources)."""
    allowed: set[str] = set()
    if not isinstance(resources, dict):
        return frozenset()
    for name in names:
        nodes = resources.get(name, [])
        if isinstance(nodes, str):
            nodes = [nodes]
        if isinstance(nodes, list | tuple):
            allowed.update(base_name(str(n)) for n in nodes)
    return frozenset(allowed)


class Gatekeeper:
    def __init__(
        self,
        node: Node,
        resource: str,
        input_topic: str,
        output_topic: str,
        msg_type: type[Message],
        resources_param: str = topics.STATE_RESOURCES,
        aliases: tuple[str, ...] = (),
    ) -> None:
        self.node = node
        self.resource = resource
        self.names = (resource, *aliases)
        """The resource and other names of it in `/state_resources` (e.g. the original
        controller's `trollface` for the speaker)."""
        self._param = resources_param
        self.allowed: frozenset[str] = frozenset()
        self.forwarded = 0
        self.blocked: Counter[str] = Counter()
        self._rl = RateLimitedLog(node.log, first=3, every=500)
        self._out = node.publisher(output_topic, msg_type)
        self._reload()
        node.subscribe(topics.STATE_CHANGE, SystemState, self._on_state_change)
        node.subscribe(input_topic, msg_type, self._on_message, queue_size=1000)

    def _reload(self) -> None:
        resources: Any = self.node.get_param(self._param, {})
        self.allowed = allowed_nodes(resources, self.names)

    def _on_state_change(self, msg: SystemState, info: MessageInfo) -> None:
        self._reload()

    def _on_message(self, msg: Message, info: MessageInfo) -> None:
        sender = base_name(info.sender)
        if sender not in self.allowed:
            self._reload()  # the state change may be on its way: the parameter is not
        if sender in self.allowed:
            self.forwarded += 1
            self._out.publish(msg)
            return
        self.blocked[sender] += 1
        self._rl.log(
            logging.INFO,
            sender,
            "%s: blocked a message from %s (allowed now: %s)",
            self.resource,
            sender,
            ", ".join(sorted(self.allowed)) or "nobody",
        )
