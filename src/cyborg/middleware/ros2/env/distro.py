"""Which ROS 2 distribution the env is made of: Jazzy (LTS, the default) or Kilted.

Robots run the long-term-support release: Jazzy Jalisco (Ubuntu 24.04, supported until
2029-05). Kilted Kaiju is supported until 2026-12-31 and kept while a team still needs it.
Both are on PyPI as `ros-<distro>-*` wheels; each gets its own cached env, so switching does
not rebuild the other.

The choice is one environment variable, `CYBORG_ROS2_DISTRO`, so that every process the
system starts (each module's own, a scenario's, the dashboard's) makes the same one; the
`--distro` option of the commands sets it. Without it, an env named by `CYBORG_ROS2_ENV`
keeps the distribution it was made with, and otherwise the default applies.
"""

from __future__ import annotations

import datetime as dt
import os
from dataclasses import dataclass
from pathlib import Path

from cyborg.middleware.ros2.env.common import Ros2SetupError

ENV_VAR = "CYBORG_ROS2_DISTRO"
DISTRO_FILE = ".cyborg-distro"
"""Written into an env by `cyborg ros2 setup`: the distribution it was made of."""


@dataclass(frozen=True)
class Distro:
    """One ROS 2 distribution as cyborg installs it from PyPI."""

    name: str
    end_of_life: dt.date
    python_range: tuple[tuple[int, int], tuple[int, int]]
    """CPython versions its wheels are built for (inclusive)."""
    profiles_var: str = "FASTDDS_DEFAULT_PROFILES_FILE"
    """The variable its Fast DDS reads an XML profile file from (Fast DDS 2, Jazzy's:
    FASTRTPS_...; Fast DDS 3 reads FASTDDS_... and warns about the old name)."""

    def wheels(self) -> tuple[str, ...]:
        """The wheels of its env; the rosidl generators come with rclpy's dependencies."""
        return (
            *(
                f"ros-{self.name}-{package}"
                for package in (
                    "rclpy[fastrtps]",
                    "std-msgs",
                    "std-srvs",
                    "geometry-msgs",
                    "nav-msgs",
                    "action-msgs",
                    "builtin-interfaces",
                    "rosgraph-msgs",
                    "unique-identifier-msgs",
                )
            ),
            "catkin_pkg",  # rosidl_adapter imports it
        )

    @property
    def title(self) -> str:
        """'Jazzy', for messages."""
        return self.name.capitalize()


DISTROS: dict[str, Distro] = {
    "jazzy": Distro(
        "jazzy", dt.date(2029, 5, 31), ((3, 10), (3, 14)), "FASTRTPS_DEFAULT_PROFILES_FILE"
    ),
    "kilted": Distro("kilted", dt.date(2026, 12, 31), ((3, 10), (3, 14))),
}
DEFAULT = "jazzy"


def by_name(name: str) -> Distro:
    """The distribution called `name`, or Ros2SetupError naming the known ones."""
    try:
        return DISTROS[name.strip().lower()]
    except KeyError:
        raise Ros2SetupError(
            [f"unknown ROS 2 distribution {name!r} (known: {', '.join(DISTROS)})"]
        ) from None


def recorded(env: Path) -> Distro | None:
    """The distribution an existing env was made of (None: none recorded, or not known)."""
    try:
        name = (env / DISTRO_FILE).read_text().strip()
    except OSError:
        return None
    return DISTROS.get(name)


def selected() -> Distro:
    """`$CYBORG_ROS2_DISTRO`; else the one of the env at `$CYBORG_ROS2_ENV`; else Jazzy."""
    name = os.environ.get(ENV_VAR, "").strip()
    if name:
        return by_name(name)
    explicit = os.environ.get("CYBORG_ROS2_ENV")
    if explicit:
        found = recorded(Path(explicit).expanduser())
        if found is not None:
            return found
    return DISTROS[DEFAULT]


def choose(name: str | None) -> None:
    """Make `name` the distribution of this process and every process it starts (None:
    leave the choice as it is)."""
    if name:
        os.environ[ENV_VAR] = by_name(name).name
