"""Run one module of the catalog as its own node (one process, one node), on any middleware.

Used by `cyborg ros node MODULE`, `cyborg ros2 node MODULE` and, through the
ROS 1 overlay's `cyborg_node` script, by roslaunch (`cyborg.middleware.ros1.roslaunch_node`).
The module's start function is the same one the embedded launcher calls: module
code does not know where it runs.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from pathlib import Path

from cyborg.errors import CyborgError
from cyborg.launch.catalog import MODULES, ModuleSpec
from cyborg.launch.config import SystemConfig
from cyborg.launch.plugins import parse_plugin
from cyborg.launch.processes import NodeProcess

log = logging.getLogger("cyborg.launch")

OpenProcess = Callable[[str, int], NodeProcess]
"""(node name, seed) -> this process as that node (CyborgError when impossible)."""


def make_config(
    behaviour: str | None,
    map_path: str | None,
    seed: int,
    fragments: Sequence[str | Path] = (),
    profile: str = "default",
) -> SystemConfig:
    from cyborg.launch.profiles import get_profile

    get_profile(profile)  # an unknown name is a one-line error before anything starts
    config = SystemConfig(seed=seed, fragments=tuple(Path(f) for f in fragments), profile=profile)
    if behaviour:
        config.behaviour_path = Path(behaviour)
    if map_path:
        config.map_path = Path(map_path)
    return config


def module_spec(name: str) -> ModuleSpec:
    """A catalog module or a user's NODE=TARGET; CyborgError for anything else."""
    spec = MODULES.get(name)
    if spec is None and "=" in name:
        spec = parse_plugin(name)  # a user's module: NODE=TARGET
    if spec is None:
        raise CyborgError(
            f"unknown module {name!r} (known: {', '.join(sorted(MODULES))}; "
            "or your own as NODE=TARGET)"
        )
    return spec


def run_module(
    name: str, config: SystemConfig, open_process: OpenProcess, node_name: str | None = None
) -> int:
    """Start module `name` on this process's node and run until SIGTERM/SIGINT."""
    spec = module_spec(name)
    process = open_process(node_name or spec.node_name, config.seed)
    try:
        module = spec.start_on(process.node, config)
    except CyborgError:
        process.shutdown()
        raise
    log.info("module %s running as %s", name, process.node.name)
    process.run_forever()
    del module
    return 0
