"""The places file beside a map_server map: what its image cannot hold.

`<stem>.places.yaml` next to `<stem>.yaml` keeps an ARNL map's goals, docks,
forbidden areas and lines (metres and degrees, as `cyborg places` speaks) and its
header lines (display name, map info), so that ARNL -> map_server -> ARNL keeps
them. It is read whenever the YAML map is loaded.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import yaml

from cyborg.maps.arnl_map import ArnlMap, Cairn, MapError
from cyborg.nesting import MAX_DEPTH, yaml_too_deep

SUFFIX = ".places.yaml"
_DERIVED = frozenset({"MinPos", "MaxPos", "NumPoints", "LineMinPos", "LineMaxPos", "NumLines"})


def places_path(map_yaml: str | Path) -> Path:
    """Where the places file of the map_server map `map_yaml` is."""
    path = Path(map_yaml)
    return path.with_name(path.stem + SUFFIX)


def _m(mm: float) -> float:
    return round(mm / 1000.0, 6) + 0.0


def _mm(m: float) -> float:
    return round(m * 1000.0, 3) + 0.0


def _entry(cairn: Cairn) -> dict[str, Any]:
    entry: dict[str, Any] = {
        "type": cairn.type,
        "label": cairn.label,
        "x": _m(cairn.x),
        "y": _m(cairn.y),
        "theta": cairn.theta,
    }
    if cairn.extra is not None:
        entry["extra"] = [_m(v) for v in cairn.extra]
    if cairn.description is not None:
        entry["description"] = cairn.description
    if cairn.internal_name:
        entry["internal_name"] = cairn.internal_name
    if cairn.icon != "ICON":
        entry["icon"] = cairn.icon
    return entry


def write_places(amap: ArnlMap, path: Path) -> int:
    """Write the map's objects and header to `path`; the number of objects. With none
    (and no header worth keeping) an old file there is removed, so it is not read back."""
    header = [[k, v] for k, v in amap.header if k not in _DERIVED and k != "Resolution"]
    if not amap.cairns and not header:
        path.unlink(missing_ok=True)
        return 0
    doc = {
        "source": Path(amap.filename).name,
        "header": header,
        "cairns": [_entry(c) for c in amap.cairns],
    }
    text = (
        "# What the image of this map_server map cannot hold: goals, forbidden areas and\n"
        "# lines (metres, degrees), ARNL header lines. cyborg reads it with the map.\n"
        + yaml.safe_dump(
            doc, sort_keys=False, allow_unicode=True, width=100, default_flow_style=None
        )
    )
    path.write_text(text, encoding="utf-8")
    return len(amap.cairns)


def _number(entry: dict[str, Any], key: str, where: str, name: str) -> float:
    value = entry.get(key, 0.0)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise MapError(f"{where}: '{key}' must be a finite number, got {value!r}", name)
    return float(value)


def _cairn(entry: Any, index: int, name: str) -> Cairn:
    where = f"cairn {index + 1}"
    if not isinstance(entry, dict) or not isinstance(entry.get("type"), str):
        raise MapError(f"{where}: must be a mapping with a 'type' (Goal, ForbiddenArea, ...)", name)
    extra = entry.get("extra")
    if extra is not None:
        if not isinstance(extra, list) or len(extra) != 4:
            raise MapError(f"{where}: 'extra' must be [x1, y1, x2, y2] in metres", name)
        values = {f"extra[{i}]": v for i, v in enumerate(extra)}
        extra = tuple(_mm(_number(values, k, where, name)) for k in values)
    description = entry.get("description")
    return Cairn(
        entry["type"],
        _mm(_number(entry, "x", where, name)),
        _mm(_number(entry, "y", where, name)),
        _number(entry, "theta", where, name),
        str(entry.get("internal_name", "")),
        str(entry.get("icon", "ICON")),
        str(entry.get("label", "")),
        extra,
        None if description is None else str(description),
    )


def read_places(
    path: Path, header: list[tuple[str, str]]
) -> tuple[list[tuple[str, str]], list[Cairn]]:
    """`header` plus the places file's header lines, and its objects; MapError names
    the file and the entry."""
    name = str(path)
    try:
        text = path.read_text(encoding="utf-8")
        deep = yaml_too_deep(text)
        if deep is not None:
            raise MapError(f"nested deeper than {MAX_DEPTH} levels: not a places file", name, deep)
        doc = yaml.safe_load(text)
    except OSError as exc:
        raise MapError(f"cannot read places file: {exc.strerror or exc}", name) from exc
    except UnicodeDecodeError:
        raise MapError("is not UTF-8 text", name) from None
    except yaml.MarkedYAMLError as exc:
        line = exc.problem_mark.line + 1 if exc.problem_mark is not None else None
        raise MapError(f"not valid YAML: {exc.problem or exc}", name, line) from None
    except yaml.YAMLError as exc:
        raise MapError(f"not valid YAML: {exc}", name) from None
    if doc is None:
        return header, []
    if not isinstance(doc, dict) or not isinstance(doc.get("cairns", []), list):
        raise MapError("a places file is a mapping with a 'cairns' list", name)
    extra_header = doc.get("header") or []
    if not isinstance(extra_header, list) or not all(
        isinstance(h, list) and len(h) == 2 for h in extra_header
    ):
        raise MapError("'header' must be a list of [key, value] pairs", name)
    cairns = [_cairn(entry, i, name) for i, entry in enumerate(doc.get("cairns") or [])]
    return [*header, *((str(k), str(v)) for k, v in extra_header)], cairns
