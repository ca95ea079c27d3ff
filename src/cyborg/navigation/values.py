"""Checks of the numbers a user gives the navigation database."""

from __future__ import annotations

import math

from cyborg.errors import CyborgError
from cyborg.navigation.models import MAX_COORDINATE_M

MAX_ROW_ID = 2**63 - 1


def finite(name: str, value: float) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise CyborgError(f"{name} must be a number, got {value!r}") from exc
    if not math.isfinite(number):
        raise CyborgError(f"{name} must be a finite number, got {value!r}")
    return number


def coordinate(name: str, value: float) -> float:
    number = finite(name, value)
    if abs(number) > MAX_COORDINATE_M:
        raise CyborgError(
            f"{name} = {number:.3g} m is beyond the {MAX_COORDINATE_M:g} m a map can span "
            "(metres, not millimetres?)"
        )
    return number + 0.0


def row_id(value: int) -> int | None:
    """`value` as an SQLite row id, None when no row can have it (so: no such row)."""
    number = int(value)
    return number if 0 < number <= MAX_ROW_ID else None
