"""Loading and validating emotion configuration files."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from cyborg.emotion import model
from cyborg.emotion.model import PAD
from cyborg.emotion.table import DEFAULT_THRESHOLD, EmotionConfigError, load_config


def test_default_is_the_thesis_table() -> None:
    config = load_config()
    assert config.names()[0] == "neutral"
    assert set(config.names()) == {
        "neutral",
        "angry",
        "bored",
        "curious",
        "dignified",
        "elated",
        "inhibited",
        "puzzled",
        "loved",
        "unconcerned",
    }
    assert config.prototype("inhibited") == PAD(-0.54, -0.04, -0.33)
    assert config.decay_rate == 0.15
    assert all(e.threshold == DEFAULT_THRESHOLD for e in config.emotions)


def test_a_file_replaces_the_table(tmp_path: Path) -> None:
    path = tmp_path / "mine.yaml"
    path.write_text(
        "default_threshold: 0.2\n"
        "emotions:\n"
        "  happy: {pleasure: 0.5, arousal: 0.5, dominance: 0.0}\n"
        "  sad: {pleasure: -0.5, arousal: -0.2, dominance: 0.0, threshold: 0.6}\n"
    )
    config = load_config(path)
    assert config.names() == ("neutral", "happy", "sad")
    assert [e.threshold for e in config.emotions] == [0.2, 0.6]
    assert model.classify(PAD(-0.1, 0.0, 0.0), config.emotions) == "sad"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("emotions: {}\n", "at least one emotion"),
        ("emotions:\n  neutral: {pleasure: 0, arousal: 0, dominance: 0}\n", "fallback"),
        ("emotions:\n  x: {pleasure: 2, arousal: 0, dominance: 0}\n", "emotions.x.pleasure"),
        ("emotions:\n  x: {pleasure: 0, arousal: 0}\n", "dominance"),
        ("schema: 9\nemotions:\n  x: {pleasure: 0, arousal: 0, dominance: 0}\n", "schema"),
        ("emotions: [1, 2\n", "not valid YAML"),
        ("- just a list\n", "mapping"),
    ],
)
def test_bad_files_fail_clearly(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(EmotionConfigError, match=message):
        load_config(path)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(EmotionConfigError, match="cannot read"):
        load_config(tmp_path / "nope.yaml")


def test_thesis_scenarios_reachable_with_default_threshold() -> None:
    """Idle's slow lowering from neutral reaches 'unconcerned'; positive feedback 'elated'."""
    config = load_config()
    pad, seen = PAD(), set()
    for _ in range(200):
        pad = model.update(pad, PAD(-0.005, -0.01, 0.0))
        seen.add(model.classify(pad, config.emotions))
    assert "unconcerned" in seen
    pad, seen = PAD(), set()
    for _ in range(200):
        pad = model.update(pad, PAD(0.02, 0.02, 0.01))
        seen.add(model.classify(pad, config.emotions))
    assert "elated" in seen


def test_the_thesis_radius_of_point_one_would_not_reach_unconcerned() -> None:
    """Why the default is 0.4: a steady feedback d settles at |E| = sqrt(d / r)."""
    narrow = tuple(replace(e, threshold=0.1) for e in load_config().emotions)
    pad, seen = PAD(), set()
    for _ in range(500):
        pad = model.update(pad, PAD(-0.005, -0.01, 0.0))
        seen.add(model.classify(pad, narrow))
    assert seen == {"neutral"}
    assert pad.arousal == pytest.approx(-((0.01 / 0.15) ** 0.5), abs=1e-3)
