"""The live view's lines and the command parser, each on its own."""

from __future__ import annotations

import io
from typing import Any

from cyborg.cli.demo_input import HELP, apply_line
from cyborg.cli.demo_view import LiveView, format_record


def test_one_line_per_record_kind() -> None:
    state = {
        "kind": "state",
        "time": "2026-12-14T09:00:02",
        "event": "music_play",
        "from_state": "idle",
        "to_state": "music",
        "sender": "cyborg_motivator",
    }
    assert format_record(state) == "09:00:02  idle --music_play--> music  (by motivator)"
    say = {"kind": "say", "time": "2026-12-14T09:00:03", "text": "Hi."}
    assert format_record(say) == '09:00:03  robot says: "Hi."'
    assert format_record({"kind": "pose", "time": "x", "x": 1}) is None
    assert format_record({"kind": "decision", "time": "x", "chosen": None}) is None


def test_a_flapping_emotion_does_not_scroll() -> None:
    out = io.StringIO()
    view = LiveView(out, settle=2.0)
    for step in range(100):  # the label changes every half second
        label = "unconcerned" if step % 2 else "neutral"
        view.on_record(
            {"kind": "emotion", "t": step * 0.5, "time": "", "emotion": label, "pad": [0, 0, 0]}
        )
        view.tick(step * 0.5 + 0.25)
    assert out.getvalue().count("emotion:") == 0
    view.on_record(
        {"kind": "emotion", "t": 60.0, "time": "", "emotion": "elated", "pad": [0.5, 0.4, 0.2]}
    )
    view.tick(61.0)
    view.tick(62.5)
    view.tick(70.0)
    assert out.getvalue().count("emotion: elated") == 1


class FakeLauncher:
    """Records what the commands asked for (the launcher itself is tested end to end)."""

    def __init__(self) -> None:
        self.calls: list[tuple[str, Any]] = []

    def __getattr__(self, name: str) -> Any:
        return lambda *args: self.calls.append((name, args))


def test_commands_reach_the_launcher() -> None:
    fake = FakeLauncher()
    emotions = ("neutral", "angry", "elated")
    apply_line("hello robot", fake, emotions)  # type: ignore[arg-type]
    apply_line("/event music_play", fake, emotions)  # type: ignore[arg-type]
    apply_line("/emotion ANGRY", fake, emotions)  # type: ignore[arg-type]
    apply_line("/pad 0.1 -0.2 0.3", fake, emotions)  # type: ignore[arg-type]
    apply_line("/emotions off", fake, emotions)  # type: ignore[arg-type]
    apply_line("/speed 10", fake, emotions)  # type: ignore[arg-type]
    assert fake.calls == [
        ("say", ("hello robot",)),
        ("send_event", ("music_play",)),
        ("set_emotion", ("angry",)),
        ("set_pad", (0.1, -0.2, 0.3)),
        ("set_emotions_enabled", (False,)),
        ("set_speed", (10.0,)),
    ]
    assert apply_line("/help", fake, emotions).message == HELP  # type: ignore[arg-type]
    assert apply_line("/quit", fake, emotions).quit  # type: ignore[arg-type]
    assert apply_line("/wait 30", fake, emotions).wait == 30  # type: ignore[arg-type]
    until = apply_line("/until idle 99", fake, emotions)  # type: ignore[arg-type]
    assert (until.until_state, until.wait) == ("idle", 99)
    for bad in ("/pad nan 0 0", "/speed -1", "/speed 1e9", "/time 25:00", "/wait -3"):
        action = apply_line(bad, fake, emotions)  # type: ignore[arg-type]
        assert action.message and not action.quit
    assert len(fake.calls) == 6


def test_speech_cannot_steer_the_terminal_or_lose_its_line() -> None:
    """A web page can send speech: escapes must not clear the screen, set the title or
    paint fake lines, and a lone surrogate must not drop the line."""
    raw = io.BytesIO()
    out = io.TextIOWrapper(raw, encoding="utf-8", errors="strict", write_through=True)
    view = LiveView(out, interactive_tty=True, status=lambda: "idle \x1b]0;t\x07")
    view.typed = "x\x1b[2J"
    view.on_record({"kind": "heard", "time": "", "text": "hi\x1b[2J\x1b]0;owned\x07\nFAKE"})
    view.on_record({"kind": "say", "time": "", "text": "caf\udce9 \u202eabc"})
    text = raw.getvalue().decode("utf-8")
    assert 'you said: "hi\\x1b[2J\\x1b]0;owned\\x07\\x0aFAKE"' in text
    assert 'robot says: "caf\\udce9 \\u202eabc"' in text
    assert "idle \\x1b]0;t\\x07" in text and "x\\x1b[2J" in text
    own = text.replace("\r\x1b[K", "").replace("\x1b[7m", "").replace("\x1b[0m", "")
    assert "\x1b" not in own and "\x07" not in own
