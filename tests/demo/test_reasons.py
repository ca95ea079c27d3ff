"""Why nothing happened, where the user is looking: a state whose module is missing (a warning
at start, the abort with its reason) and an event the controller dropped (with the reason).
The console and the dashboard both show the bridge's log, so the bridge is checked here."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from cyborg import names
from cyborg.cli.main import main
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher
from cyborg.msgs.cyborg_controller import Transition
from cyborg.tools.attach import make_bridge

WAVER = Path(__file__).resolve().parents[2] / "examples" / "node_api_module" / "waver.yaml"
SERVER = "/cyborg_waver/wave"


@pytest.fixture(autouse=True)
def home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path / "home"))
    return tmp_path / "home"


def test_the_demo_warns_of_a_missing_server_and_shows_the_abort_reason(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A fragment added without its --plugin: no -v, and still the user is told."""
    script = tmp_path / "wave.txt"
    script.write_text("/wait 6\n/until idle 300\n/event waver_wave\n/wait 8\n")
    assert main(["demo", "--add", str(WAVER), "--script", str(script)]) == 0
    out = capsys.readouterr().out
    warning = [line for line in out.splitlines() if "(controller: state waving" in line]
    assert len(warning) == 1, out
    assert SERVER in warning[0] and "not reachable" in warning[0]
    assert out.index(warning[0]) < out.index("> /event waver_wave")  # at start
    aborted = [line for line in out.splitlines() if "waving --aborted--> " in line]
    assert len(aborted) == 1, out
    assert aborted[0].endswith(f"(action server {SERVER} not reachable within 5 s)")


def test_a_dropped_event_comes_back_with_its_reason(tmp_path: Path) -> None:
    with EmbeddedLauncher(SystemConfig(home=tmp_path)) as launcher:
        records: list[dict[str, Any]] = []
        launcher.recorder.listen(records.append)
        watcher = launcher.system.node("watcher")
        drops: list[Transition] = []
        watcher.subscribe(names.DROPPED_EVENT, Transition, lambda m, _i: drops.append(m))
        launcher.run_for(0.5)
        state = launcher.recorder.state
        launcher.send_event("navigation_start_moving")  # valid in navigation_planning only
        launcher.run_for(0.5)
    assert [(d.event, d.sender, d.note) for d in drops] == [
        (
            "navigation_start_moving",
            "/cyborg_user",
            f"navigation_start_moving is not valid in {state}",
        )
    ]
    dropped = [r for r in records if r["kind"] == "dropped"]
    assert [(r["sender"], r["reason"]) for r in dropped] == [
        ("cyborg_user", f"navigation_start_moving is not valid in {state}")
    ]


def test_the_bridge_log_has_drops_and_abort_reasons(tmp_path: Path) -> None:
    """What the console's and the dashboard's event logs show."""
    config = SystemConfig(home=tmp_path, fragments=(WAVER,))
    with EmbeddedLauncher(config) as launcher:
        bridge = make_bridge(launcher.system.node("cyborg_dashboard"), launcher)
        launcher.run_for(0.5)
        bridge.command({"cmd": "event", "name": "no_such_event"})
        launcher.run_for(0.5)
        state = launcher.recorder.state
        launcher.send_event("waver_wave")
        assert launcher.run_until(
            lambda: any(t.from_state == "waving" for t in launcher.recorder.transitions), 20.0
        )
        launcher.run_for(0.1)
        texts = [entry["text"] for entry in bridge.log]
    drop = [t for t in texts if t.startswith("dropped: no_such_event")]
    assert drop == [
        f"dropped: no_such_event is not valid in {state}: no state of the behaviour has it"
        "  (from /cyborg_dashboard)"
    ]
    abort = [t for t in texts if t.startswith("waving --aborted-->")]
    assert len(abort) == 1, texts
    assert abort[0].endswith(f": action server {SERVER} not reachable within 5 s")
