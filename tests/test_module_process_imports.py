"""A module process imports only what its module uses (issue 19): the launch path of
`cyborg ros node MODULE` (the command line, the ROS 1 adapter and rospy when installed,
the module's start) in a fresh interpreter leaves numpy, scipy, matplotlib, scikit-image
and the web stack out of `sys.modules`, unless the module plans routes or decides with
numpy (the base, navigation, the motivator)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numpy", "scipy", "matplotlib", "skimage", "starlette", "uvicorn", "textual")

SCRIPT = """
import json, sys
from cyborg.cli.main import build_parser, command_word

argv = ["ros", "node", MODULE]
build_parser(command_word(argv)).parse_args(argv)
from cyborg.launch.module_runner import make_config, module_spec  # what `ros node` runs
from cyborg.middleware.ros1.system import process_opener
from cyborg.middleware.ros1.node import ros_installed

ros = ros_installed()  # imports rospy, genpy and the ROS messages where ROS 1 is installed
from cyborg.middleware.embedded.system import EmbeddedSystem

spec = module_spec(MODULE)
with EmbeddedSystem(seed=0) as system:
    module = spec.start_on(system.node(spec.node_name), make_config(None, None, 0))
    system.run_for(5.0)
print(json.dumps({"ros": ros, "heavy": sorted(m for m in HEAVY if m in sys.modules)}))
"""

LIGHT_MODULES = (
    "joke",
    "weather",
    "selfie",
    "simon_says",
    "follower",
    "idle",
    "music",
    "conversation",
    "text_to_speech",
    "gatekeeper_speaker",
    "emotion",
    "controller",
)


def imported(module: str) -> dict[str, object]:
    code = f"MODULE = {module!r}\nHEAVY = {HEAVY!r}\n" + SCRIPT
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True
    )
    result: dict[str, object] = json.loads(out.stdout.strip().splitlines()[-1])
    return result


@pytest.mark.parametrize("module", LIGHT_MODULES)
def test_a_module_process_leaves_the_heavy_packages_out(module: str) -> None:
    assert imported(module)["heavy"] == []


def test_the_base_process_does_import_what_it_plans_with() -> None:
    """The check can see the packages at all: the base plans routes with numpy/scipy."""
    assert "numpy" in imported("base")["heavy"]  # type: ignore[operator]


def test_every_command_is_found_in_the_module_that_registers_it() -> None:
    """`cyborg COMMAND` imports only COMMAND_MODULE_OF[COMMAND]: it must register it."""
    import argparse
    import importlib

    from cyborg.cli.main import COMMAND_MODULE_OF, COMMAND_MODULES

    registered: dict[str, str] = {}
    for module_name in COMMAND_MODULES:
        subparsers = argparse.ArgumentParser().add_subparsers()
        importlib.import_module(module_name).register(subparsers)
        registered.update(dict.fromkeys(subparsers.choices, module_name))
    assert registered == COMMAND_MODULE_OF


def test_the_command_word_skips_top_level_options() -> None:
    from cyborg.cli.main import command_word

    assert command_word(["--home", "ros", "-v", "ros2", "node", "idle"]) == "ros2"
    assert command_word(["--home=x", "-vv", "map", "route"]) == "map"
    assert command_word(["--version"]) is None
