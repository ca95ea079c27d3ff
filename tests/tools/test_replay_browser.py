"""`cyborg replay` in a real headless Chromium over a recorded scenario C."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from tests.tools.conftest import ARTIFACTS, wait_for
from tests.tools.replay_fixtures import ReplayThread, record_scenario
from tests.tools.test_dashboard_browser import active_states, browser, page

__all__ = ["browser", "page"]


@pytest.fixture(scope="module")
def replay(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ReplayThread]:
    log = record_scenario(tmp_path_factory.mktemp("replay") / "c.jsonl")
    server = ReplayThread(log).start()
    yield server
    server.stop()


def slider_t(page: Any) -> float:
    return float(page.get_attribute("#replay-slider", "data-t"))


def robot(page: Any) -> tuple[float, float]:
    return float(page.get_attribute("#map", "data-x")), float(page.get_attribute("#map", "data-y"))


def cafeteria(page: Any) -> tuple[float, float]:
    goal = page.evaluate("S.map.goals.find(g => g.name === 'cafeteria')")
    return goal["x"], goal["y"]


def slide_to(page: Any, t: float) -> None:
    page.evaluate(
        "(t) => { const s = document.getElementById('replay-slider'); s.value = String(t);"
        " s.dispatchEvent(new Event('input')); }",
        t,
    )


def test_replay_steps_to_the_arrival_at_the_cafeteria(replay: ReplayThread, page: Any) -> None:
    tl = replay.source.timeline
    arrival = tl.first_index("state", from_state="navigation_moving", to_state="navigation_talking")
    assert arrival is not None
    page.set_viewport_size({"width": 1280, "height": 720})
    page.goto(replay.url)
    page.wait_for_selector("#replay-bar:not([hidden])")
    assert page.text_content("#status") == "replay"
    assert page.is_disabled("#stop-button") and page.is_disabled("#event-form button")

    # the slider to a moment on the way: moving, still far from the cafeteria
    slide_to(page, tl.times[arrival] - 10.0)
    wait_for(lambda: active_states(page) == ["navigation_moving"])
    assert math.dist(robot(page), cafeteria(page)) > 3.0
    # the next transition is the arrival
    page.click("#replay-next")
    wait_for(lambda: active_states(page) == ["navigation_talking"])
    assert page.text_content("#current-state") == "navigation_talking"
    assert slider_t(page) == pytest.approx(tl.times[arrival])
    assert float(page.input_value("#replay-slider")) == pytest.approx(tl.times[arrival])
    assert math.dist(robot(page), cafeteria(page)) < 1.0
    assert "navigation_moving --succeeded--> navigation_talking" in page.text_content("#event-log")
    assert page.get_attribute("#graph g.node.st-succeeded", "data-status") == "succeeded"
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "replay-arrival.png"))
    # and back
    page.click("#replay-prev")
    wait_for(lambda: active_states(page) == ["navigation_moving"])


def test_replay_plays_forward(replay: ReplayThread, page: Any) -> None:
    tl = replay.source.timeline
    page.goto(replay.url)
    page.wait_for_selector("#replay-bar:not([hidden])")
    slide_to(page, tl.start + 1.0)
    wait_for(lambda: slider_t(page) == pytest.approx(tl.start + 1.0))
    start = slider_t(page)
    page.select_option("#replay-speed", "100")
    page.click("#replay-play")
    wait_for(lambda: slider_t(page) > start + 60.0, timeout=15)
    page.click("#replay-play")  # pause
    assert page.text_content("#replay-play") == "Play"
    utterances = page.locator("#utterances li").count()
    assert utterances >= 1


def test_replay_refuses_commands(replay: ReplayThread, page: Any) -> None:
    page.goto(replay.url)
    page.wait_for_selector("#replay-bar:not([hidden])")
    reply = page.evaluate(
        """() => new Promise((done) => {
            const old = ws.onmessage;
            ws.onmessage = (ev) => {
                const m = JSON.parse(ev.data);
                if (m.type === 'reply') done(m); else old(ev);
            };
            ws.send(JSON.stringify({cmd: 'stop', id: 99}));
        })"""
    )
    assert reply["ok"] is False and "cannot be steered" in reply["error"]
    assert Path(replay.source.path).exists()


def test_replay_shows_the_recorded_emotions_switch(replay: ReplayThread, page: Any) -> None:
    """Not "EMOTIONS ?": the recorded switch (on in scenario C), and the recorded clock."""
    page.goto(replay.url)
    page.wait_for_selector("#replay-bar:not([hidden])")
    wait_for(lambda: page.text_content("#emotions-enabled") == "on")
    assert page.text_content("#clock-label") == "recorded clock"
