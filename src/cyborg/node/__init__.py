"""The node API every module is written against.

A module gets a `Node` (from the embedded middleware or the ROS 1 adapter) and
uses only its methods: topics, services, parameters, actions, a clock and
logging. All callbacks of a node run on one asyncio event loop, one at a time,
so module code needs no locks. See docs/architecture.md.
"""

from cyborg.node.actions import ClientGoal, ServerGoal
from cyborg.node.api import (
    ActionClient,
    ActionServer,
    MessageInfo,
    Node,
    Publisher,
    ServiceError,
    ServiceUnavailable,
    Subscription,
    Timer,
)

__all__ = [
    "ActionClient",
    "ActionServer",
    "ClientGoal",
    "MessageInfo",
    "Node",
    "Publisher",
    "ServerGoal",
    "ServiceError",
    "ServiceUnavailable",
    "Subscription",
    "Timer",
]
