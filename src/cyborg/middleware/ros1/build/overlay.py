"""A ROS package overlay so ROS tools find everything without catkin.

Debian's message packages (`ros-std-msgs`, ...) install only `/usr/share/<pkg>/msg`,
with no `package.xml`, so `rosmsg`/`roslaunch` cannot find them as packages.
`build_overlay(dest)` makes a folder for `ROS_PACKAGE_PATH` holding:

- `cyborg_controller/`: its `package.xml`, links to `msg/`, `srv/`, `action/`,
  `launch/` of `ros/cyborg_controller`, and the executable `cyborg_node`
  (runs one catalog module: what the launch file's `<node type="cyborg_node">`
  starts) and `cyborg_clock` (the simulated clock);
- a `package.xml` plus a `msg`/`srv` link for each Debian message package found;
- `python/cyborg_controller`, a link to the generated message package this
  install carries (`generated.package_dir()`), for `PYTHONPATH`: a plain rospy module
  started from the venv imports it from there, and Debian's `rostopic`, `rosservice` and
  `rosmsg` run under `/usr/bin/python3`, which does not see the venv, and find a
  type's class by importing `<package>.msg` (roslib's `get_message_class`).
  Only that one package is put on their path, not the venv's site-packages, so
  the tools see no other copy of anything.
"""

from __future__ import annotations

import os
import shlex
import sys
from pathlib import Path

from cyborg.middleware.ros1.build.generated import PACKAGE, package_dir
from cyborg.middleware.ros1.build.genmsgs import default_root

MESSAGE_PACKAGES = (
    "std_msgs",
    "actionlib_msgs",
    "geometry_msgs",
    "move_base_msgs",
    "nav_msgs",
    "std_srvs",
)

_PACKAGE_XML = """<?xml version="1.0"?>
<package format="2">
  <name>{name}</name>
  <version>0.0.0</version>
  <description>Debian's {name} message definitions (overlay made by cyborg).</description>
  <maintainer email="cyborg@example.org">cyborg</maintainer>
  <license>BSD</license>
</package>
"""


def _link(target: Path, link: Path) -> None:
    if link.is_symlink() or link.exists():
        if link.is_symlink() and Path(os.readlink(link)) == target:
            return
        link.unlink()
    link.symlink_to(target)


def _write(path: Path, text: str, mode: int = 0o644) -> None:
    if not path.is_file() or path.read_text() != text:
        path.write_text(text)
    path.chmod(mode)


def build_overlay(dest: Path, root: Path | None = None, python: str | None = None) -> Path:
    """Create (or refresh) the overlay in `dest`; returns `dest` for ROS_PACKAGE_PATH."""
    source = (root or default_root()) / "ros" / PACKAGE
    if not (source / "package.xml").is_file():
        raise FileNotFoundError(f"no ROS package definitions at {source}")
    pkg = dest / PACKAGE
    pkg.mkdir(parents=True, exist_ok=True)
    _write(pkg / "package.xml", (source / "package.xml").read_text())
    for sub in ("msg", "srv", "action", "launch"):
        if (source / sub).is_dir():
            _link(source / sub, pkg / sub)
    interpreter = shlex.quote(python or sys.executable)
    for script, module, what in (
        ("cyborg_node", "cyborg.middleware.ros1.roslaunch_node", "one cyborg module as a ROS node"),
        ("cyborg_clock", "cyborg.middleware.ros1.sim_clock", "the simulated /clock"),
    ):
        _write(
            pkg / script,
            f"#!/bin/sh\n# Runs {what} (roslaunch <node type={script}>).\n"
            f'exec {interpreter} -m {module} "$@"\n',
            0o755,
        )
    for name in MESSAGE_PACKAGES:
        share = Path("/usr/share") / name
        if (share / "package.xml").is_file() or not share.is_dir():
            continue  # a real package (or not installed): nothing to add
        folder = dest / name
        folder.mkdir(exist_ok=True)
        _write(folder / "package.xml", _PACKAGE_XML.format(name=name))
        for sub in ("msg", "srv"):
            if (share / sub).is_dir():
                _link(share / sub, folder / sub)
    python_dir = dest / "python"
    python_dir.mkdir(exist_ok=True)
    _link(message_package(), python_dir / PACKAGE)
    return dest


def message_package() -> Path:
    """The folder of the generated `cyborg_controller` Python package this install carries."""
    folder = package_dir()
    if not (folder / "msg" / "__init__.py").is_file():
        raise FileNotFoundError(f"the generated {PACKAGE} classes are missing at {folder}")
    return folder.resolve()


def python_path(overlay: Path) -> str:
    """PYTHONPATH with the overlay's `python/` first (existing entries kept)."""
    folder = str(overlay / "python")
    existing = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    return os.pathsep.join([folder, *(p for p in existing if p != folder)])


def package_path(overlay: Path) -> str:
    """ROS_PACKAGE_PATH with the overlay first (existing entries kept)."""
    existing = [p for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    return os.pathsep.join([str(overlay), *(p for p in existing if p != str(overlay))])
