"""The cockpit that fits one screen, in a real headless Chromium: parallel transitions drawn
as one edge that still highlights, the first screen at 1400x900 holding the controls, the
map and the log, and the map as a control (a click sends the robot there)."""

from __future__ import annotations

from typing import Any

from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.names import GO_TO
from tests.tools.conftest import ARTIFACTS, wait_for
from tests.tools.test_dashboard_browser import NO_MOTIVATOR, active_states, browser, page
from tests.tools.test_dashboard_cockpit import OVERFLOWS, STATES_IN_VIEW, _click_state, details

__all__ = ["browser", "page"]  # the fixtures, shared with the other browser tests

BEHAVIOUR = load_behaviour(default_behaviour_path())

EDGE_TEXTS = """(title) => Array.from(document.querySelectorAll('#graph g.edge'))
  .filter(g => g.querySelector(':scope > title').textContent === title)
  .map(g => ({
    texts: Array.from(g.querySelectorAll('text')).map(t => t.textContent),
    last: g.classList.contains('last'),
    fired: Array.from(g.querySelectorAll('text.fired')).map(t => t.textContent),
  }))"""


def test_parallel_transitions_are_one_edge_that_shows_every_label_and_the_one_fired(
    live_system: Any, page: Any
) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.goto(system.url)
    page.wait_for_selector("#graph svg g.node")
    wait_for(lambda: active_states(page) == ["idle"])
    talk = [
        e for e, t in BEHAVIOUR.states["conversation"].transitions.items()
        if t == "navigation_talking"
    ]  # fmt: skip
    (edge,) = page.evaluate(EDGE_TEXTS, "conversation->navigation_talking")
    assert edge["texts"] == talk and len(talk) >= 3
    into = [e for e, t in BEHAVIOUR.transitions_of("idle").items() if t == "conversation"]
    (edge,) = page.evaluate(EDGE_TEXTS, "idle->conversation")
    assert sorted(edge["texts"]) == sorted(into) and len(into) >= 2
    assert not edge["last"]

    # a line other than the first: the edge is found by any of its events, not its first
    fired = next(e for e in edge["texts"][1:] if e != "stop")
    page.click(f"#valid-events button[data-event={fired}]")
    wait_for(lambda: active_states(page) == ["conversation"])
    wait_for(lambda: page.evaluate(EDGE_TEXTS, "idle->conversation")[0]["last"])
    (edge,) = page.evaluate(EDGE_TEXTS, "idle->conversation")
    assert edge["fired"] == [fired]
    assert page.locator("#graph g.edge.last").count() == 1


def test_the_clock_is_labelled_wall_clock_off_simulated_time(live_system: Any, page: Any) -> None:
    """On ROS without /clock (here: the embedded system on the wall clock, the same
    `ClockControl` case) the header said "SIM CLOCK" over wall time."""
    wall = live_system(speed=None, simulated=False, modules=["emotion", "base"])
    page.goto(wall.url)
    wait_for(lambda: page.text_content("#status") == "live")
    wait_for(lambda: page.text_content("#clock-label") == "wall clock")
    assert page.is_hidden("#clock-controls")
    sim = live_system(speed=1.0, modules=["emotion", "base"])
    page.goto(sim.url)
    wait_for(lambda: page.text_content("#clock-label") == "sim clock")


BOXES = """(ids) => ids.map(id => {
  const r = document.getElementById(id).getBoundingClientRect();
  return {id, top: r.top, bottom: r.bottom, height: r.height};
})"""
FIRST_SCREEN = ["controls-panel", "map", "map-panel", "event-log", "log-panel"]


def test_at_1400x900_the_controls_the_map_and_the_log_are_on_the_first_screen(
    live_system: Any, page: Any
) -> None:
    system = live_system(speed=1.0, modules=NO_MOTIVATOR)
    page.set_viewport_size({"width": 1400, "height": 900})
    page.goto(system.url)
    page.wait_for_selector("#graph svg g.node")
    wait_for(lambda: page.text_content("#status") == "live")
    page.fill("#speech-input", "hello")  # some log lines, as in use
    page.click("#speech-form button")
    wait_for(lambda: page.locator("#event-log li").count() >= 3)
    boxes = page.evaluate(BOXES, FIRST_SCREEN)
    off = [b for b in boxes if not (b["height"] > 50 and b["top"] >= 0 and b["bottom"] <= 900)]
    assert not off, off
    assert page.evaluate("scrollY") == 0
    # and the graph still reads: every state inside its box, its name at least 10 px
    leaves = {s.name for s in BEHAVIOUR.leaves()}
    seen = {s["name"]: s for s in page.evaluate(STATES_IN_VIEW) if s["name"] in leaves}
    assert set(seen) == leaves and all(s["inside"] for s in seen.values())
    assert min(s["px"] for s in seen.values()) >= 10.0
    assert page.evaluate(OVERFLOWS) == []
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "cockpit-1400x900.png"))


def test_the_graph_folds_away_and_its_height_is_kept(live_system: Any, page: Any) -> None:
    system = live_system(speed=1.0, modules=["emotion", "base"])
    page.set_viewport_size({"width": 1400, "height": 900})
    page.goto(system.url)
    page.wait_for_selector("#graph svg g.node")
    map_top = page.evaluate(BOXES, ["map-panel"])[0]["top"]
    page.click("#graph-hide")
    assert page.is_hidden("#graph")
    assert page.evaluate(BOXES, ["map-panel"])[0]["top"] < map_top - 200
    page.reload()  # the fold is kept in this browser
    page.wait_for_selector("#graph svg g.node", state="attached")
    assert page.is_hidden("#graph") and page.text_content("#graph-hide") == "show"
    page.click("#graph-hide")
    page.wait_for_selector("#graph svg g.node")
    # a height set by dragging the corner is kept too
    page.evaluate("document.querySelector('.graph-body').style.height = '250px'")
    wait_for(lambda: "250" in page.evaluate("localStorage.getItem('cyborg.graph')"))
    page.reload()
    page.wait_for_selector("#graph svg g.node")
    assert page.evaluate(BOXES, ["graph"])[0]["height"] == 250
    page.evaluate("localStorage.removeItem('cyborg.graph')")  # the next test's page: default


TO_SCREEN = """([x, y]) => {
  const m = document.getElementById('map').getScreenCTM();
  const p = new DOMPoint(x, -y).matrixTransform(m);
  return [p.x, p.y];
}"""


def robot_at(page: Any) -> tuple[float, float]:
    return float(page.get_attribute("#map", "data-x")), float(page.get_attribute("#map", "data-y"))


def click_map(page: Any, x: float, y: float) -> None:
    sx, sy = page.evaluate(TO_SCREEN, [x, y])
    page.mouse.click(sx, sy)


def test_a_click_on_the_map_confirmed_drives_the_base_there_and_stop_base_stops_it(
    live_system: Any, page: Any
) -> None:
    # the base alone: nothing else steers it
    system = live_system(speed=10.0, modules=["emotion", "base"])
    page.set_viewport_size({"width": 1400, "height": 900})
    page.goto(system.url)
    page.wait_for_selector("#map g#robot[visibility=visible]")
    wait_for(lambda: page.text_content("#status") == "live")
    start = robot_at(page)
    target = (start[0] + 6.0, start[1])  # along the hall, free floor
    page.select_option("#map-mode", "base")
    click_map(page, *target)
    page.wait_for_selector("#map-confirm:not([hidden])")
    assert "bypasses the controller" in page.text_content("#map-confirm-text")
    assert page.get_attribute("#pending-marker", "visibility") == "visible"
    base = system.launcher.modules["base"]
    assert system.call(lambda: base.mode) == "idle"  # nothing sent before the confirm
    page.click("#map-go")
    wait_for(lambda: page.text_content("#reply").startswith("sent the base to"))

    def gap() -> float:
        x, y = robot_at(page)
        return ((x - target[0]) ** 2 + (y - target[1]) ** 2) ** 0.5

    first = gap()
    wait_for(lambda: gap() < first - 2.0, timeout=20)  # closer over simulated time
    assert page.is_visible("#base-feedback")
    assert "left" in page.text_content("#base-feedback")
    assert page.evaluate(OVERFLOWS) == []  # the map's own controls and overlays fit too
    page.click("#base-stop")
    wait_for(lambda: system.call(lambda: base.mode == "idle" and base.v == 0.0), timeout=20)
    wait_for(lambda: "preempted" in page.text_content("#base-feedback")
             or "aborted" in page.text_content("#base-feedback"))  # fmt: skip
    ARTIFACTS.mkdir(exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "cockpit-map-goal.png"))


def test_a_click_on_a_place_sends_the_robot_there_through_the_controller(
    live_system: Any, page: Any
) -> None:
    system = live_system(speed=5.0, modules=NO_MOTIVATOR)
    page.set_viewport_size({"width": 1400, "height": 900})
    page.goto(system.url)
    wait_for(lambda: active_states(page) == ["idle"])
    cafeteria = page.evaluate("S.map.goals.find(g => g.name === 'cafeteria')")
    assert page.input_value("#map-mode") == "place"  # the default: through the controller
    click_map(page, cafeteria["x"] + 0.3, cafeteria["y"] - 0.2)  # near its dot is enough
    page.wait_for_selector("#map-confirm:not([hidden])")
    assert "cafeteria" in page.text_content("#map-confirm-text")
    page.click("#map-go")
    wait_for(lambda: active_states(page) == ["navigation_moving"], timeout=20)
    assert [m.data for m in system.published(GO_TO)] == ["cafeteria"]
    sent = [(m.data, s) for t, m, s in system.received if t.endswith("register_event")]
    assert ("navigation_command", "/cyborg_navigation") in sent  # the controller's event
    _click_state(page, "navigation_moving")
    page.wait_for_selector("#state-details:not([hidden])")

    def left() -> float:
        text = details(page).get("distance left", "")
        return float(text.split()[0]) if text.endswith(" m") else -1.0

    wait_for(lambda: left() > 0)
    first = left()
    wait_for(lambda: 0 < left() < first - 1.0, timeout=20)
    assert details(page)["base state"] == "MOVING_TO_GOAL"
    # on the way, another place is a change of destination (as "no, take me to el5")
    el5 = page.evaluate("S.map.goals.find(g => g.name === 'el5')")
    click_map(page, el5["x"], el5["y"])
    page.wait_for_selector("#map-confirm:not([hidden])")
    page.click("#map-go")
    wait_for(lambda: page.evaluate("S.goal && [S.goal.x, S.goal.y]") == [el5["x"], el5["y"]])
    # a click on empty floor in this mode names no place: nothing is proposed
    page.click("#details-close")
    click_map(page, cafeteria["x"] + 5.0, cafeteria["y"] + 3.0)
    wait_for(lambda: page.text_content("#reply").startswith("no place there"))
    assert page.is_hidden("#map-confirm")
