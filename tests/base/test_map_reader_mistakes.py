"""The map reader on files a user may get wrong: absurd coordinates, devices, huge
files, truncated data, byte-order marks and Latin-1 text."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from cyborg.maps import arnl_map
from cyborg.maps.arnl_map import MAX_COORDINATE_MM, MapError, parse_map, read_map
from cyborg.maps.default_map import DEFAULT_MAP_PATH

GOALS = 'Cairn: Goal 1000 1000 0 "" ICON "a"\nCairn: Goal 3000 3000 0 "" ICON "b"\n'


# -- coordinates beyond the bound are skipped with a warning that names the line ----


def test_a_goal_far_beyond_the_bound_is_skipped_with_its_line() -> None:
    m = parse_map(f'2D-Map\nCairn: Goal 1e30 0 0 "" ICON "far"\n{GOALS}DATA\n0 0\n', "f.map")
    assert [g.label for g in m.goals()] == ["a", "b"]
    assert len(m.warnings) == 1
    assert m.warnings[0].startswith("f.map:2:") and "'far'" in m.warnings[0]
    assert max(abs(v) for v in m.bounds()) <= MAX_COORDINATE_MM


@pytest.mark.parametrize("value", ["1e300", f"{MAX_COORDINATE_MM * 1.5:.0f}", "-1e8"])
def test_data_rows_beyond_the_bound_are_skipped_and_the_rest_kept(value: str) -> None:
    text = f"2D-Map\n{GOALS}DATA\n0 0\n\n{value} 5000\n7 8\nLINES\n0 0 {value} 0\n1 2 3 4\n"
    m = parse_map(text, "f.map")
    assert m.points.tolist() == [[0, 0], [7, 8]]
    assert m.lines.tolist() == [[1, 2, 3, 4]]
    assert any(w.startswith("f.map:7:") and "DATA" in w for w in m.warnings)
    assert any(w.startswith("f.map:10:") and "LINES" in w for w in m.warnings)


def test_a_point_just_inside_the_bound_is_kept() -> None:
    edge = f"{MAX_COORDINATE_MM:.0f}"
    m = parse_map(f"2D-Map\nDATA\n{edge} -{edge}\n")
    assert m.points.tolist() == [[MAX_COORDINATE_MM, -MAX_COORDINATE_MM]]
    assert m.warnings == []


def test_a_forbidden_area_with_far_corners_is_skipped() -> None:
    m = parse_map('2D-Map\nCairn: ForbiddenArea 0 0 0 "" ICON "z" 0 0 1e12 5\nDATA\n')
    assert m.forbidden_areas() == [] and "'z'" in m.warnings[0]


@pytest.mark.parametrize("token", ["nan", "inf", "-Infinity"])
def test_not_a_number_and_infinity_are_still_refused(token: str) -> None:
    with pytest.raises(MapError, match="finite"):
        parse_map(f'2D-Map\nCairn: Goal {token} 0 0 "" ICON "g"\n')
    with pytest.raises(MapError, match="finite") as info:
        parse_map(f"2D-Map\nDATA\n1 2\n{token} 3\n", "f.map")
    assert info.value.line == 4


# -- files that are not maps at all ---------------------------------------------------


def test_a_device_is_refused_without_reading_it() -> None:
    with pytest.raises(MapError, match="not a regular file"):
        read_map("/dev/zero")


def test_a_pipe_is_refused_without_blocking(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.map"
    os.mkfifo(fifo)
    with pytest.raises(MapError, match="not a regular file"):
        read_map(fifo)


def test_a_folder_is_refused(tmp_path: Path) -> None:
    with pytest.raises(MapError, match="is a folder, not a map file"):
        read_map(tmp_path)


def test_a_file_over_the_size_bound_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "big.map"
    path.write_text("2D-Map\nDATA\n" + "1 2\n" * 100)
    read_map(path)  # fine at the real bound
    monkeypatch.setattr(arnl_map, "MAX_MAP_BYTES", 200)
    with pytest.raises(MapError, match="more than the"):
        read_map(path)


# -- header counts that disagree with the data ----------------------------------------


def test_a_truncated_map_is_accepted_with_a_warning() -> None:
    m = parse_map("2D-Map\nNumPoints: 2714\nNumLines: 2\nLINES\n0 0 1 1\nDATA\n", "t.map")
    assert len(m.points) == 0 and len(m.lines) == 1
    assert len(m.warnings) == 2
    assert "NumPoints 2714" in m.warnings[0] and " 0 points" in m.warnings[0]
    assert "NumLines 2" in m.warnings[1] and " 1 lines" in m.warnings[1]


def test_counts_that_agree_give_no_warning() -> None:
    assert parse_map("2D-Map\nNumPoints: 2\nDATA\n1 2\n3 4\n").warnings == []
    assert read_map(DEFAULT_MAP_PATH).warnings == []


def test_skipped_rows_are_not_reported_again_as_a_count_mismatch() -> None:
    m = parse_map("2D-Map\nNumPoints: 2\nDATA\n1 2\n1e300 4\n")
    assert len(m.points) == 1 and len(m.warnings) == 1 and "beyond" in m.warnings[0]


# -- text encodings -------------------------------------------------------------------


def test_a_byte_order_mark_is_accepted(tmp_path: Path) -> None:
    path = tmp_path / "bom.map"
    path.write_bytes(b'\xef\xbb\xbf2D-Map\nCairn: Goal 1 2 0 "" ICON "g"\nDATA\n0 0\n')
    m = read_map(path)
    assert m.magic == "2D-Map" and m.goal("g").x == 1 and m.warnings == []
    assert parse_map("\ufeff2D-Map\nDATA\n1 2\n").points.tolist() == [[1, 2]]


def test_a_latin1_map_is_decoded_as_latin1_with_a_note(tmp_path: Path) -> None:
    path = tmp_path / "latin.map"
    text = '2D-Map\nCairn: Goal 1000 0 0 "" ICON "Kantina Øst"\nDATA\n0 0\n'
    path.write_bytes(text.encode("latin-1"))
    m = read_map(path)
    assert m.goal("kantina øst").label == "Kantina Øst"
    assert "not valid UTF-8" in m.warnings[0] and "line 2" in m.warnings[0]


def test_windows_1252_bytes_and_undefined_ones_still_decode(tmp_path: Path) -> None:
    path = tmp_path / "cp.map"
    path.write_bytes(b'2D-Map\nCairn: Goal 0 0 0 "" ICON "5 \x80"\nDATA\n')
    assert read_map(path).goals()[0].label == "5 €"
    path.write_bytes(b'2D-Map\nCairn: Goal 0 0 0 "" ICON "x\x81"\nDATA\n')  # not in cp1252
    assert read_map(path).goals()[0].label == "x\x81"


def test_utf8_is_decoded_strictly_as_utf8(tmp_path: Path) -> None:
    path = tmp_path / "utf8.map"
    path.write_text('2D-Map\nCairn: Goal 0 0 0 "" ICON "Kantina Øst"\nDATA\n', encoding="utf-8")
    m = read_map(path)
    assert m.goals()[0].label == "Kantina Øst" and m.warnings == []
