"""ISO 8601 times as a person writes them for the schedule: 24:00, offsets, the limits."""

from __future__ import annotations

import datetime as _dt
import re

from cyborg.errors import CyborgError

_HOUR_24 = re.compile(r"(\d{4}-\d{2}-\d{2})[T ]24:00(?::00(?:[.,]0+)?)?(?=$|[Zz+-])")
"""ISO 8601's end of day: 2026-12-14T24:00 is 2026-12-15T00:00."""


def _parse_iso(text: str) -> tuple[_dt.datetime, bool]:
    """The time as written (maybe aware) and whether it was a 24:00 (add one day)."""
    raw = text.strip()
    end_of_day = _HOUR_24.match(raw)
    if end_of_day is not None:
        raw = end_of_day.group(1) + "T00:00" + raw[end_of_day.end() :]
    try:
        return _dt.datetime.fromisoformat(raw), end_of_day is not None
    except ValueError as exc:
        if str(exc).startswith("Invalid isoformat"):
            raise CyborgError(f"{text!r} is not an ISO 8601 time (e.g. 2026-12-14T15:00)") from exc
        raise CyborgError(f"{text!r} is not a valid time: {exc}") from exc


def parse_time(text: str | _dt.datetime) -> _dt.datetime:
    """An ISO 8601 time as a naive local datetime (aware times are converted)."""
    if isinstance(text, _dt.datetime):
        when, end_of_day = text, False
    else:
        when, end_of_day = _parse_iso(text)
    try:
        if end_of_day:
            when += _dt.timedelta(days=1)
        if when.tzinfo is not None:
            when = when.astimezone().replace(tzinfo=None)
    except (OverflowError, OSError, ValueError) as exc:
        raise CyborgError(
            f"{text!r} is out of range: in local time it must fall within the years 1 to 9999"
        ) from exc
    return when


def utc_offset(text: str) -> _dt.timedelta | None:
    """The UTC offset written in an ISO time (None when naive or not a time)."""
    try:
        return _parse_iso(text)[0].utcoffset()
    except CyborgError:
        return None
