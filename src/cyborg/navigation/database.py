"""The navigation database: places, calendar events and sentences in SQLite.

Safe while the robot runs and a person edits it with the CLI: WAL lets readers
go on while a writer commits, every write is one `BEGIN IMMEDIATE`
transaction (all or nothing), and readers take a snapshot per call. A locked
file or a damaged one raises `CyborgError` and is never rewritten.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import os
import sqlite3
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from cyborg.errors import CyborgError
from cyborg.home import home_dir
from cyborg.navigation.defaults import SENTENCES, default_places
from cyborg.navigation.map_places import MapGoal
from cyborg.navigation.models import (
    EMOTIONS,
    PURPOSES,
    RECURRENCES,
    CalendarEvent,
    Location,
    Sentence,
    clean_name,
    normalise_heading,
)
from cyborg.navigation.schema import MIGRATIONS, SCHEMA_VERSION
from cyborg.navigation.times import parse_time, utc_offset
from cyborg.navigation.understanding import spoken_key
from cyborg.navigation.values import coordinate, finite, row_id
from cyborg.sqlite_transaction import immediate_transaction

__all__ = [
    "MIGRATIONS",
    "SCHEMA_VERSION",
    "ImportReport",
    "NavigationDatabase",
    "RemovedPlace",
    "parse_time",
    "utc_offset",
]

DB_NAME = "navigation.db"
_SQLITE_MAGIC = b"SQLite format 3\x00"
_OUR_TABLES = frozenset({"locations", "calendar", "sentences", "location_aliases", "location_tags"})
MAX_TAG_WORDS = 4
"""A tag is a word or a short phrase ('upper floor'), not a description to parse."""
TAGS_SINCE = 3
"""The schema version that added tags: a file migrated to it gets the default tags."""


def default_path() -> Path:
    return home_dir() / DB_NAME


@dataclass(frozen=True, slots=True)
class RemovedPlace:
    place: Location
    alias: str | None
    """the alias it was named by, None when named by its name"""
    events: int
    """calendar events removed with it"""


@dataclass(slots=True)
class ImportReport:
    added: list[str] = field(default_factory=list)
    moved: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    """one message per goal that was not imported"""


class NavigationDatabase:
    """Places, calendar and sentences; one connection, used from one thread.

    `read_only=True` is for commands that only read: a missing folder is an
    error instead of being created, and a file this user may not write is
    opened read-only (it must already be at the current schema).
    """

    def __init__(
        self, path: Path | str | None = None, *, timeout: float = 2.0, read_only: bool = False
    ) -> None:
        self.path = Path(path) if path is not None else default_path()
        self.timeout = timeout
        self.created = False
        self.defaults_from_map = False
        self.read_only = False
        """True when the file was opened read-only (this user may not write it)."""
        exists = self._check_header(create_folder=not read_only)
        if read_only and exists and not self._writable():
            self._conn = self._connect_read_only()
            self.read_only = True
            return
        try:
            self._conn = sqlite3.connect(
                self.path, timeout=timeout, isolation_level=None, check_same_thread=False
            )
        except sqlite3.Error as exc:
            raise CyborgError(f"cannot open the navigation database {self.path}: {exc}") from exc
        try:
            with self._errors():
                self._conn.execute("PRAGMA foreign_keys = ON")
                self._check_content()
                if not self._writable():
                    raise self._not_writable()
                self._conn.execute("PRAGMA journal_mode = WAL")
                self._migrate()
        except BaseException:
            self._conn.close()
            raise

    # -- opening ---------------------------------------------------------------
    def _check_header(self, *, create_folder: bool) -> bool:
        """Refuse a file that is not SQLite before sqlite3 may touch it; True if it exists."""
        try:
            with self.path.open("rb") as handle:
                head = handle.read(len(_SQLITE_MAGIC))
        except FileNotFoundError:
            folder = self.path.parent
            if not folder.is_dir():
                if not create_folder:
                    raise CyborgError(
                        f"the folder {folder} does not exist (no navigation database "
                        f"{self.path.name} there)"
                    ) from None
                try:
                    folder.mkdir(parents=True, exist_ok=True)
                except OSError as exc:
                    raise CyborgError(f"cannot create the folder {folder}: {exc}") from exc
            return False
        except OSError as exc:
            raise CyborgError(f"cannot read the navigation database {self.path}: {exc}") from exc
        if head and head != _SQLITE_MAGIC:
            raise self._corrupt("not an SQLite database")
        return True

    def _writable(self) -> bool:
        """Whether this user may write the file and its folder (WAL keeps files beside it)."""
        folder = self.path.parent if str(self.path.parent) else Path(".")
        if not os.access(folder, os.W_OK):
            return False
        return not self.path.exists() or os.access(self.path, os.W_OK)

    def _not_writable(self) -> CyborgError:
        return CyborgError(
            f"the navigation database {self.path} is read-only for this user; nothing was "
            "changed: run as a user who may write it (and its folder), or copy it and use "
            "--db COPY"
        )

    def _connect_read_only(self) -> sqlite3.Connection:
        """Open without writing anything: no WAL switch, no migration."""
        uri = self.path.resolve().as_uri()
        wal_in_use = Path(f"{self.path}-wal").exists()
        # Without a -wal file no writer has the database open, so it can be read as
        # immutable (needed when this user cannot create the -shm file beside it).
        tries = [f"{uri}?mode=ro"] + ([] if wal_in_use else [f"{uri}?mode=ro&immutable=1"])
        problem: Exception | None = None
        for target in tries:
            try:
                conn = sqlite3.connect(
                    target,
                    uri=True,
                    timeout=self.timeout,
                    isolation_level=None,
                    check_same_thread=False,
                )
            except sqlite3.Error as exc:
                problem = exc
                continue
            self._conn = conn
            try:
                self._check_content()
                version = self._version()
            except sqlite3.OperationalError as exc:  # e.g. cannot create the -shm file
                conn.close()
                problem = exc
                continue
            except (sqlite3.DatabaseError, UnicodeDecodeError) as exc:
                conn.close()
                raise self._corrupt(_reason(exc)) from exc
            except BaseException:
                conn.close()
                raise
            if version != SCHEMA_VERSION:
                conn.close()
                raise CyborgError(
                    f"the navigation database {self.path} is read-only for this user and needs "
                    f"upgrading (schema {version}, this cyborg uses {SCHEMA_VERSION}): run any "
                    "cyborg places command on it once as a user who may write it"
                )
            return conn
        raise CyborgError(
            f"cannot read the navigation database {self.path}, which is read-only for this "
            f"user ({problem}): run as a user who may write it, or copy it and use --db COPY"
        )

    def _check_content(self) -> None:
        """Integrity, and refuse to adopt another program's database."""
        row = self._conn.execute("PRAGMA quick_check").fetchone()
        if row is None or row[0] != "ok":
            raise sqlite3.DatabaseError(f"integrity check failed: {row}")
        tables = {
            r[0]
            for r in self._conn.execute(
                "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%'"
            )
        }
        if tables and not tables & _OUR_TABLES:
            shown = ", ".join(sorted(tables)[:5]) + (", ..." if len(tables) > 5 else "")
            raise CyborgError(
                f"{self.path} is a database of another program (tables: {shown}), not a "
                "navigation database; it was left untouched: use another --db file"
            )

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
            if "malformed" in text or "not a database" in text or "decode" in text:
                raise self._corrupt(_reason(exc)) from exc
            if "readonly" in text:
                raise self._not_writable() from exc
            raise CyborgError(f"navigation database {self.path}: {exc}") from exc
        except sqlite3.ProgrammingError as exc:  # e.g. used after close()
            raise CyborgError(f"navigation database {self.path}: {exc}") from exc
        except sqlite3.DatabaseError as exc:
            raise self._corrupt(exc) from exc
        except UnicodeDecodeError as exc:  # sqlite3 decodes a damaged error text outside its errors
            raise self._corrupt(_reason(exc)) from exc

    @contextlib.contextmanager
    def _write(self) -> Iterator[sqlite3.Connection]:
        """One write transaction: committed as a whole or not at all."""
        with self._errors(), immediate_transaction(self._conn) as conn:
            yield conn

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
        version = self._version()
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
            elif version < TAGS_SINCE:
                self._default_tags(conn)

    def _default_tags(self, conn: sqlite3.Connection) -> None:
        """Give the default places of an older file their default tags, so a robot
        upgraded in place knows the cafeteria by 'coffee' too (other places get none)."""
        ids = {name.casefold(): i for i, name in conn.execute("SELECT id, name FROM locations")}
        for place in default_places()[0]:
            location_id = ids.get(place.name.casefold())
            if location_id is not None:
                self._add_tags(conn, location_id, place.tags)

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
                place.tags,
            )
        conn.executemany(
            "INSERT INTO sentences (text, purpose, emotion) VALUES (?, ?, ?)", SENTENCES
        )

    def schema_version(self) -> int:
        with self._errors():
            return self._version()

    def _version(self) -> int:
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
            return self._locations(conn)

    def _locations(
        self, conn: sqlite3.Connection, where: str = "", *args: object
    ) -> list[Location]:
        rows = conn.execute(
            "SELECT id, name, x, y, heading, crowded, pleasantness FROM locations "
            f"{where} ORDER BY id",
            args,
        ).fetchall()
        aliases: dict[int, list[str]] = {}
        for location_id, alias in conn.execute(
            "SELECT location_id, alias FROM location_aliases ORDER BY rowid"
        ):
            aliases.setdefault(location_id, []).append(alias)
        tags: dict[int, list[str]] = {}
        for location_id, tag in conn.execute(
            "SELECT location_id, tag FROM location_tags ORDER BY rowid"
        ):
            tags.setdefault(location_id, []).append(tag)
        return [
            Location(
                r[0],
                r[1],
                r[2],
                r[3],
                r[4],
                bool(r[5]),
                r[6],
                tuple(aliases.get(r[0], ())),
                tuple(tags.get(r[0], ())),
            )
            for r in rows
        ]

    def _location_by_id(self, conn: sqlite3.Connection, location_id: int) -> Location:
        (place,) = self._locations(conn, "WHERE id = ?", location_id)
        return place

    def location(self, name: str) -> Location | None:
        """The place called `name` or with the alias `name` (case-insensitive, spacing
        cleaned as when stored)."""
        key = clean_name(name).casefold()
        for place in self.locations():
            if place.name.casefold() == key or key in (a.casefold() for a in place.aliases):
                return place
        return None

    def add_location(
        self,
        name: str,
        x: float,
        y: float,
        heading: float | None = None,
        crowded: bool | None = None,
        pleasantness: float | None = None,
        aliases: Sequence[str] = (),
        *,
        replace: bool = False,
        tags: Sequence[str] = (),
        untag: Sequence[str] = (),
    ) -> Location:
        """Add a place (heading, crowded, pleasantness default to 0, no, 0).

        With `replace`, update the existing place of that name instead: only the
        fields given (not None) change, its calendar events stay, the aliases and
        tags given are added and the tags in `untag` removed. Names are cleaned
        (`clean_name`) and must not sound like another place's name or alias to the
        speech parser (`spoken_key`); tags are words or short phrases."""
        with self._write() as conn:
            clean = self._check_name(name)
            row = next(
                (
                    (loc_id, text)
                    for loc_id, text, _, is_alias in self._names(conn)
                    if not is_alias and text.casefold() == clean.casefold()
                ),
                None,
            )
            if row is not None:
                if not replace:
                    raise CyborgError(
                        f"a place called {row[1]!r} already exists (--replace updates it)"
                    )
                self._update_location(conn, row[0], x, y, heading, crowded, pleasantness, aliases)
                location_id = row[0]
                self._remove_tags(conn, location_id, untag)
                self._add_tags(conn, location_id, tags)
            else:
                location_id = self._insert_location(
                    conn,
                    clean,
                    x,
                    y,
                    0.0 if heading is None else heading,
                    bool(crowded),
                    0.0 if pleasantness is None else pleasantness,
                    aliases,
                    tags,
                )
            return self._location_by_id(conn, location_id)

    @staticmethod
    def _check_name(name: str) -> str:
        clean = clean_name(name)
        if not clean:
            raise CyborgError("a place needs a name")
        if "\ufffd" in clean:
            raise CyborgError(
                f"{clean!r} contains U+FFFD, the mark of text that could not be decoded: "
                "fix the name (a map in Latin-1?)"
            )
        if not spoken_key(clean):
            raise CyborgError(f"{clean!r} has no letters or digits: speech could never name it")
        return clean

    @staticmethod
    def _check_values(
        x: float, y: float, heading: float, pleasantness: float
    ) -> tuple[float, float, float, float]:
        pleasant = finite("pleasantness", pleasantness)
        if not -1.0 <= pleasant <= 1.0:
            raise CyborgError(f"pleasantness must be within -1..1, got {pleasant:g}")
        return (
            coordinate("x", x),
            coordinate("y", y),
            normalise_heading(finite("heading", heading)),
            pleasant,
        )

    @staticmethod
    def _names(conn: sqlite3.Connection) -> list[tuple[int, str, str, bool]]:
        """Every name and alias: (place id, the name, the place's name, is an alias)."""
        return [
            (r[0], r[1], r[2], bool(r[3]))
            for r in conn.execute(
                "SELECT id, name, name, 0 FROM locations UNION ALL "
                "SELECT a.location_id, a.alias, l.name, 1 FROM location_aliases a "
                "JOIN locations l ON l.id = a.location_id"
            )
        ]

    def _clash(
        self, conn: sqlite3.Connection, clean: str, owner: int | None, *, alias: bool
    ) -> str | None:
        """Why `clean` cannot name place `owner` (None: a new place), or None if it can."""
        folded, spoken = clean.casefold(), spoken_key(clean)
        names = [n for n in self._names(conn) if n[0] != owner]
        for _, text, place, is_alias in names:
            if text.casefold() == folded:
                if alias:
                    return f"the name {clean!r} already belongs to another place ({place!r})"
                if is_alias:
                    return f"{clean!r} is already an alias of {place!r}"
                return f"a place called {text!r} already exists"
        for _, text, place, is_alias in names:
            if spoken_key(text) == spoken:
                if alias:
                    return (
                        f"the name {clean!r} clashes with {text!r} of another place "
                        f"({place!r}): speech cannot tell them apart"
                    )
                what = f"an alias of {place!r}" if is_alias else "another place"
                return (
                    f"{clean!r} clashes with {text!r} ({what}): speech cannot tell them "
                    "apart, choose another name"
                )
        return None

    def _add_aliases(
        self, conn: sqlite3.Connection, location_id: int, aliases: Iterable[str]
    ) -> None:
        for alias in aliases:
            clean = clean_name(alias)
            if not clean:
                continue
            clean = self._check_name(clean)
            problem = self._clash(conn, clean, location_id, alias=True)
            if problem is not None:
                raise CyborgError(problem)
            own = {t.casefold() for i, t, _, _ in self._names(conn) if i == location_id}
            if clean.casefold() in own:
                continue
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
        tags: Iterable[str] = (),
    ) -> int:
        clean = self._check_name(name)
        x, y, heading, pleasant = self._check_values(x, y, heading, pleasantness)
        problem = self._clash(conn, clean, None, alias=False)
        if problem is not None:
            raise CyborgError(problem)
        cursor = conn.execute(
            "INSERT INTO locations (name, x, y, heading, crowded, pleasantness) "
            "VALUES (?, ?, ?, ?, ?, ?)",
            (clean, x, y, heading, int(bool(crowded)), pleasant),
        )
        assert cursor.lastrowid is not None
        self._add_aliases(conn, cursor.lastrowid, aliases)
        self._add_tags(conn, cursor.lastrowid, tags)
        return cursor.lastrowid

    @staticmethod
    def _check_tag(tag: str) -> str:
        clean = clean_name(tag)
        if not spoken_key(clean) or "\ufffd" in clean:
            raise CyborgError(f"tag {clean!r} has no letters or digits a visitor could say")
        if len(spoken_key(clean).split()) > MAX_TAG_WORDS:
            raise CyborgError(
                f"tag {clean!r} is longer than {MAX_TAG_WORDS} words: give each word or short"
                " phrase as a tag of its own"
            )
        return clean

    def _add_tags(self, conn: sqlite3.Connection, location_id: int, tags: Iterable[str]) -> None:
        for tag in tags:
            clean = self._check_tag(tag)
            conn.execute(
                "INSERT OR IGNORE INTO location_tags (location_id, tag) VALUES (?, ?)",
                (location_id, clean),
            )

    def _remove_tags(self, conn: sqlite3.Connection, location_id: int, tags: Iterable[str]) -> None:
        for tag in tags:
            clean = clean_name(tag)
            gone = conn.execute(
                "DELETE FROM location_tags WHERE location_id = ? AND tag = ?", (location_id, clean)
            ).rowcount
            if not gone:
                place = self._location_by_id(conn, location_id)
                have = ", ".join(place.tags) or "none"
                raise CyborgError(
                    f"{place.name!r} has no tag {clean!r} (its tags: {have}); nothing was changed"
                )

    def _update_location(
        self,
        conn: sqlite3.Connection,
        location_id: int,
        x: float,
        y: float,
        heading: float | None,
        crowded: bool | None,
        pleasantness: float | None,
        aliases: Iterable[str],
    ) -> None:
        """Set x, y and whichever of the other fields are given; keep the rest."""
        old = self._location_by_id(conn, location_id)
        x, y, new_heading, pleasant = self._check_values(
            x,
            y,
            old.heading if heading is None else heading,
            old.pleasantness if pleasantness is None else pleasantness,
        )
        busy = old.crowded if crowded is None else bool(crowded)
        conn.execute(
            "UPDATE locations SET x = ?, y = ?, heading = ?, crowded = ?, pleasantness = ? "
            "WHERE id = ?",
            (x, y, new_heading, int(busy), pleasant, location_id),
        )
        self._add_aliases(conn, location_id, aliases)

    def move_location(self, name: str, x: float, y: float, heading: float) -> Location:
        """Set a place's coordinates, keeping everything else."""
        with self._write() as conn:
            place = self._find(conn, name)[0]
            self._update_location(conn, place.id, x, y, heading, None, None, ())
            return self._location_by_id(conn, place.id)

    def import_goals(self, goals: Iterable[MapGoal]) -> ImportReport:
        """Map goals as places, in one transaction: a goal naming a known place (by
        name, alias, or how speech hears it) moves that place and keeps the rest;
        other goals become new places; a goal that cannot be a place is skipped."""
        report = ImportReport()
        with self._write() as conn:
            for goal in goals:
                try:
                    clean = self._check_name(goal.name)
                    spoken = spoken_key(clean)
                    names = self._names(conn)
                    match = next(
                        (n for n in names if n[1].casefold() == clean.casefold()), None
                    ) or next((n for n in names if spoken_key(n[1]) == spoken), None)
                    if match is not None:
                        self._update_location(
                            conn, match[0], goal.x, goal.y, goal.heading, None, None, ()
                        )
                        report.moved.append(match[2])
                    else:
                        self._insert_location(
                            conn, clean, goal.x, goal.y, goal.heading, False, 0.0, ()
                        )
                        report.added.append(clean)
                except CyborgError as exc:  # raised before this goal wrote anything
                    report.skipped.append(f"goal {goal.name!r}: {exc}")
        return report

    def remove_location(self, name: str, *, force: bool = False) -> RemovedPlace:
        """Remove a place; its calendar events too with `force`, else refuse if it has any."""
        with self._write() as conn:
            place, alias = self._find(conn, name)
            used = conn.execute(
                "SELECT COUNT(*) FROM calendar WHERE location_id = ?", (place.id,)
            ).fetchone()[0]
            if used and not force:
                raise CyborgError(
                    f"{place.name!r} has {used} calendar event(s); remove them first or use --force"
                )
            conn.execute("DELETE FROM calendar WHERE location_id = ?", (place.id,))
            conn.execute("DELETE FROM locations WHERE id = ?", (place.id,))
        return RemovedPlace(place, alias, int(used))

    def _find(self, conn: sqlite3.Connection, name: str) -> tuple[Location, str | None]:
        """The place named `name` and the alias it was named by (None: its name)."""
        key = clean_name(name).casefold()
        found = next((n for n in self._names(conn) if n[1].casefold() == key), None)
        if found is None:
            raise CyborgError(f"no place called {clean_name(name)!r}")
        return self._location_by_id(conn, found[0]), found[1] if found[3] else None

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
            place = self._find(conn, location)[0]
            twin = conn.execute(
                "SELECT id FROM calendar WHERE location_id = ? AND start = ? AND end = ? "
                "AND recurrence IS ?",
                (place.id, begin.isoformat(), finish.isoformat(), recurrence),
            ).fetchone()
            if twin is not None:
                raise CyborgError(
                    f"calendar event {twin[0]} is the same ({place.name}, {begin.isoformat()} "
                    f"to {finish.isoformat()}, {recurrence or 'once'}); nothing was added"
                )
            cursor = conn.execute(
                "INSERT INTO calendar (location_id, start, end, recurrence, ignore) "
                "VALUES (?, ?, ?, ?, ?)",
                (place.id, begin.isoformat(), finish.isoformat(), recurrence, int(bool(ignore))),
            )
            event_id = cursor.lastrowid
        assert event_id is not None
        return CalendarEvent(event_id, place.name, begin, finish, recurrence, bool(ignore))

    def remove_event(self, event_id: int) -> None:
        row = row_id(event_id)
        with self._write() as conn:
            if (
                row is None
                or conn.execute("DELETE FROM calendar WHERE id = ?", (row,)).rowcount == 0
            ):
                raise CyborgError(f"no calendar event with id {event_id}")

    def set_event_ignored(self, event_id: int, ignore: bool) -> None:
        row = row_id(event_id)
        with self._write() as conn:
            if (
                row is None
                or conn.execute(
                    "UPDATE calendar SET ignore = ? WHERE id = ?", (int(bool(ignore)), row)
                ).rowcount
                == 0
            ):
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
            twin = conn.execute(
                "SELECT id FROM sentences WHERE text = ? AND purpose = ? AND emotion IS ?",
                (clean, purpose, emotion),
            ).fetchone()
            if twin is not None:
                raise CyborgError(
                    f"sentence {twin[0]} already says that ({purpose}, {emotion or 'any'} "
                    "emotion); nothing was added"
                )
            cursor = conn.execute(
                "INSERT INTO sentences (text, purpose, emotion) VALUES (?, ?, ?)",
                (clean, purpose, emotion),
            )
            sentence_id = cursor.lastrowid
        assert sentence_id is not None
        return Sentence(sentence_id, clean, purpose, emotion)

    def remove_sentence(self, sentence_id: int) -> None:
        row = row_id(sentence_id)
        with self._write() as conn:
            if (
                row is None
                or conn.execute("DELETE FROM sentences WHERE id = ?", (row,)).rowcount == 0
            ):
                raise CyborgError(f"no sentence with id {sentence_id}")


def _reason(exc: BaseException) -> str:
    """What went wrong, without the damaged bytes (they would reach the terminal)."""
    if isinstance(exc, UnicodeDecodeError) or "decode" in str(exc).lower():
        return "text that is not UTF-8"
    return str(exc)
