from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from cyborg.navigation.database import NavigationDatabase
from cyborg.navigation.models import Location


@pytest.fixture
def db(tmp_path: Path) -> Iterator[NavigationDatabase]:
    database = NavigationDatabase(tmp_path / "navigation.db")
    yield database
    database.close()


@pytest.fixture
def places(db: NavigationDatabase) -> list[Location]:
    return db.locations()
