"""Run one module of the catalog as its own ROS node (one process, one node).

Used by `cyborg ros node MODULE` and, through the overlay's `cyborg_node`
script, by roslaunch (`launch_node`). The module's start function is the same
one the embedded launcher calls: module code does not know where it runs.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path

from cyborg.errors import CyborgError
from cyborg.launch.catalog import MODULES
from cyborg.launch.config import SystemConfig
from cyborg.launch.plugins import parse_plugin
from cyborg.middleware.ros.node import RosProcess, RosUnavailable

log = logging.getLogger("cyborg.ros")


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


def run_module(
    name: str,
    config: SystemConfig,
    *,
    master_uri: str | None = None,
    sim_time: bool | None = None,
    node_name: str | None = None,
) -> int:
    """Start module `name` on this process's ROS node and run until SIGTERM/SIGINT."""
    spec = MODULES.get(name)
    if spec is None and "=" in name:
        spec = parse_plugin(name)  # a user's module: NODE=TARGET
    if spec is None:
        raise CyborgError(
            f"unknown module {name!r} (known: {', '.join(sorted(MODULES))}; "
            "or your own as NODE=TARGET)"
        )
    try:
        process = RosProcess(
            node_name or spec.node_name, master_uri=master_uri, sim_time=sim_time, seed=config.seed
        )
    except RosUnavailable as exc:
        raise CyborgError(str(exc)) from exc
    try:
        module = spec.start_on(process.node, config)
    except CyborgError:
        process.shutdown()
        raise
    log.info("module %s running as %s", name, process.node.name)
    process.run_forever()
    del module
    return 0
