"""Reading a `--log` file (JSON lines from `cyborg.launch.recorder`) back.

Every line must be a JSON object with a number `t` (seconds since the run
started) and a text `kind`; anything else is one error naming the file and
the line. Kinds this reader does not know are kept (a newer recorder may add
kinds) and simply not shown.
"""

from __future__ import annotations

import datetime as dt
import json
import math
import os
import stat
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any, TextIO, overload

from cyborg.errors import CyborgError
from cyborg.nesting import MAX_DEPTH, json_too_deep

MAX_BYTES = 512 * 1024 * 1024


class LogRecords(Sequence[dict[str, Any]]):
    """The records of a log, kept as their JSON lines and parsed again when read.

    A parsed record takes about six or seven times its line (a 100 MB log needed
    723 MB), and hundreds of thousands of dicts give the garbage collector much to
    walk (a far seek in a 73 MB log took 1-8 s with them, 0.06-0.2 s without). A line
    is one object, which the collector does not track. Reading a record parses its
    line (a few microseconds); each record returned is a new dict, so a reader may
    keep or change it.
    """

    def __init__(self, lines: list[str]) -> None:
        self._lines = lines

    def __len__(self) -> int:
        return len(self._lines)

    @overload
    def __getitem__(self, index: int) -> dict[str, Any]: ...

    @overload
    def __getitem__(self, index: slice) -> list[dict[str, Any]]: ...

    def __getitem__(self, index: int | slice) -> dict[str, Any] | list[dict[str, Any]]:
        if isinstance(index, slice):
            return [json.loads(line) for line in self._lines[index]]
        record: dict[str, Any] = json.loads(self._lines[index])
        return record

    def __iter__(self) -> Iterator[dict[str, Any]]:
        return (json.loads(line) for line in self._lines)

    def reordered(self, order: Sequence[int]) -> LogRecords:
        """The records in `order` (a permutation of their indices)."""
        return LogRecords([self._lines[i] for i in order])


def read_log(path: str | Path, warn: Callable[[str], None] | None = None) -> LogRecords:
    """The records of `path` in file order; CyborgError (file:line) for a broken one.

    A last line without its newline that is not a record is the one a run was writing
    when it stopped (a full disk, a kill): the complete lines before it are read and
    `warn` is told about it. Only a regular file is read, and never more than
    `MAX_BYTES` of it (a device or a pipe has no end to check beforehand).
    """
    file = Path(path)
    handle = _open_regular(file)
    records: list[str] = []
    try:
        with handle:
            if os.fstat(handle.fileno()).st_size > MAX_BYTES:
                raise CyborgError(_too_big(file))
            read = 0
            for number, line in enumerate(handle, 1):
                read += len(line)
                if read > MAX_BYTES:  # it grew while read
                    raise CyborgError(_too_big(file))
                if not line.strip():
                    continue
                if not line.endswith("\n") and not _complete(line):
                    if warn is not None:
                        warn(
                            f"{file}:{number}: the last line is cut ({len(line)} characters, "
                            "no end: the run stopped while writing it); the "
                            f"{len(records)} complete records before it are replayed"
                        )
                    break
                _record(file, number, line)  # checked now; kept as its line
                records.append(line)
    except UnicodeDecodeError:
        raise CyborgError(f"{file}: not a text file (a --log file is JSON lines)") from None
    except OSError as exc:
        raise CyborgError(f"{file}: cannot read the log: {exc.strerror or exc}") from None
    if not records:
        raise CyborgError(f"{file}: the log has no records")
    return LogRecords(records)


def _open_regular(file: Path) -> TextIO:
    """`file` open for reading if it is a regular file (opened without blocking: a FIFO
    is refused, not waited on)."""
    try:
        fd = os.open(file, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except FileNotFoundError:
        raise CyborgError(f"{file}: no such log file") from None
    except OSError as exc:
        raise CyborgError(f"{file}: cannot read the log: {exc.strerror or exc}") from None
    mode = os.fstat(fd).st_mode
    if not stat.S_ISREG(mode):
        os.close(fd)
        if stat.S_ISDIR(mode):
            raise CyborgError(f"{file} is a folder: give the .jsonl file that --log wrote")
        raise CyborgError(
            f"{file} is not a regular file (a pipe or a device): give the .jsonl file that "
            "--log wrote"
        )
    os.set_blocking(fd, True)
    return os.fdopen(fd, encoding="utf-8")


def _too_big(file: Path) -> str:
    return f"{file}: over the {MAX_BYTES // 2**20} MB a replay reads"


def _complete(line: str) -> bool:
    """Whether a last line without its newline is still a whole JSON value."""
    if json_too_deep(line):
        return True  # not cut: refused as too deep by `_record`
    try:
        json.loads(line)
    except ValueError:
        return False
    return True


def _record(file: Path, number: int, line: str) -> dict[str, Any]:
    if json_too_deep(line):  # json.loads would recurse into a RecursionError
        raise CyborgError(f"{file}:{number}: nested deeper than {MAX_DEPTH} levels: not a record")
    try:
        record = json.loads(line)
    except ValueError:
        raise CyborgError(f"{file}:{number}: not a JSON record: {line.strip()[:60]!r}") from None
    if not isinstance(record, dict):
        raise CyborgError(f"{file}:{number}: a record must be a JSON object")
    t = record.get("t")
    if isinstance(t, bool) or not isinstance(t, int | float) or not math.isfinite(t):
        raise CyborgError(f"{file}:{number}: the record has no time 't' (seconds since the start)")
    if not isinstance(record.get("kind"), str):
        raise CyborgError(f"{file}:{number}: the record has no 'kind'")
    return record


def start_epoch(records: Sequence[dict[str, Any]]) -> float:
    """The clock time (seconds since the epoch) at `t` = 0: from a decision's exact stamp
    when there is one, else from the first record's `time` (whole seconds)."""
    for record in records:
        stamp = record.get("stamp")
        if record.get("kind") == "decision" and isinstance(stamp, int | float):
            return float(stamp) - float(record["t"])
    for record in records:
        text = record.get("time")
        if isinstance(text, str):
            try:
                return dt.datetime.fromisoformat(text).timestamp() - float(record["t"])
            except ValueError:
                continue
    return 0.0
