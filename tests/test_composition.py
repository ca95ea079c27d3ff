"""`--compose` groups (cyborg.launch.composition) and what the launcher starts for them:
no ROS needed, the children are stand-ins."""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import pytest

from cyborg.errors import CyborgError
from cyborg.launch.composition import parse_groups
from cyborg.launch.processes import ProcessLauncher

MODULES = ["emotion", "text_to_speech", "gatekeeper_speaker", "idle", "music", "motivator",
           "controller"]  # fmt: skip


def test_alone_it_is_one_process_for_every_module() -> None:
    assert parse_groups("", MODULES) == [MODULES]
    assert parse_groups(None, MODULES) == [MODULES]


def test_commas_part_processes_plus_joins_and_the_rest_shares_one() -> None:
    groups = parse_groups("controller,emotion+motivator+speech", MODULES)
    assert groups == [
        ["controller"],
        ["emotion", "text_to_speech", "gatekeeper_speaker", "motivator"],  # the start order
        ["idle", "music"],  # not named: together
    ]


@pytest.mark.parametrize(
    ("text", "line"),
    [
        ("music,music+idle", "--compose: music named twice"),
        ("speech+text_to_speech", "--compose: text_to_speech named twice"),
        ("base", "--compose: 'base' is not a running module (known: emotion, text_to_speech, "
                 "gatekeeper_speaker, idle, music, motivator, controller, questions, speech)"),
    ],
)  # fmt: skip
def test_a_wrong_group_is_one_line(text: str, line: str) -> None:
    with pytest.raises(CyborgError) as caught:
        parse_groups(text, MODULES)
    assert str(caught.value) == line


class StandIn:
    """A middleware whose module processes are `python -c pass`."""

    label = "stand-in"
    python = sys.executable
    address = "here"
    run_info: dict[str, Any] = {}

    def __init__(self, composes: bool) -> None:
        self.composes = composes
        self.argv: list[str] = []

    def check(self) -> None: ...

    def prepare(self, env: dict[str, str]) -> None: ...

    def start_infrastructure(self, env: dict[str, str]) -> None: ...

    def stop_infrastructure(self) -> None: ...

    def set_sim_time(self, on: bool, env: dict[str, str]) -> None: ...

    def module_argv(self, module: str, node_args: Sequence[str]) -> list[str]:
        self.argv.append(module)
        return [sys.executable, "-c", "pass"]

    def ready_argv(self, nodes: Sequence[str], node_args: Sequence[str], since: float) -> None:
        return None


def test_the_launcher_starts_one_process_per_group_the_controllers_last(tmp_path: Path) -> None:
    middleware = StandIn(composes=True)
    launcher = ProcessLauncher(
        middleware,  # type: ignore[arg-type]
        modules=["idle", "music", "motivator", "controller"],
        compose="controller+motivator,music",
        home=tmp_path,
    )
    with launcher:
        launcher.start()
        assert middleware.argv == ["music", "idle", "motivator,controller"]
        assert [c.name for c in launcher.children] == ["music", "idle", "motivator+controller"]
        assert launcher.node_names == ["cyborg_music", "cyborg_idle", "cyborg_motivator",
                                       "cyborg_controller"]  # fmt: skip


def test_a_middleware_with_one_node_per_process_refuses_compose(tmp_path: Path) -> None:
    with pytest.raises(CyborgError) as caught:
        ProcessLauncher(StandIn(composes=False), compose="", home=tmp_path)  # type: ignore[arg-type]
    assert str(caught.value) == "stand-in runs one node per process: --compose is for ROS 2"
