"""The start most conversation tests share: the whole embedded robot, greeted."""

from __future__ import annotations

from pathlib import Path

from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.scenarios.embedded_handle import EmbeddedHandle


def greeted(tmp_path: Path, settle: float = 3.0) -> tuple[EmbeddedLauncher, EmbeddedHandle]:
    """The robot (seed 0, simulated time) in a conversation with a visitor who said
    "hello" `settle` seconds ago (its welcome said). Close the launcher when done."""
    launcher = EmbeddedLauncher(SystemConfig(home=tmp_path, seed=0))
    handle = EmbeddedHandle(launcher)
    assert handle.wait_state("idle", 10)
    handle.say("hello")
    assert handle.wait_state("conversation", 5)
    handle.run_for(settle)
    return launcher, handle
