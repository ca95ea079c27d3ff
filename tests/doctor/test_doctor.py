"""`cyborg doctor`: one line per optional part, the install command for a missing one, exit 0."""

from __future__ import annotations

import sys
import types
from pathlib import Path

import pytest

from cyborg.doctor import checks
from tests.cli import run_cli

PARTS = ("ROS 1", "ROS 2", "graphviz", "espeak-ng", "audio device", "hearing", "Chromium")


def test_one_line_per_part_and_exit_0(capsys: pytest.CaptureFixture[str]) -> None:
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
    monkeypatch.setitem(sys.modules, "cyborg.ros2env", None)  # the module is absent
    absent = checks.check_ros2()
    assert (absent.ok, absent.detail, absent.fix) == (False, "not set up", "cyborg ros2 setup")
    fake = types.ModuleType("cyborg.ros2env")
    fake.venv_dir = lambda: tmp_path / "ros2"  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "cyborg.ros2env", fake)
    no_venv = checks.check_ros2()
    assert not no_venv.ok and no_venv.fix == "cyborg ros2 setup"
    assert str(tmp_path / "ros2") in no_venv.detail


def test_ros2_ready_when_rclpy_imports_in_its_venv(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    venv = tmp_path / "ros2"
    (venv / "bin").mkdir(parents=True)
    (venv / "bin" / "python").symlink_to(sys.executable)
    (venv / "rclpy.py").write_text("")  # what `import rclpy` finds in this stand-in venv
    fake = types.ModuleType("cyborg.ros2env")
    fake.venv_dir = lambda: venv  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "cyborg.ros2env", fake)
    monkeypatch.setenv("PYTHONPATH", str(venv))
    ready = checks.check_ros2()
    assert ready.ok and ready.fix == ""
    (venv / "rclpy.py").write_text("raise ImportError('no rclpy')")
    broken = checks.check_ros2()
    assert not broken.ok and broken.fix == "cyborg ros2 setup"


def test_a_check_that_breaks_is_a_line_not_a_traceback(monkeypatch: pytest.MonkeyPatch) -> None:
    def broken() -> checks.Check:
        raise RuntimeError("boom")

    monkeypatch.setattr(checks, "CHECKS", (broken,))
    (result,) = checks.run_all()
    assert not result.ok and "boom" in result.detail
