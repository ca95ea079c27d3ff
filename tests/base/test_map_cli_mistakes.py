"""`cyborg map ...` on a user's mistakes: one-line errors (exit 1) or argparse usage
errors (exit 2), never a traceback; warnings the reader survived are shown."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from cyborg.maps.default_map import DEFAULT_MAP_PATH
from tests.cli import run_cli

Capsys = pytest.CaptureFixture[str]


run = run_cli


def one_line_error(capsys: Capsys, *argv: str) -> str:
    code, _out, err = run(capsys, *argv)
    assert code == 1, err
    assert len(err.strip().splitlines()) == 1 and err.startswith("cyborg: error: ")
    return err


@pytest.fixture
def far_map(tmp_path: Path) -> Path:
    path = tmp_path / "far.map"
    path.write_text(
        '2D-Map\nNumPoints: 3\nCairn: Goal 1e30 0 0 "" ICON "far"\n'
        'Cairn: Goal 1000 1000 0 "" ICON "a"\nCairn: Goal 3000 3000 0 "" ICON "b"\n'
        "DATA\n0 0\n1e300 5000\n5000 5000\n"
    )
    return path


# -- 1: the grid is bounded ------------------------------------------------------------


def test_a_tiny_resolution_is_a_one_line_error_with_a_way_out(capsys: Capsys) -> None:
    err = one_line_error(capsys, "map", "route", "cafeteria", "el6", "--resolution", "0.0001")
    assert "cells" in err and "limit" in err
    assert re.search(r"smallest resolution that fits is [\d.]+ m", err)


@pytest.mark.parametrize("value", ["nan", "inf", "0", "-0.1", "abc"])
def test_a_bad_resolution_is_a_usage_error(capsys: Capsys, value: str) -> None:
    code, _, err = run(capsys, "map", "route", "cafeteria", "el6", "--resolution", value)
    assert code == 2 and "--resolution" in err


# -- 2: absurd coordinates -------------------------------------------------------------


def test_far_points_are_skipped_and_the_route_planned(capsys: Capsys, far_map: Path) -> None:
    code, out, err = run(capsys, "map", "route", str(far_map), "a", "b", "--json")
    assert code == 0
    assert json.loads(out)["length_m"] > 2.8
    assert "cyborg: warning:" in err and "far.map:3:" in err and "far.map:8:" in err


def test_info_shows_the_skipped_objects(capsys: Capsys, far_map: Path) -> None:
    code, out, _ = run(capsys, "map", "info", str(far_map))
    assert code == 0
    warnings = [line for line in out.splitlines() if line.strip().startswith("warning:")]
    assert len(warnings) == 2 and "'far'" in warnings[0]
    code, out, _ = run(capsys, "map", "info", str(far_map), "--json")
    assert len(json.loads(out)["warnings"]) == 2


def test_a_skipped_goal_is_then_unknown(capsys: Capsys, far_map: Path) -> None:
    code, _, err = run(capsys, "map", "route", str(far_map), "a", "far")
    assert code == 1 and "no goal named 'far'" in err


# -- 3: render's output file -----------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "fragment"),
    [("x.txt", "cannot write .txt"), ("x.map", "cannot write .map"), ("noext", "no suffix")],
)
def test_render_refuses_what_it_cannot_write(
    capsys: Capsys, tmp_path: Path, name: str, fragment: str
) -> None:
    err = one_line_error(capsys, "map", "render", "-o", str(tmp_path / name))
    assert fragment in err and ".png" in err and ".svg" in err
    assert list(tmp_path.iterdir()) == []


def test_render_refuses_a_folder(capsys: Capsys, tmp_path: Path) -> None:
    err = one_line_error(capsys, "map", "render", "-o", str(tmp_path))
    assert "is a folder" in err
    assert not tmp_path.with_suffix(".png").exists()


def test_render_refuses_a_missing_folder(capsys: Capsys, tmp_path: Path) -> None:
    err = one_line_error(capsys, "map", "render", "-o", str(tmp_path / "no" / "x.png"))
    assert "does not exist" in err


def test_render_writes_svg_to_the_path_it_prints(capsys: Capsys, tmp_path: Path) -> None:
    target = tmp_path / "map.SVG"
    code, out, _ = run(capsys, "map", "render", "-o", str(target))
    assert code == 0 and out.strip() == f"wrote {target}"
    assert b"<svg" in target.read_bytes()[:500]
    assert [p.name for p in tmp_path.iterdir()] == ["map.SVG"]


def test_render_help_names_the_formats(capsys: Capsys) -> None:
    code, out, _ = run(capsys, "map", "render", "--help")
    assert code == 0 and "IMAGE" in out and ".svg" in out and "PNG" not in out.split("-o")[1]


# -- 4: not a map file ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("path", "fragment"), [("/dev/zero", "regular file"), ("/", "is a folder")]
)
def test_info_refuses_devices_and_folders(capsys: Capsys, path: str, fragment: str) -> None:
    assert fragment in one_line_error(capsys, "map", "info", path)


# -- 5: a truncated map ---------------------------------------------------------------


def test_info_warns_when_header_counts_disagree(capsys: Capsys, tmp_path: Path) -> None:
    path = tmp_path / "cut.map"
    path.write_text("2D-Map\nNumPoints: 2714\nDATA\n")
    code, out, _ = run(capsys, "map", "info", str(path))
    assert code == 0 and "points: 0" in out
    assert any("warning:" in line and "2714" in line for line in out.splitlines())
    code, out, _ = run(capsys, "map", "info")  # the shipped map: no warning
    assert "warning" not in out


# -- 6: encodings ---------------------------------------------------------------------


def test_info_reads_bom_and_latin1_maps(capsys: Capsys, tmp_path: Path) -> None:
    path = tmp_path / "bom.map"
    path.write_bytes(b'\xef\xbb\xbf2D-Map\nCairn: Goal 1 2 0 "" ICON "g"\nDATA\n')
    code, out, _ = run(capsys, "map", "info", str(path), "--json")
    assert code == 0 and json.loads(out)["goals"][0]["name"] == "g"
    path = tmp_path / "latin.map"
    path.write_bytes('2D-Map\nCairn: Goal 1 2 0 "" ICON "Kantina Øst"\nDATA\n'.encode("latin-1"))
    code, out, _ = run(capsys, "map", "info", str(path), "--json")
    assert code == 0 and json.loads(out)["goals"][0]["name"] == "Kantina Øst"


# -- 7: route's positions -------------------------------------------------------------


def test_a_map_file_with_to_forgotten_says_so(capsys: Capsys, tmp_path: Path) -> None:
    path = tmp_path / "quote.map"
    path.write_bytes(DEFAULT_MAP_PATH.read_bytes())
    code, _, err = run(capsys, "map", "route", str(path), "cafeteria")
    assert code == 2 and "usage:" in err and "FROM and TO" in err
    assert "no goal named" not in err


def test_an_existing_file_as_from_says_so(
    capsys: Capsys, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("mymap").write_bytes(DEFAULT_MAP_PATH.read_bytes())
    err = one_line_error(capsys, "map", "route", "mymap", "cafeteria")
    assert "'mymap' is a file" in err and "FROM TO" in err


def test_a_file_named_like_a_goal_does_not_hide_the_goal(
    capsys: Capsys, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    Path("cafeteria").write_text("not a map")
    code, out, _ = run(capsys, "map", "route", "cafeteria", "el6")
    assert code == 0 and out.startswith("cafeteria -> el6")


@pytest.mark.parametrize("positions", [[], ["cafeteria"], ["a", "b", "c", "d"]])
def test_a_wrong_number_of_positions_is_a_usage_error(capsys: Capsys, positions: list[str]) -> None:
    code, _, err = run(capsys, "map", "route", *positions)
    assert code == 2 and "usage: cyborg map route" in err and "FROM TO" in err


def test_a_format_whose_tool_is_missing_is_a_one_line_error(
    capsys: Capsys, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from matplotlib.figure import Figure

    def no_tex(*_args: object, **_kwargs: object) -> None:
        raise RuntimeError("'xelatex' not found")

    monkeypatch.setattr(Figure, "savefig", no_tex)
    err = one_line_error(capsys, "map", "render", "-o", str(tmp_path / "map.pgf"))
    assert "cannot write .pgf" in err and "xelatex" in err
