"""What every middleware's node does alike: its identity and name resolution.

The embedded, ROS 1 and ROS 2 nodes name their logger after the node, seed their
`random` from the system seed and the name (the same seed gives the same runs on
every middleware) and resolve graph names the same way.
"""

from __future__ import annotations

import logging
import random
import zlib

from cyborg.node.api import Node
from cyborg.node.names import is_valid_name, resolve


class MiddlewareNode(Node):
    """A `Node` with the identity and name resolution shared by every middleware."""

    def _identify(self, name: str, namespace: str, seed: int) -> None:
        """Set name, namespace, the node's logger and its seeded random generator."""
        self.name = name
        self.namespace = namespace
        self.log = logging.getLogger(f"cyborg.node.{name.strip('/').replace('/', '.')}")
        self.random = random.Random((seed << 32) ^ zlib.crc32(name.encode()))

    def resolve(self, name: str) -> str:
        resolved = resolve(name, self.name, self.namespace)
        if not is_valid_name(resolved):
            raise ValueError(f"invalid graph name {name!r}")
        return resolved
