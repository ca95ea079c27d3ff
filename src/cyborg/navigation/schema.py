"""The navigation database's schema, as numbered migrations."""

from __future__ import annotations

# Each entry brings the schema from version i to i + 1. Never edit a released one.
MIGRATIONS: tuple[str, ...] = (
    # 1: the thesis's tables
    """
    CREATE TABLE locations (
        id INTEGER PRIMARY KEY,
        name TEXT NOT NULL UNIQUE COLLATE NOCASE,
        x REAL NOT NULL,
        y REAL NOT NULL,
        heading REAL NOT NULL DEFAULT 0,
        crowded INTEGER NOT NULL DEFAULT 0,
        pleasantness REAL NOT NULL DEFAULT 0
    );
    CREATE TABLE calendar (
        id INTEGER PRIMARY KEY,
        location_id INTEGER NOT NULL REFERENCES locations(id) ON DELETE RESTRICT,
        start TEXT NOT NULL,
        end TEXT NOT NULL,
        ignore INTEGER NOT NULL DEFAULT 0
    );
    CREATE TABLE sentences (
        id INTEGER PRIMARY KEY,
        text TEXT NOT NULL,
        purpose TEXT NOT NULL,
        emotion TEXT
    );
    """,
    # 2: aliases and recurring calendar events
    """
    CREATE TABLE location_aliases (
        location_id INTEGER NOT NULL REFERENCES locations(id) ON DELETE CASCADE,
        alias TEXT NOT NULL UNIQUE COLLATE NOCASE
    );
    CREATE INDEX location_aliases_by_location ON location_aliases(location_id);
    ALTER TABLE calendar ADD COLUMN recurrence TEXT;
    """,
    # 3: what places are for ('food, coffee' for the cafeteria), words a visitor may use
    """
    CREATE TABLE location_tags (
        location_id INTEGER NOT NULL REFERENCES locations(id) ON DELETE CASCADE,
        tag TEXT NOT NULL COLLATE NOCASE,
        UNIQUE (location_id, tag)
    );
    """,
)
SCHEMA_VERSION = len(MIGRATIONS)
