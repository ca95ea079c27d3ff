"""Turn pydantic validation errors into problems a user can act on.

Pydantic says `dict_type ('transitions',) Input should be a valid dictionary`;
the user needs `transitions in state 'music' must be a mapping event: target,
not a list` at the right line.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from cyborg.behaviour.document import LIMIT_KEYS
from cyborg.behaviour.problems import Problem, did_you_mean
from cyborg.behaviour.yaml_source import LineTable, Path_

_EXPECTED = {
    "transitions": "a mapping of event: target state",
    "resources": "a mapping of resource: node name (or list of node names)",
    "states": "a mapping of state name: state",
    "limits": "a mapping of limits (server_timeout, preempt_timeout, max_duration)",
    "defaults": "a mapping of limits (server_timeout, preempt_timeout, max_duration)",
    "action": "an action server name",
    "description": "a text",
    "parallel": "true or false",
    "initial": "a state name",
    "include": "a list of file names",
    "extend": "a mapping of state name: what to add to it (transitions, resources)",
    "groups": "a mapping of group name: list of states",
    "version": "1",
}
_NUMBER_BOUND = {
    "greater_than": "greater than 0",
    "greater_than_equal": "0 or more",
    "finite_number": "a finite number",
}


def yaml_kind(value: Any) -> str:
    """How YAML would name a value's type, for messages."""
    if value is None:
        return "empty"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, int | float):
        return f"the number {value}"
    if isinstance(value, str):
        return f"the text '{value}'"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__


def shape_problems(
    exc: ValidationError,
    file: Path,
    lines: LineTable,
    prefix: Path_,
    where: str,
    allowed: Sequence[str],
    misplaced: dict[str, str] | None = None,
) -> list[Problem]:
    """Problems for the errors of one validated mapping at `prefix` in `file`.

    `where` names the mapping ("state 'music'", "the root file"); `allowed` are its
    keys (for 'did you mean'); `misplaced` maps a key to the hint when it is valid
    elsewhere (e.g. 'initial' in an included file).
    """
    problems: list[Problem] = []
    seen: set[tuple[int, str]] = set()
    for error in exc.errors():
        loc = tuple(error["loc"])
        line = lines.line_of(prefix + _key_path(loc))
        message, hint = _describe(
            error["type"], loc, error["input"], where, allowed, misplaced, error.get("ctx", {})
        )
        if (line, message) not in seen:
            seen.add((line, message))
            problems.append(Problem(file, line, message, hint))
    return problems


def _key_path(loc: tuple[Any, ...]) -> Path_:
    return tuple(part for part in loc if part != "[key]")


def _describe(
    kind: str,
    loc: tuple[Any, ...],
    value: Any,
    where: str,
    allowed: Sequence[str],
    misplaced: dict[str, str] | None,
    ctx: dict[str, Any] | None = None,
) -> tuple[str, str]:
    key = loc[0] if loc else ""
    if kind == "value_error" and key == "transitions" and len(loc) == 1:
        # a two-spelled outcome (`succeded` next to `succeeded`): the validator says which
        return f"transitions of {where}: {(ctx or {}).get('error', value)}", ""
    if kind == "extra_forbidden":
        sub = f" in {where}"
        if len(loc) > 1:
            sub = " in 'defaults'" if key == "defaults" else f" in the limits of {where}"
        name = loc[-1]
        if misplaced and len(loc) == 1 and name in misplaced:
            return f"'{name}' is not allowed{sub}", misplaced[name]
        keys = LIMIT_KEYS if len(loc) > 1 else allowed
        hint = did_you_mean(str(name), keys) or "allowed keys: " + ", ".join(keys)
        return f"unknown key '{name}'{sub}", hint
    if kind == "missing":
        return f"missing '{loc[-1]}' in {where}", _missing_hint(str(loc[-1]))
    if key in ("limits", "defaults") and len(loc) == 2 and loc[1] in LIMIT_KEYS:
        field = f"limit '{loc[1]}' in " + ("'defaults'" if key == "defaults" else where)
        if kind in _NUMBER_BOUND:
            return (
                f"{field} must be {_NUMBER_BOUND[kind]}, not {value}",
                "limits are durations in seconds",
            )
        return f"{field} must be a number of seconds, not {yaml_kind(value)}", ""
    if key == "transitions" and len(loc) >= 2:
        event = loc[1]
        if loc[-1] == "[key]":
            return f"an event in {where} is {yaml_kind(value)}, not a name", _quote_hint(value)
        return (
            f"target of event '{event}' in {where} must be a state name, not {yaml_kind(value)}",
            "",
        )
    if key == "resources" and len(loc) >= 2:
        if loc[-1] == "[key]":
            return f"a resource in {where} is {yaml_kind(value)}, not a name", _quote_hint(value)
        return (
            f"nodes of resource '{loc[1]}' in {where} must be a node name or a list of node "
            f"names, not {yaml_kind(value)}",
            "",
        )
    if key == "states" and len(loc) >= 2 and loc[-1] == "[key]":
        return f"a state name in {where} is {yaml_kind(value)}, not a name", _quote_hint(value)
    if key == "groups" and len(loc) >= 2:
        group = loc[1]
        if loc[-1] == "[key]":
            return f"a group name in {where} is {yaml_kind(value)}, not a name", _quote_hint(value)
        if len(loc) == 2:
            return (
                f"group '{group}' in {where} must be a list of states, not {yaml_kind(value)}",
                f"write `{group}: [{value}]`" if isinstance(value, str) else "",
            )
        return (
            f"state {loc[2] + 1} of group '{group}' in {where} must be a state name, not "
            + yaml_kind(value),
            "",
        )
    if key == "include" and len(loc) == 2:
        return f"include item {loc[1] + 1} in {where} must be a file name, not " + yaml_kind(
            value
        ), ""
    if key == "version":
        return f"unsupported version {value!r} in {where}", "this cyborg reads version 1"
    if len(loc) == 1 and key in _EXPECTED:
        hint = ""
        if key == "transitions" and isinstance(value, list):
            hint = "write `transitions: {event: target, ...}`"
        if key == "include" and isinstance(value, str):
            hint = f"write `include: [{value}]`"
        return f"'{key}' in {where} must be {_EXPECTED[str(key)]}, not {yaml_kind(value)}", hint
    path = ".".join(str(part) for part in loc)
    return f"'{path}' in {where}: {error_text(kind)}", ""


def error_text(kind: str) -> str:
    """Pydantic's error type as words ('dict_type' -> 'dict type'), when no better text exists."""
    return kind.replace("_", " ")


def _missing_hint(key: str) -> str:
    if key == "initial":
        return (
            "add `initial: <a top-level state>` (usually `initial: idle`); if another file "
            "includes this one, check that file"
        )
    return ""


def _quote_hint(value: Any) -> str:
    if isinstance(value, bool) or value is None:
        return "YAML reads yes/no/on/off/true/false/null as values: quote it or use another name"
    return "names are lower-case letters, digits and '_', starting with a letter"
