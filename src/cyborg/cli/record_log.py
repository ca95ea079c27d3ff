"""The `--log` file while a run writes it: one JSON line per record, each written
whole to the file as it comes (a killed run keeps every record up to the kill).

A write that fails (a full disk, the file-size limit, an I/O error) stops the log,
not the run: the part of the line that reached the file is cut off again so the
log ends with its last complete record, one line says logging stopped and why,
and every later record is dropped without a word. The robot goes on.
"""

from __future__ import annotations

import contextlib
import json
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any


def _to_stderr(text: str) -> None:
    with contextlib.suppress(OSError, ValueError):
        print(text, file=sys.stderr, flush=True)


class RecordLog:
    """An open `--log` file (see the module docstring); `write` never raises."""

    def __init__(self, path: Path, fd: int, warn: Callable[[str], None] = _to_stderr) -> None:
        self.path = path
        self.warn = warn
        """Where the one line saying the log stopped goes (the demo shows it in its view)."""
        self.stopped: str | None = None
        """Why the log stopped (None while it is written)."""
        self.records = 0
        self._fd: int | None = fd
        self._size = 0

    def write(self, record: dict[str, Any]) -> None:
        """Append `record` as one line, or drop it once the log has stopped."""
        if self._fd is None:
            return
        data = (json.dumps(record) + "\n").encode("utf-8")
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(self._fd, view) :]
        except OSError as exc:
            self._stop(exc)
            return
        self._size += len(data)
        self.records += 1

    def _stop(self, exc: OSError) -> None:
        assert self._fd is not None
        with contextlib.suppress(OSError):
            os.ftruncate(self._fd, self._size)  # shrinking needs no space
        with contextlib.suppress(OSError):
            os.close(self._fd)
        self._fd = None
        self.stopped = exc.strerror or str(exc)
        self.warn(
            f"cyborg: logging stopped: cannot write {self.path} ({self.stopped}); it keeps "
            f"the first {self.records} records, the run goes on"
        )

    def close(self) -> None:
        """Close the file (already closed if the log stopped)."""
        if self._fd is not None:
            with contextlib.suppress(OSError):
                os.close(self._fd)
            self._fd = None


__all__ = ["RecordLog"]
