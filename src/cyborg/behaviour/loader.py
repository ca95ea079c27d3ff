"""Load a behaviour file and its includes, validate everything, build the model.

Reading goes file by file (the root, then each include, depth first, in the
order written), state by state, so that one problem does not hide another;
`checks` then applies the rules that span states. The model is built only when
no problem was found; otherwise `BehaviourError` lists them all.
"""

from __future__ import annotations

from collections.abc import Sequence
from importlib import resources as package_resources
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from cyborg.behaviour.checks import check_all
from cyborg.behaviour.document import (
    EXTENSION_KEYS,
    EXTENSION_PREFIX,
    FRAGMENT_KEYS,
    ROOT_KEYS,
    STATE_KEYS,
    ExtensionDoc,
    FragmentDoc,
    LimitsDoc,
    RootDoc,
    StateDoc,
)
from cyborg.behaviour.extensions import apply_extensions
from cyborg.behaviour.groups import members
from cyborg.behaviour.model import Behaviour, Limits, SourceRef, StateSpec
from cyborg.behaviour.problems import BehaviourError, Problem
from cyborg.behaviour.raw import RawBehaviour, RawExtension, RawGroup, RawState
from cyborg.behaviour.shape_messages import shape_problems, yaml_kind
from cyborg.behaviour.yaml_source import LineTable, Path_, read_yaml
from cyborg.gc_pause import paused_gc

ADDED = "<added>"
"""How a fragment given with `fragments` (not by an include) is marked while it is read."""
MAX_FILE_BYTES = 20_000_000
"""Larger files are refused (a 1,000-state behaviour is about 0.3 MB)."""

_ONLY_IN_ROOT = {
    "initial": "only the root file names the initial state: move it there",
    "defaults": "only the root file has 'defaults': move them there",
}


def default_behaviour_path() -> Path:
    """The behaviour the demo runs: `cyborg/data/behaviours/default.yaml`."""
    return Path(str(package_resources.files("cyborg") / "data" / "behaviours" / "default.yaml"))


def load_behaviour(path: str | Path, fragments: Sequence[str | Path] = ()) -> Behaviour:
    """Read, validate and resolve a behaviour file; raises BehaviourError listing every problem.

    `fragments` are read after the file as if it included them (`cyborg demo --add
    greeter.yaml`): a module's fragment plugs into a behaviour without editing it."""
    return _load(Path(path), None, [Path(f) for f in fragments])


def load_behaviour_text(text: str, filename: str | Path = "<behaviour>") -> Behaviour:
    """Like load_behaviour, for text; includes are found relative to `filename`'s folder."""
    return _load(Path(filename), text, [])


def read_raw(
    path: Path, text: str | None = None, fragments: Sequence[Path] = ()
) -> tuple[RawBehaviour, list[Problem]]:
    """Everything read from the files and the problems found so far (for tools and tests)."""
    reader = _Reader(path)
    reader.read(path, text, stack=(), include_at=None)
    for fragment in fragments:
        reader.read(fragment, None, stack=(), include_at=(fragment, 0, ADDED))
    apply_extensions(reader.raw, reader.problems)
    return reader.raw, reader.problems


def _load(path: Path, text: str | None, fragments: list[Path]) -> Behaviour:
    with paused_gc():
        return _load_unpaused(path, text, fragments)


def _load_unpaused(path: Path, text: str | None, fragments: list[Path]) -> Behaviour:
    raw, problems = read_raw(path, text, fragments)
    problems.extend(check_all(raw))
    if problems:
        order = {file: index for index, file in enumerate(raw.files)}
        problems.sort(key=lambda p: (order.get(p.file, len(order)), p.line))
        raise BehaviourError(problems)
    return build_model(raw)


class _Reader:
    def __init__(self, root: Path) -> None:
        self.raw = RawBehaviour(root=root, initial=None, initial_line=1, defaults=None)
        self.problems: list[Problem] = []
        self._seen: set[Path] = set()
        self._stack_files: list[Path] = []
        """The files being read, root first: for the include-cycle message."""

    def _problem(self, file: Path, line: int, message: str, hint: str = "") -> None:
        self.problems.append(Problem(file, line, message, hint))

    def read(
        self,
        file: Path,
        text: str | None,
        stack: tuple[Path, ...],
        include_at: tuple[Path, int, str] | None,
    ) -> None:
        is_root = include_at is None
        key = _identity(file)
        if key in stack:
            assert include_at is not None
            chain = " -> ".join(p.name for p in (*self._stack_files, file))
            self._problem(
                include_at[0],
                include_at[1],
                f"include cycle: {chain}",
                f"remove the include of '{include_at[2]}'",
            )
            return
        if key in self._seen:
            return  # included twice (not a cycle): read once
        if text is None:
            text = self._read_text(file, include_at)
            if text is None:
                return
        self._seen.add(key)
        self.raw.files.append(file)
        self._stack_files.append(file)
        try:
            self._read_document(file, text, is_root, (*stack, key))
        finally:
            self._stack_files.pop()

    def _read_text(self, file: Path, include_at: tuple[Path, int, str] | None) -> str | None:
        where = include_at[:2] if include_at else (file, 0)
        try:
            if not file.is_file():
                if include_at is None:
                    message = "behaviour file not found"
                    if file.exists():
                        message = (
                            "not a file: give a behaviour file (or a folder to `cyborg check`)"
                        )
                    self._problem(file, 0, message)
                elif include_at[2] == ADDED:
                    what = "is not a file" if file.exists() else "not found"
                    self._problem(file, 0, f"added fragment {what}")
                elif file.exists():
                    self._problem(*where, f"include '{include_at[2]}' is not a file ({file})")
                else:
                    self._problem(
                        *where,
                        f"include '{include_at[2]}' not found (looked for {file})",
                        "paths are relative to the including file",
                    )
                return None
            size = file.stat().st_size
            if size > MAX_FILE_BYTES:
                self._problem(
                    where[0], where[1], f"{file} is too large for a behaviour file ({size} bytes)"
                )
                return None
            return file.read_text(encoding="utf-8")
        except (OSError, ValueError) as exc:  # ValueError: a NUL in the name, bad UTF-8
            self._problem(where[0], where[1], f"cannot read {file}: {exc}")
            return None

    def _read_document(self, file: Path, text: str, is_root: bool, stack: tuple[Path, ...]) -> None:
        document = read_yaml(text, file)
        self.problems.extend(document.problems)
        if document.problems:
            self.raw.shape_ok = False
        data = document.data
        if data is None:
            if not document.problems:
                hint = (
                    "a behaviour needs at least `initial:` and `states:`"
                    if is_root
                    else "add `states:` or remove the include"
                )
                self._problem(file, 1, "the file is empty", hint)
            self.raw.shape_ok = False
            return
        if not isinstance(data, dict):
            self._problem(
                file,
                document.lines.line_of(()),
                f"the file must be a mapping (with keys such as 'states'), not {yaml_kind(data)}",
            )
            self.raw.shape_ok = False
            return
        data = {
            key: value
            for key, value in data.items()
            if not (isinstance(key, str) and key.startswith(EXTENSION_PREFIX))
        }
        model: type[FragmentDoc] = RootDoc if is_root else FragmentDoc
        where = "the root file" if is_root else "an included file"
        try:
            top = model.model_validate(data)
        except ValidationError as exc:
            self.raw.shape_ok = False
            self.problems.extend(
                shape_problems(
                    exc,
                    file,
                    document.lines,
                    (),
                    where,
                    ROOT_KEYS if is_root else FRAGMENT_KEYS,
                    None if is_root else _ONLY_IN_ROOT,
                )
            )
            top = None
        if is_root:
            initial = data.get("initial")
            self.raw.initial = initial if isinstance(initial, str) else None
            self.raw.initial_line = document.lines.line_of(("initial",))
            if isinstance(top, RootDoc):
                self.raw.defaults = top.defaults
        states = data.get("states")
        if isinstance(states, dict):
            self._read_states(file, document.lines, states, ("states",), None)
        extend = data.get("extend")
        if isinstance(extend, dict):
            self._read_extensions(file, document.lines, extend)
        groups = data.get("groups")
        if isinstance(groups, dict):  # shapes are checked above; read the well-formed ones
            for name, listed in groups.items():
                if isinstance(listed, list) and all(isinstance(m, str) for m in listed):
                    group = RawGroup(str(name), file, document.lines, list(listed))
                    self.raw.groups.setdefault(str(name), []).append(group)
        includes = data.get("include")
        if isinstance(includes, list):
            for index, include in enumerate(includes):
                if isinstance(include, str):
                    line = document.lines.line_of(("include", index))
                    self.read(file.parent / include, None, stack, (file, line, include))

    def _read_extensions(self, file: Path, lines: LineTable, extend: dict[Any, Any]) -> None:
        for name, value in extend.items():
            if not isinstance(name, str):
                continue  # reported by the shape check (the key is not a string)
            path = ("extend", name)
            where = f"the extension of state '{name}'"
            if not isinstance(value, dict) or not value:
                self.raw.shape_ok = False
                self._problem(
                    file,
                    lines.line_of(path),
                    f"{where} must be a mapping with 'transitions' or 'resources', not "
                    f"{yaml_kind(value)}",
                    f"write `{name}: {{transitions: {{event: target}}}}`",
                )
                continue
            try:
                doc = ExtensionDoc.model_validate(value)
            except ValidationError as exc:
                self.raw.shape_ok = False
                self.problems.extend(shape_problems(exc, file, lines, path, where, EXTENSION_KEYS))
                continue
            self.raw.extensions.append(RawExtension(name, file, lines, doc))

    def _read_states(
        self,
        file: Path,
        lines: LineTable,
        states: dict[Any, Any],
        path: Path_,
        parent: str | None,
    ) -> list[str]:
        names: list[str] = []
        for name, value in states.items():
            state_path = (*path, name)
            line = lines.line_of(state_path)
            if not isinstance(name, str):
                continue  # reported by the shape check (the key is not a string)
            if value is None:
                value = {}  # `name:` alone: a leaf that waits for events
            first = self.raw.states.get(name)
            if first is not None:
                self.raw.shape_ok = False
                if first.file == file and first.path == state_path:
                    continue  # a duplicate key, reported by the YAML reader
                self._problem(
                    file,
                    line,
                    f"duplicate state name '{name}' (first defined at {first.file}:{first.line()})",
                    "state names are unique across all files: rename one",
                )
                continue
            where = f"state '{name}'"
            doc: StateDoc | None = None
            if not isinstance(value, dict):
                self.raw.shape_ok = False
                hint = (
                    f"write `{name}: {{action: {value}}}`"
                    if isinstance(value, str)
                    else f"write `{name}: {{action: ..., transitions: {{...}}}}`"
                )
                self._problem(
                    file,
                    line,
                    f"{where} must be a mapping of its keys, not {yaml_kind(value)}",
                    hint,
                )
            else:
                try:
                    doc = StateDoc.model_validate(value)
                except ValidationError as exc:
                    self.raw.shape_ok = False
                    self.problems.extend(
                        shape_problems(exc, file, lines, state_path, where, STATE_KEYS)
                    )
            state = RawState(name, file, lines, state_path, parent, doc)
            self.raw.states[name] = state
            names.append(name)
            children = value.get("states") if isinstance(value, dict) else None
            if isinstance(children, dict):
                state.children = self._read_states(
                    file, lines, children, (*state_path, "states"), name
                )
        return names


def _identity(file: Path) -> Path:
    try:
        return file.resolve()
    except (OSError, ValueError):
        return file.absolute()


def build_model(raw: RawBehaviour) -> Behaviour:
    """The resolved model of a raw behaviour that passed every check."""
    assert raw.initial is not None
    base = _apply_limits(Limits(), raw.defaults)
    specs: dict[str, StateSpec] = {}
    for state in raw.states.values():
        doc = state.doc
        assert doc is not None
        parent_limits = specs[state.parent].limits if state.parent else base
        specs[state.name] = StateSpec(
            name=state.name,
            kind=state.kind,
            action=doc.action.lstrip("/") if doc.action else None,
            transitions=dict(state.transitions),
            resources={
                resource: tuple(node.strip("/") for node in nodes)
                for resource, nodes in state.resources.items()
            },
            description=doc.description.strip(),
            limits=_apply_limits(parent_limits, doc.limits),
            parent=state.parent,
            children=tuple(state.children),
            initial=doc.initial,
            source=SourceRef(state.file, state.line()),
        )
    return Behaviour(
        initial=raw.initial,
        states=specs,
        source=raw.root,
        files=tuple(raw.files),
        groups={name: tuple(members(raw, name)) for name in raw.groups},
        warnings=tuple(raw.warnings),
    )


def _apply_limits(base: Limits, doc: LimitsDoc | None) -> Limits:
    if doc is None:
        return base
    values = {key: getattr(doc, key) for key in doc.model_fields_set}
    return Limits(
        server_timeout=values.get("server_timeout", base.server_timeout),
        preempt_timeout=values.get("preempt_timeout", base.preempt_timeout),
        max_duration=values.get("max_duration", base.max_duration),
    )
