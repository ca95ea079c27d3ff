"""The dashboard in a real headless Chromium (Debian's), driven by playwright.

Screenshots go to `artifacts/` at the repository root.
"""

from __future__ import annotations

import asyncio
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from cyborg.launch.catalog import MODULES
from cyborg.msgs.std_msgs import String
from tests.tools.conftest import ARTIFACTS, CHROMIUM, wait_for

playwright_api = pytest.importorskip(
    "playwright.sync_api", reason="needs Chromium driven by playwright (pip install playwright)"
)
if not os.path.exists(CHROMIUM):
    pytest.skip("needs Chromium: apt-get install chromium", allow_module_level=True)

# everything but the motivator, whose own choices would race the test's events
NO_MOTIVATOR = [name for name in MODULES if name != "motivator"]
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    profile = tmp_path_factory.mktemp("chromium-profile")
    with playwright_api.sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            str(profile),
            executable_path=CHROMIUM,
            headless=True,
            args=CHROMIUM_ARGS,
            viewport={"width": 1400, "height": 1700},
        )
        yield context
        context.close()


@pytest.fixture
def page(browser: Any) -> Iterator[Any]:
    page = browser.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    blocked: list[str] = []  # what the page's Content-Security-Policy stopped (issue 34)
    page.on(
        "console",
        lambda msg: "Content Security Policy" in msg.text and blocked.append(msg.text),
    )
    page.errors = errors
    yield page
    page.close()
    assert not errors, f"JavaScript errors on the page: {errors}"
    assert not blocked, f"the page's CSP blocked what the page needs: {blocked}"


def shot(page: Any, name: str) -> None:
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / f"dashboard-{name}.png"), full_page=True)


def active_states(page: Any) -> list[str]:
    return page.eval_on_selector_all(
        "#graph g.node.active", "gs => gs.map(g => g.querySelector('title').textContent)"
    )


def test_event_sent_from_the_page_changes_the_active_state(live_system: Any, page: Any) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.goto(system.url)
    page.wait_for_selector("#graph svg g.node")
    wait_for(lambda: active_states(page) == ["idle"])
    assert page.text_content("#status") == "live"

    page.fill("#event-input", "music_play")
    page.click("#event-form button")

    wait_for(lambda: active_states(page) == ["music"])
    assert page.text_content("#current-state") == "music"
    assert page.text_content("#previous-state") == "idle"
    assert page.text_content("#last-event") == "music_play"
    # the edge idle --music_play--> music is marked as the last transition
    last = page.eval_on_selector_all(
        "#graph g.edge.last", "gs => gs.map(g => g.querySelector('title').textContent)"
    )
    assert last == ["idle->music"]
    # the page's command reached the controller's topic from the bridge node
    sent = [(m.data, s) for t, m, s in system.received if t.endswith("register_event")]
    assert ("music_play", "/cyborg_dashboard") in sent
    wait_for(lambda: "idle --music_play--> music" in page.text_content("#event-log"))
    shot(page, "event")


def test_a_dropped_event_shows_as_dropped_with_its_reason_in_the_reply_box(
    live_system: Any, page: Any
) -> None:
    """Not "sent event X": the controller dropped it, and the reply box says why."""
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.goto(system.url)
    page.wait_for_selector("#graph svg g.node")
    wait_for(lambda: active_states(page) == ["idle"])
    page.fill("#event-input", "navigation_start_moving")
    page.click("#event-form button")
    reason = "dropped: navigation_start_moving is not valid in idle"
    wait_for(lambda: page.text_content("#reply") == reason)
    assert "bad" in (page.get_attribute("#reply", "class") or "")
    wait_for(lambda: reason in page.text_content("#event-log"))
    assert active_states(page) == ["idle"]
    # a taken event after it answers as before
    page.fill("#event-input", "music_play")
    page.click("#event-form button")
    wait_for(lambda: active_states(page) == ["music"])
    assert page.text_content("#reply") == "sent event music_play"
    shot(page, "dropped")


def test_pad_plot_grows_and_the_emotion_follows(live_system: Any, page: Any) -> None:
    # no module gives emotional feedback here, so the PAD is exactly what the page sets
    system = live_system(modules=["emotion", "base"])
    page.goto(system.url)
    page.wait_for_selector("#pad-plot polyline.series", state="attached")
    before = int(page.get_attribute("#pad-plot", "data-samples"))

    page.select_option("#emotion-select", "elated")
    page.click("#emotion-form button")
    wait_for(lambda: page.text_content("#current-emotion") == "elated")
    page.fill("#pad-p", "-0.5")
    page.fill("#pad-a", "0.6")
    page.fill("#pad-d", "0.1")
    page.click("#pad-form button")
    wait_for(lambda: page.text_content("#current-pad") == "(-0.50, +0.60, +0.10)")

    after = int(page.get_attribute("#pad-plot", "data-samples"))
    assert after >= before + 2
    points = page.get_attribute("#pad-plot polyline.series", "points")
    assert len(points.split()) >= 3
    # the current point sits at (P, -A) in PAD space
    assert float(page.get_attribute("#pad-point", "cx")) == pytest.approx(-0.5, abs=1e-3)
    assert float(page.get_attribute("#pad-point", "cy")) == pytest.approx(-0.6, abs=1e-3)
    values = system.published("/cyborg_controller/set_emotional_values")
    assert values and values[-1].delta_arousal == pytest.approx(0.6, abs=1e-6)
    shot(page, "pad")


def test_robot_moves_on_the_map(live_system: Any, page: Any) -> None:
    # the base alone, so that nothing else (the motivator sending it wandering) steers it
    system = live_system(speed=10.0, modules=["emotion", "base"])
    page.goto(system.url)
    page.wait_for_selector("#map g#robot[visibility=visible]")
    x0 = float(page.get_attribute("#map", "data-x"))
    y0 = float(page.get_attribute("#map", "data-y"))
    assert page.locator("#map .goal").count() >= 5
    assert page.locator("#map .forbidden").count() >= 1

    def drive() -> None:
        user = system.launcher.user
        user.publisher("/rosarnl_node/goalname", String).publish(String("el5"))

    system.call(drive)
    wait_for(lambda: len((page.get_attribute("#route", "points") or "").split()) >= 2)

    def moved() -> bool:
        x = float(page.get_attribute("#map", "data-x"))
        y = float(page.get_attribute("#map", "data-y"))
        return (x - x0) ** 2 + (y - y0) ** 2 > 2.0**2

    wait_for(moved, timeout=20)
    wait_for(lambda: len((page.get_attribute("#trail", "points") or "").split()) >= 5)
    shot(page, "map")


def test_lost_connection_reconnects(live_system: Any, page: Any) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.goto(system.url)
    wait_for(lambda: page.text_content("#status") == "live")
    page.evaluate("ws.close()")
    wait_for(lambda: page.text_content("#status") != "live", timeout=5)
    wait_for(lambda: page.text_content("#status") == "live", timeout=10)
    page.fill("#event-input", "music_play")
    page.click("#event-form button")
    wait_for(lambda: active_states(page) == ["music"])


def test_invalid_behaviour_shows_the_error(live_system: Any, page: Any, tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("schema: 1\ninitial: nowhere\nstates:\n  idle:\n    transitions: {go: away}\n")
    system = live_system(modules=["emotion", "base"], behaviour_path=bad)
    page.goto(system.url)
    page.wait_for_selector("#graph-error:not([hidden])")
    text = page.text_content("#graph-error")
    assert "cannot be shown" in text and "bad.yaml" in text
    # the rest of the page still works
    wait_for(lambda: page.get_attribute("#map", "data-x") not in ("", None))
    shot(page, "invalid-behaviour")


def test_graph_downloads_as_svg_with_the_active_state(live_system: Any, page: Any) -> None:
    system = live_system()
    page.goto(system.url)
    page.wait_for_selector("#graph svg g.node")
    with page.expect_download() as info:
        page.click("#download-svg")
    path = info.value.path()
    svg = Path(path).read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    assert "#ffd54f" in svg  # the active state's fill (cyborg.controller.graph.ACTIVE_FILL)


def test_token_is_required_when_set(live_system: Any, page: Any) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR, token="s3cret-token")
    response = page.goto(system.url.split("?")[0])
    assert response.status == 401
    page.goto(system.url)  # the printed URL carries the token
    wait_for(lambda: page.text_content("#status") == "live")
    wait_for(lambda: active_states(page) == ["idle"])


def test_motivator_decisions_show_their_breakdown(live_system: Any, page: Any) -> None:
    system = live_system(speed=5.0)  # the whole demo system, motivator included
    page.goto(system.url)
    page.wait_for_selector("#decisions table tr.chosen", timeout=20_000)
    row = page.eval_on_selector(
        "#decisions table tr.chosen", "tr => Array.from(tr.cells).map(c => c.textContent)"
    )
    event, reward, cost = row[0], float(row[1]), float(row[2])
    assert event in {"navigation_emotional", "music_play"}
    assert reward > cost >= 0.0  # a chosen event is worth more than it costs
    assert row[-1] == "chosen"
    assert "chose " + event in page.text_content("#decisions")
    shot(page, "decisions")


def _in_idle(live_system: Any, page: Any) -> Any:
    """A live system without the motivator, its page open and showing idle."""
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.goto(system.url)
    page.wait_for_selector("#graph svg g.node")
    wait_for(lambda: active_states(page) == ["idle"])
    return system


def node_titles(page: Any) -> list[str]:
    """The states the page's graph draws."""
    return list(
        page.eval_on_selector_all("#graph g.node title", "ts => ts.map(t => t.textContent)")
    )


def test_a_live_behaviour_change_redraws_the_graph_and_is_logged(
    live_system: Any, page: Any, tmp_path: Path
) -> None:
    from cyborg.behaviour.loader import default_behaviour_path
    from cyborg.tools.behaviour_change import apply_request, send_change

    system = _in_idle(live_system, page)
    assert "waving" not in node_titles(page)
    fragment = tmp_path / "waving.yaml"
    fragment.write_text(
        "version: 1\nextend:\n  idle:\n    transitions: {waver_wave: waving}\nstates:\n"
        "  waving:\n    action: cyborg_waver/wave\n"
        "    transitions: {succeeded: idle, aborted: idle, stop: conversation}\n"
    )
    request = apply_request(default_behaviour_path(), [fragment])
    operator = system.call(lambda: system.launcher.system.node("cyborg_operator"))
    answer = asyncio.run_coroutine_threadsafe(send_change(operator, request), system.loop)
    assert answer.result(20).applied
    wait_for(lambda: "waving" in node_titles(page))
    wait_for(lambda: active_states(page) == ["idle"])  # still there, still highlighted
    wait_for(lambda: "+ state waving" in page.text_content("#event-log"))
    wait_for(lambda: "waver_wave" in page.text_content("#valid-events"))  # valid in idle now


WAVING = (
    "version: 1\nextend:\n  idle:\n    transitions: {waver_wave: waving}\nstates:\n"
    "  waving:\n    action: cyborg_waver/wave\n"
    "    transitions: {succeeded: idle, aborted: idle, stop: conversation}\n"
)


def test_a_fragment_is_checked_applied_and_undone_from_the_page(
    live_system: Any, page: Any
) -> None:
    _in_idle(live_system, page)
    reply = lambda: page.text_content("#behaviour-reply") or ""  # noqa: E731
    page.fill("#fragment-name", "waving.yaml")
    page.fill("#fragment-text", WAVING.replace("succeeded: idle", "succeeded: nowhere"))
    page.click("#behaviour-check")
    wait_for(lambda: "nothing changed" in reply())
    assert "waving.yaml:8: unknown target 'nowhere'" in reply(), reply()
    page.click("#behaviour-apply")  # refused here, before anything is sent
    wait_for(
        lambda: "nothing changed" in reply() and "apply" not in page.text_content("#event-log")
    )
    assert "waving" not in node_titles(page)

    page.fill("#fragment-text", WAVING)
    page.click("#behaviour-check")
    wait_for(lambda: "applying it would change" in reply())
    assert "+ state waving" in reply() and "waving" not in node_titles(page)
    page.click("#behaviour-apply")
    wait_for(lambda: "waving" in node_titles(page))
    wait_for(lambda: "behaviour apply (revision 1)" in page.text_content("#event-log"))
    assert active_states(page) == ["idle"]  # the robot stayed where it was
    page.click("#behaviour-undo")
    wait_for(lambda: "waving" not in node_titles(page))
    wait_for(lambda: "behaviour undo (revision 2)" in page.text_content("#event-log"))
    shot(page, "behaviour")


def test_a_state_and_transitions_picked_in_the_page_are_applied_and_one_removed(
    live_system: Any, page: Any
) -> None:
    system = _in_idle(live_system, page)
    reply = lambda: page.text_content("#behaviour-reply") or ""  # noqa: E731
    page.click("#behaviour-editor summary")
    page.fill("#edit-state-name", "waving")
    page.fill("#edit-state-action", "cyborg_waver/wave")
    page.fill("#edit-state-speaker", "cyborg_waver")
    page.click("#edit-add-state")
    page.select_option("#edit-from", "idle")
    page.fill("#edit-event", "waver_wave")
    page.select_option("#edit-to", "waving")
    page.click("#edit-add-transition")
    text = page.input_value("#fragment-text")
    assert "extend:\n  idle:\n    transitions: {waver_wave: waving}" in text, text
    assert "    resources: {speaker: cyborg_waver}" in text, text
    page.click("#behaviour-check")
    wait_for(lambda: "applying it would change" in reply())
    page.click("#behaviour-apply")
    controller = system.launcher.modules["controller"]
    wait_for(lambda: "waving" in controller.behaviour.states)
    assert controller.behaviour.states["idle"].transitions["waver_wave"] == "waving"
    assert controller.behaviour.states["waving"].resources == {"speaker": ("cyborg_waver",)}

    page.on("dialog", lambda dialog: dialog.accept())
    page.select_option("#edit-from", "conversation")
    page.fill("#edit-event", "music_play")
    page.click("#edit-remove-transition")
    wait_for(lambda: "music_play" not in controller.behaviour.states["conversation"].transitions)
    assert "waving" in controller.behaviour.states  # the rest of the behaviour kept
    downloaded = page.evaluate("fetch('behaviour.yaml').then(r => r.text())")
    assert "waver_wave: waving" in downloaded  # the running behaviour, to keep as a file
