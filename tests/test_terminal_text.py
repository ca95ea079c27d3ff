"""Text that reaches a terminal, and command-line arguments that are not UTF-8."""

from __future__ import annotations

import os
import sqlite3
from pathlib import Path

import pytest

from cyborg.terminal import safe
from tests.cli import run_cli

NOT_UTF8 = os.fsdecode(b"caf\xe9x")  # what Python makes of `$'caf\xe9x'` in argv


def test_safe_escapes_what_steers_a_terminal() -> None:
    assert safe("go to the caf\u00e9, \t twice") == "go to the caf\u00e9, \t twice"
    assert safe("\x1b[2Jhi") == "\\x1b[2Jhi"  # clear screen
    assert safe("\x1b]0;owned\x07") == "\\x1b]0;owned\\x07"  # window title
    assert safe("a\nb\rc\x9bd") == "a\\x0ab\\x0dc\\x9bd"  # fake lines, C1 CSI
    assert safe("abc\u202edef") == "abc\\u202edef"  # right-to-left override
    assert safe(NOT_UTF8) == "caf\\udce9x"
    safe(NOT_UTF8).encode("utf-8")  # a lone surrogate no longer loses the line


@pytest.mark.parametrize(
    "argv",
    [
        ["places", "add", NOT_UTF8, "1", "1"],
        ["places", "add", "kiosk", "1", "1", "--alias", NOT_UTF8],
        ["sentences", "add", NOT_UTF8],
    ],
)
def test_non_utf8_arguments_are_one_line_errors(
    argv: list[str], home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run_cli(capsys, *argv)
    assert code == 1
    assert err.strip().splitlines() == [
        "cyborg: error: the argument 'caf\\xe9x' is not UTF-8 text: type it again in UTF-8 "
        "(is the terminal set to another encoding?)"
    ]
    assert not (home / "navigation.db").exists() or "kiosk" not in (
        (home / "navigation.db").read_bytes().decode("latin-1")
    )


def test_error_messages_reach_the_terminal_escaped(
    home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run_cli(capsys, "demo", "--script", "\x1b]0;owned\x07nowhere")
    assert code == 1
    assert "\x1b" not in err and "\\x1b]0;owned\\x07nowhere does not exist" in err


def test_a_damaged_schema_text_is_the_damaged_message(
    home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """sqlite3 raises UnicodeDecodeError (outside sqlite3.Error) for an error text that is
    not UTF-8, here a table name with a flipped byte."""
    assert run_cli(capsys, "places", "add", "kiosk", "1", "1")[0] == 0
    db = home / "navigation.db"
    conn = sqlite3.connect(db)
    conn.execute("PRAGMA writable_schema = ON")
    conn.execute(
        "UPDATE sqlite_master SET name = CAST(X'63616c9c' AS TEXT), "
        "sql = CAST(X'435245415445205441424c452078289c9c29' AS TEXT) WHERE name = 'calendar'"
    )
    conn.commit()
    conn.close()
    before = db.read_bytes()
    for argv in (["places", "list"], ["places", "add", "desk", "2", "2"]):
        code, _, err = run_cli(capsys, *argv)
        assert code == 1
        lines = err.strip().splitlines()
        assert len(lines) == 1 and "is damaged (text that is not UTF-8)" in lines[0], err
    assert db.read_bytes() == before
