"""The navigation database: defaults, validation, migration, concurrency, locks, damage."""

from __future__ import annotations

import math
import sqlite3
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from cyborg.errors import CyborgError
from cyborg.maps import arnl_map
from cyborg.navigation.database import MIGRATIONS, SCHEMA_VERSION, NavigationDatabase
from cyborg.navigation.defaults import PLACES
from cyborg.navigation.map_places import DEFAULT_MAP

DEFAULT_NAMES = {p.name for p in PLACES}


def test_created_with_defaults(db: NavigationDatabase) -> None:
    assert db.created
    assert {p.name for p in db.locations()} == DEFAULT_NAMES
    assert db.location("EL6") is not None and db.location("el 6").name == "el6"  # type: ignore[union-attr]
    assert db.sentences("show_way")
    assert db.schema_version() == SCHEMA_VERSION
    mode = sqlite3.connect(db.path).execute("PRAGMA journal_mode").fetchone()[0]
    assert mode == "wal"


def test_default_places_follow_the_default_map(db: NavigationDatabase) -> None:
    assert DEFAULT_MAP.exists(), "the default map ships with the package"
    goals = {(g.internal_name or g.label): g for g in arnl_map.read_map(DEFAULT_MAP).goals()}
    assert db.defaults_from_map
    for place in db.locations():
        goal = goals[place.name]
        assert (place.x, place.y) == pytest.approx((goal.x / 1000, goal.y / 1000))


def test_reopening_keeps_edits(tmp_path: Path) -> None:
    with NavigationDatabase(tmp_path / "n.db") as db:
        db.add_location("roof", 1.5, -2.0, 45, True, 0.4, ["terrace"])
        db.remove_location("elevator")
    with NavigationDatabase(tmp_path / "n.db") as db:
        assert not db.created
        roof = db.location("terrace")
        assert roof is not None and (roof.x, roof.y, roof.heading, roof.crowded) == (
            1.5,
            -2.0,
            45,
            True,
        )
        assert db.location("elevator") is None


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"name": "x", "x": math.nan, "y": 0}, "finite"),
        ({"name": "x", "x": 0, "y": math.inf}, "finite"),
        ({"name": " ", "x": 0, "y": 0}, "name"),
        ({"name": "x", "x": 0, "y": 0, "pleasantness": 2}, "pleasantness"),
        ({"name": "Cafeteria", "x": 0, "y": 0}, "already exists"),
        ({"name": "x", "x": 0, "y": 0, "aliases": ["el 6"]}, "another place"),
        ({"name": "lift", "x": 0, "y": 0}, "alias"),
    ],
)
def test_bad_places_are_refused_and_change_nothing(
    db: NavigationDatabase, kwargs: dict[str, object], message: str
) -> None:
    before = db.locations()
    with pytest.raises(CyborgError, match=message):
        db.add_location(**kwargs)  # type: ignore[arg-type]
    assert db.locations() == before


def test_calendar_validation(db: NavigationDatabase) -> None:
    with pytest.raises(CyborgError, match="ISO 8601"):
        db.add_event("cafeteria", "tomorrow", "2026-12-14T16:00")
    with pytest.raises(CyborgError, match="end after"):
        db.add_event("cafeteria", "2026-12-14T16:00", "2026-12-14T15:00")
    with pytest.raises(CyborgError, match="recurrence"):
        db.add_event("cafeteria", "2026-12-14T15:00", "2026-12-14T16:00", "hourly")
    with pytest.raises(CyborgError, match="no place"):
        db.add_event("moon", "2026-12-14T15:00", "2026-12-14T16:00")
    event = db.add_event("cafe", "2026-12-14T15:00+00:00", "2026-12-14T16:00+00:00", "weekdays")
    assert event.location == "cafeteria" and event.start.tzinfo is None
    with pytest.raises(CyborgError, match="calendar event"):
        db.remove_location("cafeteria")
    db.set_event_ignored(event.id, True)
    assert db.calendar_events()[0].ignore
    db.remove_location("cafeteria", force=True)
    assert db.calendar_events() == []


def test_sentences(db: NavigationDatabase) -> None:
    with pytest.raises(CyborgError, match="purpose"):
        db.add_sentence("Hi LOCATION", "greeting")
    with pytest.raises(CyborgError, match="emotion"):
        db.add_sentence("Hi LOCATION", "opinion", "grumpy")
    added = db.add_sentence("The LOCATION smells of coffee.", "opinion", "curious")
    assert added in db.sentences("opinion")
    db.remove_sentence(added.id)
    assert added not in db.sentences()
    with pytest.raises(CyborgError):
        db.remove_sentence(added.id)


def test_migration_from_the_first_schema(tmp_path: Path) -> None:
    path = tmp_path / "old.db"
    conn = sqlite3.connect(path)
    conn.executescript(MIGRATIONS[0])
    conn.execute(
        "INSERT INTO locations (name, x, y, heading, crowded, pleasantness) "
        "VALUES ('cafeteria', 1, 2, 3, 1, 0.5)"
    )
    conn.execute(
        "INSERT INTO calendar (location_id, start, end, ignore) "
        "VALUES (1, '2026-12-14T15:00:00', '2026-12-14T15:59:00', 0)"
    )
    conn.execute(
        "INSERT INTO sentences (text, purpose, emotion) VALUES ('I hate the LOCATION', "
        "'opinion', 'angry')"
    )
    conn.commit()  # user_version stays 0: the thesis's file carries no version
    conn.close()
    with NavigationDatabase(path) as db:
        assert db.schema_version() == SCHEMA_VERSION
        assert not db.created
        assert [(p.name, p.x, p.y, p.aliases) for p in db.locations()] == [("cafeteria", 1, 2, ())]
        (event,) = db.calendar_events()
        assert event.recurrence is None and event.location == "cafeteria"
        assert [s.text for s in db.sentences()] == ["I hate the LOCATION"]
        db.add_location("el6", 0, 0, aliases=["el 6"])  # the new table works
        assert db.location("el 6") is not None


def test_a_newer_schema_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "new.db"
    NavigationDatabase(path).close()
    conn = sqlite3.connect(path)
    conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION + 1}")
    conn.close()
    with pytest.raises(CyborgError, match="newer"):
        NavigationDatabase(path)


def test_a_corrupt_file_is_reported_and_left_untouched(tmp_path: Path) -> None:
    path = tmp_path / "navigation.db"
    path.write_bytes(b"this is my shopping list, not a database\n" * 20)
    before = path.read_bytes()
    with pytest.raises(CyborgError, match="damaged"):
        NavigationDatabase(path)
    assert path.read_bytes() == before


def test_a_damaged_database_is_reported(tmp_path: Path) -> None:
    path = tmp_path / "navigation.db"
    with NavigationDatabase(path) as db:
        for i in range(200):
            db.add_sentence(f"Sentence number {i} about the LOCATION " + "x" * 200, "opinion")
    conn = sqlite3.connect(path)
    conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    conn.close()
    data = bytearray(path.read_bytes())
    page = 4096
    data[page * 2 : page * 4] = b"\xff" * (page * 2)  # wreck some pages, keep the header
    path.write_bytes(bytes(data))
    with pytest.raises(CyborgError, match="damaged"):
        NavigationDatabase(path).sentences()


def test_a_locked_file_gives_a_clear_error_and_loses_nothing(tmp_path: Path) -> None:
    path = tmp_path / "navigation.db"
    db = NavigationDatabase(path, timeout=0.2)
    other = sqlite3.connect(path, isolation_level=None)
    other.execute("BEGIN EXCLUSIVE")
    other.execute("INSERT INTO locations (name, x, y) VALUES ('other program', 0, 0)")
    with pytest.raises(CyborgError, match="locked"):
        db.add_location("mine", 1, 1)
    assert "other program" not in {p.name for p in db.locations()}  # readers go on (WAL)
    other.execute("COMMIT")
    other.close()
    db.add_location("mine", 1, 1)
    names = {p.name for p in db.locations()}
    assert {"mine", "other program"} <= names
    db.close()


WRITER = textwrap.dedent(
    """
    import sys
    import time
    from cyborg.navigation.database import NavigationDatabase
    db = NavigationDatabase(sys.argv[1], timeout=10)
    for i in range(int(sys.argv[2])):
        db.add_location(f"room {i}", i, -i, aliases=[f"r{i}"])
        db.add_event(f"room {i}", "2026-12-14T15:00", "2026-12-14T16:00")
        time.sleep(0.01)
    db.close()
    """
)


def test_a_concurrent_edit_from_another_process(tmp_path: Path) -> None:
    path = tmp_path / "navigation.db"
    db = NavigationDatabase(path, timeout=10)
    count = 40
    writer = subprocess.Popen([sys.executable, "-c", WRITER, str(path), str(count)])
    seen = []
    try:
        while writer.poll() is None:
            places = db.locations()
            rooms = {p.name: p for p in places if p.name.startswith("room ")}
            # every snapshot is consistent: each room has its alias and coordinates
            for name, place in rooms.items():
                i = int(name.split()[1])
                assert place.aliases == (f"r{i}",) and (place.x, place.y) == (i, -i)
            events = db.calendar_events()
            assert {e.location for e in events} <= set(rooms) | {p.name for p in db.locations()}
            seen.append(len(rooms))
            db.add_sentence(f"reader was here {len(seen)}", "opinion")  # we write too
    finally:
        writer.wait(timeout=60)
    assert writer.returncode == 0
    assert seen == sorted(seen)  # never goes back
    assert len(set(seen)) > 5  # the reads really overlapped the writes
    assert len([p for p in db.locations() if p.name.startswith("room ")]) == count
    assert len(db.calendar_events()) == count
    assert len([s for s in db.sentences() if s.text.startswith("reader")]) == len(seen)
    db.close()
