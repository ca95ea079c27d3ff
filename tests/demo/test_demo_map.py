"""`cyborg demo --map FILE` (issue 15): the robot drives on the user's map, ARNL or
map_server; the base and navigation both use it."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from cyborg.cli.main import main
from cyborg.maps.default_map import DEFAULT_MAP_PATH
from cyborg.maps.map_files import load_map, save_map
from tests.cli import run_cli

TRIP = "/until idle 30\ngo to the cafeteria\n/until idle 300\n"


@pytest.fixture(autouse=True)
def home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path / "home"))
    return tmp_path / "home"


def closed_cafeteria(folder: Path) -> Path:
    """The shipped map with the cafeteria's door (x -13..-11 at y 9.5) walled up, as a
    map_server map."""
    amap = load_map(DEFAULT_MAP_PATH)
    wall = np.array([[x, 9500.0] for x in range(-13000, -10999, 50)])
    amap.points = np.vstack([amap.points, wall])
    path = folder / "closed.yaml"
    save_map(amap, path)
    return path


def said(log: Path) -> list[str]:
    records = [json.loads(line) for line in log.read_text().splitlines()]
    return [str(r["text"]) for r in records if r["kind"] == "say"]


def poses(log: Path) -> list[tuple[float, float]]:
    records = [json.loads(line) for line in log.read_text().splitlines()]
    return [(r["x"], r["y"]) for r in records if r["kind"] == "pose"]


def run(tmp_path: Path, *extra: str) -> Path:
    script = tmp_path / "trip.txt"
    script.write_text(TRIP)
    log = tmp_path / f"run{len(list(tmp_path.glob('run*.jsonl')))}.jsonl"
    assert main(["demo", "--script", str(script), "--log", str(log), *extra]) == 0
    return log


def test_the_demo_drives_on_the_map_given(tmp_path: Path) -> None:
    closed = run(tmp_path, "--map", str(closed_cafeteria(tmp_path)))
    assert any("cannot get there" in s for s in said(closed))
    start = poses(closed)[0]
    assert all(abs(x - start[0]) + abs(y - start[1]) < 0.01 for x, y in poses(closed))
    open_map = run(tmp_path, "--map", str(DEFAULT_MAP_PATH.with_suffix(".yaml")))
    assert not any("cannot get there" in s for s in said(open_map))
    assert any(abs(x + 11.0) < 0.3 and abs(y - 15.0) < 0.3 for x, y in poses(open_map))


def test_a_bad_map_is_one_line_before_the_demo_starts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("image: none.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    code, out, err = run_cli(capsys, "demo", "--map", str(bad), "--script", "/dev/null")
    assert code == 1 and err.count("\n") == 1
    assert "bad.yaml" in err and "none.pgm" in err and "does not exist" in err
    assert "demo" not in out


@pytest.mark.parametrize("module", ["ros_commands", "ros2_system_commands"])
def test_ros_up_passes_a_yaml_map_to_its_nodes_as_an_absolute_path(
    module: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import argparse
    import importlib

    from cyborg.maps.arnl_map import MapError

    node_args = importlib.import_module(f"cyborg.cli.{module}")._node_args
    save_map(load_map(DEFAULT_MAP_PATH), tmp_path / "mine.yaml")
    monkeypatch.chdir(tmp_path)
    args = argparse.Namespace(
        seed=0, profile="default", behaviour=None, map="mine.yaml", add=[], plugin=[]
    )
    out = node_args(args)
    assert out[out.index("--map") + 1] == str(tmp_path / "mine.yaml")
    (tmp_path / "mine.pgm").write_bytes(b"P5\n1 1\n255\n")  # truncated image
    with pytest.raises(MapError, match=r"mine\.pgm"):
        node_args(args)
