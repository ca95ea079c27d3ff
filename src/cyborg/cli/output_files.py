"""Files the tools write (`demo --log`, `graph -o`, `schema -o`, `map render -o`) never
destroy a file they did not write.

An existing file is overwritten only when it looks like an earlier output of the
same kind (a JSON-lines record log, an image, a schema), or is empty; anything
else needs `--force`. A file the system is using (the navigation and motivator
databases in the home folder, the behaviour files, the script) is refused even
with `--force`: writing there would silently replace what the user entered. So
are any SQLite database and its companions (`-wal`, `-shm`, `-journal`): a live
database keeps its latest commits in its write-ahead log, and replacing that
loses them without a trace (the integrity check still says "ok").
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
from collections.abc import Iterable
from pathlib import Path
from typing import IO, Any

from cyborg.cli.record_log import RecordLog
from cyborg.errors import CyborgError

SQLITE_MAGIC = b"SQLite format 3\x00"
SQLITE_COMPANIONS = ("-wal", "-shm", "-journal")
"""The files SQLite keeps beside a database `X` (`X-wal`, ...): part of it while it lives."""
_WAL_MAGIC = (b"\x37\x7f\x06\x82", b"\x37\x7f\x06\x83")
LOCK_NAME = ".demo.lock"
_IMAGE_MAGIC = {
    "png": (b"\x89PNG",),
    "pdf": (b"%PDF",),
    "svg": (b"<?xml", b"<svg", b"<!DOCTYPE svg"),
    "svgz": (b"\x1f\x8b",),
    "dot": (b"digraph", b"graph", b"strict"),
    "jpg": (b"\xff\xd8\xff",),
    "jpeg": (b"\xff\xd8\xff",),
    "ps": (b"%!PS",),
    "eps": (b"%!PS",),
    "tif": (b"II*\x00", b"MM\x00*"),
    "tiff": (b"II*\x00", b"MM\x00*"),
    "webp": (b"RIFF",),
}


def in_use(home: Path, behaviour: Path | None = None, extra: Iterable[Any] = ()) -> list[Path]:
    """The files a system on `home` reads or keeps: never an output."""
    from cyborg.behaviour.loader import default_behaviour_path

    files = [home / "navigation.db", home / "motivator.db", behaviour or default_behaviour_path()]
    files += [Path(p) for p in extra if p is not None]
    return files


def _same(a: Path, b: Path) -> bool:
    try:
        return a.resolve() == b.resolve() or (b.exists() and a.samefile(b))
    except OSError:
        return False


def _head(path: Path, size: int = 4096) -> bytes:
    try:
        with path.open("rb") as handle:
            return handle.read(size)
    except OSError:
        return b""


def _blank(path: Path) -> bool:
    """Whether the whole file is whitespace (a file of blank first 4 KiB may go on)."""
    try:
        with path.open("rb") as handle:
            while chunk := handle.read(1 << 16):
                if chunk.strip():
                    return False
    except OSError:
        return False
    return True


def sqlite_companion(path: Path) -> str | None:
    """What SQLite companion file `path` is ("an SQLite write-ahead log", "the shm file
    of the SQLite database X", ...), or None. A companion is known by its magic (a WAL)
    or by the database beside it (an -shm file has no magic; a journal may be empty)."""
    if _head(path, 4) in _WAL_MAGIC:
        return "an SQLite write-ahead log"
    for suffix in SQLITE_COMPANIONS:
        if path.name.endswith(suffix) and len(path.name) > len(suffix):
            base = path.with_name(path.name[: -len(suffix)])
            if _head(base, 16).startswith(SQLITE_MAGIC):
                return f"the {suffix[1:]} file of the SQLite database {base}"
    return None


def refuse_live(target: Path, protected: Iterable[Path] = ()) -> None:
    """CyborgError if `target` is a file in use (`protected`, or an SQLite companion of
    one) or the companion of any SQLite database: never written, even with --force.
    (An SQLite database itself each writer refuses in its own words.)"""
    for used in protected:
        for part in (used, *(used.with_name(used.name + s) for s in SQLITE_COMPANIONS)):
            if _same(target, part):
                what = _what(used)
                if part != used:
                    what = f"the {part.name[len(used.name) + 1 :]} file of {what}"
                raise CyborgError(
                    f"{target} is {what} in use: writing there would destroy it; "
                    "choose another file"
                )
    companion = sqlite_companion(target)
    if companion is not None:
        raise CyborgError(f"{target} is {companion}: not overwritten, even with --force")


def looks_like(kind: str, path: Path) -> bool:
    """Whether the file at `path` is an earlier output of `kind` ("log", "schema", or an
    image format such as "png" / "svg" / "dot")."""
    head = _head(path)
    if not head.strip() and _blank(path):
        return True  # empty: nothing to lose
    if head.startswith(SQLITE_MAGIC):
        return False
    if kind == "log":
        first = head.split(b"\n", 1)[0]
        try:
            record = json.loads(first)
        except ValueError:
            return False
        return isinstance(record, dict) and "kind" in record and "t" in record
    if kind == "schema":
        text = head.decode("utf-8", "replace").lstrip()
        return text.startswith("{") and '"$schema"' in text
    return head.lstrip().startswith(_IMAGE_MAGIC.get(kind, ()))


def check_output(
    path: str | Path, kind: str, *, force: bool = False, protected: Iterable[Path] = ()
) -> Path:
    """`path` if the tool may write it, else CyborgError saying why (see the docstring)."""
    target = Path(path)
    refuse_live(target, protected)
    if target.is_dir():
        raise CyborgError(f"{path} is a folder; give a file name")
    if target.exists() and not force and not looks_like(kind, target):
        what = "an SQLite database" if _head(target).startswith(SQLITE_MAGIC) else "a file"
        raise CyborgError(
            f"{path} is {what} that is not an earlier {_kind_name(kind)}: not overwritten "
            "(choose another file, or add --force to replace it)"
        )
    if target.exists() and force and _head(target).startswith(SQLITE_MAGIC):
        raise CyborgError(f"{path} is an SQLite database: not overwritten, even with --force")
    return target


def guarded_output(path: Path, kind: str, args: Any, extra: Iterable[Any] = ()) -> Path:
    """`check_output` for a CLI command's `-o`: its `--force`, and the home's databases and
    `extra` (the command's input files) protected."""
    from cyborg.home import home_dir

    protected = in_use(home_dir(create=False), None, extra)
    return check_output(path, kind, force=getattr(args, "force", False), protected=protected)


def open_log(path: str | Path, *, force: bool = False, protected: Iterable[Path] = ()) -> RecordLog:
    """The `--log` file, checked as above, emptied and open: each record reaches the file
    as it is written, and a full disk stops the log, never the run (see `RecordLog`)."""
    target = check_output(path, "log", force=force, protected=protected)
    try:
        fd = os.open(target, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_CLOEXEC, 0o666)
    except OSError as exc:
        raise CyborgError(f"cannot write the log {path}: {exc.strerror or exc}") from exc
    return RecordLog(target, fd)


def _what(path: Path) -> str:
    if path.suffix == ".db":
        return f"the {path.stem} database"
    if path.suffix in (".yaml", ".yml"):
        return "a behaviour file"
    return "a file"


def _kind_name(kind: str) -> str:
    return {"log": "--log record file", "schema": "schema"}.get(kind, f".{kind} image")


class HomeLock:
    """Says whether another demo already runs on this home folder (they would share, and
    both write, the motivator database: two runs under one seed then diverge)."""

    def __init__(self, home: Path) -> None:
        self.path = home / LOCK_NAME
        self._handle: IO[bytes] | None = None

    def acquire(self) -> bool:
        """True if this process is the only demo on the home; False if another holds it."""
        try:
            handle = self.path.open("ab")
        except OSError:
            return True  # cannot tell (read-only home): say nothing
        try:
            fcntl.flock(handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            return False
        self._handle = handle
        return True

    def release(self) -> None:
        if self._handle is not None:
            with contextlib.suppress(OSError):
                fcntl.flock(self._handle.fileno(), fcntl.LOCK_UN)
            self._handle.close()
            self._handle = None


def shared_home_warning(home: Path) -> str:
    return (
        f"cyborg demo: warning: another demo is running on {home}; both use its motivator "
        "database, so neither run repeats under its seed (give this one --home DIR)"
    )


__all__ = [
    "HomeLock",
    "check_output",
    "guarded_output",
    "in_use",
    "looks_like",
    "open_log",
    "refuse_live",
    "shared_home_warning",
]
