"""Telling the time and the day, from the node's clock (simulated time in the embedded
system and in tests, the computer's clock on a robot).

The navigation module keeps the calendar, so it is the one that knows what time it
is; the sentences ('It is TIME.', 'Today is DATE.') are in its database, where an
operator can change them.
"""

from __future__ import annotations

import datetime as _dt

TIME_SLOT = "TIME"
DATE_SLOT = "DATE"


def spoken_time(now: _dt.datetime) -> str:
    """The time as a person says it: '3:05 in the afternoon', '9 o'clock in the morning',
    'noon', 'midnight'."""
    hour, minute = now.hour, now.minute
    if minute == 0 and hour in (0, 12):
        return "midnight" if hour == 0 else "noon"
    if hour < 12:
        part = "in the morning"
    elif hour < 18:
        part = "in the afternoon"
    elif hour < 22:
        part = "in the evening"
    else:
        part = "at night"
    clock = hour % 12 or 12
    said = f"{clock} o'clock" if minute == 0 else f"{clock}:{minute:02d}"
    return f"{said} {part}"


def spoken_date(now: _dt.datetime) -> str:
    """The day as a person says it: 'Monday, 14 December'."""
    return f"{now:%A}, {now.day} {now:%B}"


def tell(sentence: str, now: _dt.datetime) -> str:
    """`sentence` with TIME and DATE replaced by the time and day of `now`."""
    return sentence.replace(TIME_SLOT, spoken_time(now)).replace(DATE_SLOT, spoken_date(now))
