"""The embedded middleware: every node in one process, on one event loop."""

from cyborg.middleware.embedded.system import EmbeddedNode, EmbeddedSystem

__all__ = ["EmbeddedNode", "EmbeddedSystem"]
