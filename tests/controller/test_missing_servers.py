"""The controller's start-up warning about states whose module's action server is missing."""

from __future__ import annotations

import logging

import pytest

from cyborg.middleware.embedded import EmbeddedSystem
from tests.controller.scripted import Script
from tests.controller.test_controller import Rig

SPEC = {
    "idle": {
        "action": "cyborg_idle/idle",
        "transitions": {"play": "music", "sing": "song", "talk": "conversation"},
    },
    "music": {  # music and song share one missing server: it is waited for once, 3 s
        "action": "cyborg_music/music",
        "transitions": {"aborted": "idle"},
        "limits": {"server_timeout": 2.0},
    },
    "song": {
        "action": "cyborg_music/music",
        "transitions": {"aborted": "idle"},
        "limits": {"server_timeout": 3.0},
    },
    "conversation": {
        "action": "cyborg_conversation/conversation",
        "transitions": {"aborted": "idle"},
        "limits": {"server_timeout": 1.0},
    },
}


def _warnings(caplog: pytest.LogCaptureFixture) -> list[str]:
    return [
        r.getMessage()
        for r in caplog.records
        if r.levelno == logging.WARNING and "is not reachable" in r.getMessage()
    ]


def _line(state: str, server: str, waited: str) -> str:
    return (
        f"state {state}: its action server {server} is not reachable (waited {waited} s); "
        f"entering {state} will abort (is its module running, or its --plugin given?)"
    )


def test_every_state_of_a_missing_server_is_named_once_after_its_longest_timeout(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING)
    rig = Rig(system, SPEC, _only=Script("run"), idle=Script("run"))
    rig.run(2.5)  # the conversation's server has had its 1 s; the music's 3 s are not over
    assert _warnings(caplog) == [_line("conversation", "/cyborg_conversation/conversation", "1")]
    rig.run(10.0)
    assert sorted(_warnings(caplog)) == [
        _line("conversation", "/cyborg_conversation/conversation", "1"),
        _line("music", "/cyborg_music/music", "3"),
        _line("song", "/cyborg_music/music", "3"),
    ]
    assert rig.state == ("idle",)  # the warning is all: the controller runs on


def test_no_warning_when_every_server_is_there(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    caplog.set_level(logging.WARNING)
    rig = Rig(
        system,
        SPEC,
        _only=Script("run"),
        idle=Script("run"),
        music=Script("run"),
        conversation=Script("run"),
    )  # fmt: skip (song shares the music's server)
    rig.run(10.0)
    assert _warnings(caplog) == []
    assert rig.state == ("idle",)
