"""The exported JSON Schema is valid and agrees with the loader on shapes."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

from cyborg.behaviour.loader import default_behaviour_path
from cyborg.behaviour.schema import json_schema

jsonschema = pytest.importorskip("jsonschema")

DATA = Path(__file__).parent.parent / "data"


def validator(fragment: bool = False) -> Any:
    schema = json_schema(fragment=fragment)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def read(path: Path) -> Any:
    return yaml.safe_load(path.read_text())


def test_schema_is_valid_and_accepts_the_default_files() -> None:
    assert list(validator().iter_errors(read(default_behaviour_path()))) == []
    navigation = default_behaviour_path().with_name("navigation.yaml")
    assert list(validator(fragment=True).iter_errors(read(navigation))) == []
    assert list(validator().iter_errors(read(DATA / "valid" / "hierarchy.yaml"))) == []


@pytest.mark.parametrize(
    "name",
    [
        "unknown_key.yaml",
        "transitions_list.yaml",
        "negative_limit.yaml",
        "limit_not_number.yaml",
        "resources_wrong_type.yaml",
        "invalid_state_name.yaml",
        "invalid_event_name.yaml",
        "invalid_action.yaml",
        "missing_initial.yaml",
        "unsupported_version.yaml",
        "state_not_mapping.yaml",
    ],
)
def test_schema_rejects_shape_errors(name: str) -> None:
    assert list(validator().iter_errors(read(DATA / "broken" / name)))


def test_nested_states_are_checked_recursively() -> None:
    document = {
        "initial": "a",
        "states": {"a": {"initial": "b", "states": {"b": {"transitons": {}}}}},
    }
    errors = list(validator().iter_errors(document))
    assert errors and "transitons" in errors[0].message
