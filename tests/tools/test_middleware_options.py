"""One way to choose the middleware on every command that runs or attaches to a system,
and which running system an attaching command picks (`cyborg.cli.attach_target`)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from cyborg.cli.attach_target import Target, find_target
from cyborg.launch import run_file
from tests.cli import run_cli

COMMANDS = [
    ["scenario", "A"],
    ["dashboard"],
    ["record", "--log", "x.jsonl"],
    ["behaviour", "apply"],
    ["behaviour", "undo"],
    ["up"],
]
"""Every command that runs a system or attaches to one, with what it needs besides."""


@pytest.fixture
def home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty CYBORG_HOME (no run file) and no ROS_MASTER_URI."""
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path))
    monkeypatch.delenv("ROS_MASTER_URI", raising=False)
    monkeypatch.delenv("ROS_DOMAIN_ID", raising=False)
    monkeypatch.chdir(tmp_path)
    return tmp_path


@pytest.mark.parametrize("command", COMMANDS, ids=" ".join)
@pytest.mark.parametrize(
    ("options", "line"),
    [
        (["--ros", "--ros2"], "--ros and --ros2 exclude each other: choose one middleware"),
        (
            ["--middleware", "ros2", "--ros"],
            "--middleware ros2 and --ros exclude each other: choose one middleware",
        ),
        (["--master", "http://localhost:1"], "--master is for ROS 1: give --ros too"),
        (["--ros2", "--master", "http://localhost:1"], "--master is for ROS 1: give --ros too"),
        (["--domain-id", "3"], "--domain-id is for ROS 2: give --ros2 too"),
        (["--ros", "--domain-id", "3"], "--domain-id is for ROS 2: give --ros2 too"),
        (["--ros2", "--domain-id", "233"], "--domain-id must be 0-232, got 233"),
        (["--ros", "--distro", "kilted"], "--distro is for ROS 2: give --ros2 too"),
    ],
)
def test_every_command_takes_the_same_middleware_options(
    capsys: pytest.CaptureFixture[str],
    home: Path,
    command: list[str],
    options: list[str],
    line: str,
) -> None:
    code, _, err = run_cli(capsys, *command, *options)
    assert code == 1
    assert err.strip() == f"cyborg: error: {line}"


@pytest.mark.parametrize("command", COMMANDS[2:], ids=" ".join)
def test_an_attaching_command_cannot_name_embedded(
    capsys: pytest.CaptureFixture[str], home: Path, command: list[str]
) -> None:
    code, _, err = run_cli(capsys, *command, "--middleware", "embedded")
    assert code == 2
    assert "invalid choice: 'embedded' (choose from 'ros1', 'ros2')" in err


def test_a_named_ros1_master_is_used_and_exported(
    home: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("ROS_MASTER_URI", "http://elsewhere:11311")
    target = find_target("ros1", None, "http://robot:11311")
    assert target.middleware == "ros1"
    assert target.found == ""  # named on the command line: nothing to say
    assert os.environ["ROS_MASTER_URI"] == "http://robot:11311"


def test_the_environment_is_said_when_it_chooses(
    home: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("ROS_MASTER_URI", "http://robot:11311")
    for named in (None, "ros1"):
        target = find_target(named, None)
        assert target.middleware == "ros1"
        assert (
            target.found
            == "attaching to the ROS 1 system at http://robot:11311 (from ROS_MASTER_URI)"
        )
        assert target.chosen_by == "ROS_MASTER_URI is set"


def test_the_run_file_chooses_only_what_was_not_named(home: Path) -> None:
    run_file.write(run_file.SYSTEM, {"middleware": "ros2", "domain_id": 7}, home)
    found = find_target(None, None)
    assert (found.middleware, found.domain_id) == ("ros2", 7)
    assert "in domain 7 (from " in found.found
    # ROS 1 named: the ROS 2 system of the run file is not it
    ros1 = find_target("ros1", None)
    assert (ros1.middleware, ros1.found, ros1.chosen_by) == ("ros1", "", "--ros")
    # embedded named (the dashboard's own system): no running one is attached to
    assert find_target("embedded", None).middleware is None
    run_file.write(run_file.SYSTEM, {"middleware": "ros1", "master_uri": "http://r:1"}, home)
    assert find_target("ros1", None).found.startswith("attaching to the ROS 1 system at http://r:1")
    # ROS 2 named: the ROS 1 system of the run file is not it
    assert find_target("ros2", None) == Target("ros2", None, chosen_by="--ros2")


@pytest.mark.parametrize(
    ("argv", "line"),
    [
        (
            ["up"],
            "cyborg up starts the system as processes: give --ros (ROS 1) or --ros2 (ROS 2); "
            "`cyborg demo` runs it embedded, in one process",
        ),
        (["up", "--ros", "--compose"], "--compose is for ROS 2: give --ros2 too"),
        (["up", "--ros", "--base", "nav2"], "--base is for ROS 2: give --ros2 too"),
        (["up", "--ros2", "--profile", "thesis"], "--profile is for ROS 1: give --ros too"),
        (["ros", "up", "--ros2"], None),  # `ros up` has no middleware option: argparse says so
        (["ros2", "up", "--master", "http://localhost:1"], None),
    ],
)
def test_up_takes_only_the_options_of_its_middleware(
    capsys: pytest.CaptureFixture[str], home: Path, argv: list[str], line: str | None
) -> None:
    code, _, err = run_cli(capsys, *argv)
    if line is None:
        assert code == 2 and "unrecognized arguments" in err
        return
    assert code == 1
    assert err.strip() == f"cyborg: error: {line}"


@pytest.mark.parametrize("middleware", ["ros1", "ros2"])
@pytest.mark.parametrize("spelling", ["up", "group"])
def test_up_and_the_middleware_groups_up_are_one_command(
    capsys: pytest.CaptureFixture[str],
    home: Path,
    monkeypatch: pytest.MonkeyPatch,
    middleware: str,
    spelling: str,
) -> None:
    """`cyborg up --ros2 ...` and `cyborg ros2 up ...` reach the same start with the same
    options (the start itself is replaced: the ROS tests start real systems)."""
    from cyborg.cli import ros2_system_commands, ros_commands

    started: list[tuple[str, dict[str, object]]] = []
    for module, name in ((ros_commands, "ros1"), (ros2_system_commands, "ros2")):
        monkeypatch.setattr(
            module,
            f"up_{name}",
            lambda args, name=name: started.append((name, vars(args).copy())) or 0,
        )
    group = "ros" if middleware == "ros1" else "ros2"
    argv = (["up", "--middleware", middleware] if spelling == "up" else [group, "up"]) + [
        "--speed",
        "3",
        "--modules",
        "controller,idle",
        "--sim-time",
        "--seed",
        "4",
    ]
    code, _, _ = run_cli(capsys, *argv)
    assert code == 0
    [(name, options)] = started
    assert name == middleware
    assert options["speed"] == 3.0 and options["modules"] == "controller,idle"
    assert options["sim_time"] is True and options["seed"] == 4
