"""Where ROS 2 lives: a separate venv that `cyborg ros2 setup` makes (see docs/choices.md).

ROS 1's Debian packages and ROS 2's wheels both provide Python packages named `std_msgs`,
`geometry_msgs`..., and the project's own ROS 1 `cyborg_controller` (genpy, shipped in the
wheel) has the name of the ROS 2 interface package. So ROS 2 gets its own venv, made from the
same base interpreter as the running cyborg (same Python minor, so compiled dependencies
match), without system site packages, and the running cyborg is made importable there by a
`.pth` that adds the main environment's site directories *after* the ROS 2 ones: in that venv
the ROS 2 packages win every name clash. A process of the system on ROS 2 is started with
`python()`.

- `venv_dir()`: `$CYBORG_ROS2_ENV`, else `$XDG_CACHE_HOME/cyborg/ros2`, else
  `~/.cache/cyborg/ros2`.
- `python()`: the ROS 2 env's interpreter; `process_env()` the environment to start it
  with (no PYTHONPATH: a ROS 1 tree there would shadow the ROS 2 packages).
- `status()`: `(ready, detail)` without changing anything.
- `ensure()`: make the env and build the interfaces if needed (cached); raises
  `Ros2SetupError` listing what is missing, one line each.
"""

from __future__ import annotations

from cyborg.middleware.ros2.env.build import (
    INTERFACE_PACKAGES,
    SetupReport,
    ensure,
    interfaces_dir,
    process_env,
    python,
    remove_package,
    status,
    venv_dir,
)
from cyborg.middleware.ros2.env.common import Ros2SetupError

__all__ = [
    "INTERFACE_PACKAGES",
    "Ros2SetupError",
    "SetupReport",
    "ensure",
    "interfaces_dir",
    "process_env",
    "python",
    "remove_package",
    "status",
    "venv_dir",
]
