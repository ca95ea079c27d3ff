"""Where the generated `cyborg_controller` message classes live, and how a process
imports them.

They ship inside cyborg (`cyborg/data/ros1/python/cyborg_controller`), not as a top-level
package beside it: installing cyborg must not shadow the robot's own catkin
`cyborg_controller`. A rospy process that wants them calls `use_generated_classes()`
(cyborg's benchmark nodes do), or puts `python_dir()` on its `PYTHONPATH`
(`cyborg ros env` does, through the overlay); where the robot's own package is
importable, it wins.
"""

from __future__ import annotations

import importlib.util
import sys
from importlib import resources
from pathlib import Path

PACKAGE = "cyborg_controller"
"""The ROS package (and Python package) name of the robot's types."""


def python_dir() -> Path:
    """The folder that holds the generated `cyborg_controller` package (for PYTHONPATH)."""
    return Path(str(resources.files("cyborg") / "data" / "ros1" / "python"))


def package_dir() -> Path:
    """The generated `cyborg_controller` package itself."""
    return python_dir() / PACKAGE


def use_generated_classes() -> None:
    """Make `import cyborg_controller.msg` work in this process: the robot's own package
    if one is importable, else cyborg's generated one (added at the end of the path)."""
    if importlib.util.find_spec(PACKAGE) is None:
        folder = str(python_dir())
        if folder not in sys.path:
            sys.path.append(folder)
        importlib.invalidate_caches()
