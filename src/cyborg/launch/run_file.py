"""Run files: how `cyborg record`, `dashboard` and `console` find a system on this machine.

`cyborg ros up` / `ros2 up` write `$CYBORG_HOME/run/system.json` (the middleware,
the master URI or the domain id, the launcher's pid) once every node is started,
and a dashboard (`cyborg dashboard`, `cyborg demo --dashboard`) writes
`run/dashboard.json` (its websocket address and token) once it serves. The tools
read them when they are given no address, and say which file they used. A file
whose writer is gone (killed, machine rebooted) is stale: it is ignored and
removed, so a tool never attaches to a system that no longer runs. Each writer
removes its own file on the way out, and only its own (another run may have
replaced it meanwhile).
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cyborg.home import home_dir

SYSTEM = "system"
DASHBOARD = "dashboard"


@dataclass(frozen=True)
class RunEntry:
    """What a run file says, and where it was read from (for the tools' messages)."""

    kind: str
    pid: int
    data: Mapping[str, Any]
    path: Path

    def get_str(self, key: str) -> str | None:
        value = self.data.get(key)
        return value if isinstance(value, str) else None

    def get_int(self, key: str) -> int | None:
        value = self.data.get(key)
        return value if isinstance(value, int) and not isinstance(value, bool) else None


def run_file(kind: str, home: Path | None = None) -> Path:
    """`run/<kind>.json` in the data folder."""
    return (home or home_dir(create=False)) / "run" / f"{kind}.json"


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # another user's process: it exists
    # a zombie waiting for its parent to reap it runs no system any more
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return True


def write(kind: str, data: Mapping[str, Any], home: Path | None = None) -> Path:
    """Write this process's run file of `kind` atomically (a reader never sees half)."""
    path = run_file(kind, home or home_dir())
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}")
    # only the user may read it: a dashboard's entry holds its token
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "w") as out:
        out.write(json.dumps({**data, "pid": os.getpid()}) + "\n")
    tmp.replace(path)
    return path


def read(kind: str, home: Path | None = None) -> RunEntry | None:
    """The live run file of `kind`, or None (absent, unreadable, or its process gone)."""
    path = run_file(kind, home)
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    pid = data.get("pid") if isinstance(data, dict) else None
    if not isinstance(pid, int) or isinstance(pid, bool) or pid <= 0 or not _alive(pid):
        with contextlib.suppress(OSError):
            path.unlink()  # stale: its system is gone
        return None
    return RunEntry(kind, pid, data, path)


def remove(kind: str, home: Path | None = None) -> None:
    """Remove the run file of `kind` if this process wrote it."""
    entry = read(kind, home)
    if entry is not None and entry.pid == os.getpid():
        with contextlib.suppress(OSError):
            entry.path.unlink()


@contextlib.contextmanager
def announced(kind: str, data: Mapping[str, Any]) -> Iterator[Path]:
    """The run file of `kind` exists while the block runs."""
    home = home_dir()
    path = write(kind, data, home)
    try:
        yield path
    finally:
        remove(kind, home)
