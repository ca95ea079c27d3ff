"""`--log` and every `-o` never destroy a file the tools did not write (issue 17)."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cyborg.behaviour import loader
from cyborg.behaviour.loader import default_behaviour_path
from cyborg.cli.output_files import HomeLock
from cyborg.maps.default_map import DEFAULT_MAP_PATH
from tests.cli import run_cli


def places(capsys: pytest.CaptureFixture[str]) -> str:
    code, out, _ = run_cli(capsys, "places", "list")
    assert code == 0
    return out


def test_the_log_never_replaces_the_navigation_database(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert run_cli(capsys, "places", "add", "kiosk", "3", "4", "--alias", "stand")[0] == 0
    before = places(capsys)
    db = home / "navigation.db"
    for argv in (["--log", str(db)], ["--log", str(db), "--force"]):
        script = tmp_path / "quit.txt"
        script.write_text("/quit\n")
        code, _, err = run_cli(capsys, "demo", "--script", str(script), *argv)
        assert code == 1
        assert err.strip().splitlines() == [
            f"cyborg: error: {db} is the navigation database in use: writing there would "
            "destroy it; choose another file"
        ]
    assert places(capsys) == before and "kiosk" in before
    for used in (home / "motivator.db", default_behaviour_path()):
        if used.exists():
            content = used.read_bytes()
        code, _, err = run_cli(
            capsys, "demo", "--script", str(script), "--log", str(used), "--force"
        )
        assert code == 1 and "in use" in err
        if used.exists():
            assert used.read_bytes() == content


def test_the_log_replaces_only_an_earlier_log_unless_forced(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "quit.txt"
    script.write_text("/quit\n")
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes\n")
    code, _, err = run_cli(capsys, "demo", "--script", str(script), "--log", str(notes))
    assert code == 1 and "not an earlier --log record file" in err and "--force" in err
    assert notes.read_text() == "my notes\n"
    log = tmp_path / "run.jsonl"
    for _ in range(2):  # a fresh file, then the earlier log: both written
        assert run_cli(capsys, "demo", "--script", str(script), "--log", str(log))[0] == 0
        assert json.loads(log.read_text().splitlines()[0])["kind"]
    assert run_cli(capsys, "demo", "--script", str(script), "--log", str(notes), "--force")[0] == 0
    assert json.loads(notes.read_text().splitlines()[0])["kind"]


def test_the_log_never_replaces_a_file_that_only_starts_blank(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "quit.txt"
    script.write_text("/quit\n")
    padded = tmp_path / "padded.txt"
    padded.write_text(" " * 4096 + "\n".join(f"line {n}" for n in range(100)) + "\n")
    content = padded.read_bytes()
    code, _, err = run_cli(capsys, "demo", "--script", str(script), "--log", str(padded))
    assert code == 1 and "not an earlier --log record file" in err
    assert padded.read_bytes() == content
    blank = tmp_path / "blank.txt"
    blank.write_text(" \n" * 5000)  # nothing but blanks: nothing to lose
    assert run_cli(capsys, "demo", "--script", str(script), "--log", str(blank))[0] == 0


def test_outputs_of_graph_schema_and_render_are_guarded(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    assert run_cli(capsys, "places", "add", "kiosk", "3", "4")[0] == 0
    db = home / "navigation.db"
    before = db.read_bytes()
    mine = tmp_path / "mine.svg"
    mine.write_text("not a drawing")
    other = tmp_path / "other.db"
    sqlite3.connect(other).execute("CREATE TABLE t (x)").connection.commit()
    behaviour = tmp_path / "b.yaml"
    behaviour.write_bytes(default_behaviour_path().read_bytes())
    cases = [
        (["graph", "-o", str(mine)], mine, "not an earlier .svg image"),
        (["schema", "-o", str(db)], db, "in use"),
        (["schema", "-o", str(other)], other, "an SQLite database that is not an earlier schema"),
        (["schema", "-o", str(other), "--force"], other, "SQLite database: not overwritten"),
        (["map", "render", "-o", str(mine)], mine, "not an earlier .svg image"),
        (["graph", str(behaviour), "-o", str(behaviour), "--force"], behaviour, "in use"),
    ]
    for argv, target, message in cases:
        content = target.read_bytes()
        code, _, err = run_cli(capsys, *argv)
        assert code == 1 and message in err, (argv, err)
        assert len(err.strip().splitlines()) == 1
        assert target.read_bytes() == content
    content = behaviour.read_bytes()
    with monkeypatch.context() as patch:  # the copy as the behaviour in use
        patch.setattr(loader, "default_behaviour_path", lambda: behaviour)
        argv = ["map", "convert", str(DEFAULT_MAP_PATH), str(behaviour), "--force"]
        code, _, err = run_cli(capsys, *argv)
    assert code == 1 and "in use" in err and behaviour.read_bytes() == content
    schema = tmp_path / "schema.json"
    for _ in range(2):
        assert run_cli(capsys, "schema", "-o", str(schema))[0] == 0
    assert run_cli(capsys, "graph", "-o", str(mine), "--force")[0] == 0
    assert run_cli(capsys, "graph", "-o", str(mine))[0] == 0  # now an earlier drawing
    assert db.read_bytes() == before


def test_the_log_keeps_every_record_up_to_a_kill(home: Path, tmp_path: Path) -> None:
    log = tmp_path / "run.jsonl"
    proc = subprocess.Popen(
        [sys.executable, "-m", "cyborg.cli.main", "demo", "--log", str(log), "--speed", "1"],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        env={**os.environ, "CYBORG_HOME": str(home)},
    )
    try:
        assert proc.stdout is not None
        deadline = time.monotonic() + 60
        while b"--> idle" not in proc.stdout.readline():  # the view prints after the log
            assert time.monotonic() < deadline and proc.poll() is None
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    records = [json.loads(line) for line in log.read_text().splitlines()]
    assert any(r["kind"] == "state" and r.get("to_state") == "idle" for r in records)


def test_a_second_demo_on_one_home_is_warned(
    home: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    script = tmp_path / "quit.txt"
    script.write_text("/quit\n")
    _, out, _ = run_cli(capsys, "demo", "--script", str(script))
    assert "another demo" not in out
    other = HomeLock(home)  # the first demo, still running
    assert other.acquire()
    try:
        _, out, _ = run_cli(capsys, "demo", "--script", str(script))
        assert f"another demo is running on {home}" in out and "motivator database" in out
    finally:
        other.release()
    _, out, _ = run_cli(capsys, "demo", "--script", str(script))
    assert "another demo" not in out
