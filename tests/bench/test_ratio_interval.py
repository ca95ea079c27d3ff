"""The interval the ROS 2 benchmark puts on composed / separate latency (`ratio_interval`)."""

from __future__ import annotations

import random

from cyborg.bench.ros2_bench import ratio_interval


def _blocks(centres: list[float], seed: int) -> list[list[float]]:
    rng = random.Random(seed)
    return [[rng.gauss(centre, 1.0) for _ in range(50)] for centre in centres]


def test_the_same_latencies_give_an_interval_around_one() -> None:
    separate = _blocks([12.0, 13.0, 11.5, 12.5], seed=1)
    composed = _blocks([12.0, 13.0, 11.5, 12.5], seed=2)
    for q in (50.0, 99.0):
        low, high = ratio_interval(separate, composed, q)
        assert low <= 1.0 <= high
        assert high - low < 0.3


def test_a_slower_composed_form_is_measurably_worse() -> None:
    separate = _blocks([12.0, 13.0, 11.5, 12.5], seed=1)
    composed = _blocks([14.4, 15.6, 13.8, 15.0], seed=2)  # 20 % slower in every run
    low, high = ratio_interval(separate, composed, 50.0)
    assert 1.0 < low < 1.2 < high


def test_drift_between_runs_widens_the_interval() -> None:
    """Runs that disagree with each other (the machine's drift) make the ratio less certain
    than the same number of values from steady runs: eight runs of each form, pooled alike."""
    drift = [9.0, 15.0, 10.0, 14.0, 11.0, 13.0, 12.0, 12.5]
    steady = ratio_interval(_blocks([12.0] * 8, 1), _blocks([12.0] * 8, 2), 50.0)
    drifting = ratio_interval(_blocks(drift, 1), _blocks(drift[::-1], 2), 50.0)
    assert drifting[0] <= 1.0 <= drifting[1]
    assert drifting[1] - drifting[0] > 4 * (steady[1] - steady[0])
