"""Benchmarks of the emotion system and the motivator (they measure, never assert)."""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from cyborg.bench.registry import Figure, benchmark
from cyborg.emotion import model
from cyborg.emotion.model import PAD
from cyborg.emotion.node import EmotionSystem
from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator.decision import EventTable, decide
from cyborg.motivator.defaults import EventSpec
from cyborg.motivator.node import Motivator
from cyborg.motivator.store import MotivatorStore, StoredEvent
from cyborg.msgs.cyborg_controller import SystemState
from cyborg.names import STATE_CHANGE

EVENTS = 10_000


def _events(count: int) -> list[StoredEvent]:
    """`count` events in `idle` with varied rewards and saturations."""
    return [
        StoredEvent(
            i,
            "idle",
            f"event_{i}",
            (((i * 37) % 21 - 10) / 100, ((i * 11) % 21 - 10) / 100, ((i * 7) % 21 - 10) / 100),
            (i % 10) / 10,
            0.33,
            "",
        )
        for i in range(1, count + 1)
    ]


def _median_ms(samples: list[float]) -> float:
    return statistics.median(samples) * 1000.0


@benchmark("motivator")
def motivator_decision(quick: bool) -> list[Figure]:
    table = EventTable(_events(EVENTS))
    runs = 30 if quick else 300
    samples: list[float] = []
    pad = (-0.1, -0.3, 0.05)
    for _ in range(runs):
        start = time.perf_counter()
        decision = decide(table, "idle", pad)
        table.apply(decision.chosen)
        samples.append(time.perf_counter() - start)
    figures = [
        Figure(
            "motivator.decision_10k_events_ms",
            _median_ms(samples),
            "ms",
            f"median of {runs}: evaluate, choose, explain, update saturations (target < 5)",
        )
    ]
    figures.append(_full_decision(quick))
    return figures


def _full_decision(quick: bool) -> Figure:
    """The node's whole decision: also JSON on the topic and the SQLite writes."""
    runs = 10 if quick else 50
    with tempfile.TemporaryDirectory() as tmp, EmbeddedSystem(seed=0) as system:
        store = MotivatorStore(Path(tmp) / "bench.db")
        for e in store.events():
            store.remove_event(e.state, e.event)
        store.add_events(
            EventSpec(e.state, e.event, e.reward, e.saturation_step) for e in _events(EVENTS)
        )
        wanted = {e.event: e.saturation for e in _events(EVENTS)}
        store.save_saturations((e.id, wanted[e.event]) for e in store.events())
        motivator = Motivator(system.node("cyborg_motivator"), store, period=3600.0)
        controller = system.node("bench_controller")
        controller.publisher(STATE_CHANGE, SystemState, latch=True).publish(
            SystemState("", "", "idle")
        )
        system.run_for(0.01)
        samples = []
        for _ in range(runs):
            start = time.perf_counter()
            motivator.decide()
            samples.append(time.perf_counter() - start)
        store.close()
    return Figure(
        "motivator.decision_10k_events_with_store_ms",
        _median_ms(samples),
        "ms",
        f"median of {runs}: Motivator.decide() incl. publishing and SQLite writes",
    )


@benchmark("emotion")
def emotion_updates(quick: bool) -> list[Figure]:
    count = 20_000 if quick else 200_000
    with EmbeddedSystem(seed=0) as system:
        emotion = EmotionSystem(system.node("cyborg_emotion"))
        deltas = [
            (0.01 * ((i % 7) - 3), 0.02 * ((i % 5) - 2), 0.005 * ((i % 3) - 1)) for i in range(100)
        ]
        start = time.perf_counter()
        for i in range(count):
            emotion.apply_feedback(deltas[i % 100])
        node_elapsed = time.perf_counter() - start
    pad = PAD()
    start = time.perf_counter()
    for i in range(count):
        pad = model.update(pad, PAD(*deltas[i % 100]))
    model_elapsed = time.perf_counter() - start
    return [
        Figure(
            "emotion.updates_per_s",
            count / node_elapsed,
            "1/s",
            "EmotionSystem.apply_feedback: check, update, label, history, publish",
        ),
        Figure(
            "emotion.model_updates_per_s", count / model_elapsed, "1/s", "the pure PAD update alone"
        ),
    ]
