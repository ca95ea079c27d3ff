"""Fault: an output path that names a live database's write-ahead log or shared memory.

Injected: while a connection holds the navigation database open (as a running demo
does), `schema -o`, `graph -o`, `demo --log` and `scenario --log` aimed at its
`-wal` and `-shm` files, with and without --force; the same for a database outside
the home folder. Before, `schema -o navigation.db-wal --force` replaced the log:
the place added just before was gone and the integrity check still said "ok".
Expected: every writer refuses in one line, the files are untouched, the place
stays.
"""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from cyborg.navigation.database import NavigationDatabase
from tests.cli import run_cli


def _writers(target: Path, script: Path) -> list[list[str]]:
    return [
        ["schema", "-o", str(target)],
        ["graph", "-o", str(target)],
        ["demo", "--script", str(script), "--log", str(target)],
        ["scenario", "A", "--log", str(target)],
    ]


def test_a_live_databases_wal_and_shm_are_never_written(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "quit.txt"
    script.write_text("/quit\n")
    db = home / "navigation.db"
    with NavigationDatabase(db) as running:  # the demo's connection: the WAL stays
        assert run_cli(capsys, "places", "add", "kiosk", "3", "4")[0] == 0
        wal, shm = db.with_name("navigation.db-wal"), db.with_name("navigation.db-shm")
        assert wal.stat().st_size > 0 and shm.exists()
        for target in (wal, shm):
            content = target.read_bytes()
            for argv in _writers(target, script):
                for force in ([], ["--force"]):
                    code, _, err = run_cli(capsys, *argv, *force)
                    assert code == 1, (argv, force, err)
                    assert err.count("\n") == 1 and "in use" in err, (argv, err)
                    assert target.read_bytes() == content
        assert "kiosk" in [place.name for place in running.locations()]
    assert run_cli(capsys, "places", "list")[1].count("kiosk") == 1
    assert sqlite3.connect(db).execute("PRAGMA integrity_check").fetchone() == ("ok",)


def test_any_databases_companions_are_refused_even_with_force(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "quit.txt"
    script.write_text("/quit\n")
    other = tmp_path / "other.db"
    holder = sqlite3.connect(other)
    holder.execute("PRAGMA journal_mode = WAL")
    holder.execute("CREATE TABLE t (x)")
    holder.execute("INSERT INTO t VALUES (1)")
    holder.commit()
    try:
        for target in (tmp_path / "other.db-wal", tmp_path / "other.db-shm"):
            content = target.read_bytes()
            for argv in _writers(target, script):
                code, _, err = run_cli(capsys, *argv, "--force")
                assert code == 1 and "not overwritten, even with --force" in err, (argv, err)
                assert target.read_bytes() == content
    finally:
        holder.close()
