"""A motivator that varies: seeded tie breaks, least recently chosen, and the mood's weight."""

from __future__ import annotations

import random
from pathlib import Path

import numpy as np

from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator import formulas
from cyborg.motivator.decision import EventTable, decide
from cyborg.motivator.node import Motivator
from cyborg.motivator.store import MotivatorStore, StoredEvent
from tests.motivator.test_motivator_node import FakeController

NAMES = [f"activity_{k}" for k in range(5)]


def _chosen(seed: int, tmp_path: Path, decisions: int = 5) -> tuple[list[str], list[str]]:
    """(chosen events, tie-break notes) of `decisions` decisions among five equal rewards."""
    tmp_path.mkdir(exist_ok=True)
    with EmbeddedSystem(seed=seed) as system, MotivatorStore(tmp_path / f"{seed}.db") as store:
        for name in NAMES:
            store.add_event("lobby", name, 0.1, 0.0, 0.0)
        controller = FakeController(system)
        controller.enter("lobby")
        motivator = Motivator(system.node("cyborg_motivator"), store, period=1.0)
        system.run_until(lambda: len(controller.events) >= decisions, 60)
        motivator.close()
        ties = [d["tie_break"] for d in controller.decisions if d["chosen"]]
        return controller.events[:decisions], ties[:decisions]


def test_five_equal_rewards_are_not_chosen_in_list_order(tmp_path: Path) -> None:
    orders = [tuple(_chosen(seed, tmp_path)[0]) for seed in range(6)]
    assert all(sorted(order) == NAMES for order in orders)  # each one once, none twice
    # the seed decides, not the list: list order is one of 120 (seed 4 happens to draw it)
    assert orders.count(tuple(NAMES)) <= 1
    assert len(set(orders)) >= 4
    _, ties = _chosen(0, tmp_path / "again")
    assert "seeded random choice among 5" in ties[0]  # the explanation says why


def test_the_same_seed_gives_the_same_sequence(tmp_path: Path) -> None:
    assert _chosen(7, tmp_path / "a")[0] == _chosen(7, tmp_path / "b")[0]


def _table(rewards: list[tuple[float, float, float]], sats: list[float]) -> EventTable:
    return EventTable(
        [
            StoredEvent(k, "lobby", f"e{k}", r, s, 0.33, "")
            for k, (r, s) in enumerate(zip(rewards, sats, strict=True))
        ]
    )


def test_the_one_chosen_least_recently_wins_a_tie() -> None:
    table = _table([(0.1, 0.0, 0.0)] * 3, [0.0] * 3)
    table.last_chosen[:] = [5.0, 2.0, 9.0]
    d = decide(table, "lobby", (0.0, 0.0, 0.0), rng=random.Random(0))
    assert d.explanation["chosen"] == "e1"
    assert "least recently" in d.explanation["tie_break"]


def test_a_mood_changes_which_activity_wins() -> None:
    # at PAD (0.4, 0, 0) a lively event has R = 0.75 * 0.04, a cheering one 0.51 * 0.05: the
    # drives alone pick the lively one; the cheering one goes with the cheerful mood (fit 1)
    table = _table([(0.0, 0.08, 0.0), (0.1, 0.0, 0.0)], [0.0, 0.0])
    cheerful = (0.4, 0.0, 0.0)
    assert decide(table, "lobby", cheerful, mood_weight=0.0).explanation["chosen"] == "e0"
    moody = decide(table, "lobby", cheerful).explanation
    assert moody["chosen"] == "e1"
    assert moody["candidates"][0]["fit"] == 1.0 and moody["candidates"][1]["fit"] == 0.0
    assert "mood fit +1.00" in moody["reason"]
    # a gloomy robot at (-0.4, 0, 0): the drives favour cheering up, the mood does not
    gloomy = decide(table, "lobby", (-0.4, 0.0, 0.0)).explanation
    assert decide(table, "lobby", (-0.4, 0.0, 0.0), mood_weight=0.0).explanation["chosen"] == "e1"
    assert gloomy["chosen"] == "e0"


def test_the_mood_never_makes_an_event_worth_its_cost() -> None:
    """R == cost stays out even when the mood would lift its score 50% above the cost."""
    # at PAD (0.5, 0, 0) a pleasure reward of 0.5 is clipped to a drive change of 0.25:
    # R = 0.4375 * 0.25, and saturation 0.4375^2 makes the cost the same exact number
    pad = (0.5, 0.0, 0.0)
    reward, equal = np.array([[0.5, 0.0, 0.0]]), 0.4375**2
    ev = formulas.evaluate(pad, reward, np.array([equal]))
    assert ev.reward[0] == ev.cost[0] and ev.fit[0] == 1.0 and ev.score[0] > ev.cost[0]
    assert formulas.choose(ev) is None
    above = formulas.evaluate(pad, reward, np.array([np.nextafter(equal, 0.0)]))
    assert formulas.choose(above) == 0
