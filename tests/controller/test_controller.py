"""The controller's rules (digest section 4), driven with scripted modules."""

from __future__ import annotations

import asyncio
from typing import Any

import pytest

from cyborg.controller.node import SPIN_LIMIT, ControllerNode
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.cyborg_controller import SystemState, Transition
from cyborg.msgs.std_msgs import String
from tests.controller.scripted import Script, ScriptedModule, build

FLAT = {
    "idle": {
        "action": "cyborg_idle/idle",
        "transitions": {"music_play": "music", "talk": "conversation", "aborted": "idle"},
    },
    "music": {
        "action": "cyborg_music/music",
        "transitions": {"succeeded": "idle", "aborted": "idle", "talk": "conversation"},
        "resources": {"speaker": "cyborg_music"},
        "limits": {"preempt_timeout": 1.0, "server_timeout": 2.0},
    },
    "conversation": {
        "action": "cyborg_conversation/conversation",
        "transitions": {"aborted": "idle", "bye": "idle", "joke": "music"},
        "resources": {"speaker": ["cyborg_conversation", "cyborg_navigation"]},
    },
}


class Rig:
    """A controller, three modules and a user node publishing events."""

    def __init__(self, system: EmbeddedSystem, spec: dict[str, Any] = FLAT, **scripts: Script):
        self.system = system
        self.behaviour = build(spec, "idle")
        self.modules: dict[str, ScriptedModule] = {}
        for name, state in self.behaviour.states.items():
            if (state.action and name in scripts) or (state.action and not scripts.get("_only")):
                module_name = state.action.split("/")[0]
                node = system.nodes.get("/" + module_name) or system.node(module_name)
                self.modules[name] = ScriptedModule(
                    node, "/" + state.action, scripts.get(name, Script("run"))
                )
        self.controller = ControllerNode(system.node("cyborg_controller"), self.behaviour)
        self.user = system.node("user")
        self.events = self.user.publisher("/cyborg_controller/register_event", String)
        self.state_changes: list[SystemState] = []
        self.transitions: list[Transition] = []
        self.user.subscribe(
            "/cyborg_controller/state_change",
            SystemState,
            lambda m, i: self.state_changes.append(m),
        )
        self.user.subscribe(
            "/cyborg_controller/transition", Transition, lambda m, i: self.transitions.append(m)
        )
        self.controller.start()

    def send(self, *events: str) -> None:
        for event in events:
            self.events.publish(String(event))

    def run(self, seconds: float) -> None:
        self.system.run_for(seconds)

    @property
    def state(self) -> tuple[str, ...]:
        return self.controller.active_leaves()

    def path(self) -> list[tuple[str, str]]:
        return [(t.event, "+".join(t.to_states)) for t in self.transitions]


def test_starts_in_initial_state_and_sends_its_goal(system: EmbeddedSystem) -> None:
    rig = Rig(system)
    rig.run(0.5)
    assert rig.state == ("idle",)
    assert rig.state_changes[-1] == SystemState("", "", "idle")
    goal = rig.modules["idle"].goals[0]
    assert (goal.previous_state, goal.event, goal.current_state, goal.order) == (
        "",
        "",
        "idle",
        "EXECUTE",
    )


def test_transition_preempts_the_running_module_and_starts_the_next(
    system: EmbeddedSystem,
) -> None:
    rig = Rig(system)
    rig.run(0.5)
    rig.send("music_play")
    rig.run(0.5)
    assert rig.state == ("music",)
    assert rig.modules["idle"].cancelled == 1
    assert rig.modules["idle"].running == 0
    assert rig.state_changes[-1] == SystemState("music_play", "idle", "music")
    goal = rig.modules["music"].goals[0]
    assert (goal.previous_state, goal.event, goal.current_state) == ("idle", "music_play", "music")
    assert system.params["/state_resources"] == {"speaker": "cyborg_music"}
    assert rig.transitions[-1].sender == "/user"


def test_succeeded_and_aborted_outcomes_are_transitions(system: EmbeddedSystem) -> None:
    rig = Rig(system, music=Script("succeed", after=3.0), conversation=Script("abort", after=1.0))
    rig.run(0.1)
    rig.send("music_play")
    rig.run(1.0)
    assert rig.state == ("music",)
    rig.run(3.0)
    assert rig.state == ("idle",)
    assert rig.path()[-1] == ("succeeded", "idle")
    rig.send("talk")
    rig.run(2.0)
    assert rig.path()[-2:] == [("talk", "conversation"), ("aborted", "idle")]
    assert "scripted abort" in rig.transitions[-1].note
    assert rig.transitions[-1].sender == "/cyborg_controller"


def test_unreachable_server_gives_aborted_after_the_bounded_wait(system: EmbeddedSystem) -> None:
    rig = Rig(system)
    rig.modules["music"].server.close()  # nobody serves cyborg_music/music
    rig.run(0.1)
    rig.send("music_play")
    rig.run(1.9)
    assert rig.state == ("music",)
    rig.run(0.2)  # server_timeout of music is 2 s
    assert rig.state == ("idle",)
    assert rig.path()[-1] == ("aborted", "idle")
    assert "not reachable" in rig.transitions[-1].note


def test_server_dying_mid_goal_gives_aborted(system: EmbeddedSystem) -> None:
    rig = Rig(system)
    rig.run(0.1)
    rig.send("music_play")
    rig.run(1.0)
    system.nodes["/cyborg_music"].kill()
    rig.run(0.01)
    assert rig.state == ("idle",)
    assert rig.path()[-1] == ("aborted", "idle")
    assert "went away" in rig.transitions[-1].note


def test_module_that_ignores_cancel_is_abandoned_within_its_limit(system: EmbeddedSystem) -> None:
    rig = Rig(system, music=Script("ignore_cancel", after=0.0))
    rig.run(0.1)
    rig.send("music_play")
    rig.run(1.0)
    rig.send("talk")
    rig.run(0.9)
    assert rig.state == ("music",)  # still waiting for the cancel to be confirmed
    rig.run(0.2)  # preempt_timeout of music is 1 s
    assert rig.state == ("conversation",)
    assert rig.controller.stats.abandoned_modules == 1
    assert rig.transitions[-1].preempt_duration >= 1.0
    # its resource is revoked: the speaker now belongs to the conversation only
    assert system.params["/state_resources"]["speaker"] == [
        "cyborg_conversation",
        "cyborg_navigation",
    ]


def test_events_during_a_transition_keep_their_order(system: EmbeddedSystem) -> None:
    rig = Rig(system, idle=Script("run", cancel_delay=0.5))
    rig.run(0.1)
    # idle takes 0.5 s to confirm its cancel: the next events arrive meanwhile
    rig.send("music_play", "talk", "bye", "music_play")
    rig.run(5.0)
    assert rig.path()[1:] == [
        ("music_play", "music"),
        ("talk", "conversation"),
        ("bye", "idle"),
        ("music_play", "music"),
    ]
    assert rig.transitions[2].queued_for >= 0.5


def test_invalid_events_are_dropped_and_counted(system: EmbeddedSystem) -> None:
    rig = Rig(system)
    rig.run(0.1)
    rig.send("bye", "joke", "no_such_event", "Bad Name!", "", "x" * 1_000_000, "succeeded")
    rig.run(0.5)
    assert rig.state == ("idle",)
    assert rig.path() == [("", "idle")]
    assert rig.controller.stats.dropped_invalid == 3
    assert rig.controller.stats.dropped_malformed == 4
    assert rig.modules["idle"].cancelled == 0


def test_module_crash_in_execute_is_an_abort(system: EmbeddedSystem) -> None:
    rig = Rig(system, music=Script("raise", after=0.5))
    rig.run(0.1)
    rig.send("music_play")
    rig.run(1.0)
    assert rig.path()[-1] == ("aborted", "idle")
    assert "scripted crash" in rig.transitions[-1].note


def test_max_duration_ends_the_state_with_aborted(system: EmbeddedSystem) -> None:
    spec = {**FLAT, "music": {**FLAT["music"], "limits": {"max_duration": 10.0}}}
    rig = Rig(system, spec)
    rig.run(0.1)
    rig.send("music_play")
    rig.run(9.0)
    assert rig.state == ("music",)
    rig.run(1.5)
    assert rig.state == ("idle",)
    assert "max_duration" in rig.transitions[-1].note
    assert rig.modules["music"].cancelled == 1


HIERARCHY = {
    "idle": {"action": "m/idle", "transitions": {"go": "nav", "both": "dual", "aborted": "idle"}},
    "nav": {
        "initial": "planning",
        "transitions": {"aborted": "idle", "stop": "idle"},
        "resources": {"base": "cyborg_navigation"},
        "states": {
            "planning": {
                "action": "cyborg_navigation/planning",
                "transitions": {"start": "moving"},
            },
            "moving": {
                "action": "cyborg_navigation/moving",
                "transitions": {"succeeded": "talking"},
            },
            "talking": {
                "action": "cyborg_navigation/talking",
                "transitions": {"succeeded": "idle"},
            },
        },
    },
    "dual": {
        "parallel": True,
        "transitions": {"aborted": "idle", "stop": "idle"},
        "states": {
            "face": {
                "initial": "smile",
                "states": {
                    "smile": {
                        "action": "f/smile",
                        "transitions": {"frown": "sad"},
                        "resources": {"face": "f"},
                    },
                    "sad": {
                        "action": "f/sad",
                        "transitions": {"succeeded": "smile"},
                        "resources": {"face": "f"},
                    },
                },
            },
            "voice": {
                "initial": "hum",
                "states": {
                    "hum": {
                        "action": "v/hum",
                        "transitions": {"sing": "song"},
                        "resources": {"speaker": "v"},
                    },
                    "song": {
                        "action": "v/song",
                        "transitions": {"succeeded": "hum"},
                        "resources": {"speaker": "v"},
                    },
                },
            },
        },
    },
}


def test_compound_state_enters_its_initial_child_and_inherits_transitions(
    system: EmbeddedSystem,
) -> None:
    rig = Rig(system, HIERARCHY, moving=Script("succeed", after=2.0))
    rig.run(0.1)
    rig.send("go")
    rig.run(0.1)
    assert rig.state == ("planning",)
    assert system.params["/state_resources"] == {"base": "cyborg_navigation"}
    rig.send("start")
    rig.run(2.5)
    assert rig.state == ("talking",)
    rig.send("stop")  # the parent's transition applies to every child
    rig.run(0.1)
    assert rig.state == ("idle",)
    assert rig.modules["talking"].cancelled == 1


def test_parallel_regions_run_side_by_side_and_outcomes_stay_in_their_region(
    system: EmbeddedSystem,
) -> None:
    rig = Rig(system, HIERARCHY, sad=Script("succeed", after=1.0), song=Script("run"))
    rig.run(0.1)
    rig.send("both")
    rig.run(0.1)
    assert rig.state == ("smile", "hum")
    assert rig.modules["smile"].running == 1 and rig.modules["hum"].running == 1
    assert system.params["/state_resources"] == {"face": "f", "speaker": "v"}
    rig.send("sing", "frown")
    rig.run(0.5)
    assert rig.state == ("sad", "song")
    rig.run(1.0)  # sad succeeds: only the face region moves
    assert rig.state == ("smile", "song")
    assert rig.modules["song"].running == 1
    rig.send("stop")
    rig.run(0.1)
    assert rig.state == ("idle",)
    assert rig.modules["smile"].running == 0 and rig.modules["song"].running == 0


def test_same_inputs_give_the_same_trace() -> None:
    def trace() -> list[tuple[str, str, float]]:
        with EmbeddedSystem(seed=7) as sim:
            rig = Rig(sim, music=Script("succeed", after=2.5), idle=Script("run", cancel_delay=0.3))
            for _ in range(5):
                rig.send("music_play", "talk", "joke")
                rig.run(4.0)
            return [(t.event, "+".join(t.to_states), t.stamp) for t in rig.transitions]

    first = trace()
    assert len(first) > 10
    assert trace() == first


def test_wall_clock_mode_runs_the_same_rules() -> None:
    with EmbeddedSystem(simulated=False) as sim:
        rig = Rig(sim, music=Script("succeed", after=0.05))
        rig.run(0.02)
        rig.send("music_play")
        assert sim.run_until(lambda: len(rig.transitions) >= 3, timeout=2.0)
        assert rig.path() == [("", "idle"), ("music_play", "music"), ("succeeded", "idle")]


async def _noop() -> None:
    await asyncio.sleep(0)


def test_restarted_controller_stops_what_its_predecessor_left_running(
    system: EmbeddedSystem,
) -> None:
    rig = Rig(system)
    rig.run(0.1)
    rig.send("music_play")
    rig.run(1.0)
    assert rig.modules["music"].running == 1
    system.nodes["/cyborg_controller"].kill()  # the controller process dies
    rig.run(1.0)
    assert rig.modules["music"].running == 1  # modules do not notice a dead client
    fresh = ControllerNode(system.node("cyborg_controller"), rig.behaviour)
    fresh.start()
    rig.run(0.5)
    assert fresh.active_leaves() == ("idle",)
    assert rig.modules["music"].running == 0
    assert rig.modules["idle"].running == 1
    assert system.params["/state_resources"] == {}
    rig.send("music_play")
    rig.run(0.5)
    assert fresh.active_leaves() == ("music",)


def test_flood_of_events_keeps_order_and_invariants(system: EmbeddedSystem) -> None:
    rig = Rig(system)
    rig.run(0.1)
    for _ in range(2000):
        rig.send("music_play", "talk", "bye", "nonsense")
    rig.run(2.0)
    events = [event for event, _ in rig.path()[1:]]
    assert events == ["music_play", "talk", "bye"] * 2000
    assert rig.controller.stats.dropped_invalid == 2000
    assert sum(m.running for m in rig.modules.values()) == 1


@pytest.mark.timeout(30)
def test_a_cycle_of_instant_modules_does_not_stop_the_clock(
    system: EmbeddedSystem, caplog: pytest.LogCaptureFixture
) -> None:
    """Two modules that succeed at once, each into the other: without a guard no
    simulated time would ever pass and `run_for` would never return."""
    cycle = {
        "ping": {"action": "ping/ping", "transitions": {"succeeded": "pong", "aborted": "ping"}},
        "pong": {"action": "pong/pong", "transitions": {"succeeded": "ping", "aborted": "ping"}},
    }
    instant = Script("succeed", after=0.0)
    rig = Rig(system, cycle, ping=instant, pong=instant)
    start = system.loop.time()
    with caplog.at_level("WARNING"):
        rig.run(0.003)
    assert system.loop.time() - start == pytest.approx(0.003)
    assert rig.controller.stats.transitions > 2 * SPIN_LIMIT
    assert any("without time passing" in r.getMessage() for r in caplog.records)
    assert rig.state in {("ping",), ("pong",)}
