"""Places from the goals of an ARNL `.map` file (read by `cyborg.base.arnl_map`)."""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cyborg.errors import CyborgError, NotAvailableError

PLACE_TYPES = ("Goal", "GoalWithHeading", "RobotHome", "Dock")
"""Cairn types that name a place the robot can be sent to."""

DEFAULT_MAP = Path(__file__).resolve().parent.parent / "data" / "maps" / "glassgarden.map"


@dataclass(frozen=True, slots=True)
class MapGoal:
    name: str
    kind: str
    x: float
    """metres"""
    y: float
    heading: float
    """degrees"""


def read_goals(path: Path | str) -> list[MapGoal]:
    """The goals of the map at `path`, in metres and degrees.

    Raises CyborgError when the file is missing or malformed and
    NotAvailableError when the map reader is not installed.
    """
    path = Path(path)
    if not path.is_file():
        raise CyborgError(f"map file {path} does not exist")
    try:
        arnl_map = importlib.import_module("cyborg.base.arnl_map")
    except ModuleNotFoundError as exc:
        raise NotAvailableError(
            "the ARNL map reader (cyborg.base.arnl_map) is not installed"
        ) from exc
    try:
        goals = list(arnl_map.read_map(path).goals())
    except CyborgError:
        raise
    except (OSError, ValueError, UnicodeDecodeError) as exc:
        raise CyborgError(f"cannot read map {path}: {exc}") from exc
    out: list[MapGoal] = []
    for goal in goals:
        parsed = _goal(goal)
        if parsed is not None:
            out.append(parsed)
    return out


def _field(goal: Any, name: str, default: Any = None) -> Any:
    if isinstance(goal, dict):
        return goal.get(name, default)
    return getattr(goal, name, default)


def _goal(goal: Any) -> MapGoal | None:
    kind = str(_field(goal, "type", "Goal"))
    if kind not in PLACE_TYPES:
        return None
    name = str(_field(goal, "label", "") or _field(goal, "internal_name", "") or "").strip()
    if not name:
        return None
    try:
        x = float(_field(goal, "x")) / 1000.0
        y = float(_field(goal, "y")) / 1000.0
        theta = float(_field(goal, "theta", 0.0) or 0.0)
    except (TypeError, ValueError):
        return None
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(theta)):
        return None
    return MapGoal(name, kind, x, y, theta if kind != "Goal" else 0.0)


def name_key(name: str) -> str:
    """A loose key for matching map goal names to place names ('Entrance_2' ~ 'entrance 2')."""
    return "".join(ch for ch in name.lower() if ch.isalnum())
