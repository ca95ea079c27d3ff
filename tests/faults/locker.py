"""Another process holding SQLite write locks: `with DatabaseLocker(path, ...): ...`."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from types import TracebackType

_SCRIPT = r"""
import sqlite3, sys
conns = []
for path in sys.argv[1:]:
    conn = sqlite3.connect(path, isolation_level=None, timeout=10)
    conn.execute("BEGIN EXCLUSIVE")
    conns.append(conn)
print("locked", flush=True)
sys.stdin.readline()
for conn in conns:
    conn.execute("COMMIT")
    conn.close()
print("released", flush=True)
"""


class DatabaseLocker:
    """A second Python process that takes `BEGIN EXCLUSIVE` on each file until released."""

    def __init__(self, *paths: Path) -> None:
        self.paths = paths
        self.process: subprocess.Popen[str] | None = None

    def __enter__(self) -> DatabaseLocker:
        self.process = subprocess.Popen(
            [sys.executable, "-c", _SCRIPT, *map(str, self.paths)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        assert self.process.stdout is not None
        line = self.process.stdout.readline().strip()
        if line != "locked":
            self.process.kill()
            raise RuntimeError(f"the locker did not get its locks: {line!r}")
        return self

    def release(self) -> None:
        process = self.process
        if process is None or process.poll() is not None:
            return
        assert process.stdin is not None and process.stdout is not None
        process.stdin.write("\n")
        process.stdin.flush()
        assert process.stdout.readline().strip() == "released"
        process.wait(10)

    def __exit__(
        self, kind: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        try:
            self.release()
        finally:
            if self.process is not None and self.process.poll() is None:
                self.process.kill()
                self.process.wait(10)
