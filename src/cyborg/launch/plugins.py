"""A user's own module, started next to the catalog's: `--plugin NODE=TARGET`.

TARGET is `package.module:function` (importable) or `path/to/file.py:function`;
the function is called with the module's node (the node API, embedded or ROS:
the same code runs on both) and returns the module object, which is kept alive:

    def start(node: Node) -> Greeter:
        return Greeter(node)

Its states come from a behaviour fragment given with `--add FILE`.
"""

from __future__ import annotations

import importlib
import importlib.util
import inspect
import re
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from cyborg.errors import CyborgError
from cyborg.launch.catalog import MODULES, ModuleSpec
from cyborg.launch.config import SystemConfig
from cyborg.node.api import Node

NODE_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
_MODULE_PATH = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$")


def parse_plugin(text: str) -> ModuleSpec:
    """`NODE=TARGET` as a module spec; every mistake is a CyborgError naming it."""
    node_name, sep, target = text.partition("=")
    node_name, target = node_name.strip(), target.strip()
    if not sep or not node_name or not target:
        raise CyborgError(f"--plugin {text!r}: write NODE=TARGET, e.g. cyborg_waver=waver.py:start")
    if not NODE_NAME.match(node_name):
        raise CyborgError(
            f"--plugin {text!r}: node name {node_name!r} must be letters, digits and '_', "
            "starting with a letter"
        )
    if node_name in {spec.node_name for spec in MODULES.values()} or node_name in MODULES:
        raise CyborgError(f"--plugin {text!r}: {node_name!r} is a module of the system already")
    start = load_start(target)

    def start_plugin(node: Node, config: SystemConfig) -> Any:
        return start(node)

    return ModuleSpec(node_name, node_name, start_plugin, f"plugin {target}")


def parse_plugins(texts: Iterable[str] | None) -> list[ModuleSpec]:
    plugins = [parse_plugin(text) for text in texts or ()]
    names = [p.node_name for p in plugins]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise CyborgError(f"--plugin: node {', '.join(twice)} given twice")
    return plugins


def load_start(target: str) -> Callable[[Node], Any]:
    """The function named by `package.module:function` or `file.py:function`."""
    where, sep, attribute = target.rpartition(":")
    if not sep or not where or not attribute.isidentifier():
        raise CyborgError(
            f"plugin {target!r}: name the function too, as module:function or file.py:function"
        )
    module = _import_file(Path(where)) if where.endswith(".py") else _import_module(where)
    function = getattr(module, attribute, None)
    if function is None:
        raise CyborgError(f"plugin {target!r}: {where} has no {attribute!r}")
    if not callable(function):
        raise CyborgError(f"plugin {target!r}: {attribute!r} is not a function")
    try:
        inspect.signature(function).bind(None)
    except TypeError as exc:
        raise CyborgError(
            f"plugin {target!r}: {attribute} must take one argument, the node ({exc})"
        ) from exc
    except ValueError:  # a builtin without a signature: let the call decide
        pass
    return function


def _import_module(name: str) -> Any:
    if not _MODULE_PATH.match(name):
        raise CyborgError(f"plugin module {name!r} is not a Python module path or a .py file")
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name and name.startswith(exc.name):
            raise CyborgError(f"plugin module {name!r} not found (on sys.path)") from exc
        raise CyborgError(f"plugin module {name!r} failed to import: {exc}") from exc
    except Exception as exc:
        raise CyborgError(f"plugin module {name!r} failed to import: {_describe(exc)}") from exc


def _import_file(path: Path) -> Any:
    if not path.is_file():
        raise CyborgError(
            f"plugin file {path} " + ("is not a file" if path.exists() else "not found")
        )
    name = f"cyborg_plugin_{re.sub(r'[^A-Za-z0-9_]', '_', str(path.resolve()))}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise CyborgError(f"plugin file {path} cannot be imported")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except Exception as exc:
        del sys.modules[name]
        raise CyborgError(f"plugin file {path} failed to import: {_describe(exc)}") from exc
    return module


def _describe(exc: BaseException) -> str:
    if isinstance(exc, SyntaxError):
        return f"{exc.msg} at line {exc.lineno}"
    return f"{type(exc).__name__}: {exc}"
