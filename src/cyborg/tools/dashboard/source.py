"""What the dashboard app serves: the live bridge, or a recorded run (`cyborg replay`)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

Item = tuple[str, Any]


class Source(Protocol):
    def now(self) -> float:
        """The clock time of what is shown (stamped on every delta)."""
        ...

    def snapshot(self) -> dict[str, Any]: ...

    def command(self, data: Any) -> str:
        """Carry out one JSON command; returns what was done, raises CommandError."""
        ...

    def download_svg(self) -> str: ...

    def view_svg(self, collapsed: list[str]) -> str:
        """The page's graph with these compound states drawn as one node each."""
        ...

    def add_listener(self, listener: Callable[[list[Item]], None]) -> None: ...

    def close(self) -> None: ...
