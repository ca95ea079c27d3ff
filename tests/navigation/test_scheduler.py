"""The schedule on simulated time: start, end, recurrence, pulled away and back."""

from __future__ import annotations

import datetime as dt

from cyborg.navigation.models import CalendarEvent, Location
from cyborg.navigation.scheduler import Scheduler, occurrence_at, running

CAFE = Location(1, "cafeteria", 10.0, 0.0)
EL6 = Location(2, "el6", 30.0, 0.0)
PLACES = [CAFE, EL6]
MONDAY = dt.datetime(2026, 12, 14)  # a Monday


def event(
    start: str,
    end: str,
    recurrence: str | None = None,
    ignore: bool = False,
    location: str = "cafeteria",
    id: int = 1,
) -> CalendarEvent:
    return CalendarEvent(
        id,
        location,
        dt.datetime.fromisoformat(start),
        dt.datetime.fromisoformat(end),
        recurrence,
        ignore,
    )


ONCE = event("2026-12-14T15:00", "2026-12-14T15:59")


def at(hh_mm: str, day: dt.datetime = MONDAY) -> dt.datetime:
    hour, minute = map(int, hh_mm.split(":"))
    return day.replace(hour=hour, minute=minute)


def test_running_between_start_and_end_only() -> None:
    assert occurrence_at(ONCE, at("14:59")) is None
    assert occurrence_at(ONCE, at("15:00")) is not None
    assert occurrence_at(ONCE, at("15:29")) is not None
    assert occurrence_at(ONCE, at("15:59")) is None  # the end is exclusive
    assert occurrence_at(ONCE, at("15:29") + dt.timedelta(days=1)) is None


def test_recurrences() -> None:
    daily = event("2026-12-14T15:00", "2026-12-14T16:00", "daily")
    weekdays = event("2026-12-14T15:00", "2026-12-14T16:00", "weekdays")
    weekly = event("2026-12-14T15:00", "2026-12-14T16:00", "weekly")
    for days, d, wd, wk in [
        (-1, False, False, False),  # before the first occurrence
        (0, True, True, True),  # Monday
        (1, True, True, False),  # Tuesday
        (5, True, False, False),  # Saturday
        (6, True, False, False),  # Sunday
        (7, True, True, True),  # next Monday
    ]:
        when = at("15:30") + dt.timedelta(days=days)
        assert (occurrence_at(daily, when) is not None) == d, days
        assert (occurrence_at(weekdays, when) is not None) == wd, days
        assert (occurrence_at(weekly, when) is not None) == wk, days
    occ = occurrence_at(weekly, at("15:30") + dt.timedelta(days=14))
    assert occ is not None and occ.start == at("15:00") + dt.timedelta(days=14)


def test_an_occurrence_across_midnight() -> None:
    night = event("2026-12-14T23:00", "2026-12-15T01:00", "daily")
    assert occurrence_at(night, at("00:30", MONDAY + dt.timedelta(days=2))) is not None
    assert occurrence_at(night, at("01:30", MONDAY + dt.timedelta(days=2))) is None


def test_ignored_events_do_not_run() -> None:
    assert running([event("2026-12-14T15:00", "2026-12-14T16:00", ignore=True)], at("15:30")) == []


class Sim:
    """Simulated time and position around a scheduler."""

    def __init__(self, *events: CalendarEvent) -> None:
        self.scheduler = Scheduler(tolerance=1.0, retry_after=30.0)
        self.events = list(events)
        self.when = at("14:50")
        self.seconds = 0.0
        self.position: tuple[float, float] | None = (30.0, 0.0)
        self.state = "idle"

    def step(self, seconds: float = 5.0) -> str | None:
        self.when += dt.timedelta(seconds=seconds)
        self.seconds += seconds
        due = self.scheduler.check(
            self.when, self.seconds, self.position, self.state, self.events, PLACES
        )
        return None if due is None else due.place.name

    def run(self, seconds: float) -> list[str]:
        out = []
        for _ in range(int(seconds / 5)):
            name = self.step()
            if name is not None:
                out.append(name)
        return out


def test_once_per_event_then_again_when_pulled_away() -> None:
    sim = Sim(ONCE)
    assert sim.run(9 * 60) == []  # 14:50 .. 14:59: not yet
    assert sim.run(55) == []
    assert sim.step() == "cafeteria"  # starts at 15:00
    assert sim.when == at("15:00")
    sim.scheduler.taken()
    sim.state = "navigation_moving"
    assert sim.run(60) == []
    sim.position = (10.2, 0.0)  # arrived
    sim.state = "idle"
    assert sim.run(5 * 60) == []
    sim.position = (30.0, 0.0)  # a user took it to el6 (scenario C)
    sim.state = "navigation_moving"
    assert sim.run(60) == []  # only in idle
    sim.state = "idle"
    assert sim.step() == "cafeteria"  # sent back
    sim.scheduler.taken()
    sim.position = (10.0, 0.0)
    assert sim.run(60 * 60) == []  # ends at 15:59


def test_the_schedule_waits_for_the_stay_after_a_trip() -> None:
    """Scenario C's way back waited 0.6 s after "Here we are": the stay holds for the
    schedule too (issue 28: it stays with its visitor)."""
    sim = Sim(ONCE)
    sim.run(10 * 60)
    sim.scheduler.taken()
    sim.position = (10.0, 0.0)  # at the cafeteria
    sim.run(60)
    sim.position = (30.0, 0.0)  # a visitor took it to el6, it arrived just now
    sim.scheduler.arrived(sim.seconds)
    assert sim.run(15) == []  # staying with the visitor
    assert sim.run(10) == ["cafeteria"]  # then back to the calendar's place


def test_not_taken_is_retried() -> None:
    sim = Sim(ONCE)
    sim.when = at("15:00")
    assert sim.step() == "cafeteria"
    assert sim.run(25) == []
    assert sim.run(10) == ["cafeteria"]  # 30 s later the controller still has not taken it


def test_taken_but_refused_is_not_repeated() -> None:
    sim = Sim(ONCE)
    sim.when = at("15:00")
    assert sim.step() == "cafeteria"
    sim.scheduler.taken()  # planning chose elsewhere (angry): once per event
    assert sim.run(30 * 60) == []


def test_already_there_gives_nothing_until_pulled_away() -> None:
    sim = Sim(ONCE)
    sim.position = (10.0, 0.5)
    sim.when = at("15:00")
    assert sim.run(10 * 60) == []
    sim.position = (20.0, 0.0)
    assert sim.step() == "cafeteria"


def test_unknown_position_counts_as_away() -> None:
    sim = Sim(ONCE)
    sim.position = None
    sim.when = at("15:10")
    assert sim.step() == "cafeteria"


def test_every_day_of_a_recurring_event() -> None:
    sim = Sim(event("2026-12-14T15:00", "2026-12-14T15:30", "weekdays"))
    emitted = []
    for day in range(7):
        sim.when = at("15:05") + dt.timedelta(days=day)
        name = sim.step()
        sim.scheduler.taken()
        emitted.append(name)
    assert emitted == ["cafeteria"] * 5 + [None, None]


def test_the_newest_running_event_wins() -> None:
    sim = Sim(ONCE, event("2026-12-14T15:10", "2026-12-14T15:40", location="el6", id=2))
    sim.position = (0.0, 0.0)
    sim.when = at("15:20")
    assert sim.step() == "el6"
