"""The JSON Schema of behaviour files, for editors (e.g. the YAML language server)."""

from __future__ import annotations

from typing import Any

from cyborg.behaviour.document import ExtensionDoc, FragmentDoc, RootDoc, StateDoc


def json_schema(fragment: bool = False) -> dict[str, Any]:
    """JSON Schema (draft 2020-12) of a root behaviour file (or an included one).

    States are defined recursively. The schema checks shapes and names only;
    `cyborg check` applies every rule (targets, reachability, ...).
    """
    root = (FragmentDoc if fragment else RootDoc).model_json_schema()
    state = StateDoc.model_json_schema()
    definitions: dict[str, Any] = dict(root.pop("$defs", {}))
    definitions.update(state.pop("$defs", {}))
    definitions["State"] = state
    extension = ExtensionDoc.model_json_schema()
    definitions.update(extension.pop("$defs", {}))
    definitions["Extension"] = extension
    schema: dict[str, Any] = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        **root,
        "$defs": definitions,
    }
    return _replace_markers(schema)


def _replace_markers(node: Any) -> Any:
    """Swap the markers of `document` for references to the State and Extension schemas."""
    if isinstance(node, dict):
        if node.get("x-cyborg-state") is True:
            return {"$ref": "#/$defs/State"}
        if node.get("x-cyborg-extension") is True:
            return {"$ref": "#/$defs/Extension"}
        return {key: _replace_markers(value) for key, value in node.items()}
    if isinstance(node, list):
        return [_replace_markers(item) for item in node]
    return node
