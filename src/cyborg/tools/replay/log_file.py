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
from pathlib import Path
from typing import Any

from cyborg.errors import CyborgError
from cyborg.nesting import MAX_DEPTH, json_too_deep

MAX_BYTES = 512 * 1024 * 1024


def read_log(path: str | Path) -> list[dict[str, Any]]:
    """The records of `path` in file order; CyborgError (file:line) for a broken one."""
    file = Path(path)
    try:
        size = file.stat().st_size
    except FileNotFoundError:
        raise CyborgError(f"{file}: no such log file") from None
    except OSError as exc:
        raise CyborgError(f"{file}: cannot read the log: {exc.strerror or exc}") from None
    if file.is_dir():
        raise CyborgError(f"{file} is a folder: give the .jsonl file that --log wrote")
    if size > MAX_BYTES:
        raise CyborgError(f"{file}: {size} bytes is over the {MAX_BYTES} bytes a replay reads")
    records: list[dict[str, Any]] = []
    try:
        with file.open(encoding="utf-8") as lines:
            for number, line in enumerate(lines, 1):
                if line.strip():
                    records.append(_record(file, number, line))
    except UnicodeDecodeError:
        raise CyborgError(f"{file}: not a text file (a --log file is JSON lines)") from None
    except OSError as exc:
        raise CyborgError(f"{file}: cannot read the log: {exc.strerror or exc}") from None
    if not records:
        raise CyborgError(f"{file}: the log has no records")
    return records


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


def start_epoch(records: list[dict[str, Any]]) -> float:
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
