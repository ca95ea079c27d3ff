"""Controller benchmarks: event -> next goal ACTIVE, a flood of events, a big behaviour."""

from __future__ import annotations

import asyncio
import gc
import statistics
import time
from typing import Any

from cyborg.behaviour.generate import generate_behaviour_text
from cyborg.behaviour.loader import load_behaviour_text
from cyborg.behaviour.model import Behaviour, StateSpec
from cyborg.bench.registry import Figure, benchmark
from cyborg.controller.engine import StatechartEngine
from cyborg.controller.invariants import configuration_problems, resource_problems
from cyborg.controller.node import ControllerNode
from cyborg.controller.runner import LeafRunner
from cyborg.middleware.embedded import EmbeddedSystem
from cyborg.msgs.cyborg_controller import StateMachineAction, Transition
from cyborg.msgs.std_msgs import String
from cyborg.names import REGISTER_EVENT
from cyborg.node.actions import ServerGoal


def ping_pong_behaviour() -> Behaviour:
    """Two module states that an event `go` flips between."""
    states = {
        name: StateSpec(
            name=name,
            kind="leaf",
            action=f"bench_{name}/run",
            transitions={"go": other, "aborted": "ping"},
            resources={"speaker": (f"bench_{name}",)},
        )
        for name, other in (("ping", "pong"), ("pong", "ping"))
    }
    return Behaviour(initial="ping", states=states)


async def _run_until_preempted(goal: ServerGoal[Any, Any, Any]) -> None:
    await asyncio.Event().wait()


def _percentile(samples: list[float], q: float) -> float:
    ordered = sorted(samples)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


def measure_event_to_active(transitions: int) -> list[float]:
    """Wall seconds from publishing an event to the next module's goal being ACTIVE."""
    with EmbeddedSystem(seed=0) as sim:
        for name in ("ping", "pong"):
            sim.node(f"bench_{name}").action_server(
                f"/bench_{name}/run", StateMachineAction, _run_until_preempted
            )
        controller = ControllerNode(sim.node("cyborg_controller"), ping_pong_behaviour())
        activated = asyncio.Event()
        stamps: list[float] = []

        def on_active(runner: LeafRunner) -> None:
            stamps.append(time.perf_counter())
            activated.set()

        controller.on_goal_active(on_active)
        controller.start()
        user = sim.node("bench_user")
        pub = user.publisher(REGISTER_EVENT, String)
        samples: list[float] = []

        async def drive() -> None:
            await activated.wait()  # the initial state's goal
            for _ in range(transitions):
                activated.clear()
                start = time.perf_counter()
                pub.publish(String("go"))
                await activated.wait()
                samples.append(stamps[-1] - start)

        sim.run(drive())
    return samples


@benchmark("controller")
def event_to_active(quick: bool) -> list[Figure]:
    samples = measure_event_to_active(1000 if quick else 10_000)
    note = f"embedded, {len(samples)} transitions, preempting the previous module each time"
    return [
        Figure("controller.event_to_active_p50_ms", statistics.median(samples) * 1e3, "ms", note),
        Figure("controller.event_to_active_p99_ms", _percentile(samples, 0.99) * 1e3, "ms", note),
    ]


@benchmark("controller")
def load_big_behaviour(quick: bool) -> list[Figure]:
    text = generate_behaviour_text(states=1000, transitions_per_state=10)
    samples = []
    for _ in range(2 if quick else 5):
        gc.collect()  # each load starts from the same heap, as in a fresh controller
        start = time.perf_counter()
        engine = StatechartEngine(load_behaviour_text(text, "generated.yaml"))
        engine.start()
        samples.append(time.perf_counter() - start)
        del engine
    return [
        Figure(
            "controller.load_1000_states_s",
            statistics.median(samples),
            "s",
            "parse + validate + build the running statechart, 1,000 states / 10,000 transitions",
        )
    ]


@benchmark("controller")
def event_flood(quick: bool) -> list[Figure]:
    """Events published as fast as possible; every transition checked for the invariants."""
    events = 5_000 if quick else 50_000
    behaviour = ping_pong_behaviour()
    with EmbeddedSystem(seed=0) as sim:
        for name in ("ping", "pong"):
            sim.node(f"bench_{name}").action_server(
                f"/bench_{name}/run", StateMachineAction, _run_until_preempted
            )
        controller = ControllerNode(
            sim.node("cyborg_controller"), behaviour, queue_limit=events + 10
        )
        violations = 0

        def check(transition: Transition) -> None:
            nonlocal violations
            violations += len(configuration_problems(behaviour, controller.engine.active_states()))
            violations += len(resource_problems(behaviour, transition.to_states))

        controller.on_transition(check)
        controller.start()
        pub = sim.node("bench_flooder").publisher(REGISTER_EVENT, String)

        async def flood() -> float:
            await controller.ready.wait()
            await asyncio.sleep(0.1)
            start = time.perf_counter()
            for i in range(events):
                pub.publish(String("go" if i % 2 == 0 else "not_valid_here"))
            while controller.stats.transitions + controller.stats.dropped_invalid < events:
                await asyncio.sleep(0.001)
            return time.perf_counter() - start

        elapsed = sim.run(flood())
        transitions = controller.stats.transitions
    return [
        Figure(
            "controller.transitions_per_s_flood",
            transitions / elapsed,
            "1/s",
            f"{events} events (half invalid), each transition preempting a module",
        ),
        Figure("controller.flood_invariant_violations", float(violations), "count"),
    ]
