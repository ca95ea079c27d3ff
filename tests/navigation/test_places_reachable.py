"""`cyborg places add` refuses places the robot cannot reach; `cyborg places check`."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cyborg.cli.main import main


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def db(tmp_path: Path) -> str:
    return str(tmp_path / "nav.sqlite")


@pytest.mark.parametrize(
    ("x", "y", "fragment"),
    [
        ("500", "500", "is off the map"),
        ("0", "3", "inside a wall"),  # the atrium's west wall
        ("25", "15", "no route from the start"),  # outside the building's walls
    ],
)
def test_an_unreachable_place_is_refused_in_one_line(
    capsys: pytest.CaptureFixture[str], db: str, x: str, y: str, fragment: str
) -> None:
    code, _, err = run(capsys, "places", "add", "toilet", x, y, "--db", db)
    assert code == 1
    assert len(err.strip().splitlines()) == 1 and fragment in err and "--force" in err
    code, out, _ = run(capsys, "places", "list", "--json", "--db", db)
    assert "toilet" not in out


def test_force_keeps_it_with_a_warning(capsys: pytest.CaptureFixture[str], db: str) -> None:
    code, out, err = run(capsys, "places", "add", "mars", "500", "500", "--force", "--db", db)
    assert code == 0 and "place 'mars'" in out
    assert err.startswith("cyborg: warning:") and "off the map" in err
    code, out, _ = run(capsys, "places", "list", "--json", "--db", db)
    assert any(p["name"] == "mars" for p in json.loads(out))


def test_check_lists_the_places_it_cannot_reach(
    capsys: pytest.CaptureFixture[str], db: str
) -> None:
    assert run(capsys, "places", "add", "bench corner", "12", "9", "--db", db)[0] == 0
    code, out, _ = run(capsys, "places", "check", "--db", db)
    assert code == 0 and "places reachable" in out
    run(capsys, "places", "add", "toilet", "25", "15", "--force", "--db", db)
    code, out, _ = run(capsys, "places", "check", "--json", "--db", db)
    assert code == 1
    report = json.loads(out)
    assert [p["name"] for p in report["unreachable"]] == ["toilet"]
    assert "no route" in report["unreachable"][0]["reason"]
