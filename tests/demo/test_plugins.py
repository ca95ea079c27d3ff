"""A user's own module and fragment in the embedded system: `--plugin` and `--add`."""

from __future__ import annotations

from pathlib import Path

import pytest

from cyborg.cli.main import main
from cyborg.errors import CyborgError
from cyborg.launch.config import SystemConfig
from cyborg.launch.embedded import EmbeddedLauncher, ordered_modules, with_plugins
from cyborg.launch.plugins import parse_plugin, parse_plugins

WAVER = Path(__file__).resolve().parents[2] / "examples" / "node_api_module"
WAVER_PLUGIN = f"cyborg_waver={WAVER / 'waver.py'}:start"


def test_the_example_plugin_waves_in_the_default_behaviour(tmp_path: Path) -> None:
    config = SystemConfig(home=tmp_path, fragments=(WAVER / "waver.yaml",))
    with EmbeddedLauncher(config, plugins=[parse_plugin(WAVER_PLUGIN)]) as launcher:
        assert "cyborg_waver" in launcher.modules
        launcher.run_for(1.0)
        launcher.say("Can you wave, please?")
        recorder = launcher.recorder
        assert launcher.run_until(lambda: recorder.state == "conversation", 20.0)
        steps = [(t.event, t.from_state, t.to_state, t.sender) for t in recorder.transitions]
        assert ("waver_wave", "idle", "waving", "cyborg_waver") in steps
        assert ("succeeded", "waving", "conversation", "cyborg_controller") in steps
        said = [(u.text, u.state) for u in recorder.utterances]
        assert ("*waves* Hello there!", "waving") in said
        assert launcher.modules["cyborg_waver"].waves == 1


def test_without_its_fragment_the_plugins_event_is_dropped(tmp_path: Path) -> None:
    with EmbeddedLauncher(
        SystemConfig(home=tmp_path), plugins=[parse_plugin(WAVER_PLUGIN)]
    ) as sys_:
        sys_.run_for(1.0)
        sys_.say("wave")
        sys_.run_for(5.0)
        assert "waving" not in {t.to_state for t in sys_.recorder.transitions}
        assert sys_.modules["controller"].stats.dropped_invalid >= 1


def test_plugins_start_before_the_motivator_and_controller() -> None:
    plugin = parse_plugin(WAVER_PLUGIN)
    names = [s.name for s in with_plugins(ordered_modules(), [plugin])]
    assert names[-3:] == ["cyborg_waver", "motivator", "controller"]


def write(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("waver.py:start", "write NODE=TARGET"),
        ("=waver.py:start", "write NODE=TARGET"),
        ("9bad=x.py:start", "node name '9bad'"),
        ("cyborg_idle=x.py:start", "a module of the system already"),
        ("idle=x.py:start", "a module of the system already"),
        ("n=nowhere.py:start", "plugin file nowhere.py not found"),
        ("n=nowhere.py", "name the function too"),
        ("n=no_such_package_xyz:start", "plugin module 'no_such_package_xyz' not found"),
        ("n=not a module:start", "not a Python module path"),
        ("n={dir}:start", "is not a file"),
        ("n={broken}:start", "failed to import: expected ':' at line 2"),
        ("n={raising}:start", "failed to import: RuntimeError: no hardware"),
        ("n={plain}:missing", "has no 'missing'"),
        ("n={plain}:VALUE", "'VALUE' is not a function"),
        ("n={plain}:two_args", "must take one argument, the node"),
    ],
)
def test_plugin_mistakes_are_clear(tmp_path: Path, text: str, words: str) -> None:
    folder = tmp_path / "plugins.py"
    folder.mkdir()
    files = {
        "dir": folder,
        "broken": write(tmp_path, "broken.py", "x = 1\ndef start(node) oops\n"),
        "raising": write(tmp_path, "raising.py", "raise RuntimeError('no hardware')\n"),
        "plain": write(
            tmp_path, "plain.py", "VALUE = 3\ndef two_args(node, extra):\n    return None\n"
        ),
    }
    with pytest.raises(CyborgError) as caught:
        parse_plugin(text.format(**files))
    assert words in str(caught.value)


def test_a_node_given_twice_is_refused() -> None:
    with pytest.raises(CyborgError, match="cyborg_waver given twice"):
        parse_plugins([WAVER_PLUGIN, WAVER_PLUGIN])


def test_a_failing_plugin_start_stops_the_system_with_one_line(tmp_path: Path) -> None:
    bad = write(tmp_path, "bad.py", "def start(node):\n    raise ValueError('no arm')\n")
    with pytest.raises(CyborgError, match="module cyborg_bad failed to start: no arm"):
        EmbeddedLauncher(
            SystemConfig(home=tmp_path), plugins=[parse_plugin(f"cyborg_bad={bad}:start")]
        )


def test_demo_with_add_and_plugin(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path / "home"))
    script = write(tmp_path, "script.txt", "can you wave?\n/wait 5\n")
    argv = ["demo", "--script", str(script), "--add", str(WAVER / "waver.yaml")]
    assert main([*argv, "--plugin", WAVER_PLUGIN]) == 0
    out = capsys.readouterr().out
    assert "idle --waver_wave--> waving" in out
    assert '"*waves* Hello there!"' in out


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--plugin", "oops"], "write NODE=TARGET"),
        (["--add", "/nonexistent/fragment.yaml"], "added fragment not found"),
    ],
)
def test_demo_plugin_mistakes_are_one_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    extra: list[str],
    message: str,
) -> None:
    monkeypatch.setenv("CYBORG_HOME", str(tmp_path / "home"))
    assert main(["demo", "--script", "/dev/null", *extra]) == 1
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_check_and_graph_take_added_fragments(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["check", "--add", str(WAVER / "waver.yaml")]) == 0
    assert "13 states" in capsys.readouterr().out
    clash = write(tmp_path, "clash.yaml", "extend:\n  idle:\n    transitions: {music_play: idle}\n")
    assert main(["check", "--add", str(clash)]) == 1
    err = capsys.readouterr().err
    assert f"{clash}:3: state 'idle' already has a transition on 'music_play'" in err
    dot = tmp_path / "b.dot"
    assert main(["graph", "--add", str(WAVER / "waver.yaml"), "-o", str(dot)]) == 0
    assert "waver_wave" in dot.read_text()
