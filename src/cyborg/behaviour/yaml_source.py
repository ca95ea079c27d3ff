"""Read YAML into plain data plus the line of every key and item.

PyYAML's `safe_load` forgets where things were and silently keeps the last of
two equal keys. We compose the node tree instead (the C composer when
available), detect duplicate keys, and build plain dicts, lists and scalars
together with a table from each path (tuple of keys and list indices) to its
1-based line, so that every later problem can name its line.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from cyborg.behaviour.problems import Problem
from cyborg.nesting import MAX_DEPTH, yaml_too_deep

Path_ = tuple[Any, ...]
"""A location inside a document: keys and list indices from the root."""

_Loader: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
MAX_VALUES = 1_000_000
"""Values after expanding aliases (a 1,000-state behaviour has about 32,000): more is
a YAML 'billion laughs', refused before it eats the memory."""
_STR_TAG = "tag:yaml.org,2002:str"
_MERGE_TAG = "tag:yaml.org,2002:merge"


@dataclass(slots=True)
class LineTable:
    """Path -> line of the key (or list item) that starts it."""

    lines: dict[Path_, int] = field(default_factory=dict)

    def line_of(self, path: Path_) -> int:
        """The line of `path`, or of its nearest recorded ancestor (1 for the document)."""
        for end in range(len(path), 0, -1):
            line = self.lines.get(path[:end])
            if line is not None:
                return line
        return self.lines.get((), 1)


@dataclass(slots=True)
class YamlDocument:
    """What `read_yaml` returns: the data, the line of every path, and the problems found."""

    data: Any
    """Plain Python data (None for an empty document)."""
    lines: LineTable
    problems: list[Problem]
    """Syntax errors and duplicate keys; `data` is None after a syntax error."""


def read_yaml(text: str, file: Path) -> YamlDocument:
    """Read `text` (called `file` in problems) without raising: bad syntax, duplicate keys and
    documents too deep or too large become problems; fatal ones leave `data` None."""
    table = LineTable()
    problems: list[Problem] = []
    deep = yaml_too_deep(text)
    if deep is not None:  # before composing: the C composer crashes on ~50,000 levels
        problems.append(Problem(file, deep, "the YAML is nested too deeply", _TOO_DEEP_HINT))
        return YamlDocument(None, table, problems)
    try:
        node = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else 1
        what = exc.problem or str(exc)
        context = f" ({exc.context})" if exc.context else ""
        problems.append(
            Problem(file, line, f"YAML syntax error: {what}{context}", _syntax_hint(what))
        )
        return YamlDocument(None, table, problems)
    except yaml.YAMLError as exc:  # e.g. a reader error on bad characters
        problems.append(Problem(file, 1, f"YAML error: {exc}"))
        return YamlDocument(None, table, problems)
    except RecursionError:
        problems.append(Problem(file, 1, "the YAML is nested too deeply to read", _TOO_DEEP_HINT))
        return YamlDocument(None, table, problems)
    if node is None:
        return YamlDocument(None, table, problems)
    table.lines[()] = node.start_mark.line + 1
    builder = _Builder(file, table, problems)
    try:
        data = builder.build(node, ())
    except _Refused as refused:
        problems.append(Problem(file, refused.line, refused.message, refused.hint))
        return YamlDocument(None, table, problems)
    return YamlDocument(data, table, problems)


class _Refused(Exception):
    """A document too deep, too large or recursive: one problem, no data."""

    def __init__(self, line: int, message: str, hint: str) -> None:
        super().__init__(message)
        self.line, self.message, self.hint = line, message, hint


def _syntax_hint(what: str) -> str:
    if "tab" in what:
        return "indent with spaces, not tabs"
    if "mapping values are not allowed" in what:
        return "put a space after ':' and check the indentation; quote values containing ': '"
    if "could not find expected ':'" in what or "expected <block end>" in what:
        return "check the indentation of this line and the one before"
    return ""


_TOO_DEEP_HINT = f"a behaviour is a few levels deep; at most {MAX_DEPTH} levels are read"


class _Builder:
    def __init__(self, file: Path, table: LineTable, problems: list[Problem]) -> None:
        self.file = file
        self.lines = table.lines
        self.problems = problems
        self.constructor = yaml.constructor.SafeConstructor()
        self._values = 0
        self._open: set[int] = set()
        """The collection nodes being built: one met again is an alias of itself."""

    def build(self, node: yaml.Node, path: Path_) -> Any:
        self._values += 1
        line = node.start_mark.line + 1
        if self._values > MAX_VALUES:
            raise _Refused(
                line,
                f"the document expands to more than {MAX_VALUES:,} values",
                "YAML aliases (*name) repeat what they refer to: use fewer of them",
            )
        if isinstance(node, yaml.ScalarNode):
            return self._scalar(node)
        if len(path) >= MAX_DEPTH:
            raise _Refused(line, "the YAML is nested too deeply", _TOO_DEEP_HINT)
        if id(node) in self._open:
            raise _Refused(
                line, "an alias (*name) refers to the value it is in", "remove the alias"
            )
        self._open.add(id(node))
        try:
            return self._collection(node, path)
        finally:
            self._open.discard(id(node))

    def _scalar(self, node: yaml.ScalarNode) -> Any:
        if node.tag == _STR_TAG:
            return node.value
        try:
            return self.constructor.construct_object(node, deep=True)
        except (yaml.YAMLError, ValueError) as exc:  # e.g. `!!python/name:`, `!!int x`
            problem = getattr(exc, "problem", None) or str(exc)
            self.problems.append(
                Problem(
                    self.file,
                    node.start_mark.line + 1,
                    f"cannot read the value '{node.value}': {problem}",
                    "behaviour files use plain YAML values: remove the '!!' tag",
                )
            )
            return None

    def _collection(self, node: yaml.Node, path: Path_) -> Any:
        if isinstance(node, yaml.SequenceNode):
            items = []
            for index, item in enumerate(node.value):
                item_path = (*path, index)
                self.lines[item_path] = item.start_mark.line + 1
                items.append(self.build(item, item_path))
            return items
        assert isinstance(node, yaml.MappingNode)
        out: dict[Any, Any] = {}
        first_line: dict[Any, int] = {}
        merged: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            line = key_node.start_mark.line + 1
            if key_node.tag == _MERGE_TAG:
                self._merge(value_node, path, merged, line)
                continue
            if not isinstance(key_node, yaml.ScalarNode):
                self.problems.append(
                    Problem(self.file, line, "a key must be a plain name, not a list or mapping")
                )
                continue
            key = self.build(key_node, path)
            if key in first_line:
                self.problems.append(
                    Problem(
                        self.file,
                        line,
                        f"duplicate key '{key}' (first at line {first_line[key]})",
                        "YAML keeps only the last one: remove or rename one of them",
                    )
                )
                continue
            first_line[key] = line
            key_path = (*path, key)
            self.lines[key_path] = line
            out[key] = self.build(value_node, key_path)
        for key, value in merged.items():
            out.setdefault(key, value)  # explicit keys win over merged ones
        return out

    def _merge(self, node: yaml.Node, path: Path_, merged: dict[Any, Any], line: int) -> None:
        """`<<: *anchor` (or a list of anchors): the mappings' keys, earlier ones first."""
        sources = node.value if isinstance(node, yaml.SequenceNode) else [node]
        for source in sources:
            if not isinstance(source, yaml.MappingNode):
                self.problems.append(
                    Problem(self.file, line, "'<<' must merge a mapping (`<<: *anchor`)")
                )
                continue
            own_lines, self.lines = self.lines, {}
            value = self.build(source, path)  # its lines are where the anchor is: not kept
            self.lines = own_lines
            for key, item in value.items():
                merged.setdefault(key, item)
                self.lines.setdefault((*path, key), line)
