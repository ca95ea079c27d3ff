"""The wheel a user installs carries every file the package reads at run time.

The list of files is derived from the source tree (every file under the
packages in src/ that is not Python source), so a new static file, data file
or template is covered without editing this test."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src"
SKIP_SUFFIXES = {".py", ".pyc", ".pyo"}


def _runtime_files() -> list[str]:
    """Non-Python files of every package under src/, as paths inside the wheel."""
    files = []
    # os.walk follows links: cyborg/data/ros is a link to the ROS package definitions in ros/
    for folder, dirs, names in os.walk(SRC, followlinks=True):
        dirs[:] = [d for d in dirs if d != "__pycache__" and not d.endswith(".egg-info")]
        for name in names:
            path = Path(folder, name)
            if path.suffix not in SKIP_SUFFIXES:
                files.append(path.relative_to(SRC).as_posix())
    return sorted(files)


def _has_setuptools() -> bool:
    try:
        import setuptools
    except ImportError:
        return False
    major = int(setuptools.__version__.split(".")[0])
    return major >= 64


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # Build from a clean copy: a stale build/ folder in the work tree would hide a missing file.
    tree = tmp_path_factory.mktemp("tree")
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info")
    shutil.copytree(SRC, tree / "src", ignore=ignore, symlinks=True)
    shutil.copytree(ROOT / "ros", tree / "ros", ignore=ignore)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, tree / name)
    out = tmp_path_factory.mktemp("wheel")
    cmd = [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(out), str(tree)]
    if _has_setuptools():
        cmd.insert(4, "--no-build-isolation")  # no network needed
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    (built,) = out.glob("cyborg-*.whl")
    return built


def test_source_tree_has_runtime_files() -> None:
    files = _runtime_files()
    assert "cyborg/tools/dashboard/static/index.html" in files
    assert "cyborg/data/emotions.yaml" in files
    assert "cyborg/data/ros/cyborg_controller/package.xml" in files  # cyborg ros up reads it


def test_wheel_ships_every_runtime_file(wheel: Path) -> None:
    with zipfile.ZipFile(wheel) as archive:
        shipped = set(archive.namelist())
    missing = [name for name in _runtime_files() if name not in shipped]
    assert not missing, f"missing from the wheel: {missing}"


def test_wheel_ships_the_ros1_classes_inside_cyborg_and_nothing_beside_it(wheel: Path) -> None:
    """The generated rospy classes come with cyborg, but not as a top-level
    `cyborg_controller` that would shadow the robot's own catkin package."""
    with zipfile.ZipFile(wheel) as archive:
        shipped = archive.namelist()
    tops = {name.split("/", 1)[0] for name in shipped}
    assert {t for t in tops if not t.endswith(".dist-info")} == {"cyborg"}
    generated = "cyborg/data/ros1/python/cyborg_controller/"
    assert generated + "msg/_SystemState.py" in shipped
    assert generated + "srv/_EmotionalStateService.py" in shipped


def test_wheel_ships_no_bytecode(wheel: Path) -> None:
    with zipfile.ZipFile(wheel) as archive:
        assert not [n for n in archive.namelist() if "__pycache__" in n or n.endswith(".pyc")]
