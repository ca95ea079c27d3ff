"""How deep a document nests, measured before anything builds it.

The parsers that build trees recurse once per level: PyYAML's C composer crashes
the process (a segmentation fault, no message) on a few tens of thousands of
levels, its Python composer and `json.loads` raise RecursionError on a few
thousand. No file the project reads needs more than a few levels, so every user
file is measured first, by a pass that keeps no tree and stops at the limit.
"""

from __future__ import annotations

import re

import yaml

MAX_DEPTH = 64
"""Levels of lists and mappings read in any YAML or JSON input (a behaviour is a few
levels deep; a map_server YAML or a log record one or two)."""

_YamlLoader: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_OPEN = (yaml.MappingStartEvent, yaml.SequenceStartEvent)
_CLOSE = (yaml.MappingEndEvent, yaml.SequenceEndEvent)
_JSON_STRING = re.compile(r'"[^"\\]*(?:\\.[^"\\]*)*"', re.DOTALL)


def yaml_too_deep(text: str, limit: int = MAX_DEPTH) -> int | None:
    """The 1-based line where `text` nests deeper than `limit`, or None.

    Walks the parser's event stream (an explicit stack, no recursion, no tree) and
    stops at the first level past the limit. A syntax error ends the walk with None:
    the real parse that follows reports it with its line.
    """
    depth = 0
    try:
        for event in yaml.parse(text, Loader=_YamlLoader):
            if isinstance(event, _OPEN):
                depth += 1
                if depth > limit:
                    mark = event.start_mark
                    return mark.line + 1 if mark is not None else 1
            elif isinstance(event, _CLOSE):
                depth -= 1
    except yaml.YAMLError:
        return None
    return None


def json_too_deep(text: str, limit: int = MAX_DEPTH) -> bool:
    """Whether the JSON `text` nests deeper than `limit` (brackets outside strings).

    Linear: a line with fewer brackets than the limit (every real record) is passed by
    a count alone; only a suspicious one has its strings removed and its brackets
    walked.
    """
    if text.count("[") + text.count("{") <= limit:
        return False
    depth = 0
    for char in _JSON_STRING.sub("", text):
        if char in "[{":
            depth += 1
            if depth > limit:
                return True
        elif char in "]}":
            depth -= 1
    return False


__all__ = ["MAX_DEPTH", "json_too_deep", "yaml_too_deep"]
