"""ROS map_server maps (issue 15): read as map_server reads them, written as map_saver
writes them, converted from and back to ARNL without losing walls or goals, and the
shipped map in both formats. Real files throughout (Pillow reads and writes them)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from cyborg.maps.default_map import DEFAULT_MAP_PATH, DEFAULT_MAP_SERVER_PATH
from cyborg.maps.map_files import load_map, save_map, wall_agreement
from cyborg.maps.map_server import read_occupancy
from cyborg.maps.occupancy import grid_from_map
from cyborg.maps.planner import plan_route
from tests.cli import run_cli

Capsys = pytest.CaptureFixture[str]


def write_yaml(folder: Path, image: str, **keys: object) -> Path:
    doc = {"image": image, "resolution": 0.1, "origin": [0.0, 0.0, 0.0], **keys}
    path = folder / "m.yaml"
    path.write_text("".join(f"{k}: {json.dumps(v)}\n" for k, v in doc.items()))
    return path


def room(folder: Path, suffix: str = ".pgm", mode: str = "L") -> Path:
    """A 4 x 3 m room at 0.1 m: a wall around, black = occupied, white = free, and a
    grey (unknown) patch; row 0 of the image is the top (y = 3 m)."""
    pixels = np.full((30, 40), 254, dtype=np.uint8)
    pixels[0, :] = pixels[-1, :] = pixels[:, 0] = pixels[:, -1] = 0
    pixels[1:4, 30:39] = 205
    img = Image.fromarray(pixels, mode="L").convert(mode)
    path = folder / f"room{suffix}"
    img.save(path)
    return path


def test_cells_are_read_as_map_server_reads_them(tmp_path: Path) -> None:
    room(tmp_path)
    occ = read_occupancy(write_yaml(tmp_path, "room.pgm"))
    assert occ.occupied.shape == (30, 40)
    assert occ.occupied[0].all() and occ.occupied[-1].all()  # bottom and top walls
    assert not occ.occupied[1:-1, 1:-1].any()
    # the grey patch near the image's top is unknown, at the top rows of the map
    assert occ.unknown[26:29, 30:39].all() and occ.unknown.sum() == 27


def test_negate_swaps_black_and_white(tmp_path: Path) -> None:
    room(tmp_path)
    occ = read_occupancy(write_yaml(tmp_path, "room.pgm", negate=1))
    assert occ.occupied[1:-1, 1:-1].all() and not occ.occupied[0].any()


def test_thresholds_decide_occupied_free_and_unknown(tmp_path: Path) -> None:
    room(tmp_path)  # grey 205: p = 0.196
    occ = read_occupancy(write_yaml(tmp_path, "room.pgm", occupied_thresh=0.15, free_thresh=0.1))
    assert occ.occupied[26:29, 30:39].all()


def test_raw_mode_takes_values_as_occupancy(tmp_path: Path) -> None:
    pixels = np.array([[0, 50, 100], [64, 65, 255]], dtype=np.uint8)
    Image.fromarray(pixels, mode="L").save(tmp_path / "raw.png")
    occ = read_occupancy(write_yaml(tmp_path, "raw.png", mode="raw"))
    # flipped: image row 1 is map row 0
    assert occ.occupied.tolist() == [[False, True, False], [False, False, True]]
    assert occ.unknown.tolist() == [[False, False, True], [False, False, False]]


@pytest.mark.parametrize(("suffix", "mode"), [(".png", "L"), (".png", "RGB"), (".pgm", "L")])
def test_png_and_pgm_images_give_the_same_walls(tmp_path: Path, suffix: str, mode: str) -> None:
    room(tmp_path, suffix, mode)
    occ = read_occupancy(write_yaml(tmp_path, f"room{suffix}"))
    assert occ.occupied.sum() == 2 * 40 + 2 * 28


def test_a_plain_p2_pgm_is_read(tmp_path: Path) -> None:
    (tmp_path / "p2.pgm").write_text("P2\n# plain\n3 2\n255\n0 254 0\n254 254 254\n")
    occ = read_occupancy(write_yaml(tmp_path, "p2.pgm"))
    assert occ.occupied.tolist() == [[False, False, False], [True, False, True]]


def test_a_room_read_from_yaml_plans_inside_and_not_through_walls(tmp_path: Path) -> None:
    room(tmp_path)
    amap = load_map(write_yaml(tmp_path, "room.pgm", origin=[-2.0, 5.0, 0.0]))
    grid = grid_from_map(amap, 0.1, 0.3)
    route = plan_route(grid, (-1.2, 6.5), (1.2, 6.5))
    assert 2.3 < route.length_m < 2.6
    assert grid.occupied_at(-1.95, 6.5) and not grid.occupied_at(-1.8, 6.5)


def test_origin_yaw_rotates_the_cells(tmp_path: Path) -> None:
    Image.fromarray(np.array([[0]], dtype=np.uint8), mode="L").save(tmp_path / "dot.pgm")
    amap = load_map(write_yaml(tmp_path, "dot.pgm", origin=[1.0, 2.0, 1.5707963267948966]))
    assert np.allclose(amap.points, [[950.0, 2050.0]])


# -- ARNL <-> map_server ------------------------------------------------------------
def test_the_shipped_map_converted_and_back_keeps_walls_and_goals(tmp_path: Path) -> None:
    arnl = load_map(DEFAULT_MAP_PATH)
    save_map(arnl, tmp_path / "gg.yaml")
    as_yaml = load_map(tmp_path / "gg.yaml")
    save_map(as_yaml, tmp_path / "back.map")
    back = load_map(tmp_path / "back.map")
    for other in (as_yaml, back):
        assert wall_agreement(arnl, other) > 0.99
        assert [(g.label, g.type, g.x, g.y, g.theta) for g in other.goals()] == [
            (g.label, g.type, g.x, g.y, g.theta) for g in arnl.goals()
        ]
        assert other.forbidden_areas() == arnl.forbidden_areas()
        assert other.forbidden_lines() == arnl.forbidden_lines()
    assert back.header_value("Display") == arnl.header_value("Display")


def test_routes_are_nearly_as_long_on_both_formats() -> None:
    lengths = []
    for path in (DEFAULT_MAP_PATH, DEFAULT_MAP_SERVER_PATH):
        amap = load_map(path)
        grid = grid_from_map(amap)
        a, b = amap.goal("cafeteria"), amap.goal("el6")
        lengths.append(
            plan_route(grid, (a.x / 1000, a.y / 1000), (b.x / 1000, b.y / 1000)).length_m
        )
    assert lengths[1] == pytest.approx(lengths[0], rel=0.02)


def test_the_shipped_map_server_files_are_the_conversion_of_the_arnl_map(
    tmp_path: Path,
) -> None:
    save_map(load_map(DEFAULT_MAP_PATH), tmp_path / "glassgarden.yaml")
    for name in ("glassgarden.yaml", "glassgarden.pgm", "glassgarden.places.yaml"):
        shipped = DEFAULT_MAP_PATH.parent / name
        assert shipped.read_bytes() == (tmp_path / name).read_bytes(), (
            f"{name} is stale: run python -m cyborg.maps.default_map"
        )


def test_a_map_without_goals_leaves_no_places_file(tmp_path: Path) -> None:
    room(tmp_path)
    amap = load_map(write_yaml(tmp_path, "room.pgm"))
    (tmp_path / "out.places.yaml").write_text("cairns: []\n")  # stale, from before
    save_map(amap, tmp_path / "out.yaml")
    assert not (tmp_path / "out.places.yaml").exists()


# -- the command line ---------------------------------------------------------------
def test_convert_says_where_the_goals_went_and_how_well_walls_agree(
    capsys: Capsys, tmp_path: Path
) -> None:
    code, out, err = run_cli(
        capsys, "map", "convert", str(DEFAULT_MAP_PATH), str(tmp_path / "g.yaml")
    )
    assert code == 0, err
    lines = out.splitlines()
    assert "g.pgm" in lines[0]
    assert lines[1].startswith("12 goals and forbidden areas") and "g.places.yaml" in lines[1]
    assert "walls agree with glassgarden.map on 100.00 %" in lines[2]
    code, out, err = run_cli(
        capsys, "map", "convert", str(tmp_path / "g.yaml"), str(tmp_path / "b.map")
    )
    assert code == 0 and "9 of 9 goals kept" in out


def test_map_commands_take_the_yaml_form(capsys: Capsys) -> None:
    yaml_map = str(DEFAULT_MAP_SERVER_PATH)
    code, out, _ = run_cli(capsys, "map", "info", yaml_map, "--json")
    info = json.loads(out)
    assert code == 0 and info["format"] == "map_server" and len(info["goals"]) == 9
    code, out, _ = run_cli(capsys, "map", "route", yaml_map, "cafeteria", "el6", "--json")
    on_yaml = json.loads(out)["length_m"]
    code, out, _ = run_cli(capsys, "map", "route", "cafeteria", "el6", "--json")
    assert on_yaml == pytest.approx(json.loads(out)["length_m"], rel=0.02)


OK = "image: room.pgm\n"


def one_line_error(capsys: Capsys, *argv: str) -> str:
    code, _out, err = run_cli(capsys, *argv)
    assert code == 1, err
    assert len(err.strip().splitlines()) == 1 and err.startswith("cyborg: error: "), err
    return err


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("image: room.pgm\nresolution: [\n", "m.yaml:3: not valid YAML"),
        ("- a list\n", "m.yaml: a map_server map is a YAML mapping"),
        ("image: room.pgm\norigin: [0, 0, 0]\n", "m.yaml: missing 'resolution'"),
        (OK + "resolution: -1\norigin: [0, 0, 0]\n", "m.yaml:2: 'resolution' must be > 0"),
        (OK + "resolution: .1\norigin: [0, 0]\nmode: fancy\n", "m.yaml:4: 'mode' must be"),
        (OK + "resolution: .1\norigin: [0, nan]\n", "m.yaml:3: 'origin' must be"),
        (OK + "resolution: .1\norigin: [0, 0]\nnegate: 2\n", "m.yaml:4: 'negate' must be 0 or 1"),
        (OK + "resolution: .1\norigin: [0, 0]\nfree_thresh: 0.9\n", "free_thresh < occupied"),
        ("image: nothere.pgm\nresolution: .1\norigin: [0, 0]\n", "its image"),
        ("image: m.yaml\nresolution: .1\norigin: [0, 0]\n", "not an image that can be read"),
    ],
)  # fmt: skip
def test_bad_yaml_or_image_is_one_line_naming_the_file(
    capsys: Capsys, tmp_path: Path, text: str, expected: str
) -> None:
    room(tmp_path)
    path = tmp_path / "m.yaml"
    path.write_text(text)
    err = one_line_error(capsys, "map", "info", str(path))
    assert expected in err


def test_the_image_instead_of_its_yaml_says_so(capsys: Capsys, tmp_path: Path) -> None:
    err = one_line_error(capsys, "map", "info", str(room(tmp_path)))
    assert "room.pgm: is an image" in err and ".yaml" in err


def test_a_broken_image_is_one_line_naming_the_image(capsys: Capsys, tmp_path: Path) -> None:
    (tmp_path / "room.pgm").write_bytes(b"P5\n40 30\n255\n" + b"\x00" * 10)  # truncated
    err = one_line_error(
        capsys, "map", "route", str(write_yaml(tmp_path, "room.pgm")), "0,0", "1,1"
    )
    assert "room.pgm" in err


def test_a_bad_places_file_is_one_line_naming_it(capsys: Capsys, tmp_path: Path) -> None:
    room(tmp_path)
    write_yaml(tmp_path, "room.pgm")
    (tmp_path / "m.places.yaml").write_text("cairns:\n- {type: Goal, x: abc}\n")
    err = one_line_error(capsys, "map", "info", str(tmp_path / "m.yaml"))
    assert "m.places.yaml" in err and "cairn 1" in err and "'x'" in err


def test_convert_does_not_overwrite_what_is_not_a_map(capsys: Capsys, tmp_path: Path) -> None:
    (tmp_path / "notes.pgm").write_text("my notes\n")
    err = one_line_error(
        capsys, "map", "convert", str(DEFAULT_MAP_PATH), str(tmp_path / "notes.yaml")
    )
    assert "notes.pgm" in err and "--force" in err
    assert (tmp_path / "notes.pgm").read_text() == "my notes\n"
    err = one_line_error(capsys, "map", "convert", str(DEFAULT_MAP_PATH), str(tmp_path / "x.txt"))
    assert "must end in .map" in err


def test_places_commands_take_the_yaml_form(
    capsys: Capsys, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path))
    yaml_map = str(DEFAULT_MAP_SERVER_PATH)
    code, out, err = run_cli(capsys, "places", "check", "--map", yaml_map, "--json")
    assert code == 0, err
    assert json.loads(out)["unreachable"] == []
    err = one_line_error(capsys, "places", "add", "wall", "20", "10", "--map", yaml_map)
    assert "inside a wall" in err
    code, out, err = run_cli(capsys, "places", "import-map", yaml_map, "--json")
    assert code == 0, err
    assert json.loads(out)["goals"] == 9
