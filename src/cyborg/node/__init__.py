"""The node API every module is written against.

A module gets a `Node` (from the embedded middleware, the ROS 1 adapter or the ROS 2
adapter) and uses only its methods and the shared names of `cyborg.names`: topics,
services, parameters, actions, a clock and logging. All callbacks of a node run on one
asyncio event loop, one at a time, so module code needs no locks. What every adapter
promises is checked by one conformance suite (tests/conformance). See
docs/architecture.md.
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
