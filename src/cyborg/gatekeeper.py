"""Gatekeepers: relays in front of output modules (thesis 6.1.1).

A gatekeeper forwards a message from its input topic to its output topic only
when the publishing node is listed for its resource in `/state_resources`,
which it re-reads on every state change. It counts what it blocks.

A message from a node not listed makes it re-read `/state_resources` once before
it blocks: the controller writes the parameter before it sends the new state's
goal, but the state change may reach the gatekeeper after the module's first
words do (separate connections over ROS), and those words must not be lost.

Where the middleware tells when a message was sent (ROS 2), it is judged by the list in
force then, from the lists the controller publishes on `STATE_RESOURCES_TOPIC` as it
enters each state (DDS keeps no order across topics and processes, and a parameter
fetch can time out on a loaded machine, so these lists alone decide):
- a state's last words, sent before its result, may arrive after the next list: they
  are judged by the list in force when they were sent, the state that held the resource;
- a module's first words may arrive before its state's list (the controller publishes
  it before it sends the goal): a message sent after the newest list, from a node that
  list does not allow, waits up to LIST_WAIT for a newer list before it is blocked.
A rogue sender could claim an old send time: that gains it only a list among the last
PAST_LISTS that allowed it anyway.

Before a gatekeeper has seen any resource list (just after start-up, while ROS 2
discovery may not have matched it with the controller yet), it does not judge
blind: it holds messages (at most HOLD_LIMIT, for HOLD_SECONDS on the node
clock) and judges them once the first list arrives, or blocks them then.
"""

from __future__ import annotations

import json
import logging
from collections import Counter, deque
from typing import Any

from cyborg import names
from cyborg.msgs.base import Message
from cyborg.msgs.cyborg_controller import SystemState
from cyborg.msgs.std_msgs import String
from cyborg.node.api import MessageInfo, Node
from cyborg.node.names import base_name
from cyborg.node.ratelimit import RateLimitedLog

HOLD_SECONDS = 2.0
"""How long a message waits for the first resource list before it is blocked."""
HOLD_LIMIT = 100
"""Messages held at most while no resource list has been seen (the oldest is blocked)."""
PAST_LISTS = 8
"""Published lists kept (with their send times) to judge messages sent while they held."""
LIST_WAIT = 1.0
"""How long (node clock) a message sent after the newest list, from a node it does not
allow, waits for a newer list (its state's, overtaken by the module's first words)."""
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
        resources_param: str = names.STATE_RESOURCES,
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
        self._lists: deque[tuple[float, frozenset[str]]] = deque(maxlen=PAST_LISTS)
        """(send time, allowed nodes) of the lists published on STATE_RESOURCES_TOPIC."""
        self._hold_timer: Any = None
        self._waiting: deque[tuple[Message, str, float, float]] = deque()
        """(message, sender, send time, give-up time) of messages waiting for a newer list."""
        self._wait_timer: Any = None
        self.forwarded = 0
        self.blocked: Counter[str] = Counter()
        self._rl = RateLimitedLog(node.log, first=3, every=500)
        self._out = node.publisher(output_topic, msg_type)
        self._reload()
        node.subscribe(names.STATE_CHANGE, SystemState, self._on_state_change)
        node.subscribe(names.STATE_RESOURCES_TOPIC, String, self._on_resources, queue_size=50)
        node.subscribe(names.BEHAVIOUR_CHANGED, String, self._on_behaviour_changed)
        node.subscribe(input_topic, msg_type, self._on_message, queue_size=1000)

    def _reload(self) -> None:
        resources: Any = self.node.get_param(self._param, _UNKNOWN)
        self.known = resources is not _UNKNOWN
        self.allowed = allowed_nodes(resources, self.names)
        if self.known and self._held:
            self._judge_held()

    def _on_state_change(self, msg: SystemState, info: MessageInfo) -> None:
        self._reload()

    def _on_behaviour_changed(self, msg: String, info: MessageInfo) -> None:
        """A live change can give the active state other resources without a state change:
        the controller wrote them before answering, so read them again now."""
        try:
            applied = bool(json.loads(msg.data).get("applied"))
        except (ValueError, AttributeError):
            return
        if applied:
            self._reload()

    def _on_resources(self, msg: String, info: MessageInfo) -> None:
        if info.sent is None:
            return  # no send time (ROS 1, embedded: delivery keeps order): the parameter
        try:
            resources = json.loads(msg.data)
        except ValueError:
            self.node.log.warning("%s: ignored a malformed resource list", self.resource)
            return
        if self._lists and info.sent <= self._lists[-1][0]:
            return  # not newer than one seen (a latched copy again): history, not news
        self._lists.append((info.sent, allowed_nodes(resources, self.names)))
        if self._held:  # the first list: what waited for one is judged by it
            self._judge_held()
        self._rejudge_waiting()

    def _sent_before_latest_list(self, sent: float | None) -> bool:
        return sent is not None and bool(self._lists) and sent < self._lists[-1][0]

    def allowed_when(self, sent: float | None) -> frozenset[str]:
        """The nodes allowed when a message sent at `sent` was sent: by the published list
        in force then; without a send time or a list as old, by the parameter now."""
        if sent is None:
            return self.allowed
        then = [allowed for since, allowed in self._lists if since <= sent]
        return then[-1] if then else self.allowed

    def _on_message(self, msg: Message, info: MessageInfo) -> None:
        sender = base_name(info.sender)
        if self._lists and info.sent is not None:
            self._judge_by_lists(msg, sender, info.sent)
            return
        if sender not in self.allowed:
            self._reload()  # the state change may be on its way: the parameter is not
        if not self.known or self._held:  # no list seen yet: wait for it (in order)
            self._hold(msg, sender, info.sent)
            return
        self._judge(msg, sender)

    def _judge_by_lists(self, msg: Message, sender: str, sent: float) -> None:
        if sender in self.allowed_when(sent):
            self._forward(msg)
        elif self._sent_before_latest_list(sent):
            self._block(sender)  # the list in force when it was sent said no
        else:  # its state's list may still be on its way
            full = len(self._waiting) >= HOLD_LIMIT
            if full:
                self._block(self._waiting.popleft()[1])
            self._waiting.append((msg, sender, sent, self.node.now() + LIST_WAIT))
            if full or self._wait_timer is None:
                self._arm_wait()

    def _rejudge_waiting(self) -> None:
        """A newer list came: judge by it what waited for one (in order); keep waiting
        what was sent after it and is still not allowed."""
        waiting, self._waiting = self._waiting, deque()
        for msg, sender, sent, give_up in waiting:
            if sender in self.allowed_when(sent):
                self._forward(msg)
            elif self._sent_before_latest_list(sent):
                self._block(sender)
            else:
                self._waiting.append((msg, sender, sent, give_up))
        self._arm_wait()

    def _arm_wait(self) -> None:
        """The wait timer runs for the oldest waiting message, and only while one waits."""
        if self._wait_timer is not None:
            self._wait_timer.cancel()
            self._wait_timer = None
        if self._waiting:
            delay = self._waiting[0][3] - self.node.now()
            self._wait_timer = self.node.call_later(delay, self._wait_expired)

    def _wait_expired(self) -> None:
        """The oldest waiting message waited LIST_WAIT for a newer list: read the parameter
        (a second source, in case a list was lost) and judge by it every message whose
        wait has ended."""
        self._wait_timer = None
        self._reload()
        msg, sender = self._waiting.popleft()[:2]  # the timer ran for this one
        self._judge(msg, sender)
        now = self.node.now()
        while self._waiting and self._waiting[0][3] <= now:
            msg, sender = self._waiting.popleft()[:2]
            self._judge(msg, sender)
        self._arm_wait()

    def _hold(self, msg: Message, sender: str, sent: float | None) -> None:
        if len(self._held) >= HOLD_LIMIT:
            self._block(self._held.popleft()[1])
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
            if self._lists and sent is not None:
                self._judge_by_lists(msg, sender, sent)
            else:
                self._judge(msg, sender)

    def _judge(self, msg: Message, sender: str) -> None:
        if sender in self.allowed:
            self._forward(msg)
            return
        self._block(sender)

    def _forward(self, msg: Message) -> None:
        self.forwarded += 1
        self._out.publish(msg)

    def _block(self, sender: str) -> None:
        self.blocked[sender] += 1
        self._rl.log(
            logging.INFO,
            sender,
            "%s: blocked a message from %s (allowed now: %s)",
            self.resource,
            sender,
            ", ".join(sorted(self.allowed)) or "nobody",
        )
