"""A robot's own ROS 2: a sourced install instead of the env cyborg makes.

A robot on Ubuntu 24.04 has ROS 2 Jazzy under /opt/ros/jazzy (and often a colcon workspace
over it); `source /opt/ros/jazzy/setup.bash` sets `ROS_DISTRO`, `AMENT_PREFIX_PATH`,
`PYTHONPATH` and `LD_LIBRARY_PATH`, after which rclpy imports in the robot's Python. Then a
second copy of ROS 2 in a venv would be wrong: cyborg uses that install, runs every process
with the interpreter it was started with and that environment, and builds only its own
interface packages, as an overlay (`overlay_dir()`), against the install; a package the
workspace already has (its ament index lists it) is used as it is and not built.

`$CYBORG_ROS2_ENV` set explicitly still means the env cyborg makes there.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from dataclasses import dataclass
from pathlib import Path

from cyborg.middleware.ros2.env.common import _site_packages

OVERLAY_VAR = "CYBORG_ROS2_OVERLAY"


@dataclass(frozen=True)
class Install:
    """The sourced ROS 2: its distribution and prefixes, in AMENT_PREFIX_PATH's order."""

    distro: str
    prefixes: tuple[Path, ...]

    @property
    def base(self) -> Path:
        """The prefix of ROS 2 itself (the one with the rosidl generators): the interfaces
        are built against its headers and libraries."""
        for prefix in reversed(self.prefixes):
            if (prefix / "share" / "rosidl_generator_c").is_dir():
                return prefix
        return self.prefixes[-1]


def sourced() -> Install | None:
    """The sourced install, or None: ROS_DISTRO and AMENT_PREFIX_PATH set, rclpy importable
    in this Python, and no `$CYBORG_ROS2_ENV` asking for cyborg's own env."""
    if os.environ.get("CYBORG_ROS2_ENV"):
        return None
    distro = os.environ.get("ROS_DISTRO", "").strip()
    prefixes = tuple(
        Path(p) for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p
    )
    if not distro or not prefixes:
        return None
    overlay = overlay_dir(distro)
    prefixes = tuple(p for p in prefixes if p != overlay)
    if not prefixes or importlib.util.find_spec("rclpy") is None:
        return None
    return Install(distro, prefixes)


def overlay_dir(distro: str) -> Path:
    """Where cyborg's interfaces for a sourced install go: `$CYBORG_ROS2_OVERLAY`, else
    `$XDG_CACHE_HOME/cyborg/ros2-overlay-<distro>`."""
    explicit = os.environ.get(OVERLAY_VAR)
    if explicit:
        return Path(explicit).expanduser().absolute()
    cache = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(cache).expanduser().absolute() / "cyborg" / f"ros2-overlay-{distro}"


def provided(install: Install, package: str) -> Path | None:
    """The prefix of the install (or workspace) that already has interface package
    `package` (its ament index lists it), or None."""
    for prefix in install.prefixes:
        index = prefix / "share" / "ament_index" / "resource_index" / "rosidl_interfaces"
        if (index / package).is_file():
            return prefix
    return None


def process_env(install: Install, base: dict[str, str]) -> dict[str, str]:
    """The environment of a process of the system on the sourced install: the user's, with
    the overlay first on the Python, library and ament paths (so the overlay's
    `cyborg_controller` wins over the ROS 1 one the cyborg wheel carries)."""
    env = dict(base)
    overlay = overlay_dir(install.distro)
    for name, path in (
        ("PYTHONPATH", _site_packages(overlay)),
        ("LD_LIBRARY_PATH", overlay / "lib"),
        ("AMENT_PREFIX_PATH", overlay),
    ):
        parts = [p for p in env.get(name, "").split(os.pathsep) if p and p != str(path)]
        env[name] = os.pathsep.join([str(path), *parts])
    return env


def needs_reexec(install: Install) -> bool:
    """Whether this process must start again to see the overlay on its sys.path."""
    return str(_site_packages(overlay_dir(install.distro))) not in sys.path
