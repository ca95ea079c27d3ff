"""The dashboard as a cockpit, in a real headless Chromium: layout at two screen sizes, the
graph's fit, status colours and details, the stop button, the simulated clock, and the
signal-over-noise parts (collapsed decisions, log filters, labelled utterances, offline)."""

from __future__ import annotations

import json
from typing import Any

import pytest

from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.msgs.std_msgs import String
from cyborg.names import DECISION
from tests.tools.conftest import ARTIFACTS, wait_for
from tests.tools.test_dashboard_browser import NO_MOTIVATOR, active_states, browser, page

__all__ = ["browser", "page"]  # the fixtures, shared with the other browser tests

BEHAVIOUR = load_behaviour(default_behaviour_path())
SIZES = [(1280, 720), (1920, 1080)]

OVERFLOWS = """() => {
  const name = (p) => p.id || p.querySelector('h2')?.textContent.slice(0, 20);
  return Array.from(document.querySelectorAll('.panel, header, #replay-bar'))
  .filter(p => p.offsetParent !== null || p.tagName === 'HEADER')
  .flatMap(p => {
    const box = p.getBoundingClientRect();
    const out = [];
    if (p.scrollWidth > p.clientWidth + 1 || p.scrollHeight > p.clientHeight + 1)
      out.push(`${name(p)}: content larger than its box`);
    for (const c of p.querySelectorAll('*')) {
      const r = c.getBoundingClientRect();
      if (!r.width || !r.height || c.closest('#graph svg')) continue;
      if (r.left < box.left - 1 || r.right > box.right + 1 ||
          r.top < box.top - 1 || r.bottom > box.bottom + 1)
        out.push(`${name(p)}: ${c.tagName}#${c.id} sticks out`);
    }
    return out;
  });
}"""

STATES_IN_VIEW = """() => {
  const box = document.getElementById('graph').getBoundingClientRect();
  const svg = document.querySelector('#graph svg');
  const scale = svg.getScreenCTM().a;
  return Array.from(document.querySelectorAll('#graph g.node')).map(g => {
    const r = g.getBoundingClientRect();
    const text = g.querySelector('text');
    return {
      name: g.querySelector('title').textContent,
      inside: r.left >= box.left - 1 && r.right <= box.right + 1 &&
        r.top >= box.top - 1 && r.bottom <= box.bottom + 1 &&
        r.bottom <= innerHeight + 1 && r.right <= innerWidth + 1,
      px: text ? parseFloat(text.getAttribute('font-size')) * scale : null,
    };
  });
}"""

EDGE_LABEL_PX = """() => {
  const scale = document.querySelector('#graph svg').getScreenCTM().a;
  return Math.min(...Array.from(document.querySelectorAll('#graph g.edge text'))
    .map(t => parseFloat(t.getAttribute('font-size')) * scale));
}"""


def shot(page: Any, name: str) -> None:
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / f"cockpit-{name}.png"))


@pytest.mark.parametrize(("width", "height"), SIZES)
def test_layout_fits_and_every_state_is_readable_after_fit(
    live_system: Any, page: Any, width: int, height: int
) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.set_viewport_size({"width": width, "height": height})
    page.goto(system.url)
    page.wait_for_selector("#graph svg g.node")
    wait_for(lambda: page.text_content("#status") == "live")
    page.fill("#speech-input", "hello")  # some log and utterance lines, as in use
    page.click("#speech-form button")
    wait_for(lambda: page.locator("#utterances li").count() >= 1)
    page.click("#graph-zoom-in")
    page.click("#graph-zoom-in")
    page.click("#graph-fit")
    states = page.evaluate(STATES_IN_VIEW)
    leaves = {s.name for s in BEHAVIOUR.leaves()}
    seen = {s["name"]: s for s in states if s["name"] in leaves}
    assert set(seen) == leaves
    assert all(s["inside"] for s in seen.values()), [n for n, s in seen.items() if not s["inside"]]
    # a state's name at least 10 px, an edge label at least 9 px (the issue saw 6-7 px)
    assert min(s["px"] for s in seen.values()) >= 10.0
    assert page.evaluate(EDGE_LABEL_PX) >= 9.0
    assert page.evaluate(OVERFLOWS) == []
    shot(page, f"{width}x{height}")


def test_zoom_and_pan_move_the_view(live_system: Any, page: Any) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.set_viewport_size({"width": 1280, "height": 720})
    page.goto(system.url)
    page.wait_for_selector("#graph svg g.node")
    box = page.locator("#graph").bounding_box()
    fitted = page.get_attribute("#graph svg", "viewBox")
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.wheel(0, -400)
    zoomed = [float(v) for v in page.get_attribute("#graph svg", "viewBox").split()]
    assert zoomed[2] < float(fitted.split()[2]) / 1.5  # narrower: zoomed in
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] / 2 + 200, box["y"] + box["height"] / 2 + 50, steps=5)
    page.mouse.up()
    panned = [float(v) for v in page.get_attribute("#graph svg", "viewBox").split()]
    assert panned[0] < zoomed[0] and panned[1] < zoomed[1] and panned[2] == zoomed[2]
    page.click("#graph-fit")
    assert page.get_attribute("#graph svg", "viewBox") == fitted


def _click_state(page: Any, name: str) -> None:
    page.locator("#graph g.node", has=page.locator(f"title:text-is('{name}')")).click()


def details(page: Any) -> dict[str, str]:
    return page.eval_on_selector_all(
        "#details-list dd",
        "dds => Object.fromEntries(dds.map(d => [d.dataset.key, d.textContent]))",
    )


def test_status_colours_and_a_click_opens_the_details(live_system: Any, page: Any) -> None:
    system = live_system(speed=2.0, modules=NO_MOTIVATOR)
    page.set_viewport_size({"width": 1280, "height": 720})
    page.goto(system.url)
    page.wait_for_selector("#graph svg g.node")
    wait_for(lambda: active_states(page) == ["idle"])
    status = (
        "(n) => document.querySelector(`#graph g.node[data-status]`) && "
        "Array.from(document.querySelectorAll('#graph g.node')).find("
        "g => g.querySelector('title').textContent === n)?.dataset.status"
    )
    assert page.evaluate(status, "music") == "never"
    assert page.evaluate(status, "idle") == "active"

    page.click("#valid-events button[data-event=music_play]")
    wait_for(lambda: active_states(page) == ["music"])
    page.click("#valid-events button[data-event=conversation_detected]")
    wait_for(lambda: active_states(page) == ["conversation"])
    assert page.evaluate(status, "music") == "preempted"  # left on an event, not its outcome
    assert page.evaluate(status, "idle") == "preempted"

    _click_state(page, "music")
    page.wait_for_selector("#state-details:not([hidden])")
    assert page.text_content("#details-name") == "music"
    d = details(page)
    spec = BEHAVIOUR.states["music"]
    assert d["action server"] == spec.action
    assert d["description"] == (spec.description or "\u2013")
    for resource, nodes in spec.resources.items():
        assert f"{resource}: {', '.join(nodes)}" in d["resources"]
    assert f"preempt {spec.limits.preempt_timeout:g} s" in d["limits"]
    assert d["times entered"] == "1"
    assert d["last outcome"] == "preempted"
    assert "event=music_play" in d["last goal"] and "current_state=music" in d["last goal"]
    assert page.locator("#graph g.node.selected").count() == 1

    _click_state(page, "conversation")  # the active one: its time in state runs
    wait_for(lambda: details(page).get("time in state", "").endswith("(now)"))
    first = details(page)["total time"]
    wait_for(lambda: details(page)["total time"] != first)
    shot(page, "details")


def test_the_stop_button_stops_a_trip(live_system: Any, page: Any) -> None:
    system = live_system(speed=5.0, modules=NO_MOTIVATOR)
    page.goto(system.url)
    wait_for(lambda: active_states(page) == ["idle"])
    page.fill("#speech-input", "go to the cafeteria")
    page.click("#speech-form button")
    wait_for(lambda: active_states(page) == ["navigation_moving"], timeout=20)
    x0 = float(page.get_attribute("#map", "data-x"))

    def driving() -> bool:
        return abs(float(page.get_attribute("#map", "data-x")) - x0) > 0.5

    wait_for(driving, timeout=20)  # the robot is under way
    page.click("#stop-button")
    wait_for(lambda: active_states(page) != ["navigation_moving"])
    assert page.text_content("#last-event") == "stop"
    sent = [(m.data, s) for t, m, s in system.received if t.endswith("register_event")]
    assert ("stop", "/cyborg_dashboard") in sent

    base = system.launcher.modules["base"]
    wait_for(lambda: system.call(lambda: base.v == 0.0 and base.w == 0.0), timeout=20)
    shot(page, "stopped")
    assert active_states(page) != ["navigation_moving"]


def test_the_clock_pauses_steps_and_changes_speed(live_system: Any, page: Any) -> None:
    system = live_system(speed=2.0, modules=NO_MOTIVATOR)
    loop = system.loop
    page.goto(system.url)
    page.wait_for_selector("#clock-controls:not([hidden])")
    wait_for(lambda: page.text_content("#sim-clock").endswith("2x"))

    page.click("#clock-pause")
    wait_for(lambda: system.call(lambda: loop.paused))
    wait_for(lambda: page.text_content("#sim-clock").endswith("paused"))
    held = system.call(lambda: loop.time())
    page.select_option("#clock-step-size", "5")
    page.click("#clock-step")
    wait_for(lambda: system.call(lambda: loop.step_left) == 0 and system.call(loop.time) > held)
    assert system.call(lambda: loop.time()) == pytest.approx(held + 5.0, abs=1e-6)
    assert system.call(lambda: loop.paused)

    page.select_option("#clock-speed", "10")
    wait_for(lambda: system.call(lambda: loop.rate) == 10.0)
    page.click("#clock-pause")  # now "Resume"
    wait_for(lambda: not system.call(lambda: loop.paused))
    wait_for(lambda: system.call(lambda: loop.time()) > held + 6.0)
    wait_for(lambda: page.text_content("#sim-clock").endswith("10x"))


def test_repeated_decisions_collapse_and_the_last_choice_stays(live_system: Any, page: Any) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.goto(system.url)
    wait_for(lambda: page.text_content("#status") == "live")
    chosen = {
        "stamp": 100.0,
        "state": "idle",
        "emotion": "neutral",
        "pad": [0, 0, 0],
        "chosen": "music_play",
        "reason": "music_play has the largest score",
        "candidates": [
            {
                "event": "music_play",
                "R": 0.2,
                "cost": 0.1,
                "r": [0.1, 0, 0],
                "saturation": 0,
                "verdict": "chosen",
            }
        ],
    }
    nothing = {
        "state": "navigation_moving",
        "emotion": "neutral",
        "pad": [0, 0, 0],
        "chosen": None,
        "reason": "no motivational events in state navigation_moving",
        "candidates": [],
    }

    def publish() -> None:
        pub = system.launcher.user.publisher(DECISION, String)
        pub.publish(String(json.dumps(chosen)))
        for i in range(14):
            pub.publish(String(json.dumps({**nothing, "stamp": 102.0 + 2 * i})))

    system.call(publish)
    wait_for(lambda: "\u00d7 14" in page.text_content("#decisions"))
    assert page.locator("#decisions .decision").count() == 2  # the 14 and the one choice
    pinned = page.text_content("#last-choice")
    assert "last choice" in pinned and "chose music_play" in pinned
    assert page.locator("#last-choice tr.chosen").count() == 1


def test_the_log_filters_by_kind_node_and_severity(live_system: Any, page: Any) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.goto(system.url)
    wait_for(lambda: active_states(page) == ["idle"])
    page.fill("#event-input", "no_such_event")  # refused by the controller: a warning
    page.click("#event-form button")
    page.click("#valid-events button[data-event=music_play]")
    wait_for(lambda: active_states(page) == ["music"])
    wait_for(lambda: "dropped" in page.text_content("#event-log"))
    log = "#event-log li"
    kinds = page.eval_on_selector_all(log, "lis => lis.map(l => l.className.split(' ')[0])")
    assert {"transition", "event", "command", "dropped"} <= set(kinds)

    page.uncheck("#log-kinds input[data-kind=transition]")
    kinds = page.eval_on_selector_all(log, "lis => lis.map(l => l.className.split(' ')[0])")
    assert "transition" not in kinds and "event" in kinds
    page.check("#log-kinds input[data-kind=transition]")

    page.select_option("#log-level", "warning")
    lines = page.eval_on_selector_all(log, "lis => lis.map(l => l.textContent)")
    assert lines and all("dropped" in line for line in lines)
    page.select_option("#log-level", "info")

    page.select_option("#log-node", "/cyborg_controller")
    kinds = page.eval_on_selector_all(log, "lis => lis.map(l => l.className.split(' ')[0])")
    assert kinds and set(kinds) <= {"transition", "dropped"}
    page.select_option("#log-node", "")
    assert page.locator(log).count() >= 4


def test_utterances_are_labelled_and_shown_once(live_system: Any, page: Any) -> None:
    system = live_system(speed=2.0, modules=NO_MOTIVATOR)
    page.goto(system.url)
    wait_for(lambda: active_states(page) == ["idle"])
    page.fill("#speech-input", "hello")
    page.click("#speech-form button")

    def rows() -> list[tuple[str, str]]:
        return page.eval_on_selector_all(
            "#utterances li",
            "lis => lis.map(l => [l.dataset.status, l.lastChild.textContent])",
        )

    wait_for(lambda: any(s == "spoken" for s, _ in rows()), timeout=20)
    said = [text for status, text in rows() if status != "heard"]
    assert len(said) == len(set(said)), said  # one line per utterance, not said and spoken
    assert ["heard", "hello"] in rows()
    labels = page.eval_on_selector_all("#utterances li .label", "ls => ls.map(l => l.textContent)")
    assert set(labels) <= {"said", "spoken", "cut off", "heard"}


def test_a_lost_connection_greys_out_the_controls(live_system: Any, page: Any) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.goto(system.url)
    wait_for(lambda: page.text_content("#status") == "live")
    assert not page.is_disabled("#stop-button")
    system.stop()  # the system and its server go away
    wait_for(lambda: page.text_content("#status") != "live")
    assert page.evaluate("document.body.classList.contains('offline')")
    for control in ("#stop-button", "#event-form button", "#speech-input", "#pad-form button"):
        assert page.is_disabled(control), control
    assert page.locator("#valid-events button:not([disabled])").count() == 0


def test_pad_plot_has_a_time_axis_and_hover_values(live_system: Any, page: Any) -> None:
    system = live_system(speed=2.0, modules=["emotion", "base"])
    page.goto(system.url)
    page.wait_for_selector("#pad-plot polyline.series", state="attached")
    page.fill("#pad-p", "0.5")
    page.click("#pad-form button")
    wait_for(lambda: page.text_content("#current-pad").startswith("(+0.50"))
    ticks = page.eval_on_selector_all("#pad-plot text.tick", "ts => ts.map(t => t.textContent)")
    assert len(ticks) == 3 and all(len(t) == 8 and t.count(":") == 2 for t in ticks)
    box = page.locator("#pad-plot").bounding_box()
    page.mouse.move(box["x"] + box["width"] - 2, box["y"] + box["height"] / 2)
    page.wait_for_selector("#pad-hover[visibility=visible]", state="attached")
    assert "P +0.50" in page.text_content("#pad-hover-text")


def test_the_map_zooms_and_its_scale_bar_follows(live_system: Any, page: Any) -> None:
    system = live_system(speed=1.0, modules=["emotion", "base"])
    page.set_viewport_size({"width": 1280, "height": 720})
    page.goto(system.url)
    page.wait_for_selector("#map g#robot[visibility=visible]", state="attached")
    page.locator("#map").scroll_into_view_if_needed()
    before = float(page.get_attribute("#scale-bar", "data-metres"))
    width = float(page.get_attribute("#map", "viewBox").split()[2])
    box = page.locator("#map").bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.wheel(0, -600)
    assert float(page.get_attribute("#map", "viewBox").split()[2]) < width / 2
    after = float(page.get_attribute("#scale-bar", "data-metres"))
    assert after < before  # a shorter bar for a closer view
    page.dblclick("#map")
    assert float(page.get_attribute("#map", "viewBox").split()[2]) == pytest.approx(width)


def node_titles(page: Any) -> list[str]:
    return page.eval_on_selector_all(
        "#graph g.node", "gs => gs.map(g => g.querySelector('title').textContent)"
    )


def test_a_compound_state_collapses_and_expands(live_system: Any, page: Any) -> None:
    system = live_system(speed=5.0, modules=NO_MOTIVATOR)
    page.set_viewport_size({"width": 1280, "height": 720})
    page.goto(system.url)
    wait_for(lambda: active_states(page) == ["idle"])
    page.fill("#speech-input", "go to the cafeteria")
    page.click("#speech-form button")
    wait_for(lambda: active_states(page) == ["navigation_moving"], timeout=20)
    page.evaluate("window.scrollTo(0, 0)")  # typing scrolled the form into view
    label = page.locator(
        "#graph g.cluster", has=page.locator("title:text-is('cluster_navigation')")
    ).locator("text")
    box = label.first.bounding_box()
    page.mouse.dblclick(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    wait_for(lambda: page.get_attribute("#graph", "data-collapsed") == "navigation")
    titles = node_titles(page)
    assert "navigation" in titles and "navigation_moving" not in titles
    assert active_states(page) == ["navigation"]  # the active leaf is inside it
    assert page.evaluate(STATES_IN_VIEW) and page.evaluate(OVERFLOWS) == []
    shot(page, "collapsed")
    _click_state(page, "navigation")
    page.wait_for_selector("#details-toggle:not([hidden])")
    assert page.text_content("#details-toggle") == "expand"
    page.click("#details-toggle")
    wait_for(lambda: page.get_attribute("#graph", "data-collapsed") == "")
    assert "navigation_moving" in node_titles(page)
    # the server checks the names
    status = page.evaluate(
        "fetch('graph/view.svg?collapse=idle').then(r => r.text().then(t => [r.status, t]))"
    )
    assert status == [400, "not a compound or parallel state: idle"]
