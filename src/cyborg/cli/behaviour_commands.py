"""`cyborg check`, `cyborg graph` and `cyborg schema`: behaviour files from the command line."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cyborg.behaviour.loader import default_behaviour_path, load_behaviour, read_raw
from cyborg.behaviour.model import Behaviour
from cyborg.behaviour.problems import BehaviourError, Problem
from cyborg.behaviour.reach import added_entries, entry_warnings
from cyborg.behaviour.schema import json_schema
from cyborg.cli.output_files import guarded_output
from cyborg.cli.plugin_options import add_fragment_option
from cyborg.errors import CyborgError


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    check = subparsers.add_parser(
        "check",
        help="validate behaviour files",
        description="Validate behaviour files (and their includes); print every problem with "
        "its file, line and fix. Exit 0 when all are valid, 1 otherwise.",
    )
    check.add_argument(
        "files",
        nargs="*",
        type=Path,
        metavar="FILE",
        help="behaviour files or folders of them (default: the default behaviour)",
    )
    check.add_argument("--json", action="store_true", help="one JSON document on stdout")
    add_fragment_option(check)
    check.set_defaults(func=run_check)

    graph = subparsers.add_parser(
        "graph",
        help="draw a behaviour",
        description="Draw a behaviour: states, hierarchy, parallel regions, transitions "
        "labelled by event, resources. The format comes from OUT's suffix.",
    )
    graph.add_argument("file", nargs="?", type=Path, metavar="FILE", help="default: the default")
    graph.add_argument(
        "-o", "--output", required=True, type=Path, metavar="OUT", help=".svg, .png, .pdf or .dot"
    )
    graph.add_argument(
        "--force", action="store_true", help="replace OUT even if it is not an earlier output"
    )
    add_fragment_option(graph)
    graph.set_defaults(func=run_graph)

    schema = subparsers.add_parser(
        "schema",
        help="print the JSON Schema of behaviour files",
        description="The JSON Schema of behaviour files, for editors.",
    )
    schema.add_argument("-o", "--output", type=Path, metavar="FILE", help="default: stdout")
    schema.add_argument(
        "--fragment", action="store_true", help="the schema of an included file (no 'initial')"
    )
    schema.add_argument(
        "--force", action="store_true", help="replace OUT even if it is not an earlier output"
    )
    schema.set_defaults(func=run_schema)


def summary(behaviour: Behaviour, name: str | None = None) -> str:
    """e.g. 'default.yaml: valid: 12 states (11 leaves), 45 transitions, 1 include'."""
    states = behaviour.states.values()
    leaves = sum(1 for s in states if s.kind == "leaf")
    transitions = sum(len(s.transitions) for s in states)
    includes = len(behaviour.files) - 1
    if name is None:
        name = behaviour.source.name if behaviour.source else "behaviour"
    leaves_text = f" ({leaves} leaves)" if leaves != len(behaviour.states) else ""
    return (
        f"{name}: valid: {len(behaviour.states)} states{leaves_text}, {transitions} transitions, "
        f"{includes} include{'' if includes == 1 else 's'}"
    )


def invalid_summary(problems: Sequence[Problem], root: Path, given: bool) -> str:
    """'bad.yaml: invalid: 3 problems': named by the files that have the problems (a fragment
    given with `--add` is to blame, not the behaviour it was added to)."""
    files = list(dict.fromkeys(str(p.file) for p in problems))
    count = len(problems)
    text = f"{', '.join(files)}: invalid: {count} problem{'s' * (count != 1)}"
    if str(root) not in files:
        text += f" (checked with {root if given else 'the default behaviour'})"
    return text


def _expand(paths: list[Path]) -> list[Path]:
    if not paths:
        return [default_behaviour_path()]
    files: list[Path] = []
    for path in paths:
        if path.is_dir():
            found = sorted(p for p in path.iterdir() if p.suffix in (".yaml", ".yml"))
            if not found:
                raise CyborgError(f"no .yaml files in folder '{path}'")
            files.extend(_roots(found))
        else:
            files.append(path)
    return files


def _roots(files: list[Path]) -> list[Path]:
    """The files of a folder that no other file of it includes: its fragments are checked
    with the files that include them, not as behaviours of their own."""
    included: set[Path] = set()
    for file in files:
        raw, _ = read_raw(file)
        included.update(p.resolve() for p in raw.files[1:])
    return [f for f in files if f.resolve() not in included]


def run_check(args: argparse.Namespace) -> int:
    results: list[dict[str, Any]] = []
    failed = False
    for file in _expand(args.files):
        name = None if not args.files else str(file)  # as the user gave it
        try:
            behaviour = load_behaviour(file, args.add)
        except BehaviourError as exc:
            failed = True
            results.append({"file": str(file), "valid": False, "problems": exc.problems})
            if not args.json:
                for problem in exc.problems:
                    print(problem, file=sys.stderr)
                print(invalid_summary(exc.problems, file, given=bool(args.files)), file=sys.stderr)
            continue
        entries = added_entries(behaviour, args.add)
        results.append(
            {
                "file": str(file),
                "valid": True,
                "summary": summary(behaviour, name),
                "reached_from": {e.state: list(e.sources) for e in entries},
                "warnings": [
                    str(w) for w in (*behaviour.warnings, *entry_warnings(entries, behaviour))
                ],
            }
        )
        if not args.json:
            print(summary(behaviour, name))
            for entry in entries:
                print(entry)
            for warning in (*behaviour.warnings, *entry_warnings(entries, behaviour)):
                print(f"warning: {warning}", file=sys.stderr)
    if args.json:
        for result in results:
            if not result["valid"]:
                result["problems"] = [
                    {"file": str(p.file), "line": p.line, "message": p.message, "hint": p.hint}
                    for p in result["problems"]
                ]
        print(json.dumps({"valid": not failed, "files": results}, indent=2))
    return 1 if failed else 0


def run_graph(args: argparse.Namespace) -> int:
    from cyborg.controller.graph import behaviour_to_dot, render  # graphviz only when drawing

    source = args.file or default_behaviour_path()
    guarded_output(args.output, args.output.suffix[1:].lower(), args, [source, *args.add])
    behaviour = load_behaviour(source, args.add)
    out = render(behaviour_to_dot(behaviour), args.output)
    print(f"wrote {out}")
    return 0


def run_schema(args: argparse.Namespace) -> int:
    text = json.dumps(json_schema(fragment=args.fragment), indent=2) + "\n"
    if args.output is None:
        sys.stdout.write(text)
        return 0
    guarded_output(args.output, "schema", args)
    try:
        args.output.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise CyborgError(f"cannot write '{args.output}': {exc.strerror}") from exc
    print(f"wrote {args.output}")
    return 0
