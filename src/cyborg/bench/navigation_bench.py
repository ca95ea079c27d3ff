"""Benchmarks of the navigation module (they measure, never assert)."""

from __future__ import annotations

import datetime as dt
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from cyborg.bench.registry import Figure, benchmark
from cyborg.navigation.database import NavigationDatabase
from cyborg.navigation.scheduler import Scheduler
from cyborg.navigation.understanding import understand

PHRASES = (
    "could you please take me to the cafeteria?",
    "where's the infromation desk",
    "what do you think of el6",
    "hello, how are you today?",
    "go to entrance 2",
)


def _per_call_us(fn: Callable[[], object], repeats: int) -> tuple[float, float]:
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append((time.perf_counter() - start) * 1e6)
    samples.sort()
    return statistics.median(samples), samples[int(0.99 * (len(samples) - 1))]


@benchmark("navigation")
def navigation_bench(quick: bool) -> list[Figure]:
    repeats = 200 if quick else 2000
    with tempfile.TemporaryDirectory() as folder:
        db = NavigationDatabase(Path(folder) / "navigation.db")
        places = db.locations()
        index = iter(range(10**9))

        def parse() -> None:
            understand(PHRASES[next(index) % len(PHRASES)], places, expecting_answer=True)

        parse_median, parse_p99 = _per_call_us(parse, repeats)
        many = [*places]
        for i in range(100 - len(places)):
            many.append(db.add_location(f"room {i}", i, i, aliases=[f"r {i}"]))
        parse100_median, _ = _per_call_us(
            lambda: understand("please take me to room 42", many), max(20, repeats // 10)
        )
        read_median, _ = _per_call_us(db.locations, repeats)
        for i in range(50):
            db.add_event(f"room {i}", "2026-12-14T09:00", "2026-12-14T10:00", "daily")
        events = db.calendar_events()
        scheduler = Scheduler()
        when = dt.datetime(2026, 12, 20, 9, 30)
        check_median, _ = _per_call_us(
            lambda: scheduler.check(when, 0.0, (0.0, 0.0), "navigation_moving", events, many),
            repeats,
        )
        written = iter(range(10**9))  # each a new sentence: identical ones are refused
        write_median, _ = _per_call_us(
            lambda: db.add_sentence(f"The LOCATION is fine ({next(written)}).", "opinion"),
            max(20, repeats // 10),
        )
        db.close()
    return [
        Figure("navigation.understand_median_us", parse_median, "us", "9 default places"),
        Figure("navigation.understand_p99_us", parse_p99, "us", "9 default places"),
        Figure("navigation.understand_100_places_us", parse100_median, "us", "200 names"),
        Figure("navigation.db_read_places_us", read_median, "us", "100 places with aliases"),
        Figure("navigation.db_write_us", write_median, "us", "one committed transaction (WAL)"),
        Figure("navigation.schedule_check_us", check_median, "us", "50 daily events"),
    ]
