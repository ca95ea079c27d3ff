"""Places from the goals of an ARNL `.map` file (read by `cyborg.maps.arnl_map`)."""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cyborg.errors import CyborgError, NotAvailableError
from cyborg.navigation.models import MAX_COORDINATE_M, normalise_heading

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
    """The usable goals of the map at `path`, in metres and degrees (see `read_map_goals`)."""
    return read_map_goals(path)[0]


def read_map_goals(path: Path | str) -> tuple[list[MapGoal], list[str]]:
    """The goals of the map at `path` that name a place, and why others were skipped.

    Raises CyborgError when the file is missing or malformed and
    NotAvailableError when the map reader is not installed.
    """
    path = Path(path)
    if not path.is_file():
        raise CyborgError(f"map file {path} does not exist")
    try:
        map_files = importlib.import_module("cyborg.maps.map_files")
    except ModuleNotFoundError as exc:
        raise NotAvailableError("the map reader (cyborg.maps.map_files) is not installed") from exc
    try:
        read = map_files.load_map(path)  # ARNL .map or map_server .yaml
        goals = list(read.goals())
    except CyborgError:
        raise
    except (OSError, ValueError, UnicodeDecodeError) as exc:
        raise CyborgError(f"cannot read map {path}: {exc}") from exc
    out: list[MapGoal] = []
    skipped: list[str] = list(getattr(read, "warnings", []))  # the reader's: far points, ...
    for goal in goals:
        parsed = _goal(goal)
        if isinstance(parsed, MapGoal):
            out.append(parsed)
        elif parsed is not None:
            skipped.append(parsed)
    return out, skipped


def _field(goal: Any, name: str, default: Any = None) -> Any:
    if isinstance(goal, dict):
        return goal.get(name, default)
    return getattr(goal, name, default)


def _goal(goal: Any) -> MapGoal | str | None:
    """The goal as a place, a reason to skip it, or None when it is not a place at all."""
    kind = str(_field(goal, "type", "Goal"))
    if kind not in PLACE_TYPES:
        return None
    name = str(_field(goal, "label", "") or _field(goal, "internal_name", "") or "").strip()
    if not name:
        return f"a {kind} without a name: skipped"
    if "\ufffd" in name:
        return (
            f"goal {name!r} has bytes that are not UTF-8 (is the map Latin-1?): skipped; "
            "fix its label or add the place with `cyborg places add`"
        )
    try:
        x = float(_field(goal, "x")) / 1000.0
        y = float(_field(goal, "y")) / 1000.0
        theta = float(_field(goal, "theta", 0.0) or 0.0)
    except (TypeError, ValueError):
        return f"goal {name!r} has no valid coordinates: skipped"
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(theta)):
        return f"goal {name!r} has coordinates that are not finite: skipped"
    if abs(x) > MAX_COORDINATE_M or abs(y) > MAX_COORDINATE_M:
        return (
            f"goal {name!r} at ({x:.3g}, {y:.3g}) m is farther than {MAX_COORDINATE_M:g} m "
            "from the origin: skipped"
        )
    return MapGoal(name, kind, x, y, normalise_heading(theta) if kind != "Goal" else 0.0)


def name_key(name: str) -> str:
    """A loose key for matching map goal names to place names ('Entrance_2' ~ 'entrance 2')."""
    return "".join(ch for ch in name.lower() if ch.isalnum())
