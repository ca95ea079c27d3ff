"""Build a bridge for a running system: find its behaviour, map, emotions and base.

Tolerant on purpose: it takes an `EmbeddedSystem`, a launcher that holds one
(as `.system`), or a bare node, and uses whatever of the controller, the
simulator and the configuration it can find; what it cannot find it loads from
the files the system would use (the default behaviour and map).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cyborg.node.api import Node
from cyborg.tools.bridge import Bridge

BRIDGE_NODE = "cyborg_dashboard"


def find_system(target: Any) -> Any:
    """The EmbeddedSystem in `target` (itself, `.system`, `.embedded`), or None."""
    for candidate in (target, getattr(target, "system", None), getattr(target, "embedded", None)):
        if candidate is not None and hasattr(candidate, "node") and hasattr(candidate, "loop"):
            return candidate
    return None


def _modules(target: Any) -> list[Any]:
    """Module objects a launcher keeps (a dict or list attribute), for duck-typed lookups."""
    found: list[Any] = []
    for attr in ("modules", "started", "objects", "running"):
        value = getattr(target, attr, None)
        if isinstance(value, dict):
            found.extend(value.values())
        elif isinstance(value, list | tuple):
            found.extend(value)
    for attr in ("controller", "base", "simulator"):
        value = getattr(target, attr, None)
        if value is not None:
            found.append(value)
    return found


def load_behaviour_or_error(
    path: str | Path | None, fragments: Sequence[str | Path] = ()
) -> tuple[Any, str]:
    """(behaviour, "") or (None, the loader's message listing every problem)."""
    from cyborg.behaviour.loader import default_behaviour_path, load_behaviour
    from cyborg.errors import CyborgError

    try:
        return load_behaviour(path or default_behaviour_path(), fragments), ""
    except CyborgError as exc:
        return None, str(exc)
    except OSError as exc:
        return None, f"cannot read behaviour {path}: {exc.strerror}"


def emotion_table(path: str | Path | None = None) -> dict[str, tuple[float, float, float]]:
    from cyborg.emotion.table import load_config

    config = load_config(path)
    return {e.name: e.pad.as_tuple() for e in config.emotions}


def make_bridge(
    node: Node,
    target: Any = None,
    *,
    behaviour_path: str | Path | None = None,
    map_path: str | Path | None = None,
) -> Bridge:
    from cyborg.launch.config import default_map_path
    from cyborg.maps.geometry import map_geometry
    from cyborg.maps.map_files import load_map

    modules = _modules(target) if target is not None else []
    config = getattr(target, "config", None)
    behaviour = next((m.behaviour for m in modules if _is_controller(m)), None)
    error = ""
    if behaviour is None:
        behaviour, error = load_behaviour_or_error(
            behaviour_path or getattr(config, "behaviour_path", None),
            () if behaviour_path else getattr(config, "fragments", ()),
        )
    base = next((m for m in modules if hasattr(m, "route") and hasattr(m, "map")), None)
    arnl_map = getattr(base, "map", None)
    geometry = None
    if arnl_map is None:
        path = map_path or getattr(config, "map_path", None) or default_map_path()
        try:
            arnl_map = load_map(path)
        except Exception as exc:  # a broken map must not keep the rest from showing
            node.log.warning("no map for the dashboard: %s", exc)
    if arnl_map is not None:
        geometry = map_geometry(arnl_map)
    route_provider = (lambda: base.route) if base is not None else None
    return Bridge(
        node,
        behaviour=behaviour,
        behaviour_error=error,
        geometry=geometry,
        emotions=emotion_table(),
        route_provider=route_provider,
        arnl_map=arnl_map,
    )


def _is_controller(module: Any) -> bool:
    return hasattr(module, "behaviour") and hasattr(module, "active_leaves")
