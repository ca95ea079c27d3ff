"""The navigation database: places, calendar events and sentences in SQLite.

Safe while the robot runs and a person edits it with the CLI: WAL lets readers
go on while a writer commits, every write is one `BEGIN IMMEDIATE`
transaction (all or nothing), and readers take a snapshot per call. A locked
file or a damaged one raises `CyborgError` and is never rewritten.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import math
import sqlite3
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path

from cyborg.errors import CyborgError
from cyborg.home import home_dir
from cyborg.navigation.defaults import SENTENCES, default_places
from cyborg.navigation.models import (
    EMOTIONS,
    PURPOSES,
    RECURRENCES,
    CalendarEvent,
    Location,
    Sentence,
)

DB_NAME = "navigation.db"
_SQLITE_MAGIC = b"SQLite format 3\x00"

# Each entry brings the schema from version i to i + 1. Never edit a released one.
MIGRATIONS: tuple[str, ...] = (
    # 1: the thesis's tables
    """
    CREATE TABLE locations (
        id INTEGER PRIMARY KEY,
        name TEXT NOT NULL UNIQUE COLLATE NOCASE,
        x REAL NOT NULL,
        y REAL NOT NULL,
        heading REAL NOT NULL DEFAULT 0,
        crowded INTEGER NOT NULL DEFAULT 0,
        pleasantness REAL NOT NULL DEFAULT 0
    );
    CREATE TABLE calendar (
        id INTEGER PRIMARY KEY,
        location_id INTEGER NOT NULL REFERENCES locations(id) ON DELETE RESTRICT,
        start TEXT NOT NULL,
        end TEXT NOT NULL,
        ignore INTEGER NOT NULL DEFAULT 0
    );
    CREATE TABLE sentences (
        id INTEGER PRIMARY KEY,
        text TEXT NOT NULL,
        purpose TEXT NOT NULL,
        emotion TEXT
    );
    """,
    # 2: aliases and recurring calendar events
    """
    CREATE TABLE location_aliases (
        location_id INTEGER NOT NULL REFERENCES locations(id) ON DELETE CASCADE,
        alias TEXT NOT NULL UNIQUE COLLATE NOCASE
    );
    CREATE INDEX location_aliases_by_location ON location_aliases(location_id);
    ALTER TABLE calendar ADD COLUMN recurrence TEXT;
    """,
)
SCHEMA_VERSION = len(MIGRATIONS)


def default_path() -> Path:
    return home_dir() / DB_NAME


def parse_time(text: str | _dt.datetime) -> _dt.datetime:
    """An ISO 8601 time as a naive local datetime (aware times are converted)."""
    if isinstance(text, _dt.datetime):
        when = text
    else:
        try:
            when = _dt.datetime.fromisoformat(text.strip())
        except ValueError as exc:
            raise CyborgError(f"{text!r} is not an ISO 8601 time (e.g. 2026-12-14T15:00)") from exc
    if when.tzinfo is not None:
        when = when.astimezone().replace(tzinfo=None)
    return when


def _finite(name: str, value: float) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise CyborgError(f"{name} must be a number, got {value!r}") from exc
    if not math.isfinite(number):
        raise CyborgError(f"{name} must be a finite number, got {value!r}")
    return number


class NavigationDatabase:
    """Places, calendar and sentences; one connection, used from one thread."""

    def __init__(self, path: Path | str | None = None, *, timeout: float = 2.0) -> None:
        self.path = Path(path) if path is not None else default_path()
        self.timeout = timeout
        self.created = False
        self.defaults_from_map = False
        self._check_header()
        try:
            self._conn = sqlite3.connect(
                self.path, timeout=timeout, isolation_level=None, check_same_thread=False
            )
        except sqlite3.Error as exc:
            raise CyborgError(f"cannot open the navigation database {self.path}: {exc}") from exc
        try:
            with self._errors():
                self._conn.execute("PRAGMA foreign_keys = ON")
                row = self._conn.execute("PRAGMA quick_check").fetchone()
                if row is None or row[0] != "ok":
                    raise sqlite3.DatabaseError(f"integrity check failed: {row}")
                self._conn.execute("PRAGMA journal_mode = WAL")
                self._migrate()
        except BaseException:
            self._conn.close()
            raise

    # -- opening ---------------------------------------------------------------
    def _check_header(self) -> None:
        """Refuse a file that is not SQLite before sqlite3 may touch it."""
        try:
            with self.path.open("rb") as handle:
                head = handle.read(len(_SQLITE_MAGIC))
        except FileNotFoundError:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            return
        except OSError as exc:
            raise CyborgError(f"cannot read the navigation database {self.path}: {exc}") from exc
        if head and head != _SQLITE_MAGIC:
            raise self._corrupt("not an SQLite database")

    def _corrupt(self, why: object) -> CyborgError:
        return CyborgError(
            f"the navigation database {self.path} is damaged ({why}); it was left untouched: "
            "restore a backup or move it away to start with a fresh one"
        )

    @contextlib.contextmanager
    def _errors(self) -> Iterator[None]:
        try:
            yield
        except CyborgError:
            raise
        except sqlite3.IntegrityError as exc:
            raise CyborgError(f"the navigation database refused the change: {exc}") from exc
        except sqlite3.OperationalError as exc:
            text = str(exc).lower()
            if "locked" in text or "busy" in text:
                raise CyborgError(
                    f"the navigation database {self.path} is locked by another program "
                    f"(waited {self.timeout:g} s); nothing was changed, try again"
                ) from exc
            if "malformed" in text or "not a database" in text:
                raise self._corrupt(exc) from exc
            raise CyborgError(f"navigation database {self.path}: {exc}") from exc
        except sqlite3.ProgrammingError as exc:  # e.g. used after close()
            raise CyborgError(f"navigation database {self.path}: {exc}") from exc
        except sqlite3.DatabaseError as exc:
            raise self._corrupt(exc) from exc

    @contextlib.contextmanager
    def _write(self) -> Iterator[sqlite3.Connection]:
        """One write transaction: committed as a whole or not at all."""
        with self._errors():
            self._conn.execute("BEGIN IMMEDIATE")
            try:
                yield self._conn
                self._conn.execute("COMMIT")
            except BaseException:
                if self._conn.in_transaction:
                    self._conn.execute("ROLLBACK")
                raise

    @contextlib.contextmanager
    def _read(self) -> Iterator[sqlite3.Connection]:
        """A consistent snapshot across several SELECTs."""
        with self._errors():
            self._conn.execute("BEGIN")
            try:
                yield self._conn
            finally:
                self._conn.execute("COMMIT")

    def _migrate(self) -> None:
        version = int(self._conn.execute("PRAGMA user_version").fetchone()[0])
        if version > SCHEMA_VERSION:
            raise CyborgError(
                f"the navigation database {self.path} has schema version {version}, newer than "
                f"this cyborg understands ({SCHEMA_VERSION}); upgrade cyborg"
            )
        if version == SCHEMA_VERSION:
            return
        with self._write() as conn:
            version = int(conn.execute("PRAGMA user_version").fetchone()[0])
            fresh = (
                version == 0
                and not conn.execute(
                    "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'locations'"
                ).fetchone()
            )
            if version == 0 and not fresh:
                version = 1  # the thesis's file carries no version: it is schema 1
            for number in range(version, SCHEMA_VERSION):
                for statement in MIGRATIONS[number].split(";"):
                    if statement.strip():
                        conn.execute(statement)
            conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
            if fresh:
                self._insert_defaults(conn)
                self.created = True

    def _insert_defaults(self, conn: sqlite3.Connection) -> None:
        places, from_map = default_places()
        self.defaults_from_map = from_map
        for place in places:
            self._insert_location(
                conn,
                place.name,
                place.x,
                place.y,
                place.heading,
                place.crowded,
                place.pleasantness,
                place.aliases,
            )
        conn.executemany(
            "INSERT INTO sentences (text, purpose, emotion) VALUES (?, ?, ?)", SENTENCES
        )

    def schema_version(self) -> int:
        with self._errors():
            return int(self._conn.execute("PRAGMA user_version").fetchone()[0])

    def close(self) -> None:
        self._conn.close()

    def __enter__(self) -> NavigationDatabase:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- locations -----------------------------------------------------------
    def locations(self) -> list[Location]:
        with self._read() as conn:
            rows = conn.execute(
                "SELECT id, name, x, y, heading, crowded, pleasantness FROM locations ORDER BY id"
            ).fetchall()
            aliases: dict[int, list[str]] = {}
            for location_id, alias in conn.execute(
                "SELECT location_id, alias FROM location_aliases ORDER BY rowid"
            ):
                aliases.setdefault(location_id, []).append(alias)
        return [
            Location(r[0], r[1], r[2], r[3], r[4], bool(r[5]), r[6], tuple(aliases.get(r[0], ())))
            for r in rows
        ]

    def location(self, name: str) -> Location | None:
        """The place called `name` or with the alias `name` (case-insensitive)."""
        key = name.strip().casefold()
        for place in self.locations():
            if place.name.casefold() == key or key in (a.casefold() for a in place.aliases):
                return place
        return None

    def add_location(
        self,
        name: str,
        x: float,
        y: float,
        heading: float = 0.0,
        crowded: bool = False,
        pleasantness: float = 0.0,
        aliases: Sequence[str] = (),
        *,
        replace: bool = False,
    ) -> Location:
        """Add a place; with `replace`, update an existing one of that name instead
        (its calendar events stay; the aliases given are added)."""
        with self._write() as conn:
            row = conn.execute(
                "SELECT id FROM locations WHERE name = ?", (name.strip(),)
            ).fetchone()
            if row is not None:
                if not replace:
                    raise CyborgError(f"a place called {name.strip()!r} already exists")
                self._update_location(conn, row[0], x, y, heading, crowded, pleasantness, aliases)
            else:
                self._insert_location(conn, name, x, y, heading, crowded, pleasantness, aliases)
        found = self.location(name)
        assert found is not None
        return found

    def _check_location(
        self, name: str, x: float, y: float, heading: float, pleasantness: float
    ) -> tuple[str, float, float, float, float]:
        clean = " ".join(name.split())
        if not clean:
            raise CyborgError("a place needs a name")
        pleasant = _finite("pleasantness", pleasantness)
        if not -1.0 <= pleasant <= 1.0:
            raise CyborgError(f"pleasantness must be within -1..1, got {pleasant:g}")
        return clean, _finite("x", x), _finite("y", y), _finite("heading", heading), pleasant

    def _add_aliases(
        self, conn: sqlite3.Connection, location_id: int, aliases: Iterable[str]
    ) -> None:
        for alias in aliases:
            clean = " ".join(alias.split())
            if not clean:
                continue
            owner = conn.execute(
                "SELECT id FROM locations WHERE name = ? UNION "
                "SELECT location_id FROM location_aliases WHERE alias = ?",
                (clean, clean),
            ).fetchone()
            if owner is not None:
                if owner[0] == location_id:
                    continue
                raise CyborgError(f"the name {clean!r} already belongs to another place")
            conn.execute(
                "INSERT INTO location_aliases (location_id, alias) VALUES (?, ?)",
                (location_id, clean),
            )

    def _insert_location(
        self,
        conn: sqlite3.Connection,
        name: str,
        x: float,
        y: float,
        heading: float,
        crowded: bool,
        pleasantness: float,
        aliases: Iterable[str],
    ) -> None:
        clean, x, y, heading, pleasant = self._check_location(name, x, y, heading, pleasantness)
        if conn.execute("SELECT 1 FROM location_aliases WHERE alias = ?", (clean,)).fetchone():
            raise CyborgError(f"{clean!r} is already an alias of another place")
        cursor = conn.execute(
            "INSERT INTO locations (name, x, y, heading, crowded, pleasantness) "
            "VALUES (?, ?, ?, ?, ?, ?)",
            (clean, x, y, heading, int(bool(crowded)), pleasant),
        )
        assert cursor.lastrowid is not None
        self._add_aliases(conn, cursor.lastrowid, aliases)

    def _update_location(
        self,
        conn: sqlite3.Connection,
        location_id: int,
        x: float,
        y: float,
        heading: float,
        crowded: bool,
        pleasantness: float,
        aliases: Iterable[str],
    ) -> None:
        _, x, y, heading, pleasant = self._check_location("_", x, y, heading, pleasantness)
        conn.execute(
            "UPDATE locations SET x = ?, y = ?, heading = ?, crowded = ?, pleasantness = ? "
            "WHERE id = ?",
            (x, y, heading, int(bool(crowded)), pleasant, location_id),
        )
        self._add_aliases(conn, location_id, aliases)

    def move_location(self, name: str, x: float, y: float, heading: float) -> Location:
        """Set a place's coordinates, keeping everything else (used by import-map)."""
        place = self.location(name)
        if place is None:
            raise CyborgError(f"no place called {name!r}")
        with self._write() as conn:
            conn.execute(
                "UPDATE locations SET x = ?, y = ?, heading = ? WHERE id = ?",
                (_finite("x", x), _finite("y", y), _finite("heading", heading), place.id),
            )
        moved = self.location(place.name)
        assert moved is not None
        return moved

    def remove_location(self, name: str, *, force: bool = False) -> Location:
        """Remove a place; its calendar events too with `force`, else refuse if it has any."""
        with self._write() as conn:
            place = self._find(conn, name)
            used = conn.execute(
                "SELECT COUNT(*) FROM calendar WHERE location_id = ?", (place.id,)
            ).fetchone()[0]
            if used and not force:
                raise CyborgError(
                    f"{place.name!r} has {used} calendar event(s); remove them first or use --force"
                )
            conn.execute("DELETE FROM calendar WHERE location_id = ?", (place.id,))
            conn.execute("DELETE FROM locations WHERE id = ?", (place.id,))
        return place

    def _find(self, conn: sqlite3.Connection, name: str) -> Location:
        row = conn.execute(
            "SELECT id FROM locations WHERE name = ? UNION "
            "SELECT location_id FROM location_aliases WHERE alias = ?",
            (name.strip(), name.strip()),
        ).fetchone()
        if row is None:
            raise CyborgError(f"no place called {name!r}")
        r = conn.execute(
            "SELECT id, name, x, y, heading, crowded, pleasantness FROM locations WHERE id = ?",
            (row[0],),
        ).fetchone()
        return Location(r[0], r[1], r[2], r[3], r[4], bool(r[5]), r[6])

    # -- calendar ------------------------------------------------------------
    def calendar_events(self) -> list[CalendarEvent]:
        with self._read() as conn:
            rows = conn.execute(
                "SELECT c.id, l.name, c.start, c.end, c.recurrence, c.ignore "
                "FROM calendar c JOIN locations l ON l.id = c.location_id ORDER BY c.start, c.id"
            ).fetchall()
        events = []
        for r in rows:
            try:
                events.append(
                    CalendarEvent(r[0], r[1], parse_time(r[2]), parse_time(r[3]), r[4], bool(r[5]))
                )
            except CyborgError:
                continue  # a hand-edited row with a bad time: skipped, the rest still works
        return events

    def add_event(
        self,
        location: str,
        start: str | _dt.datetime,
        end: str | _dt.datetime,
        recurrence: str | None = None,
        ignore: bool = False,
    ) -> CalendarEvent:
        begin, finish = parse_time(start), parse_time(end)
        if finish <= begin:
            raise CyborgError("a calendar event must end after it starts")
        if recurrence in ("", "none"):
            recurrence = None
        if recurrence is not None and recurrence not in RECURRENCES:
            raise CyborgError(
                f"unknown recurrence {recurrence!r}; use one of {', '.join(RECURRENCES)}"
            )
        period = {"daily": 1, "weekdays": 1, "weekly": 7}.get(recurrence or "")
        if period is not None and finish - begin > _dt.timedelta(days=period):
            raise CyborgError(f"a {recurrence} event cannot last longer than {period} day(s)")
        with self._write() as conn:
            place = self._find(conn, location)
            cursor = conn.execute(
                "INSERT INTO calendar (location_id, start, end, recurrence, ignore) "
                "VALUES (?, ?, ?, ?, ?)",
                (place.id, begin.isoformat(), finish.isoformat(), recurrence, int(bool(ignore))),
            )
            event_id = cursor.lastrowid
        assert event_id is not None
        return CalendarEvent(event_id, place.name, begin, finish, recurrence, bool(ignore))

    def remove_event(self, event_id: int) -> None:
        with self._write() as conn:
            if conn.execute("DELETE FROM calendar WHERE id = ?", (int(event_id),)).rowcount == 0:
                raise CyborgError(f"no calendar event with id {event_id}")

    def set_event_ignored(self, event_id: int, ignore: bool) -> None:
        with self._write() as conn:
            cursor = conn.execute(
                "UPDATE calendar SET ignore = ? WHERE id = ?", (int(bool(ignore)), int(event_id))
            )
            if cursor.rowcount == 0:
                raise CyborgError(f"no calendar event with id {event_id}")

    # -- sentences -----------------------------------------------------------
    def sentences(self, purpose: str | None = None) -> list[Sentence]:
        query = "SELECT id, text, purpose, emotion FROM sentences"
        args: tuple[str, ...] = ()
        if purpose is not None:
            query += " WHERE purpose = ?"
            args = (purpose,)
        with self._errors():
            rows = self._conn.execute(query + " ORDER BY id", args).fetchall()
        return [Sentence(r[0], r[1], r[2], r[3]) for r in rows]

    def add_sentence(self, text: str, purpose: str, emotion: str | None = None) -> Sentence:
        clean = " ".join(text.split())
        if not clean:
            raise CyborgError("a sentence needs some text")
        if purpose not in PURPOSES:
            raise CyborgError(f"unknown purpose {purpose!r}; use one of {', '.join(PURPOSES)}")
        if emotion in ("", "any"):
            emotion = None
        if emotion is not None and emotion not in EMOTIONS:
            raise CyborgError(f"unknown emotion {emotion!r}; use one of {', '.join(EMOTIONS)}")
        with self._write() as conn:
            cursor = conn.execute(
                "INSERT INTO sentences (text, purpose, emotion) VALUES (?, ?, ?)",
                (clean, purpose, emotion),
            )
            sentence_id = cursor.lastrowid
        assert sentence_id is not None
        return Sentence(sentence_id, clean, purpose, emotion)

    def remove_sentence(self, sentence_id: int) -> None:
        with self._write() as conn:
            if (
                conn.execute("DELETE FROM sentences WHERE id = ?", (int(sentence_id),)).rowcount
                == 0
            ):
                raise CyborgError(f"no sentence with id {sentence_id}")
