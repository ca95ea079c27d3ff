"""`--distro jazzy|kilted`: the ROS 2 distribution of a command that makes, runs or
attaches to the system on ROS 2. One option, the same on every such command; `main` turns it
into `$CYBORG_ROS2_DISTRO` so every process the command starts makes the same choice."""

from __future__ import annotations

from typing import Any

from cyborg.middleware.ros2.env.distro import DEFAULT, DISTROS, ENV_VAR


def add_distro_option(parser: Any) -> None:
    """Add `--distro` to `parser` (the default: `$CYBORG_ROS2_DISTRO`, else the env's)."""
    parser.add_argument(
        "--distro",
        choices=tuple(DISTROS),
        default=None,
        help=f"the ROS 2 distribution (default: ${ENV_VAR}, else the one of "
        f"$CYBORG_ROS2_ENV, else {DEFAULT})",
    )
