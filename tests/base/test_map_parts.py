"""The ARNL map reader's parts one by one: every error's exact text with its file and line,
warnings for skipped rows, extents and derived header lines (the mutation run's
survivors, docs/testing.md)."""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg.maps.arnl_map import (
    MAX_MAP_BYTES,
    ArnlMap,
    Cairn,
    MapError,
    format_map,
    parse_map,
    read_map,
)

BOUND = "the coordinate bound of +-10000000 mm (10 km)"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "m.map:1: empty map file"),
        ("\n  \n", "m.map:1: empty map file"),
        ("\n" + "x" * 50, "m.map:2: not an ARNL map: first line is " + repr("x" * 40)
         + ", expected one of 2D-Map, 2D-Map-Ex, 2D-Map-Ex2"),
        ("2D-Map\nNumPoints: 1\n\n" + "y" * 70,
         "m.map:4: expected 'Key: values' or a section, got " + repr("y" * 60)),
        ("2D-Map\nDATA\n1 2\n\nLINES\n0 0 1 1\n" + "1 2 3\n",
         "m.map:7: LINES: expected 4 numbers, got 3 in '1 2 3'"),
        ("2D-Map\nDATA\n1 x\n", "m.map:3: DATA: 'x' is not a number"),
    ],
)  # fmt: skip
def test_every_map_error_names_the_file_the_line_and_the_problem(text: str, message: str) -> None:
    with pytest.raises(MapError) as caught:
        parse_map(text, "m.map")
    assert str(caught.value) == message


def test_read_errors_name_the_file(tmp_path: Path) -> None:
    folder = tmp_path / "maps"
    folder.mkdir()
    missing = tmp_path / "gone.map"
    for path, message in (
        (folder, f"{folder}: is a folder, not a map file"),
        (Path("/dev/null"), "/dev/null: not a regular file (a device, pipe or socket?)"),
        (missing, f"{missing}: cannot read map: No such file or directory"),
    ):
        with pytest.raises(MapError) as caught:
            read_map(path)
        assert str(caught.value) == message
        assert caught.value.filename == str(path)


def test_a_map_of_exactly_the_size_bound_is_read_and_one_byte_more_is_not(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import cyborg.maps.arnl_map as arnl_map

    body = "2D-Map\nDATA\n1 2\n"
    monkeypatch.setattr(arnl_map, "MAX_MAP_BYTES", len(body))
    path = tmp_path / "m.map"
    path.write_text(body, encoding="utf-8")
    assert len(read_map(path).points) == 1
    path.write_text(body + "\n", encoding="utf-8")
    with pytest.raises(MapError) as caught:
        read_map(path)
    assert str(caught.value).startswith(f"{path}: ")
    assert MAX_MAP_BYTES == 200_000_000


def test_the_reader_s_encoding_note_comes_first_and_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "m.map"
    path.write_bytes(b'2D-Map\nCairn: Goal 0 0 0 "" ICON "Kantina \xd8st"\nDATA\n20000000 0\n')
    amap = read_map(path)
    assert amap.warnings[0].startswith(f"{path}: ") and "read as Windows-1252" in amap.warnings[0]
    assert amap.warnings[1].startswith(f"{path}:4: DATA: 1 row beyond")
    assert amap.filename == str(path)


@pytest.mark.parametrize(
    ("skipped", "shown"),
    [
        (1, "1 row beyond {b} skipped (line 3)"),
        (5, "5 rows beyond {b} skipped (line 3, 4, 5, 6, 7)"),
        (6, "6 rows beyond {b} skipped (line 3, 4, 5, 6, 7 and 1 more)"),
        (8, "8 rows beyond {b} skipped (line 3, 4, 5, 6, 7 and 3 more)"),
    ],
)
def test_skipped_rows_are_counted_and_the_first_five_named(skipped: int, shown: str) -> None:
    rows = "\n".join(["2e7 0"] * skipped)
    amap = parse_map(f"2D-Map\nDATA\n{rows}\n1 2\n", "m.map")
    assert amap.warnings == [f"m.map:3: DATA: {shown.format(b=BOUND)}"]
    assert amap.points.tolist() == [[1.0, 2.0]]


def test_a_cairn_beyond_the_bound_is_skipped_by_any_of_its_coordinates() -> None:
    for cairn in (
        'Cairn: Goal 0 2e7 0 "" ICON "far"',
        'Cairn: ForbiddenLine 0 0 0 "" ICON "far" 0 0 0 2e7',
    ):
        amap = parse_map(f"2D-Map\n{cairn}\nDATA\n", "m.map")
        assert amap.cairns == []
        kind = cairn.split()[1]
        assert amap.warnings == [f"m.map:2: Cairn {kind} 'far' lies beyond {BOUND}: skipped"]


def test_sections_of_one_kind_add_up_and_the_counts_see_them_all() -> None:
    amap = parse_map(
        "2D-Map\nNumPoints: 3\nNumLines: 2\nLINES\n0 0 1 1\nDATA\n1 1\nLINES\n2 2 3 3\n"
        "DATA\n2 2\n3 3\nSONAR_DATA\n5 5\nSONAR_DATA\n6 6\n",
        "m.map",
    )
    assert amap.points.tolist() == [[1, 1], [2, 2], [3, 3]]
    assert amap.lines.tolist() == [[0, 0, 1, 1], [2, 2, 3, 3]]
    assert amap.sensor_points["SONAR"].tolist() == [[5, 5], [6, 6]]
    assert amap.warnings == []  # both counts agree with every section's rows
    short = parse_map("2D-Map\nNumPoints: 4\nDATA\n1 1\nDATA\n2 2\n", "m.map")
    assert short.warnings == [
        "m.map: header says NumPoints 4 but the DATA section has 2 points"
        " (a truncated or hand-edited file?)"
    ]


_coord = st.integers(-50_000, 50_000).map(float)


@settings(max_examples=60, deadline=None)
@given(
    points=st.lists(st.tuples(_coord, _coord), max_size=8),
    lines=st.lists(st.tuples(_coord, _coord, _coord, _coord), max_size=5),
    cairns=st.lists(
        st.builds(
            Cairn,
            type=st.sampled_from(["Goal", "ForbiddenArea", "ForbiddenLine"]),
            x=_coord,
            y=_coord,
            theta=st.sampled_from([0.0, 30.0, 90.0]),
            extra=st.tuples(_coord, _coord, _coord, _coord),
        ),
        max_size=4,
    ),
)
def test_bounds_and_the_derived_header_cover_every_coordinate(
    points: list[tuple[float, float]],
    lines: list[tuple[float, ...]],
    cairns: list[Cairn],
) -> None:
    amap = ArnlMap(
        points=np.array(points, dtype=np.float64).reshape(-1, 2),
        lines=np.array(lines, dtype=np.float64).reshape(-1, 4),
        cairns=cairns,
    )
    xy = [*points, *((x1, y1) for x1, y1, _, _ in lines), *((x2, y2) for _, _, x2, y2 in lines)]
    for c in cairns:
        xy.append((c.x, c.y))
        if c.type == "ForbiddenArea":
            xy += c.area_corners()
    if xy:
        xs, ys = zip(*xy, strict=True)
        assert amap.bounds() == pytest.approx((min(xs), min(ys), max(xs), max(ys)))
    else:
        assert amap.bounds() == (0.0, 0.0, 0.0, 0.0)
    header = dict(parse_map(format_map(amap)).header)
    assert header["NumPoints"] == str(len(points)) and header["NumLines"] == str(len(lines))

    def pair(values: list[tuple[float, float]], pick: object) -> str:
        return " ".join(str(int(pick(v[i] for v in values))) for i in (0, 1))  # type: ignore[operator]

    if points:
        assert header["MinPos"] == pair(points, min) and header["MaxPos"] == pair(points, max)
    else:
        assert "MinPos" not in header
    ends = list(itertools.chain.from_iterable(((a, b), (c, d)) for a, b, c, d in lines))
    if lines:
        assert header["LineMinPos"] == pair(ends, min)
        assert header["LineMaxPos"] == pair(ends, max)
    else:
        assert "LineMinPos" not in header


def test_a_map_error_carries_its_file_and_line() -> None:
    error = MapError("bad", "f.map", 3)
    assert (str(error), error.filename, error.line) == ("f.map:3: bad", "f.map", 3)
    error = MapError("bad")
    assert (str(error), error.filename, error.line) == ("<map>: bad", "<map>", None)


def test_an_unknown_goal_lists_the_known_ones_or_none() -> None:
    amap = parse_map(
        '2D-Map\nCairn: Goal 0 0 0 "" ICON "b"\nCairn: Goal 0 0 0 "" ICON "a"\nDATA\n', "m.map"
    )
    with pytest.raises(MapError) as caught:
        amap.goal("c")
    assert str(caught.value) == "m.map: no goal named 'c' (goals: a, b)"
    with pytest.raises(MapError) as caught:
        parse_map("2D-Map\nDATA\n", "m.map").goal("c")
    assert str(caught.value) == "m.map: no goal named 'c' (goals: none)"


def test_the_size_refusal_says_both_sizes_in_megabytes() -> None:
    from cyborg.maps.arnl_map import _too_big

    assert _too_big(350_000_000) == "file is 350 MB, more than the 200 MB a map may have"


def test_undecodable_bytes_are_named_by_line_and_the_codec_used() -> None:
    from cyborg.maps.arnl_map import decode_map_bytes

    assert decode_map_bytes(b"\xef\xbb\xbf2D-Map\n") == ("2D-Map\n", None)  # UTF-8, BOM dropped
    assert decode_map_bytes(b"\n\xd8") == (
        "\n\u00d8",
        "not valid UTF-8 (byte 0xd8 on line 2): read as Windows-1252",
    )
    assert decode_map_bytes(b"\xd8\n") == (
        "\u00d8\n",
        "not valid UTF-8 (byte 0xd8 on line 1): read as Windows-1252",
    )
    assert decode_map_bytes(b"2D-Map\n\x81x") == (
        "2D-Map\n\x81x",
        "not valid UTF-8 (byte 0x81 on line 2): read as Latin-1",
    )


@pytest.mark.parametrize(
    ("cairn", "message"),
    [
        ('Cairn: Goal 0 x 0 "" ICON "a"', "m.map:2: Cairn: 'x' is not a number"),
        ('Cairn: ForbiddenLine 0 0 0 "" ICON "a" 1 2 3 nan',
         "m.map:2: Cairn: 'nan' is not a finite number"),
        ("Cairn: Goal 0 0", 'm.map:2: Cairn needs at least: Type X Y Theta "InternalName" ICON'
         ' "Label"'),
    ],
)  # fmt: skip
def test_a_bad_cairn_is_named_with_its_line(cairn: str, message: str) -> None:
    with pytest.raises(MapError) as caught:
        parse_map(f"2D-Map\n{cairn}\nDATA\n", "m.map")
    assert str(caught.value) == message


def test_words_after_the_label_are_the_description_and_an_empty_icon_is_written_icon() -> None:
    amap = parse_map('2D-Map\nCairn: Goal 1.5 0 0 "" "" "a" no go\nDATA\n')
    assert amap.cairns[0].description == "no go"
    assert 'Cairn: Goal 1.5 0 0 "" ICON "a" "no go"' in format_map(amap)
    custom = parse_map('2D-Map\nCairn: Goal 0 0 0 "" MyIcon "a"\nDATA\n')
    assert 'Cairn: Goal 0 0 0 "" MyIcon "a"' in format_map(custom)


def test_rows_are_written_as_integers_when_every_value_is_one() -> None:
    text = format_map(parse_map("2D-Map\nLINES\n0 0 1.5 2\nDATA\n1 2\n-3 4\n"))
    assert text.endswith("LINES\n0 0 1.5 2\nDATA\n1 2\n-3 4\n")
    assert "LineMinPos: 0 0\nLineMaxPos: 1.5 2\n" in text
    assert "MinPos: -3 2\nMaxPos: 1 4\n" in text
    halves = format_map(parse_map("2D-Map\nDATA\n2 4\n1 3.5\n"))
    assert halves.endswith("DATA\n2 4\n1 3.5\n")


def test_a_written_map_is_utf8_replaces_the_old_file_and_leaves_no_temporary(
    tmp_path: Path,
) -> None:
    from cyborg.maps.arnl_map import write_map

    path = tmp_path / "m.map"
    path.write_text("old", encoding="utf-8")
    write_map(parse_map('2D-Map\nCairn: Goal 0 0 0 "" ICON "Kantina \u00d8st"\nDATA\n'), path)
    assert "Kantina \u00d8st".encode() in path.read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.map"]
    missing = tmp_path / "no" / "m.map"
    with pytest.raises(MapError) as caught:
        write_map(ArnlMap(), missing)
    assert str(caught.value) == f"{missing}: cannot write map: No such file or directory"


def test_with_cairns_copies_the_cairn_list_and_the_header() -> None:
    from cyborg.maps.arnl_map import with_cairns

    amap = parse_map('2D-Map\nKey: v\nCairn: Goal 0 0 0 "" ICON "a"\nDATA\n1 2\n')
    goal = Cairn("Goal", 5, 5, 0, label="b")
    cairns = [goal]
    copy = with_cairns(amap, cairns)
    assert copy.cairns == [goal] and copy.cairns is not cairns
    assert copy.header == amap.header and copy.header is not amap.header
    assert amap.cairns[0].label == "a" and copy.points is amap.points


def test_without_a_file_name_errors_say_map() -> None:
    from cyborg.maps.arnl_map import parse_cairn

    with pytest.raises(MapError) as caught:
        parse_map("")
    assert str(caught.value) == "<map>:1: empty map file"
    with pytest.raises(MapError) as caught:
        parse_cairn("Goal 0")
    assert str(caught.value).startswith("<map>:0: Cairn needs at least")


def test_a_map_with_a_header_and_no_section_has_no_points() -> None:
    amap = parse_map("2D-Map\nResolution: 100\nEmpty:\n")
    assert len(amap.points) == 0 and amap.header == [("Resolution", "100"), ("Empty", "")]
    assert format_map(amap) == "2D-Map\nResolution: 100\nEmpty:\nNumPoints: 0\nNumLines: 0\nDATA\n"


def test_derived_header_lines_keep_their_place_once_and_vanish_without_data() -> None:
    text = (
        "2D-Map\nMaxPos: 9 9\nResolution: 100\nMinPos: 0 0\nMinPos: 1 1\nLineMinPos: 0 0\n"
        "DATA\n1 2\n"
    )
    out = format_map(parse_map(text))
    assert out.startswith("2D-Map\nMaxPos: 1 2\nResolution: 100\nMinPos: 1 2\nNumPoints: 1\n")
    assert "LineMinPos" not in out and out.count("MinPos") == 1


def test_data_rows_are_checked_one_by_one_whatever_numpy_accepts() -> None:
    for rows, message in (
        ("1 2 # a comment", "m.map:3: DATA: expected 2 numbers, got 5 in '1 2 # a comment'"),
        ("5", "m.map:3: DATA: expected 2 numbers, got 1 in '5'"),
        ("1 " * 40, f"m.map:3: DATA: expected 2 numbers, got 40 in {('1 ' * 40).strip()[:60]!r}"),
    ):
        with pytest.raises(MapError) as caught:
            parse_map(f"2D-Map\nDATA\n{rows}\n", "m.map")
        assert str(caught.value) == message


def test_a_section_of_blank_lines_has_no_rows_and_a_sensor_name_may_hold_digits() -> None:
    amap = parse_map("2D-Map\nLINES\n\n   \nDATA\n1 2\nS1_DATA\n3 4\n")
    assert amap.lines.shape == (0, 4) and amap.points.tolist() == [[1, 2]]
    assert amap.sensor_points["S1"].tolist() == [[3, 4]]


def test_coordinates_exactly_at_the_bound_are_kept() -> None:
    amap = parse_map("2D-Map\nCairn: Goal 10000000 -10000000 0 \"\" ICON \"edge\"\nDATA\n"
                     "10000000 -10000000\n")  # fmt: skip
    assert amap.points.tolist() == [[1e7, -1e7]] and len(amap.cairns) == 1
    assert amap.warnings == []


def test_a_forbidden_area_without_its_rectangle_has_no_corners() -> None:
    area = Cairn("ForbiddenArea", 1.0, 2.0, 30.0)
    assert area.area_corners() == []
    assert ArnlMap(cairns=[area]).bounds() == (1.0, 2.0, 1.0, 2.0)


def test_a_file_that_grew_past_the_bound_after_its_size_was_checked_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import os

    import cyborg.maps.arnl_map as arnl_map
    from cyborg.maps.arnl_map import _too_big

    body = "2D-Map\nDATA\n1 2\n"
    monkeypatch.setattr(arnl_map, "MAX_MAP_BYTES", len(body))
    path = tmp_path / "m.map"
    path.write_text(body + "3 4\n", encoding="utf-8")
    real_stat = Path.stat

    def stat_before_growth(self: Path, **kw: Any) -> os.stat_result:
        info = real_stat(self, **kw)
        if self == path:  # what stat saw, a moment before the file grew
            return os.stat_result((*info[:6], len(body), *info[7:]))
        return info

    monkeypatch.setattr(Path, "stat", stat_before_growth)
    with pytest.raises(MapError) as caught:
        read_map(path)
    assert str(caught.value) == f"{path}: {_too_big(len(body) + 1)}"
    assert _too_big(1_500_000) == "file is 2 MB, more than the 0 MB a map may have"


def test_backslashes_and_quotes_in_names_survive_a_write_and_a_read() -> None:
    cairn = Cairn("Goal", 0, 0, 0, internal_name='a\\b "c"', label="C:\\maps\\", description="\\")
    again = parse_map(format_map(ArnlMap(cairns=[cairn])))
    assert again.cairns == [cairn]
