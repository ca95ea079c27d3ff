"""The emotion system's configuration: the named-emotion table and the model's constants.

The default is the thesis's table in `cyborg/data/emotions.yaml`; any YAML file
of the same shape replaces it. Validation is pydantic's, so a bad file fails
with the key at fault, never later inside the running node.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from cyborg.emotion.model import DECAY_RATE, MAX_DELTA, NEUTRAL, PAD, NamedEmotion
from cyborg.errors import CyborgError
from cyborg.nesting import MAX_DEPTH, yaml_too_deep

DEFAULT_THRESHOLD = 0.4
"""Radius of each named emotion unless the table says otherwise (see the docs for why)."""

SCHEMA = 1


class EmotionConfigError(CyborgError):
    """The emotion configuration file is missing or invalid."""


class _EmotionEntry(BaseModel):
    model_config = ConfigDict(extra="forbid")
    pleasure: float = Field(ge=-1.0, le=1.0)
    arousal: float = Field(ge=-1.0, le=1.0)
    dominance: float = Field(ge=-1.0, le=1.0)
    threshold: float | None = Field(default=None, gt=0.0, le=3.5)


class _ConfigFile(BaseModel):
    model_config = ConfigDict(extra="forbid")
    schema_: int = Field(default=SCHEMA, alias="schema")
    decay_rate: float = Field(default=DECAY_RATE, ge=0.0, le=1.0)
    default_threshold: float = Field(default=DEFAULT_THRESHOLD, gt=0.0, le=3.5)
    max_delta: float = Field(default=MAX_DELTA, gt=0.0, le=2.0)
    time_decay_period: float | None = Field(default=None, gt=0.0)
    history_size: int = Field(default=1000, ge=1, le=1_000_000)
    emotions: dict[str, _EmotionEntry]

    @field_validator("schema_")
    @classmethod
    def _known_schema(cls, value: int) -> int:
        if value != SCHEMA:
            raise ValueError(f"unsupported schema {value} (this version reads schema {SCHEMA})")
        return value

    @field_validator("emotions")
    @classmethod
    def _names(cls, value: dict[str, _EmotionEntry]) -> dict[str, _EmotionEntry]:
        if not value:
            raise ValueError("the table needs at least one emotion")
        if NEUTRAL in value:
            raise ValueError(f"'{NEUTRAL}' is the fallback label and cannot be in the table")
        for name in value:
            if not name.isidentifier():
                raise ValueError(f"emotion name {name!r} must be a plain word")
        return value


@dataclass(frozen=True, slots=True)
class EmotionConfig:
    """Everything the emotion system needs besides its node."""

    emotions: tuple[NamedEmotion, ...]
    decay_rate: float = DECAY_RATE
    max_delta: float = MAX_DELTA
    time_decay_period: float | None = None
    """Seconds between decay steps without feedback; None: decay only on feedback (thesis)."""
    history_size: int = 1000
    source: str = "<default>"

    def names(self) -> tuple[str, ...]:
        return (NEUTRAL, *(e.name for e in self.emotions))

    def prototype(self, name: str) -> PAD:
        """The PAD of a named emotion (`neutral` is the origin); KeyError when unknown."""
        if name == NEUTRAL:
            return PAD()
        for emotion in self.emotions:
            if emotion.name == name:
                return emotion.pad
        raise KeyError(name)


def _from_data(data: Any, source: str) -> EmotionConfig:
    if not isinstance(data, dict):
        raise EmotionConfigError(f"{source}: expected a mapping with an 'emotions' table")
    try:
        parsed = _ConfigFile.model_validate(data)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"]) or "file"
        raise EmotionConfigError(f"{source}: {where}: {first['msg']}") from exc
    emotions = tuple(
        NamedEmotion(
            name,
            PAD(entry.pleasure, entry.arousal, entry.dominance),
            entry.threshold if entry.threshold is not None else parsed.default_threshold,
        )
        for name, entry in parsed.emotions.items()
    )
    return EmotionConfig(
        emotions=emotions,
        decay_rate=parsed.decay_rate,
        max_delta=parsed.max_delta,
        time_decay_period=parsed.time_decay_period,
        history_size=parsed.history_size,
        source=source,
    )


def load_config(path: str | Path | None = None) -> EmotionConfig:
    """Read an emotion configuration file; None reads the thesis default."""
    if path is None:
        text = resources.files("cyborg").joinpath("data", "emotions.yaml").read_text("utf-8")
        source = "<default emotions.yaml>"
    else:
        source = str(path)
        try:
            text = Path(path).read_text("utf-8")
        except OSError as exc:
            raise EmotionConfigError(f"cannot read emotion table {source}: {exc.strerror}") from exc
    deep = yaml_too_deep(text)
    if deep is not None:
        raise EmotionConfigError(f"{source}:{deep}: nested deeper than {MAX_DEPTH} levels")
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise EmotionConfigError(f"{source}: not valid YAML: {exc}") from exc
    return _from_data(data, source)


def default_config() -> EmotionConfig:
    return load_config(None)
