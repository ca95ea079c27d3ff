"""The bridge node on the embedded middleware: what it follows, what it refuses, what it sends."""

from __future__ import annotations

import json
import math
import re
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cyborg import names
from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.cyborg_controller import EmotionalState, SystemState, Transition
from cyborg.msgs.geometry_msgs import (
    Point,
    Pose,
    PoseWithCovariance,
    PoseWithCovarianceStamped,
    Quaternion,
)
from cyborg.msgs.std_msgs import Header, String
from cyborg.tools import graph_view
from cyborg.tools.attach import emotion_table
from cyborg.tools.bridge import Bridge
from cyborg.tools.commands import CommandError, SetPad, parse_command
from cyborg.tools.dashboard.hub import ClientSession, Hub, to_json

BEHAVIOUR = load_behaviour(default_behaviour_path())


@pytest.fixture
def system() -> Any:
    with EmbeddedSystem(seed=1) as system:
        yield system


def make_bridge(system: EmbeddedSystem, **kwargs: Any) -> Bridge:
    return Bridge(
        system.node("cyborg_dashboard"), behaviour=BEHAVIOUR, emotions=emotion_table(), **kwargs
    )


def pose_msg(x: float, y: float, yaw: float = 0.0) -> PoseWithCovarianceStamped:
    pose = Pose(Point(x, y, 0.0), Quaternion.from_yaw(yaw))
    return PoseWithCovarianceStamped(Header(0, 0.0, "map"), PoseWithCovariance(pose))


def test_follows_the_controller_and_marks_the_last_transition(system: EmbeddedSystem) -> None:
    bridge = make_bridge(system)
    seen: list[list[Any]] = []
    bridge.add_listener(seen.append)
    ctl = system.node("cyborg_controller")
    state_pub = ctl.publisher(names.STATE_CHANGE, SystemState, latch=True)
    trans_pub = ctl.publisher(names.TRANSITION, Transition, latch=True)
    state_pub.publish(SystemState("navigation_emotional", "idle", "navigation_planning"))
    trans_pub.publish(
        Transition("navigation_emotional", "/cyborg_motivator", ("idle",), ("navigation_planning",))
    )
    system.run_for(0.1)
    assert bridge.state["previous"] == "idle" and bridge.state["current"] == "navigation_planning"
    assert bridge.state["active"] == ["navigation_planning"]
    assert "navigation_start_wandering" in bridge.state["valid"]
    assert "succeeded" not in bridge.state["valid"]
    hl = bridge.snapshot()["highlight"]
    assert hl["nodes"] == ["navigation_planning"] and hl["clusters"] == ["cluster_navigation"]
    assert hl["edge"] == {"title": "idle->navigation_planning", "label": "navigation_emotional"}
    kinds = [kind for batch in seen for kind, _ in batch]
    assert {"state", "highlight", "transition", "log"} <= set(kinds)
    assert "#ffd54f" in bridge.download_svg()


def test_every_transition_of_the_default_behaviour_maps_to_one_drawn_edge() -> None:
    svg = graph_view.render_svg(graph_view.behaviour_to_dot(BEHAVIOUR))
    edges = set()
    for block in re.findall(r'<g id="edge\d+" class="edge">(.*?)</g>', svg, re.S):
        title = re.search(r"<title>(.*?)</title>", block).group(1)  # type: ignore[union-attr]
        title = title.replace("&#45;", "-").replace("&gt;", ">")
        for label in re.findall(r"<text[^>]*>(.*?)</text>", block):
            edges.add((title, label))
    for leaf in BEHAVIOUR.leaves():
        for event in BEHAVIOUR.transitions_of(leaf.name):
            last = graph_view.last_transition(BEHAVIOUR, [leaf.name], event)
            hl = graph_view.highlight(BEHAVIOUR, [leaf.name], last)
            assert hl["edge"] is not None
            assert (hl["edge"]["title"], hl["edge"]["label"]) in edges, (leaf.name, event)


def test_keeps_a_pad_history_and_refuses_nan(system: EmbeddedSystem) -> None:
    bridge = make_bridge(system, history=5)
    pub = system.node("cyborg_emotion").publisher(names.EMOTIONAL_STATE, EmotionalState)
    for i in range(7):
        pub.publish(EmotionalState("neutral", "elated", 0.1 * i, 0.0, 0.0))
    pub.publish(EmotionalState("elated", "angry", math.nan, 0.0, 0.0))
    system.run_for(0.1)
    assert len(bridge.pad_history) == 5
    assert bridge.pad_history[-1][1] == pytest.approx(0.6)
    assert bridge.emotion["current"] == "elated"


def test_decisions_utterances_and_bad_json(system: EmbeddedSystem) -> None:
    bridge = make_bridge(system)
    node = system.node("cyborg_motivator")
    decisions = node.publisher("/cyborg_motivator/decision", String)
    decisions.publish(String(json.dumps({"chosen": "music_play", "reason": "why"})))
    decisions.publish(String("not json {"))
    decisions.publish(String("[1, 2]"))
    node.publisher(names.TEXT_TO_SPEECH, String).publish(String("Hello!"))
    system.run_for(0.1)
    assert [d["chosen"] for d in bridge.decisions] == ["music_play"]
    assert [(u["kind"], u["text"]) for u in bridge.utterances] == [("say", "Hello!")]


def test_pose_trail_and_route(system: EmbeddedSystem) -> None:
    route = [(1.0, 1.0), (5.0, 1.0)]
    bridge = make_bridge(system, route_provider=lambda: route)
    pub = system.node("rosarnl_node").publisher(
        "/rosarnl_node/amcl_pose", PoseWithCovarianceStamped
    )
    for i in range(10):
        pub.publish(pose_msg(0.05 * i, 0.0))
    pub.publish(pose_msg(math.inf, 0.0))
    system.run_for(0.1)
    assert bridge.pose is not None and bridge.pose["x"] == pytest.approx(0.45)
    # a point per 0.15 m moved
    assert [p[0] for p in bridge.trail] == pytest.approx([0.0, 0.15, 0.3, 0.45])
    assert bridge.route == [[1.0, 1.0], [5.0, 1.0]]


def test_commands_publish_on_the_right_topics(system: EmbeddedSystem) -> None:
    bridge = make_bridge(system)
    probe = system.node("probe")
    got: list[tuple[str, Any]] = []
    for topic, kind in (
        (names.REGISTER_EVENT, String),
        (names.TEXT_FROM_SPEECH, String),
        (names.SET_EMOTIONAL_STATE, String),
        (names.EMOTIONAL_CONTROLLER, String),
    ):
        probe.subscribe(topic, kind, lambda m, i, t=topic: got.append((t, m.data)))
    bridge.command({"cmd": "event", "name": "music_play"})
    bridge.command({"cmd": "speech", "text": "  hi  "})
    bridge.command({"cmd": "emotion", "name": "ELATED"})
    bridge.command({"cmd": "emotions", "on": False})
    with pytest.raises(CommandError, match="unknown emotion"):
        bridge.command({"cmd": "emotion", "name": "furious"})
    system.run_for(0.1)
    assert got == [
        (names.REGISTER_EVENT, "music_play"),
        (names.TEXT_FROM_SPEECH, "hi"),
        (names.SET_EMOTIONAL_STATE, "elated"),
        (names.EMOTIONAL_CONTROLLER, "off"),
    ]


@settings(max_examples=60, deadline=None)
@given(st.floats(allow_nan=True, allow_infinity=True))
def test_pad_values_outside_the_cube_are_refused(value: float) -> None:
    data = {"cmd": "pad", "pleasure": value, "arousal": 0.0, "dominance": 0.0}
    if math.isfinite(value) and -1.0 <= value <= 1.0:
        assert parse_command(data) == SetPad(value, 0.0, 0.0)
    else:
        with pytest.raises(CommandError, match=r"\[-1, 1\]"):
            parse_command(data)


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ("event", "JSON object"),
        ({"cmd": "dance"}, "unknown command"),
        ({"cmd": "event", "name": "Bad Name"}, "not an event name"),
        ({"cmd": "event", "name": "succeeded"}, "outcome"),
        ({"cmd": "speech", "text": "   "}, "non-empty"),
        ({"cmd": "speech", "text": "x" * 1001}, "limited"),
        ({"cmd": "emotions", "on": "yes"}, "true or false"),
        ({"cmd": "pad", "pleasure": True, "arousal": 0, "dominance": 0}, "number"),
    ],
)
def test_bad_commands_get_a_clear_error(data: Any, message: str) -> None:
    with pytest.raises(CommandError, match=message):
        parse_command(data)


def test_a_slow_client_gets_only_the_newest_pose(system: EmbeddedSystem) -> None:
    bridge = make_bridge(system)
    hub = Hub(bridge)
    sent: list[str] = []

    async def send(text: str) -> None:
        sent.append(text)

    session: ClientSession = hub.open(send)
    session._resync = False
    session.push([("pose", {"x": 1}), ("log", {"text": "a"}), ("pose", {"x": 2}), ("log", {})])
    task = system.loop.create_task(session.run())
    system.run_for(0.01)
    task.cancel()
    message = json.loads(sent[0])
    assert message["items"] == [["pose", {"x": 2}], ["log", {"text": "a"}], ["log", {}]]
    assert to_json({"v": math.nan}) == '{"v":null}'


def test_go_to_a_place_is_refused_where_the_behaviour_takes_no_navigation_command(
    system: EmbeddedSystem,
) -> None:
    """The map's "go there" is the controller's navigation_command: in a state that does not
    take it (telling a joke) the operator is told so at once, and nothing is sent."""
    from cyborg.names import GO_TO

    bridge = make_bridge(system, geometry={"goals": [{"name": "cafeteria"}], "bounds": None})
    sent: list[str] = []
    system.node("probe").subscribe(GO_TO, String, lambda m, _i: sent.append(m.data))
    ctl = system.node("cyborg_controller")
    state_pub = ctl.publisher(names.STATE_CHANGE, SystemState, latch=True)
    state_pub.publish(SystemState("joke_tell", "idle", "joke"))
    system.run_for(0.1)
    with pytest.raises(CommandError, match="navigation_command is not taken in joke"):
        bridge.command({"cmd": "go", "place": "cafeteria"})
    with pytest.raises(CommandError, match="no place 'moon' on the map; known: cafeteria"):
        bridge.command({"cmd": "go", "place": "moon"})
    state_pub.publish(SystemState("succeeded", "joke", "idle"))
    system.run_for(0.1)
    assert bridge.command({"cmd": "go", "place": "cafeteria"}).startswith("asked navigation")
    system.run_for(0.1)
    assert sent == ["cafeteria"]
