"""The cockpit that fits one screen, in a real headless Chromium: parallel transitions drawn
as one edge that still highlights, the first screen at 1400x900 holding the controls, the
map and the log, and the map as a control (a click sends the robot there)."""

from __future__ import annotations

from typing import Any

from cyborg.controller.behaviour.loader import default_behaviour_path, load_behaviour
from tests.tools.conftest import wait_for
from tests.tools.test_dashboard_browser import NO_MOTIVATOR, active_states, browser, page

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
