"""The motivator's SQLite database: motivational events and the recent decisions.

Created with the default events on first use at `home_dir()/motivator.db`
unless a path is given. The schema version is SQLite's `user_version`; a file
of a newer version, a file that is not a database, the SQLite file of another
program (it lacks our tables: it is refused, never adopted), or a locked
one gives a `MotivatorStoreError` saying what is wrong and what to do.

The file keeps SQLite's rollback journal, not WAL: a reader then sees a file
damaged behind its back at its next read and never writes into it, where a WAL
checkpoint would copy pages into the damaged file. A writer blocks readers
only while it commits (or holds `BEGIN EXCLUSIVE`); `timeout` covers a commit.
"""

from __future__ import annotations

import contextlib
import json
import math
import re
import sqlite3
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cyborg.behaviour.document import NAME_PATTERN
from cyborg.behaviour.model import OUTCOME_EVENTS
from cyborg.errors import CyborgError
from cyborg.home import home_dir
from cyborg.motivator.defaults import DEFAULT_EVENTS, EventSpec
from cyborg.motivator.formulas import SATURATION_STEP
from cyborg.sqlite_transaction import immediate_transaction

SCHEMA_VERSION = 1
DB_NAME = "motivator.db"
KEEP_DECISIONS = 200
"""Decisions kept in the database for `cyborg motivator explain`."""

MAX_DECISIONS_ASKED = 2**62
"""Larger `decisions(limit)` are clamped (SQLite integers are 64-bit)."""

_NAME = re.compile(NAME_PATTERN)
"""The behaviour's naming rule for states and events."""
_TABLES = frozenset({"events", "decisions"})

_SCHEMA = """
CREATE TABLE events (
    id INTEGER PRIMARY KEY,
    state TEXT NOT NULL,
    event TEXT NOT NULL,
    reward_pleasure REAL NOT NULL,
    reward_arousal REAL NOT NULL,
    reward_dominance REAL NOT NULL,
    saturation REAL NOT NULL DEFAULT 0 CHECK (saturation BETWEEN 0 AND 1),
    saturation_step REAL NOT NULL DEFAULT 0.33 CHECK (saturation_step BETWEEN 0 AND 1),
    description TEXT NOT NULL DEFAULT '',
    UNIQUE (state, event)
);
CREATE TABLE decisions (
    id INTEGER PRIMARY KEY,
    stamp REAL NOT NULL,
    state TEXT NOT NULL,
    chosen TEXT,
    explanation TEXT NOT NULL
);
"""


class MotivatorStoreError(CyborgError):
    """The motivator database cannot be used as asked."""


class EventExistsError(MotivatorStoreError):
    """`add_event` without `replace` of a (state, event) that is already there."""

    def __init__(self, state: str, event: str, hint: str = "replace=True overwrites it") -> None:
        super().__init__(f"event {event!r} already exists in state {state!r} ({hint})")
        self.state = state
        self.event = event


@dataclass(frozen=True, slots=True)
class StoredEvent:
    id: int
    state: str
    event: str
    reward: tuple[float, float, float]
    saturation: float
    saturation_step: float
    description: str

    def to_dict(self) -> dict[str, Any]:
        return {
            "state": self.state,
            "event": self.event,
            "reward": list(self.reward),
            "saturation": self.saturation,
            "saturation_step": self.saturation_step,
            "description": self.description,
        }


def default_path() -> Path:
    return home_dir() / DB_NAME


def _check_name(kind: str, value: str) -> str:
    if not _NAME.fullmatch(value):
        hint = ""
        if _NAME.fullmatch(value.lower()):
            hint = f": use lower case, {value.lower()!r}"
        raise MotivatorStoreError(
            f"{kind} name {value!r} must start with a lower-case letter and hold only "
            f"lower-case letters, digits and _ (as in the behaviour){hint}"
        )
    return value


def check_event(state: str, event: str) -> None:
    """Refuse names breaking the behaviour's rule and outcome events (see `add_event`)."""
    _check_name("state", state)
    _check_name("event", event)
    if event in OUTCOME_EVENTS:
        raise MotivatorStoreError(
            f"{event!r} is an outcome: only the controller raises it when a module's goal "
            f"ends, so the motivator cannot choose it in {state!r}"
        )


def _check_step(event: str, step: float) -> float:
    if not (math.isfinite(step) and 0.0 <= step <= 1.0):
        raise MotivatorStoreError(f"{event}: saturation step {step} must be within [0, 1]")
    return float(step)


def _check_reward(values: Iterable[float]) -> tuple[float, float, float]:
    out = tuple(float(v) for v in values)
    if len(out) != 3:
        raise MotivatorStoreError("a reward has three values: pleasure, arousal, dominance")
    for axis, value in zip(("pleasure", "arousal", "dominance"), out, strict=True):
        if not math.isfinite(value) or abs(value) > 2.0:
            raise MotivatorStoreError(f"reward {axis} = {value} must be a number within ±2")
    return out


class MotivatorStore:
    """One connection to a motivator database; `with MotivatorStore() as store: ...`."""

    def __init__(self, path: str | Path | None = None, *, timeout: float = 2.0) -> None:
        self.path = Path(path) if path is not None else default_path()
        self.timeout = timeout
        try:
            # autocommit: every write below is one explicit BEGIN IMMEDIATE transaction
            self._conn = sqlite3.connect(self.path, timeout=timeout, isolation_level=None)
        except sqlite3.Error as exc:
            raise MotivatorStoreError(f"cannot open motivator database {self.path}: {exc}") from exc
        self._conn.row_factory = sqlite3.Row
        try:
            self._prepare()
        except BaseException:
            self._conn.close()
            raise

    # -- lifecycle -------------------------------------------------------------
    def __enter__(self) -> MotivatorStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self._conn.close()

    @contextlib.contextmanager
    def _guard(self, doing: str, *, write: bool = False) -> Iterator[sqlite3.Connection]:
        """Turn SQLite failures into errors a user can act on; `write`: one transaction."""
        try:
            if not write:
                yield self._conn
                return
            with immediate_transaction(self._conn) as conn:
                yield conn
        except sqlite3.IntegrityError as exc:
            raise MotivatorStoreError(f"{doing}: {exc}") from exc
        except sqlite3.OperationalError as exc:
            if "locked" in str(exc) or "busy" in str(exc):
                raise MotivatorStoreError(
                    f"the motivator database {self.path} is locked by another program that "
                    f"is writing to it (waited {self.timeout:g} s while {doing}); nothing was "
                    "changed, try again when it is done"
                ) from exc
            raise MotivatorStoreError(f"{doing}: {self.path}: {exc}") from exc
        except sqlite3.DatabaseError as exc:
            raise MotivatorStoreError(
                f"{doing}: {self.path} is not a usable motivator database ({exc}); "
                "move it away to start again with the defaults"
            ) from exc

    def _prepare(self) -> None:
        """Check the file is ours (or empty: then create our tables and the defaults)."""
        with self._guard("opening it") as conn:
            self._check_intact(conn)
            if self._check_ours(conn):
                return
        with self._guard("creating it", write=True) as conn:
            if self._check_ours(conn):  # another program created it meanwhile
                return
            for statement in _SCHEMA.split(";"):
                if statement.strip():
                    conn.execute(statement)
            conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
            self._insert_defaults(conn)

    def _check_intact(self, conn: sqlite3.Connection) -> None:
        """Refuse a damaged file before anything reads or writes it: SQLite answers many
        queries over a zeroed page, and writing there spreads the damage."""
        try:
            rows = [str(row[0]) for row in conn.execute("PRAGMA quick_check(3)")]
        except sqlite3.DatabaseError as exc:
            if "malformed" not in str(exc):
                raise  # locked, not a database: said by `_guard`
            rows = [str(exc)]
        if rows != ["ok"]:
            why = "; ".join(" ".join(row.split()) for row in rows)[:200]
            raise MotivatorStoreError(
                f"the motivator database {self.path} is damaged ({why}); "
                "it was left untouched: move it away to start again with the default "
                "events (or restore a backup)"
            )

    def _check_ours(self, conn: sqlite3.Connection) -> bool:
        """True for a motivator database, False for an empty file; raises for anything else."""
        version = int(conn.execute("PRAGMA user_version").fetchone()[0])
        objects = conn.execute("SELECT type, name FROM sqlite_master").fetchall()
        tables = {name for kind, name in objects if kind == "table"}
        if not objects and version == 0:
            return False
        if not _TABLES.issubset(tables):
            found = ", ".join(sorted(tables)) if tables else f"no tables, user_version {version}"
            raise MotivatorStoreError(
                f"{self.path} is not a motivator database: it is an SQLite file of another "
                f"program ({found}) and was left untouched; give the motivator its own file"
            )
        if version > SCHEMA_VERSION:
            raise MotivatorStoreError(
                f"{self.path} has motivator schema {version}, newer than this cyborg's "
                f"({SCHEMA_VERSION}); update cyborg or use another file"
            )
        return True

    @staticmethod
    def _insert_defaults(conn: sqlite3.Connection) -> None:
        conn.executemany(
            "INSERT INTO events (state, event, reward_pleasure, reward_arousal, "
            "reward_dominance, saturation_step, description) VALUES (?, ?, ?, ?, ?, ?, ?)",
            [
                (e.state, e.event, *e.reward, e.saturation_step, e.description)
                for e in DEFAULT_EVENTS
            ],
        )

    @property
    def schema_version(self) -> int:
        with self._guard("reading the schema version") as conn:
            return int(conn.execute("PRAGMA user_version").fetchone()[0])

    def data_version(self) -> int:
        """Changes when another connection commits: the cue to reload the events."""
        with self._guard("checking for changes") as conn:
            return int(conn.execute("PRAGMA data_version").fetchone()[0])

    # -- events ----------------------------------------------------------------
    def events(self, state: str | None = None) -> list[StoredEvent]:
        """The events (of one state, or all) in the order they were added."""
        query = "SELECT * FROM events"
        args: tuple[str, ...] = ()
        if state is not None:
            query += " WHERE state = ?"
            args = (state,)
        with self._guard("reading events") as conn:
            rows = conn.execute(query + " ORDER BY id", args).fetchall()
        return [
            StoredEvent(
                row["id"],
                row["state"],
                row["event"],
                (row["reward_pleasure"], row["reward_arousal"], row["reward_dominance"]),
                row["saturation"],
                row["saturation_step"],
                row["description"],
            )
            for row in rows
        ]

    def add_event(
        self,
        state: str,
        event: str,
        reward_pleasure: float,
        reward_arousal: float,
        reward_dominance: float,
        saturation_step: float | None = None,
        description: str | None = None,
        *,
        replace: bool = False,
    ) -> StoredEvent:
        """Add a motivational event (the thesis's `add_event`).

        `replace` overwrites the reward of an existing one, and its step and
        description only when given (None keeps them; a new event gets the
        default step and an empty description). Outcomes (`succeeded`,
        `aborted`) and names breaking the behaviour's naming rule are refused.
        """
        check_event(state, event)
        reward = _check_reward((reward_pleasure, reward_arousal, reward_dominance))
        if saturation_step is not None:
            _check_step(event, saturation_step)
        with self._guard(f"adding {state}/{event}", write=True) as conn:
            exists = conn.execute(
                "SELECT * FROM events WHERE state = ? AND event = ?", (state, event)
            ).fetchone()
            if exists and not replace:
                raise EventExistsError(state, event)
            if exists:
                conn.execute(
                    "UPDATE events SET reward_pleasure = ?, reward_arousal = ?, "
                    "reward_dominance = ?, saturation_step = ?, description = ? WHERE id = ?",
                    (
                        *reward,
                        exists["saturation_step"] if saturation_step is None else saturation_step,
                        exists["description"] if description is None else description,
                        exists["id"],
                    ),
                )
            else:
                conn.execute(
                    "INSERT INTO events (state, event, reward_pleasure, reward_arousal, "
                    "reward_dominance, saturation_step, description) "
                    "VALUES (?, ?, ?, ?, ?, ?, ?)",
                    (
                        state,
                        event,
                        *reward,
                        SATURATION_STEP if saturation_step is None else saturation_step,
                        description or "",
                    ),
                )
        return next(e for e in self.events(state) if e.event == event)

    def add_events(self, events: Iterable[EventSpec]) -> int:
        """Add many new events in one transaction (all or none); returns how many."""
        rows = []
        for e in events:
            check_event(e.state, e.event)
            reward = _check_reward(e.reward)
            step = _check_step(e.event, e.saturation_step)
            rows.append((e.state, e.event, *reward, step, e.description))
        with self._guard("adding events", write=True) as conn:
            conn.executemany(
                "INSERT INTO events (state, event, reward_pleasure, reward_arousal, "
                "reward_dominance, saturation_step, description) VALUES (?, ?, ?, ?, ?, ?, ?)",
                rows,
            )
        return len(rows)

    def remove_event(self, state: str, event: str) -> None:
        with self._guard(f"removing {state}/{event}", write=True) as conn:
            cursor = conn.execute(
                "DELETE FROM events WHERE state = ? AND event = ?", (state, event)
            )
        if cursor.rowcount == 0:
            raise MotivatorStoreError(f"no motivational event {event!r} in state {state!r}")

    def reset(self, *, saturations_only: bool = False) -> None:
        """Zero every saturation, or (default) go back to the default events."""
        with self._guard("resetting the motivator", write=True) as conn:
            if saturations_only:
                conn.execute("UPDATE events SET saturation = 0")
                return
            conn.execute("DELETE FROM events")
            conn.execute("DELETE FROM decisions")
            self._insert_defaults(conn)

    def save_saturations(self, values: Iterable[tuple[int, float]]) -> None:
        """Write (event id, saturation) pairs."""
        with self._guard("saving saturations", write=True) as conn:
            conn.executemany(
                "UPDATE events SET saturation = ? WHERE id = ?",
                [(min(1.0, max(0.0, s)), i) for i, s in values],
            )

    # -- decisions -------------------------------------------------------------
    def add_decision(self, explanation: dict[str, Any], keep: int = KEEP_DECISIONS) -> None:
        """Record one decision (its explanation as JSON) and forget all but the last `keep`."""
        self.write((), [(explanation, json.dumps(explanation))], keep)

    def write(
        self,
        saturations: Iterable[tuple[int, float]],
        decisions: Iterable[tuple[dict[str, Any], str]],
        keep: int = KEEP_DECISIONS,
    ) -> None:
        """Save (event id, saturation) pairs and record decisions (each its explanation and
        that as JSON), oldest first, in one transaction; all but the last `keep` decisions
        are forgotten."""
        pairs = [(min(1.0, max(0.0, s)), i) for i, s in saturations]
        rows = [
            (e.get("stamp", 0.0), e.get("state") or "", e.get("chosen"), text)
            for e, text in decisions
        ]
        doing = "recording a decision" if rows else "saving saturations"
        with self._guard(doing, write=True) as conn:
            if pairs:
                conn.executemany("UPDATE events SET saturation = ? WHERE id = ?", pairs)
            last = None
            for row in rows[-keep:]:
                last = conn.execute(
                    "INSERT INTO decisions (stamp, state, chosen, explanation) VALUES (?, ?, ?, ?)",
                    row,
                ).lastrowid
            if last is not None:
                conn.execute("DELETE FROM decisions WHERE id <= ?", (last - keep,))

    def decisions(self, limit: int = 10) -> list[dict[str, Any]]:
        """The last `limit` (a positive integer; huge ones are clamped) decisions, oldest first."""
        if isinstance(limit, bool) or not isinstance(limit, int) or limit < 1:
            raise MotivatorStoreError(
                f"the number of decisions must be a positive integer, not {limit!r}"
            )
        with self._guard("reading decisions") as conn:
            rows = conn.execute(
                "SELECT explanation FROM decisions ORDER BY id DESC LIMIT ?",
                (min(limit, MAX_DECISIONS_ASKED),),
            ).fetchall()
        out: list[dict[str, Any]] = []
        for row in reversed(rows):
            try:
                out.append(json.loads(row[0]))
            except json.JSONDecodeError:
                continue
        return out
