"""Several modules in one process, each still its own node (`cyborg ros2 up --compose`).

A small robot computer pays for every process: on ROS 2 each one carries an
interpreter, rclpy, a DDS participant and its threads (about 90 MB here). A
composed process runs a group of modules as separate nodes on one context,
executor and asyncio loop; the graph (node names, topics, services, actions,
parameters, QoS) is the one of one process per module.

Groups are written as the user names them: `,` separates processes, `+` joins
modules into one (`controller,emotion+motivator+speech`); every module not named
shares one more process. `--compose` alone puts every module in one process.
What a crash then takes down is the whole group (docs/ros2.md).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from typing import Any

from cyborg.errors import CyborgError
from cyborg.launch.config import SystemConfig
from cyborg.launch.module_runner import OpenProcess, module_spec

log = logging.getLogger("cyborg.launch")

ALIASES: dict[str, tuple[str, ...]] = {
    "speech": ("text_to_speech", "gatekeeper_speaker", "speech_recognition"),
    "questions": ("joke", "weather", "selfie", "simon_says", "follower"),
}
"""Names for modules that belong together; an alias stands for those of its modules that
run (`speech` is the speaker, its gatekeeper and, when started, the recogniser)."""


def parse_groups(text: str | None, modules: Sequence[str]) -> list[list[str]]:
    """The processes (each a list of module names, in `modules`' order) that `--compose
    TEXT` makes of `modules`; None or '' is one process for all. CyborgError for a name
    that is not running or is named twice."""
    groups: list[list[str]] = []
    named: set[str] = set()
    for part in (text or "").split(","):
        if not part.strip():
            continue
        group: list[str] = []
        for word in (w.strip() for w in part.split("+")):
            members = _members(word, modules)
            twice = named.intersection(members)
            if twice:
                raise CyborgError(f"--compose: {', '.join(sorted(twice))} named twice")
            named.update(members)
            group.extend(members)
        groups.append(sorted(group, key=modules.index))
    rest = [m for m in modules if m not in named]
    if rest:
        groups.append(rest)
    return [g for g in groups if g]


def _members(word: str, modules: Sequence[str]) -> list[str]:
    if word in modules:
        return [word]
    alias = [m for m in ALIASES.get(word, ()) if m in modules]
    if alias:
        return alias
    known = ", ".join([*modules, *sorted(a for a in ALIASES if a not in modules)])
    raise CyborgError(f"--compose: {word!r} is not a running module (known: {known})")


def run_group(names: Sequence[str], config: SystemConfig, open_process: OpenProcess) -> int:
    """Start modules `names` (in order) as nodes of this one process; run until
    SIGTERM/SIGINT. A module that fails to start stops the whole group: half a group
    would look up to the launcher while its other modules are missing."""
    specs = [module_spec(name) for name in names]
    process: Any = open_process(specs[0].node_name, config.seed)  # a Ros2Process: add_node
    kept: list[Any] = []
    try:
        for index, spec in enumerate(specs):
            node = process.node if index == 0 else process.add_node(spec.node_name, config.seed)
            kept.append(spec.start_on(node, config))
    except CyborgError:
        process.shutdown()
        raise
    log.info("modules %s running in one process", ", ".join(names))
    process.run_forever()
    del kept
    return 0
