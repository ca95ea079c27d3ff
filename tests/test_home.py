"""The data folder: $CYBORG_HOME / --home, and the mistakes a user can make with it."""

from __future__ import annotations

from pathlib import Path

import pytest

from cyborg.cli.main import main
from cyborg.errors import CyborgError
from cyborg.home import home_dir


def test_home_is_created_and_honours_the_environment(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path / "a" / "b"))
    assert home_dir() == tmp_path / "a" / "b" and (tmp_path / "a" / "b").is_dir()


@pytest.mark.parametrize(("sub", "words"), [("", "is a file"), ("inner", "is a file")])
def test_a_home_that_is_a_file_is_one_line(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    sub: str,
    words: str,
) -> None:
    file = tmp_path / "homefile"
    file.write_text("not a folder")
    home = file / sub if sub else file
    monkeypatch.setenv("CYBORG_HOME", str(home))
    with pytest.raises(CyborgError, match=words):
        home_dir()
    for argv in (
        ["places", "list"],
        ["motivator", "list"],
        ["--home", str(home), "places", "list"],
    ):
        assert main(argv) == 1
        err = capsys.readouterr().err
        assert words in err and "Traceback" not in err
    assert file.read_text() == "not a folder"
