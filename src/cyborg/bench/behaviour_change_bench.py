"""A live behaviour change: how long the controller takes, and how long events wait for it.

The controller runs the default behaviour in the embedded system, its module states
answered by servers that run until preempted; a user flips it between `idle` and
`conversation` with events all the while. Each change is the default behaviour plus the
waver's fragment, then undo, alternating: validate the text, build the statechart, swap,
publish. `behaviour.apply_ms` is the wall time from the request to its answer;
`behaviour.apply_longest_event_gap_ms` the longest wait between two handled events in
the runs with changes, beside the same in a run without (`..._without_changes`).
"""

from __future__ import annotations

import asyncio
import itertools
import statistics
import tempfile
import time
import uuid
from pathlib import Path
from typing import Any

from cyborg.behaviour.change_request import APPLY, UNDO, ChangeRequest
from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
from cyborg.bench.registry import Figure, benchmark
from cyborg.controller.node import ControllerNode
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.cyborg_controller import StateMachineAction
from cyborg.msgs.std_msgs import String
from cyborg.names import REGISTER_EVENT
from cyborg.node.actions import ServerGoal

FRAGMENT = """version: 1
extend:
  free_to_talk:
    transitions: {waver_wave: waving}
states:
  waving:
    action: cyborg_waver/wave
    resources: {speaker: cyborg_waver}
    transitions: {stop: conversation, succeeded: conversation, aborted: idle}
"""
"""A module's fragment, as examples/node_api_module/waver.yaml (a wheel has no examples)."""
FLIP = {"idle": "conversation_detected", "conversation": "stop"}


async def _until_preempted(goal: ServerGoal[Any, Any, Any]) -> None:
    await asyncio.Event().wait()


def _fragment_text() -> str:
    """The default behaviour with the fragment, as one text (what a tool sends)."""
    from cyborg.behaviour.dump import behaviour_to_text

    with tempfile.TemporaryDirectory() as tmp:
        fragment = Path(tmp) / "waver.yaml"
        fragment.write_text(FRAGMENT)
        return behaviour_to_text(load_behaviour(default_behaviour_path(), [fragment]))


def measure(changes: int, events: int) -> tuple[list[float], float]:
    """(wall seconds per change, longest wall gap between handled events) with `changes`
    changes spread over `events` flips (no change when `changes` is 0)."""
    base = load_behaviour(default_behaviour_path())
    text = _fragment_text()
    with EmbeddedSystem(seed=0) as sim:
        nodes: dict[str, Any] = {}
        for action in sorted({*base.action_servers().values(), "cyborg_waver/wave"}):
            owner = action.split("/")[0]
            node = nodes.get(owner) or nodes.setdefault(owner, sim.node(owner))
            node.action_server(f"/{action}", StateMachineAction, _until_preempted)
        controller = ControllerNode(sim.node("cyborg_controller"), base)
        handled: list[float] = []
        moved = asyncio.Event()

        def on_transition(_t: object) -> None:
            handled.append(time.perf_counter())
            moved.set()

        controller.on_transition(on_transition)
        controller.start()
        pub = sim.node("bench_user").publisher(REGISTER_EVENT, String)
        took: list[float] = []

        async def drive() -> None:
            await controller.ready.wait()
            every = max(1, events // changes) if changes else 0
            for i in range(events):
                state = controller.active_leaves()[0]
                moved.clear()
                pub.publish(String(FLIP.get(state, "stop")))
                if every and i % every == every // 2:
                    op = APPLY if len(took) % 2 == 0 else UNDO
                    start = time.perf_counter()
                    request = ChangeRequest(uuid.uuid4().hex, op, text, "b.yaml")
                    controller.request_change(request)
                    while not controller.changes or controller.changes[-1].id != request.id:
                        await asyncio.sleep(0.0001)  # simulated: lets the clock move
                    took.append(time.perf_counter() - start)
                    assert controller.changes[-1].applied, controller.changes[-1].reason
                await moved.wait()
                await asyncio.sleep(0.01)  # simulated: a user is not a flood

        sim.run(drive())
    gaps = [b - a for a, b in itertools.pairwise(handled)]
    return took, max(gaps) if gaps else 0.0


@benchmark("controller")
def behaviour_apply(quick: bool) -> list[Figure]:
    changes, events = (10, 200) if quick else (50, 2000)
    _, quiet_gap = measure(0, events)
    took, gap = measure(changes, events)
    applies, undos = took[0::2], took[1::2]
    note = f"default behaviour + the waver's fragment, then undo, {len(took)} changes, embedded"
    return [
        Figure("behaviour.apply_ms", statistics.median(applies) * 1e3, "ms",
               f"request -> answer (validate + build + swap + publish), median; {note}"),
        Figure("behaviour.apply_max_ms", max(applies) * 1e3, "ms", note),
        Figure("behaviour.undo_ms", statistics.median(undos) * 1e3, "ms",
               f"request -> answer (build + swap + publish: no text to validate); {note}"),
        Figure("behaviour.apply_longest_event_gap_ms", gap * 1e3, "ms",
               f"longest wall time between two handled events, {events} events; {note}"),
        Figure("behaviour.apply_longest_event_gap_without_changes_ms", quiet_gap * 1e3, "ms",
               f"the same {events} events, same process, no change"),
    ]  # fmt: skip
