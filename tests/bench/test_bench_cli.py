"""`cyborg bench` runs figures and prints them in the promised format (it asserts no speed)."""

from __future__ import annotations

import json

import pytest

from cyborg.cli.main import main


def test_bench_json_prints_one_object_per_figure(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "controller", "--quick", "--json"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    figures = {row["name"]: row for row in map(json.loads, lines)}
    for name in (
        "controller.event_to_active_p50_ms",
        "controller.event_to_active_p99_ms",
        "controller.load_1000_states_s",
        "controller.transitions_per_s_flood",
    ):
        assert {"name", "value", "unit"} <= set(figures[name]) <= {"name", "value", "unit", "note"}
        assert figures[name]["value"] > 0
    assert "transitions" in figures["controller.event_to_active_p50_ms"]["note"]  # how measured
    assert figures["controller.flood_invariant_violations"]["value"] == 0


def test_unknown_area_is_a_clear_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "nonsense"]) == 1
    err = capsys.readouterr().err
    assert "unknown benchmark area nonsense" in err and "controller" in err


@pytest.mark.parametrize(
    ("options", "areas"),
    [
        (["--ros"], {"ros"}),
        (["--middleware", "ros2"], {"ros2"}),
        (["--ros2", "--distro", "kilted"], {"ros2"}),
    ],
)
def test_the_middleware_option_picks_its_areas(
    capsys: pytest.CaptureFixture[str], options: list[str], areas: set[str]
) -> None:
    assert main(["bench", "--list", *options]) == 0
    listed = {line.split()[0] for line in capsys.readouterr().out.splitlines()}
    assert listed == areas


def test_embedded_lists_every_area_but_the_ros_ones(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "--list"]) == 0
    every = {line.split()[0] for line in capsys.readouterr().out.splitlines()}
    assert main(["bench", "--list", "--middleware", "embedded"]) == 0
    embedded = {line.split()[0] for line in capsys.readouterr().out.splitlines()}
    assert {"controller", "dashboard", "system"} <= embedded
    assert embedded == every - {"ros", "ros2"}


def test_an_area_of_another_middleware_is_a_clear_error(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["bench", "ros", "--ros2"]) == 1
    err = capsys.readouterr().err.strip()
    assert (
        err
        == "cyborg: error: benchmark area ros runs on ROS 1, not ROS 2: leave out one of the two"
    )
