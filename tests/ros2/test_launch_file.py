"""The ROS 2 launch file (`ros2 launch cyborg_controller cyborg.launch.py`) starts what
`cyborg ros2 up` starts: the same modules in the same order, each as `cyborg ros2 node`,
with launch arguments that are `up`'s options under the same names and defaults. No launch
package is on PyPI, so the file is read, not run."""

from __future__ import annotations

import argparse
import ast
from pathlib import Path
from typing import Any

import pytest

from cyborg.cli.main import build_parser
from cyborg.cli.ros2_system_commands import up_modules
from cyborg.errors import CyborgError
from cyborg.launch.embedded import ordered_modules, with_plugins
from cyborg.middleware.ros2 import env as ros2env

LAUNCH = ros2env.interfaces_dir() / "cyborg_controller" / "launch" / "cyborg.launch.py"


def _constant(tree: ast.Module, name: str) -> Any:
    for node in tree.body:
        if isinstance(node, ast.Assign) and [getattr(t, "id", "") for t in node.targets] == [name]:
            return ast.literal_eval(node.value)
    raise AssertionError(f"{LAUNCH.name} has no {name}")


def _tree() -> ast.Module:
    return ast.parse(Path(LAUNCH).read_text())


def _up_defaults() -> argparse.Namespace:
    return build_parser("ros2").parse_args(["ros2", "up"])


def test_the_launch_file_lists_exactly_the_modules_ros2_up_starts_in_its_order() -> None:
    started = [spec.name for spec in with_plugins(ordered_modules(None), [])]
    assert list(_constant(_tree(), "MODULES")) == started


def test_with_nav2_both_leave_out_exactly_the_simulated_base() -> None:
    text = Path(LAUNCH).read_text()
    # the launch file skips the module named "base" when base:=nav2; up does the same
    assert 'if module == "base" and value["base"] == "nav2":' in text
    nav2 = up_modules("nav2", None)
    assert nav2 is not None
    modules = list(_constant(_tree(), "MODULES"))
    assert nav2.split(",") == [m for m in modules if m != "base"]


def test_each_module_runs_as_cyborg_ros2_node_as_up_runs_it() -> None:
    lists = [
        [e.value if isinstance(e, ast.Constant) else None for e in node.elts]
        for node in ast.walk(_tree())
        if isinstance(node, ast.List) and node.elts
    ]
    assert ["cyborg", "ros2", "node", None, None] in lists  # module, *node_args
    assert ["cyborg", "ros2", "clock", "--speed", None] in lists


def test_the_launch_arguments_are_ros2_ups_options_with_its_defaults() -> None:
    arguments = _constant(_tree(), "ARGUMENTS")
    defaults = vars(_up_defaults())
    for name, (default, _help) in arguments.items():
        assert name in defaults, f"{name} is no option of cyborg ros2 up"
        ours = defaults[name]
        expected = (
            "" if ours is None else str(ours).lower() if isinstance(ours, bool) else str(ours)
        )
        assert default == expected, name
    # the options every node is given, and the clock's, are all there
    assert {"sim_time", "speed", "behaviour", "map", "seed", "base"} <= set(arguments)


def test_up_with_nav2_refuses_the_simulated_base_as_a_second_base() -> None:
    with pytest.raises(CyborgError, match="leave the simulated base"):
        up_modules("nav2", "navigation, base")
    assert up_modules("nav2", "navigation,controller") == "navigation,controller"
    assert up_modules("rosarnl", None) is None  # up's own default: every module
