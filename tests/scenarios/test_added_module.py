"""A module added with `--add` (the default behaviour unedited) takes control of the whole robot.

The node-API example (examples/node_api_module) runs in the embedded system with every
module, motivator included, on simulated time: its event must take the robot from
idle, from a conversation and from wandering, and its line must pass the speaker
gatekeeper, as its README promises.
"""

from __future__ import annotations

from pathlib import Path

from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.launch.plugins import parse_plugin

WAVER = Path(__file__).resolve().parents[2] / "examples" / "node_api_module"
LINE = "*waves* Hello there!"


def _system(home: Path) -> EmbeddedLauncher:
    config = SystemConfig(home=home, seed=0, fragments=(WAVER / "waver.yaml",))
    plugin = parse_plugin(f"cyborg_waver={WAVER / 'waver.py'}:start")
    return EmbeddedLauncher(config, plugins=[plugin])


def _waves_from(launcher: EmbeddedLauncher, state: str, text: str = "Can you wave?") -> None:
    recorder = launcher.recorder
    seen = len(recorder.transitions)
    launcher.say(text)
    assert launcher.run_until(lambda: recorder.state == "waving", 10.0), recorder.transitions[seen:]
    entered = next(t for t in recorder.transitions[seen:] if t.to_state == "waving")
    assert (entered.from_state, entered.event, entered.sender) == (
        state,
        "waver_wave",
        "cyborg_waver",
    )
    # the gatekeeper let the waver speak: the state gives it the speaker
    assert launcher.run_until(lambda: (LINE, "waving") in _said(launcher), 10.0)
    assert launcher.run_until(lambda: recorder.state == "conversation", 20.0)
    assert recorder.transitions[-1].event == "succeeded"


def _said(launcher: EmbeddedLauncher) -> list[tuple[str, str]]:
    return [(u.text, u.state) for u in launcher.recorder.utterances]


def test_the_added_module_takes_control_from_idle(tmp_path: Path) -> None:
    with _system(tmp_path) as launcher:
        launcher.run_for(1.0)
        assert launcher.recorder.state == "idle"
        _waves_from(launcher, "idle")


def test_the_added_module_takes_control_from_a_conversation(tmp_path: Path) -> None:
    with _system(tmp_path) as launcher:
        launcher.run_for(1.0)
        launcher.say("Hello")
        assert launcher.run_until(lambda: launcher.recorder.state == "conversation", 5.0)
        launcher.run_for(1.0)
        before = len(launcher.recorder.utterances)
        # a greeting with the request: the conversation would answer the greeting, but the
        # module's event wins: the robot does not greet twice
        _waves_from(launcher, "conversation", "Good morning, can you wave?")
        assert _said(launcher)[before:] == [(LINE, "waving")]


def test_the_added_module_takes_control_from_wandering(tmp_path: Path) -> None:
    with _system(tmp_path) as launcher:
        params = launcher.system.params
        wandering = lambda: (  # noqa: E731
            launcher.recorder.state == "navigation_moving"
            and params.get("/cyborg_navigation/wandering", False)
        )
        assert launcher.run_until(wandering, 120.0)
        _waves_from(launcher, "navigation_moving")
        assert launcher.modules["base"].mode != "wander"  # leaving the state stopped the base
