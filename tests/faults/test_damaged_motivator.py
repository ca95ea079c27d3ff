"""Fault: a motivator database with a zeroed page.

Injected: one 4 KiB page of a used motivator.db (events and 300 decisions) set to
zeros, as a torn write or a bad sector leaves it; `cyborg motivator list` and `cyborg
demo` run on it. Before, both returned 0 and the demo wrote into the damaged file
(the navigation database was already checked and refused). Expected: one line
saying the database is damaged and what to do, exit code 1, the file byte for byte
as it was.
"""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from cyborg.motivator.store import MotivatorStore
from tests.cli import run_cli

PAGE = 4096


def _damaged(home: Path, page: int) -> Path:
    db = home / "motivator.db"
    with MotivatorStore(db) as store:
        for number in range(300):
            store.add_decision({"state": "idle", "chosen": None, "reason": "x" * 200, "n": number})
    data = bytearray(db.read_bytes())
    assert len(data) >= page * PAGE
    data[(page - 1) * PAGE : page * PAGE] = bytes(PAGE)
    db.write_bytes(data)
    try:
        verdict = sqlite3.connect(db).execute("PRAGMA integrity_check").fetchall()
    except sqlite3.DatabaseError:
        verdict = []
    assert verdict != [("ok",)]
    return db


@pytest.mark.parametrize("page", [5, 10])
def test_a_damaged_motivator_database_is_refused_and_untouched(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], page: int
) -> None:
    db = _damaged(home, page)
    content = db.read_bytes()
    script = tmp_path / "talk.txt"
    script.write_text("hello\n/wait 5\n/quit\n")
    for argv in (["motivator", "list"], ["demo", "--script", str(script)]):
        code, _, err = run_cli(capsys, *argv)
        assert code == 1, (argv, err)
        (line,) = err.splitlines()
        assert line.startswith(f"cyborg: error: the motivator database {db} is damaged ("), line
        assert line.endswith(
            "; it was left untouched: move it away to start again with the default events "
            "(or restore a backup)"
        ), line
        assert db.read_bytes() == content
    assert not db.with_name("motivator.db-journal").exists()
