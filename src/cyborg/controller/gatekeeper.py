"""Gatekeepers: relays in front of output modules (thesis 6.1.1).

A gatekeeper forwards a message from its input topic to its output topic only
when the publishing node is listed for its resource in `/state_resources`,
which it re-reads on every state change. It counts what it blocks.

A message from a node not listed makes it re-read `/state_resources` once before
it blocks: the controller writes the parameter before it sends the new state's
goal, but the state change may reach the gatekeeper after the module's first
words do (separate connections over ROS), and those words must not be lost.

Where the middleware tells when a message was sent (ROS 2), it is judged by the list in
force then: a state's last words, sent before its result, may arrive after the state
change that its result caused (DDS keeps no order across topics and processes) and
are still the words of the state that held the resource. A message sent after a change
is judged by the list after it, however early it arrives.

Before a gatekeeper has seen any resource list (just after start-up, while ROS 2
discovery may not have matched it with the controller yet), it does not judge
blind: it holds messages (at most HOLD_LIMIT, for HOLD_SECONDS on the node
clock) and judges them once the first list arrives, or blocks them then.
"""

from __future__ import annotations

import logging
from collections import Counter, deque
from typing import Any

from cyborg.controller import topics
from cyborg.msgs.base import Message
from cyborg.msgs.cyborg_controller import SystemState
from cyborg.node.api import MessageInfo, Node
from cyborg.node.names import base_name
from cyborg.node.ratelimit import RateLimitedLog

HOLD_SECONDS = 2.0
"""How long a message waits for the first resource list before it is blocked."""
HOLD_LIMIT = 100
"""Messages held at most while no resource list has been seen (the oldest is blocked)."""
PAST_LISTS = 8
"""State changes whose previous list is kept, to judge messages sent before them."""
_UNKNOWN = object()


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
        self.known = False
        """A resource list has been seen (until then messages are held, not judged)."""
        self._held: deque[tuple[Message, str, float | None]] = deque()
        self._past: deque[tuple[float, frozenset[str]]] = deque(maxlen=PAST_LISTS)
        """(sent time of a state change, the list in force until it), oldest first."""
        self._hold_timer: Any = None
        self.forwarded = 0
        self.blocked: Counter[str] = Counter()
        self._rl = RateLimitedLog(node.log, first=3, every=500)
        self._out = node.publisher(output_topic, msg_type)
        self._reload()
        node.subscribe(topics.STATE_CHANGE, SystemState, self._on_state_change)
        node.subscribe(input_topic, msg_type, self._on_message, queue_size=1000)

    def _reload(self) -> None:
        resources: Any = self.node.get_param(self._param, _UNKNOWN)
        self.known = resources is not _UNKNOWN
        self.allowed = allowed_nodes(resources, self.names)
        if self.known and self._held:
            self._judge_held()

    def _on_state_change(self, msg: SystemState, info: MessageInfo) -> None:
        before, known = self.allowed, self.known
        self._reload()
        if known and info.sent is not None:
            self._past.append((info.sent, before))

    def allowed_when(self, sent: float | None) -> frozenset[str]:
        """The nodes allowed when a message sent at `sent` (None: now) was sent."""
        if sent is not None:
            for until, allowed in self._past:
                if sent < until:
                    return allowed
        return self.allowed

    def _on_message(self, msg: Message, info: MessageInfo) -> None:
        sender = base_name(info.sender)
        if sender not in self.allowed_when(info.sent):
            self._reload()  # the state change may be on its way: the parameter is not
        if not self.known or self._held:  # no list seen yet: wait for it (in order)
            self._hold(msg, sender, info.sent)
            return
        self._judge(msg, sender, info.sent)

    def _hold(self, msg: Message, sender: str, sent: float | None) -> None:
        if len(self._held) >= HOLD_LIMIT:
            self._block(*self._held.popleft()[:2])
        self._held.append((msg, sender, sent))
        if self._hold_timer is None:
            self._hold_timer = self.node.call_later(HOLD_SECONDS, self._hold_expired)

    def _hold_expired(self) -> None:
        self._hold_timer = None
        self._reload()
        if self._held:  # still no list: judge them on what is known (nobody is allowed)
            self._judge_held()

    def _judge_held(self) -> None:
        held, self._held = self._held, deque()
        if self._hold_timer is not None:
            self._hold_timer.cancel()
            self._hold_timer = None
        for msg, sender, sent in held:
            self._judge(msg, sender, sent)

    def _judge(self, msg: Message, sender: str, sent: float | None = None) -> None:
        if sender in self.allowed_when(sent):
            self.forwarded += 1
            self._out.publish(msg)
            return
        self._block(msg, sender)

    def _block(self, msg: Message, sender: str) -> None:
        self.blocked[sender] += 1
        self._rl.log(
            logging.INFO,
            sender,
            "%s: blocked a message from %s (allowed now: %s)",
            self.resource,
            sender,
            ", ".join(sorted(self.allowed)) or "nobody",
        )
