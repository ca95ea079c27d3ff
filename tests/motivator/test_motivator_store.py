"""The motivator's SQLite store: defaults, schema, editing, locked and corrupt files."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from cyborg.motivator.defaults import DEFAULT_EVENTS
from cyborg.motivator.store import (
    DB_NAME,
    SCHEMA_VERSION,
    MotivatorStore,
    MotivatorStoreError,
)


@pytest.fixture
def db(tmp_path: Path) -> Path:
    return tmp_path / "m.db"


def test_created_with_defaults_in_home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path / "home"))
    with MotivatorStore() as store:
        assert store.path == tmp_path / "home" / DB_NAME
        events = store.events()
    assert [(e.state, e.event, e.reward) for e in events] == [
        (d.state, d.event, d.reward) for d in DEFAULT_EVENTS
    ]
    assert all(e.saturation == 0.0 and e.saturation_step == 0.33 for e in events)
    assert (tmp_path / "home" / DB_NAME).is_file()


def test_defaults_hold_the_thesis_events() -> None:
    by_state = {}
    for e in DEFAULT_EVENTS:
        by_state.setdefault(e.state, set()).add(e.event)
    assert by_state["idle"] == {"navigation_emotional", "music_play"}
    assert by_state["conversation"] == {
        "joke_tell",
        "weather_tell",
        "selfie_take",
        "simon_says_play",
        "follower_follow",
    }
    nav = next(e for e in DEFAULT_EVENTS if e.event == "navigation_emotional")
    assert nav.reward == (0.0, 0.05, -0.01)
    # each question a reward of its own: a choice between them is not a coin toss
    assert len({e.reward for e in DEFAULT_EVENTS if e.state == "conversation"}) == 5


def test_schema_version_and_reopen_keeps_data(db: Path) -> None:
    with MotivatorStore(db) as store:
        assert store.schema_version == SCHEMA_VERSION
        store.remove_event("idle", "music_play")
    with MotivatorStore(db) as store:
        assert "music_play" not in {e.event for e in store.events()}


def test_add_replace_remove(db: Path) -> None:
    with MotivatorStore(db) as store:
        added = store.add_event("idle", "dance", 0.1, 0.05, -0.02, 0.5, "a dance")
        assert added.reward == (0.1, 0.05, -0.02) and added.saturation_step == 0.5
        with pytest.raises(MotivatorStoreError, match="already exists"):
            store.add_event("idle", "dance", 0.0, 0.0, 0.0)
        store.add_event("idle", "dance", 0.2, 0.0, 0.0, replace=True)
        assert store.events("idle")[-1].reward == (0.2, 0.0, 0.0)
        store.remove_event("idle", "dance")
        with pytest.raises(MotivatorStoreError, match="no motivational event"):
            store.remove_event("idle", "dance")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("idle", "bad name", 0.0, 0.0, 0.0), "event name"),
        (("", "x", 0.0, 0.0, 0.0), "state name"),
        (("idle", "x", float("nan"), 0.0, 0.0), "pleasure"),
        (("idle", "x", 0.0, 5.0, 0.0), "arousal"),
    ],
)
def test_bad_events_refused(db: Path, args: tuple, message: str) -> None:
    with MotivatorStore(db) as store, pytest.raises(MotivatorStoreError, match=message):
        store.add_event(*args)


def test_bad_step_refused(db: Path) -> None:
    with MotivatorStore(db) as store, pytest.raises(MotivatorStoreError, match="step"):
        store.add_event("idle", "x", 0.1, 0.0, 0.0, saturation_step=1.5)


def test_reset(db: Path) -> None:
    with MotivatorStore(db) as store:
        ids = [e.id for e in store.events()]
        store.save_saturations([(ids[0], 0.7)])
        store.add_event("idle", "dance", 0.1, 0.0, 0.0)
        store.reset(saturations_only=True)
        assert {e.saturation for e in store.events()} == {0.0}
        assert len(store.events()) == len(DEFAULT_EVENTS) + 1
        store.add_decision({"stamp": 1.0, "state": "idle", "chosen": None})
        store.reset()
        assert len(store.events()) == len(DEFAULT_EVENTS)
        assert store.decisions() == []


def test_decisions_are_kept_bounded_oldest_first(db: Path) -> None:
    with MotivatorStore(db) as store:
        for i in range(30):
            store.add_decision({"stamp": float(i), "state": "idle", "chosen": None}, keep=10)
        out = store.decisions(100)
    assert [d["stamp"] for d in out] == [float(i) for i in range(20, 30)]


def test_locked_file_gives_a_clear_error(db: Path) -> None:
    MotivatorStore(db).close()
    holder = sqlite3.connect(db)
    holder.execute("BEGIN EXCLUSIVE")
    try:
        with pytest.raises(MotivatorStoreError, match="locked by another program"):
            MotivatorStore(db, timeout=0.05)
    finally:
        holder.rollback()
        holder.close()


def test_locked_while_open_then_recovers(db: Path) -> None:
    with MotivatorStore(db, timeout=0.05) as store:
        holder = sqlite3.connect(db)
        holder.execute("BEGIN EXCLUSIVE")
        with pytest.raises(MotivatorStoreError, match="locked"):
            store.add_event("idle", "x", 0.1, 0.0, 0.0)
        holder.rollback()
        holder.close()
        store.add_event("idle", "x", 0.1, 0.0, 0.0)


def test_corrupt_file(db: Path) -> None:
    db.write_bytes(b"this is not a database at all" * 100)
    with pytest.raises(MotivatorStoreError, match="not a usable motivator database"):
        MotivatorStore(db)


def test_foreign_sqlite_file(db: Path) -> None:
    conn = sqlite3.connect(db)
    conn.execute("CREATE TABLE other (x)")
    conn.commit()
    conn.close()
    with pytest.raises(MotivatorStoreError, match="not a motivator database"):
        MotivatorStore(db)


def test_newer_schema(db: Path) -> None:
    MotivatorStore(db).close()
    conn = sqlite3.connect(db)
    conn.execute("PRAGMA user_version = 99")
    conn.close()
    with pytest.raises(MotivatorStoreError, match="newer"):
        MotivatorStore(db)


def test_unopenable_path(tmp_path: Path) -> None:
    with pytest.raises(MotivatorStoreError, match="cannot open"):
        MotivatorStore(tmp_path / "missing" / "dir" / "m.db")
