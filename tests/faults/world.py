"""The whole embedded system under a fault: the launcher, an invariant watch on its
controller and the few helpers the fault tests share."""

from __future__ import annotations

import datetime as dt
from pathlib import Path
from typing import Any

from cyborg.controller.node import ControllerNode
from cyborg.launch.catalog import MODULES
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from tests.faults.watch import InvariantWatch, log_problems


class World:
    """`EmbeddedLauncher` on simulated time with its data in `home`, watched.

    `keep_transitions=False` (the soak): the watch keeps counts and a digest only."""

    def __init__(
        self,
        home: Path,
        *,
        seed: int = 1,
        start: dt.datetime | None = None,
        options: dict[str, dict[str, Any]] | None = None,
        keep_transitions: bool = True,
    ) -> None:
        self.config = SystemConfig(home=home, seed=seed, options=options or {})
        self.launcher = EmbeddedLauncher(self.config, start=start)
        self.system = self.launcher.system
        self.recorder = self.launcher.recorder
        self.watch = InvariantWatch(self.controller.behaviour, keep=keep_transitions)
        self.watch.attach(self.controller)
        self.run(1.0)

    @property
    def controller(self) -> ControllerNode:
        controller: ControllerNode = self.launcher.modules["controller"]
        return controller

    def module(self, name: str) -> Any:
        return self.launcher.modules[name]

    @property
    def state(self) -> str:
        return "+".join(self.controller.active_leaves())

    def run(self, seconds: float) -> None:
        self.launcher.run_for(seconds)

    def wait_state(self, state: str, timeout: float) -> bool:
        return self.launcher.run_until(lambda: self.state == state, timeout)

    def run_until_state_left(self, state: str, timeout: float) -> bool:
        return self.launcher.run_until(lambda: self.state != state, timeout)

    def wait_said(self, text: str, timeout: float) -> bool:
        return self.launcher.run_until(
            lambda: any(text in u.text for u in self.recorder.utterances), timeout
        )

    def said_since(self, count: int) -> list[str]:
        return [u.text for u in self.recorder.utterances[count:]]

    def restart_controller(self, *, kill: bool = True) -> ControllerNode:
        """Stop the controller (killed as a crashed process, or shut down) and start a new one."""
        old = self.system.nodes["/cyborg_controller"]
        if kill:
            old.kill()
        else:
            old.shutdown()
        spec = MODULES["controller"]
        controller: ControllerNode = spec.start(self.system.node(spec.node_name), self.config)
        self.launcher.modules["controller"] = controller
        self.watch.attach(controller)
        return controller

    def assert_healthy(self) -> None:
        """The invariants held at every transition, hold now, and the log is complete."""
        assert self.watch.problems == []
        assert self.watch.check_now(self.controller) == []
        assert log_problems(self.watch, self.recorder.transitions) == []

    def close(self) -> None:
        self.launcher.shutdown()
