"""The motivator tests' embedded system (seeded) and database."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.middleware.embedded.system import EmbeddedSystem
from cyborg.motivator.store import MotivatorStore


@pytest.fixture
def system() -> Iterator[EmbeddedSystem]:
    with EmbeddedSystem(seed=3) as sys_:
        yield sys_


@pytest.fixture
def store(tmp_path: Path) -> Iterator[MotivatorStore]:
    with MotivatorStore(tmp_path / "m.db") as s:
        yield s
