"""`cyborg doctor`: one line per optional part, the install command for a missing one, exit 0."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from cyborg.doctor import checks
from tests.cli import run_cli

PARTS = (
    "ROS 1",
    "ROS 2 Jazzy",
    "ROS 2 Kilted",
    "graphviz",
    "espeak-ng",
    "audio device",
    "hearing",
    "Chromium",
)


def test_one_line_per_part_and_exit_0(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("CYBORG_ROS2_ENV", raising=False)  # one line per distribution
    code, out, _ = run_cli(capsys, "doctor")
    assert code == 0
    lines = out.splitlines()
    assert len(lines) == len(PARTS)
    for line, part in zip(lines, PARTS, strict=True):
        assert line.split(None, 1)[1].startswith(part), line
        assert line.startswith(("ok ", "missing ")), line
        assert ("; install: " in line) == line.startswith("missing"), line


@pytest.fixture
def nothing_installed(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setattr(checks, "_which", lambda name: None)
    monkeypatch.setattr(checks, "CHROMIUM", str(tmp_path / "no-chromium"))
    monkeypatch.setattr(checks, "_importable", lambda module: False)
    monkeypatch.setattr(checks, "DEBIAN_PYTHON", str(tmp_path / "no-python3"))


@pytest.mark.usefixtures("nothing_installed")
@pytest.mark.parametrize(
    ("check", "command"),
    [
        (checks.check_graphviz, "sudo apt-get install graphviz"),
        (checks.check_espeak, "sudo apt-get install espeak-ng"),
        (checks.check_chromium, "sudo apt-get install chromium"),
        (checks.check_voice, "pip install 'cyborg[voice]'"),
        (checks.check_ros1, "sudo apt-get install python3-rospy python3-actionlib"),
    ],
)
def test_a_missing_part_names_the_command_that_installs_it(
    check: checks.Callable[[], checks.Check], command: str
) -> None:
    result = check()
    assert not result.ok
    assert result.fix.startswith(command)
    assert result.line().startswith("missing ")


def test_ros1_in_a_venv_that_cannot_see_debians_packages(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """Debian's python3 has rospy, this venv does not see it: the fix is the venv, not apt."""
    monkeypatch.setattr(checks, "_importable", lambda module: False)
    monkeypatch.setattr(checks, "DEBIAN_PYTHON", sys.executable)  # stands in for Debian's
    monkeypatch.setattr(checks, "_imports_in", lambda python, module, timeout=60.0: True)
    monkeypatch.setattr(sys, "prefix", str(tmp_path / "venv"))
    result = checks.check_ros1()
    assert not result.ok
    assert "--system-site-packages" in result.fix
    assert "does not see the system's packages" in result.detail


def test_ros2_without_its_module_or_venv_says_run_setup(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setitem(sys.modules, "cyborg.middleware.ros2.env", None)  # the module is absent
    [absent] = checks.check_ros2()
    assert (absent.ok, absent.detail, absent.fix) == (False, "not set up", "cyborg ros2 setup")
    monkeypatch.delitem(sys.modules, "cyborg.middleware.ros2.env")
    monkeypatch.delenv("CYBORG_ROS2_ENV", raising=False)
    monkeypatch.delenv("CYBORG_ROS2_DISTRO", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    jazzy, kilted = checks.check_ros2()
    assert jazzy.part == "ROS 2 Jazzy (chosen)" and kilted.part == "ROS 2 Kilted"
    assert not jazzy.ok and jazzy.fix == "cyborg ros2 setup --distro jazzy"
    assert str(tmp_path / "cyborg" / "ros2-jazzy") in jazzy.detail
    assert not kilted.ok and kilted.fix == "cyborg ros2 setup --distro kilted"


def _stand_in_env(venv: Path) -> None:
    (venv / "bin").mkdir(parents=True)
    (venv / "bin" / "python").symlink_to(sys.executable)
    (venv / "rclpy.py").write_text("")  # what `import rclpy` finds in this stand-in venv


def test_ros2_ready_when_rclpy_imports_in_its_venv(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    kilted = tmp_path / "cyborg" / "ros2-kilted"
    _stand_in_env(kilted)
    monkeypatch.delenv("CYBORG_ROS2_ENV", raising=False)
    monkeypatch.setenv("CYBORG_ROS2_DISTRO", "kilted")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", str(kilted))
    jazzy_check, kilted_check = checks.check_ros2()
    assert kilted_check.ok and kilted_check.fix == "" and "chosen" in kilted_check.part
    assert "2026-12-31" in kilted_check.detail
    assert not jazzy_check.ok
    (kilted / "rclpy.py").write_text("raise ImportError('no rclpy')")
    broken = checks.check_ros2()[1]
    assert not broken.ok and broken.fix == "cyborg ros2 setup --distro kilted"


def test_ros2_with_an_env_named_checks_that_one_only(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    _stand_in_env(tmp_path / "mine")
    (tmp_path / "mine" / ".cyborg-distro").write_text("kilted\n")
    monkeypatch.delenv("CYBORG_ROS2_DISTRO", raising=False)
    monkeypatch.setenv("CYBORG_ROS2_ENV", str(tmp_path / "mine"))
    monkeypatch.setenv("PYTHONPATH", str(tmp_path / "mine"))
    [only] = checks.check_ros2()
    assert only.ok and only.part == "ROS 2 Kilted (chosen)"


def test_a_check_that_breaks_is_a_line_not_a_traceback(monkeypatch: pytest.MonkeyPatch) -> None:
    def broken() -> checks.Check:
        raise RuntimeError("boom")

    monkeypatch.setattr(checks, "CHECKS", (broken,))
    (result,) = checks.run_all()
    assert not result.ok and "boom" in result.detail
