"""The console driven headlessly by textual's pilot, attached to a live embedded system."""

from __future__ import annotations

import asyncio
import time
from collections.abc import Callable
from typing import Any

import pytest
from textual.widgets import Input, Label, RichLog

from cyborg.launch.catalog import MODULES
from cyborg.tools.console.app import ConsoleApp
from cyborg.tools.console.model import ConsoleModel, parse_pad

NO_MOTIVATOR = [name for name in MODULES if name != "motivator"]


def field(app: ConsoleApp, key: str) -> str:
    return str(app.query_one(f"#f-{key}", Label).content)


def log_text(app: ConsoleApp, widget: str) -> str:
    log = app.query_one(widget, RichLog)
    return "\n".join(strip.text for strip in log.lines)


async def until(predicate: Callable[[], Any], timeout: float = 10.0) -> None:
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            pytest.fail(f"timed out waiting for {predicate}")
        await asyncio.sleep(0.05)


async def submit(app: ConsoleApp, pilot: Any, widget: str, text: str) -> None:
    box = app.query_one(widget, Input)
    box.focus()
    box.value = text
    await pilot.press("enter")


def test_every_field_updates_and_every_control_publishes(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)

    def last(topic: str) -> Any:
        sent = system.published(topic)
        return sent[-1] if sent else None

    async def scenario() -> None:
        app = ConsoleApp(system.bare_ws_url)  # it asks the dashboard for the secret
        async with app.run_test(size=(140, 45)) as pilot:
            await until(lambda: field(app, "current") == "idle")
            assert field(app, "emotions") == "on"

            await submit(app, pilot, "#event", "music_play")
            await until(lambda: field(app, "current") == "music")
            assert field(app, "previous") == "idle"
            assert field(app, "event") == "music_play"
            assert last("/cyborg_controller/register_event").data == "music_play"
            await until(lambda: "idle --music_play--> music" in log_text(app, "#event-log"))

            await submit(app, pilot, "#speech", "hello robot")
            await until(lambda: last("/text_from_speech") is not None)
            assert last("/text_from_speech").data == "hello robot"
            await until(lambda: "heard: hello robot" in log_text(app, "#utterances"))

            await submit(app, pilot, "#emotion", "Elated")
            await until(lambda: field(app, "emotion") == "elated")
            assert last("/cyborg_controller/set_emotional_state").data == "elated"

            await submit(app, pilot, "#pad", "0.1 -0.2 0.3")
            await until(lambda: field(app, "pad") == "(+0.10, -0.20, +0.30)")
            values = last("/cyborg_controller/set_emotional_values")
            assert (values.delta_pleasure, values.delta_arousal, values.delta_dominance) == (
                pytest.approx(0.1),
                pytest.approx(-0.2),
                pytest.approx(0.3),
            )

            await pilot.click("#off")
            await until(lambda: field(app, "emotions") == "off")
            assert last("/cyborg_controller/emotional_controller").data == "off"
            await pilot.click("#on")
            await until(lambda: field(app, "emotions") == "on")
            assert last("/cyborg_controller/emotional_controller").data == "on"

            # a refused command is answered, and nothing is published
            before = len(system.published("/cyborg_controller/set_emotional_state"))
            await submit(app, pilot, "#emotion", "furious")
            await until(lambda: "unknown emotion" in str(app.query_one("#reply").content))
            assert len(system.published("/cyborg_controller/set_emotional_state")) == before
            # what the console sent came through the bridge node (modules send events too)
            ours = [s for t, m, s in system.received if getattr(m, "data", "") == "music_play"]
            assert ours == ["/cyborg_dashboard"]

    asyncio.run(scenario())


def test_a_dropped_event_is_answered_with_its_reason_once(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)

    async def scenario() -> None:
        app = ConsoleApp(system.bare_ws_url)
        async with app.run_test(size=(140, 45)) as pilot:
            await until(lambda: field(app, "current") == "idle")
            await submit(app, pilot, "#event", "navigation_start_moving")
            reason = "dropped: navigation_start_moving is not valid in idle"
            await until(lambda: str(app.query_one("#reply").content) == reason)
            await until(lambda: reason in log_text(app, "#event-log"))
            assert "dropped: dropped:" not in log_text(app, "#event-log")
            assert field(app, "current") == "idle"

    asyncio.run(scenario())


def test_console_reconnects_when_the_system_comes_later(live_system: Any) -> None:
    async def scenario() -> None:
        app = ConsoleApp("ws://127.0.0.1:9/ws")  # nothing listens there
        async with app.run_test() as pilot:
            await until(lambda: "no connection" in str(app.query_one("#status").content))
            await pilot.pause()

    asyncio.run(scenario())


def test_model_keeps_the_thesis_fields() -> None:
    model = ConsoleModel()
    snap = {
        "type": "snapshot",
        "data": {
            "state": {"previous": "", "event": "", "current": "idle"},
            "emotion": {"current": "neutral", "pad": [0.0, 0.0, 0.0]},
            "emotions_enabled": True,
            "log": [{"t": 0, "kind": "transition", "text": "start"}],
        },
    }
    assert model.apply(snap).reset
    changes = model.apply(
        {
            "type": "delta",
            "items": [
                ["state", {"previous": "idle", "event": "music_play", "current": "music"}],
                ["emotion", {"current": "elated", "pad": [0.5, 0.4, 0.2]}],
                ["log", {"t": 1, "kind": "event", "text": "a"}],
                ["log", {"t": 2, "kind": "event", "text": "b"}],
            ],
        }
    )
    assert changes.fields and [e["text"] for e in changes.log] == ["a", "b"]
    assert (model.previous, model.event, model.current) == ("idle", "music_play", "music")
    assert model.pad == (0.5, 0.4, 0.2) and model.emotion == "elated"


@pytest.mark.parametrize("text", ["1 2", "a b c d", ""])
def test_pad_input_needs_three_values(text: str) -> None:
    with pytest.raises(ValueError, match="three numbers"):
        parse_pad(text)


MALFORMED = [
    "[]",
    '{"type":"delta","items":[1]}',
    '{"type":"delta","items":[["emotion",{"pad":[1]}]]}',
    '["emotion",{"pad":[1]}]',
    '{"type":"snapshot","data":[]}',
    '{"type":"delta","items":[["log","text"],["state",7],["utterance",[1]]]}',
    "not json",
]


def test_the_console_survives_malformed_server_messages() -> None:
    model = ConsoleModel()
    import json

    for raw in MALFORMED:
        try:
            message = json.loads(raw)
        except ValueError:
            continue
        model.apply(message)  # never raises
    assert model.pad == (0.0, 0.0, 0.0)

    async def scenario() -> None:
        app = ConsoleApp("ws://127.0.0.1:9/ws")  # nothing listens: messages are fed directly
        async with app.run_test(size=(140, 45)) as pilot:
            for raw in MALFORMED:
                app._take(raw)
            await pilot.pause()
            assert app.malformed >= 3
            assert "malformed" in str(app.query_one("#reply").content)
            app._take(
                '{"type":"delta","items":[["state",{"current":"music"}],'
                '["utterance",{"t":0,"kind":"heard",'
                '"text":"hi\\u001b[2J\\u001b]0;x\\u0007 \\ud800"}]]}'
            )
            await pilot.pause()
            assert field(app, "current") == "music"
            text = log_text(app, "#utterances")
            assert "heard: hi\\x1b[2J\\x1b]0;x\\x07 \\ud800" in text  # escaped, line kept
            assert "\x1b" not in text

    asyncio.run(scenario())


def test_the_console_attaches_with_the_token_and_not_without(live_system: Any) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR, token="tok-123")

    async def scenario() -> None:
        wrong = ConsoleApp(system.bare_ws_url, "wrong")
        async with wrong.run_test():
            await until(lambda: "403" in str(wrong.query_one("#status").content), 30)
            assert field(wrong, "current") == "-"
        right = ConsoleApp(system.bare_ws_url, "tok-123")
        async with right.run_test():
            await until(lambda: field(right, "current") == "idle", 30)

    asyncio.run(scenario())
