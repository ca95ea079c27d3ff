"""The live web dashboard: a starlette app serving the bridge over one websocket."""

from cyborg.tools.dashboard.server import (
    DEFAULT_HOST,
    DEFAULT_PORT,
    DashboardServer,
    serve_embedded,
)

__all__ = ["DEFAULT_HOST", "DEFAULT_PORT", "DashboardServer", "serve_embedded"]
