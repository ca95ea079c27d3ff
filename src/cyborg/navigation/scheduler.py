"""The schedule: which calendar event is running, and when to ask to go there.

`Scheduler.check` is pure logic on a given time and position; the navigation
node calls it periodically and emits `navigation_scheduler` when it says so.
Rules: an occurrence of a calendar event that is running, not ignored, and
whose place the robot is not at gives one emission; another one only after the
robot was at the place and got pulled away (scenario C), or when the last one
was not taken by the controller (no state change with that event) within
`retry_after` seconds. Emissions happen only in `ready_states` (idle), where
the event is a valid transition, and not within `stay` seconds of the end of a
trip (`arrived`): the robot stays with the visitor it just brought, as the
motivator's courtesy makes it stay for its own ideas. The calendar does
not override the stay: an event lasts minutes, so going 20 s later costs little,
while leaving 0.6 s after "Here we are" walks away from the visitor's "thank you".
"""

from __future__ import annotations

import datetime as _dt
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from cyborg.motivator.courtesy import STAY
from cyborg.navigation.models import CalendarEvent, Location

EVENT = "navigation_scheduler"
EVENTS = frozenset({EVENT, "navigation_schedualer"})
"""EVENT and the original controller's spelling of it (the thesis profile sends that)."""


@dataclass(frozen=True, slots=True)
class Occurrence:
    event: CalendarEvent
    start: _dt.datetime
    end: _dt.datetime

    @property
    def key(self) -> tuple[int, str]:
        return (self.event.id, self.start.isoformat())


def _recurs_on(event: CalendarEvent, day: _dt.date) -> bool:
    if day < event.start.date():
        return False
    if event.recurrence is None:
        return day == event.start.date()
    if event.recurrence == "daily":
        return True
    if event.recurrence == "weekdays":
        return day.weekday() < 5
    if event.recurrence == "weekly":
        return day.weekday() == event.start.weekday()
    return False


def occurrence_at(event: CalendarEvent, when: _dt.datetime) -> Occurrence | None:
    """The occurrence of `event` running at `when` (start inclusive, end exclusive)."""
    duration = event.end - event.start
    for back in range(duration.days + 2):
        day = when.date() - _dt.timedelta(days=back)
        if not _recurs_on(event, day):
            continue
        start = _dt.datetime.combine(day, event.start.time())
        if start <= when < start + duration:
            return Occurrence(event, start, start + duration)
    return None


def running(events: Iterable[CalendarEvent], when: _dt.datetime) -> list[Occurrence]:
    """Occurrences running at `when`, most recently started first; ignored events skipped."""
    found = [occ for e in events if not e.ignore if (occ := occurrence_at(e, when)) is not None]
    return sorted(found, key=lambda o: (o.start, o.event.id), reverse=True)


@dataclass
class _Track:
    emitted_at: float | None = None
    taken: bool = False
    was_there: bool = False


@dataclass(frozen=True, slots=True)
class Emission:
    occurrence: Occurrence
    place: Location
    reason: str


@dataclass
class Scheduler:
    tolerance: float = 1.0
    """metres: closer than this to a place counts as being there"""
    retry_after: float = 30.0
    ready_states: frozenset[str] = frozenset({"idle"})
    stay: float = STAY
    """seconds after a trip ended in which nothing is emitted (the courtesy's stay)"""
    _arrived_at: float = -math.inf
    _tracks: dict[tuple[int, str], _Track] = field(default_factory=dict)
    _last: tuple[int, str] | None = None

    def check(
        self,
        when: _dt.datetime,
        now: float,
        position: tuple[float, float] | None,
        state: str,
        events: Sequence[CalendarEvent],
        places: Sequence[Location],
    ) -> Emission | None:
        """The emission due now, if any (and remember it)."""
        by_name = {p.name.casefold(): p for p in places}
        current = running(events, when)
        live = {occ.key for occ in current}
        self._tracks = {k: v for k, v in self._tracks.items() if k in live}
        due: Emission | None = None
        for occ in current:
            place = by_name.get(occ.event.location.casefold())
            if place is None:
                continue
            track = self._tracks.setdefault(occ.key, _Track())
            if position is not None and math.dist(position, (place.x, place.y)) <= self.tolerance:
                track.was_there = True
                continue
            if track.emitted_at is None:
                reason = "started"
            elif track.was_there:
                reason = "pulled away"
            elif not track.taken and now - track.emitted_at >= self.retry_after:
                reason = "not taken, retrying"
            else:
                continue
            staying = now - self._arrived_at < self.stay
            if due is None and state in self.ready_states and not staying:
                due = Emission(occ, place, reason)
        if due is not None:
            track = self._tracks[due.occurrence.key]
            track.emitted_at, track.taken, track.was_there = now, False, False
            self._last = due.occurrence.key
        return due

    def arrived(self, now: float) -> None:
        """A trip ended (navigation_talking -> idle) at node time `now`: the stay begins."""
        self._arrived_at = now

    def taken(self) -> None:
        """The controller changed state on the last emission."""
        if self._last is not None and self._last in self._tracks:
            self._tracks[self._last].taken = True
