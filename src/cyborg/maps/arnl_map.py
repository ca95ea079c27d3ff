"""ARNL `.map` files (MobileRobots/Omron ARIA format): read and write.

A map is an intro line (`2D-Map`, `2D-Map-Ex`, `2D-Map-Ex2`), header lines
`Key: values` (kept in order, unknown keys included), `Cairn:` objects (goals,
forbidden lines and areas, custom types) and data sections: `LINES`
(`x1 y1 x2 y2`), `DATA` (`x y`) and, in the extended formats, sensor sections
such as `SONAR_DATA` or `SONAR_LINES`. Coordinates are millimetres, angles degrees.
Header counts are informative only: the data is counted (a disagreement is kept
as a warning in `ArnlMap.warnings`). Points are parsed with numpy so a
100,000-point map loads in a few tens of milliseconds.

Files are UTF-8 (a byte-order mark is allowed); a file that is not valid UTF-8
is read as Windows-1252 (Mapper3 runs on Windows), failing that as Latin-1.
Coordinates beyond `MAX_COORDINATE_MM` (10 km) from the origin are skipped with
a warning: no building is that large, and such values would make any grid absurd.
"""

from __future__ import annotations

import math
import re
import stat
import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import numpy.typing as npt

from cyborg.errors import CyborgError
from cyborg.maps.cairn_words import split_words

MAGICS = ("2D-Map", "2D-Map-Ex", "2D-Map-Ex2")
GOAL_TYPES = ("Goal", "GoalWithHeading", "RobotHome", "Dock")
FORBIDDEN_LINE = "ForbiddenLine"
FORBIDDEN_AREA = "ForbiddenArea"
# header keys whose values the writer recomputes from the data
_DERIVED_KEYS = frozenset({"MinPos", "MaxPos", "NumPoints", "LineMinPos", "LineMaxPos", "NumLines"})
_SECTION_RE = re.compile(r"^(?:([A-Za-z][A-Za-z0-9]*)_)?(DATA|LINES)$")
_KEY_RE = re.compile(r"^([A-Za-z][A-Za-z0-9_.\-]*):(.*)$")

MAX_COORDINATE_MM = 1e7
"""Coordinates (mm) beyond this distance from the origin on either axis (10 km) are
skipped with a warning; not-a-number and infinite values are refused."""
MAX_MAP_BYTES = 200_000_000
"""The largest map file read (a 1,000,000-point map is about 13 MB)."""

FloatArray = npt.NDArray[np.float64]


class MapError(CyborgError):
    """A map file that cannot be read: names the file and the line."""

    def __init__(self, message: str, filename: str = "<map>", line: int | None = None) -> None:
        self.filename = filename
        self.line = line
        where = filename if line is None else f"{filename}:{line}"
        super().__init__(f"{where}: {message}")


@dataclass(frozen=True, slots=True)
class Cairn:
    """A map object. Position in mm, theta in degrees; `extra` holds the
    `x1 y1 x2 y2` pair of lines and areas (mm), None for point objects."""

    type: str
    x: float
    y: float
    theta: float
    internal_name: str = ""
    icon: str = "ICON"
    label: str = ""
    extra: tuple[float, ...] | None = None
    description: str | None = None

    @property
    def is_goal(self) -> bool:
        return self.type in GOAL_TYPES

    def area_corners(self) -> list[tuple[float, float]]:
        """A ForbiddenArea's four corners (mm): the rectangle of `extra`,
        rotated by `theta` degrees about the map origin."""
        if self.extra is None or len(self.extra) != 4:
            return []
        x1, y1, x2, y2 = self.extra
        c, s = math.cos(math.radians(self.theta)), math.sin(math.radians(self.theta))
        return [(c * x - s * y, s * x + c * y) for x, y in ((x1, y1), (x2, y1), (x2, y2), (x1, y2))]


@dataclass(slots=True)
class ArnlMap:
    """A parsed map; `header` keeps every `Key: value` line (except Cairns) in order."""

    magic: str = "2D-Map"
    header: list[tuple[str, str]] = field(default_factory=list)
    points: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))
    lines: FloatArray = field(default_factory=lambda: np.zeros((0, 4)))
    cairns: list[Cairn] = field(default_factory=list)
    sensor_points: dict[str, FloatArray] = field(default_factory=dict)
    """Extra point sections of the extended formats, e.g. {'SONAR': array}."""
    sensor_lines: dict[str, FloatArray] = field(default_factory=dict)
    filename: str = "<map>"
    warnings: list[str] = field(default_factory=list)
    """Problems the reader survived (`file:line: ...`), for `cyborg map info` to show."""

    def header_value(self, key: str) -> str | None:
        for k, v in self.header:
            if k == key:
                return v
        return None

    def goals(self) -> list[Cairn]:
        return [c for c in self.cairns if c.is_goal]

    def forbidden_lines(self) -> list[Cairn]:
        return [c for c in self.cairns if c.type == FORBIDDEN_LINE and c.extra is not None]

    def forbidden_areas(self) -> list[Cairn]:
        return [c for c in self.cairns if c.type == FORBIDDEN_AREA and c.extra is not None]

    def goal(self, name: str) -> Cairn:
        """The goal labelled `name` (case-insensitive); MapError lists the known ones."""
        wanted = name.strip().lower()
        for cairn in self.goals():
            if cairn.label.lower() == wanted:
                return cairn
        known = ", ".join(sorted(c.label for c in self.goals())) or "none"
        raise MapError(f"no goal named {name!r} (goals: {known})", self.filename)

    def bounds(self) -> tuple[float, float, float, float]:
        """(min_x, min_y, max_x, max_y) in mm over points, lines and cairns."""
        xs: list[float] = []
        ys: list[float] = []
        if len(self.points):
            xs += [float(self.points[:, 0].min()), float(self.points[:, 0].max())]
            ys += [float(self.points[:, 1].min()), float(self.points[:, 1].max())]
        if len(self.lines):
            xs += [float(self.lines[:, [0, 2]].min()), float(self.lines[:, [0, 2]].max())]
            ys += [float(self.lines[:, [1, 3]].min()), float(self.lines[:, [1, 3]].max())]
        for c in self.cairns:
            xs.append(c.x)
            ys.append(c.y)
            for cx, cy in c.area_corners() if c.type == FORBIDDEN_AREA else []:
                xs.append(cx)
                ys.append(cy)
        if not xs:
            return (0.0, 0.0, 0.0, 0.0)
        return (min(xs), min(ys), max(xs), max(ys))


# ---------------------------------------------------------------------------
# reading


def read_map(path: str | Path) -> ArnlMap:
    """Read an ARNL map file; MapError (a CyborgError) on any problem."""
    path = Path(path)
    name = str(path)
    try:
        info = path.stat()
        if stat.S_ISDIR(info.st_mode):
            raise MapError("is a folder, not a map file", name)
        if not stat.S_ISREG(info.st_mode):
            raise MapError("not a regular file (a device, pipe or socket?)", name)
        if info.st_size > MAX_MAP_BYTES:
            raise MapError(_too_big(info.st_size), name)
        with path.open("rb") as handle:
            data = handle.read(MAX_MAP_BYTES + 1)  # the file may grow after stat
    except OSError as exc:
        raise MapError(f"cannot read map: {exc.strerror or exc}", name) from exc
    if len(data) > MAX_MAP_BYTES:
        raise MapError(_too_big(len(data)), name)
    text, note = decode_map_bytes(data)
    result = parse_map(text, name)
    if note:
        result.warnings.insert(0, f"{name}: {note}")
    return result


def _too_big(size: int) -> str:
    return (
        f"file is {size / 1e6:,.0f} MB, more than the {MAX_MAP_BYTES / 1e6:,.0f} MB a map may have"
    )


def decode_map_bytes(data: bytes) -> tuple[str, str | None]:
    """The text of a map file and a note when it was not UTF-8. UTF-8 is decoded
    strictly (a byte-order mark is dropped); otherwise the whole file is read as
    Windows-1252, or as Latin-1 (which accepts any byte) if that fails too."""
    try:
        return data.decode("utf-8-sig"), None
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        where = f"byte 0x{data[exc.start]:02x} on line {line}"
    for codec, label in (("cp1252", "Windows-1252"), ("latin-1", "Latin-1")):
        try:
            return data.decode(codec), f"not valid UTF-8 ({where}): read as {label}"
        except UnicodeDecodeError:
            continue
    raise AssertionError("latin-1 decodes any bytes")  # pragma: no cover


def _number(token: str, what: str, filename: str, lineno: int) -> float:
    try:
        value = float(token)
    except ValueError:
        raise MapError(f"{what}: {token!r} is not a number", filename, lineno) from None
    if not math.isfinite(value):
        raise MapError(f"{what}: {token!r} is not a finite number", filename, lineno)
    return value


def parse_cairn(value: str, filename: str = "<map>", lineno: int = 0) -> Cairn:
    """Parse the part after `Cairn:`: Type X Y Theta "Name" Icon "Label" [x1 y1 x2 y2] ["desc"]."""
    try:
        tokens = split_words(value)  # shlex.split's words, in linear time
    except ValueError as exc:
        raise MapError(f"Cairn: {exc}", filename, lineno) from None
    if len(tokens) < 7:
        raise MapError(
            'Cairn needs at least: Type X Y Theta "InternalName" ICON "Label"', filename, lineno
        )
    kind = tokens[0]
    x, y, theta = (_number(t, "Cairn", filename, lineno) for t in tokens[1:4])
    name, icon, label = tokens[4], tokens[5], tokens[6]
    rest = tokens[7:]
    extra: tuple[float, ...] | None = None
    description: str | None = None
    count = 0
    while count < len(rest) and count <= 4 and _is_number(rest[count]):
        count += 1  # more than 4 is an error: no need to read a million of them
    numbers = [_number(t, "Cairn", filename, lineno) for t in rest[:count]]
    rest = rest[count:]
    if numbers:
        if len(numbers) != 4:
            raise MapError(
                f"Cairn {kind}: expected 4 region numbers x1 y1 x2 y2, got "
                f"{'more than 4' if count > 4 else count}",
                filename,
                lineno,
            )
        extra = tuple(numbers)
    if kind in (FORBIDDEN_LINE, FORBIDDEN_AREA) and extra is None:
        raise MapError(f"Cairn {kind} needs its x1 y1 x2 y2", filename, lineno)
    if rest:
        description = " ".join(rest)
    return Cairn(kind, x, y, theta, name, icon, label, extra, description)


def _is_number(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def parse_map(text: str, filename: str = "<map>") -> ArnlMap:
    """Parse map text. Blank lines are ignored; everything else must make sense."""
    if text.startswith("\ufeff"):  # a byte-order mark, as some Windows editors write
        text = text[1:]
    lines = text.splitlines()
    index = 0
    while index < len(lines) and not lines[index].strip():
        index += 1
    if index == len(lines):
        raise MapError("empty map file", filename, 1)
    magic = lines[index].strip()
    if magic not in MAGICS:
        raise MapError(
            f"not an ARNL map: first line is {magic[:40]!r}, expected one of {', '.join(MAGICS)}",
            filename,
            index + 1,
        )
    result = ArnlMap(magic=magic, filename=filename)
    index += 1
    # metadata section: until the first data section intro
    while index < len(lines):
        raw = lines[index].strip()
        if not raw:
            index += 1
            continue
        if _SECTION_RE.match(raw):
            break
        match = _KEY_RE.match(raw)
        if match is None:
            raise MapError(
                f"expected 'Key: values' or a section, got {raw[:60]!r}", filename, index + 1
            )
        key, value = match.group(1), match.group(2).strip()
        if key == "Cairn":
            cairn = parse_cairn(value, filename, index + 1)
            if _within_bounds(cairn.x, cairn.y, *(cairn.extra or ())):
                result.cairns.append(cairn)
            else:
                result.warnings.append(
                    f"{filename}:{index + 1}: Cairn {cairn.type} {cairn.label!r} lies beyond"
                    f" {_BOUND_TEXT}: skipped"
                )
        else:
            result.header.append((key, value))
        index += 1
    # data sections
    rows_read = {"DATA": 0, "LINES": 0}  # rows of the main sections, skipped ones included
    while index < len(lines):  # at a section's name: the header ended at one, rows end at one
        raw = lines[index].strip()
        section = _SECTION_RE.match(raw)
        assert section is not None
        sensor, kind = section.group(1), section.group(2)
        start = index + 1
        end = start
        while end < len(lines) and not _is_section(lines[end]):
            end += 1
        width = 2 if kind == "DATA" else 4
        data, skipped = _parse_rows(lines, start, end, width, raw, filename)
        if skipped:
            result.warnings.append(_skipped_warning(raw, skipped, filename))
        if sensor is None:
            rows_read[kind] += len(data) + len(skipped)
            if kind == "DATA":
                result.points = np.concatenate([result.points, data])
            else:
                result.lines = np.concatenate([result.lines, data])
        else:
            target = result.sensor_points if kind == "DATA" else result.sensor_lines
            previous = target.get(sensor)
            target[sensor] = data if previous is None else np.concatenate([previous, data])
        index = end
    for key, kind, what in (("NumPoints", "DATA", "points"), ("NumLines", "LINES", "lines")):
        stated = _header_count(result.header_value(key))
        if stated is not None and stated != rows_read[kind]:
            result.warnings.append(
                f"{filename}: header says {key} {stated} but the {kind} section has"
                f" {rows_read[kind]} {what} (a truncated or hand-edited file?)"
            )
    return result


_BOUND_TEXT = f"the coordinate bound of +-{MAX_COORDINATE_MM:.0f} mm (10 km)"


def _within_bounds(*values: float) -> bool:
    return all(abs(v) <= MAX_COORDINATE_MM for v in values)


def _skipped_warning(section: str, skipped: list[int], filename: str) -> str:
    shown = ", ".join(map(str, skipped[:5])) + (
        f" and {len(skipped) - 5} more" if len(skipped) > 5 else ""
    )
    rows = "row" if len(skipped) == 1 else "rows"
    return (
        f"{filename}:{skipped[0]}: {section}: {len(skipped)} {rows} beyond {_BOUND_TEXT}"
        f" skipped (line {shown})"
    )


def _header_count(value: str | None) -> int | None:
    if not value:
        return None
    try:
        return int(value.split()[0])
    except ValueError:
        return None


def _is_section(line: str) -> bool:
    text = line.strip()
    return text[:1].isalpha() and _SECTION_RE.match(text) is not None


def _parse_rows(
    lines: list[str], start: int, end: int, width: int, section: str, filename: str
) -> tuple[FloatArray, list[int]]:
    """The rows of a data section and the (1-based) line numbers of the rows skipped
    for lying beyond MAX_COORDINATE_MM."""
    if start >= end:
        return np.zeros((0, width)), []
    try:  # numpy's C parser; on any problem the slow path below finds the line
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data" on blank sections
            arr = np.loadtxt(lines[start:end], dtype=np.float64, comments=None, ndmin=2)
        if arr.size == 0:
            return np.zeros((0, width)), []
        # min/max are NaN when any value is, so this also sends NaN to the slow path
        if (
            arr.shape[1] == width
            and arr.min() >= -MAX_COORDINATE_MM
            and arr.max() <= MAX_COORDINATE_MM
        ):
            return arr, []
    except ValueError:
        pass
    # slow path: name the first bad line, drop rows out of bounds
    kept: list[list[float]] = []
    skipped: list[int] = []
    for i in range(start, end):
        tokens = lines[i].split()
        if not tokens:
            continue
        if len(tokens) != width:
            raise MapError(
                f"{section}: expected {width} numbers, got {len(tokens)}"
                f" in {' '.join(tokens)[:60]!r}",
                filename,
                i + 1,
            )
        row = [_number(token, section, filename, i + 1) for token in tokens]
        if _within_bounds(*row):
            kept.append(row)
        else:
            skipped.append(i + 1)
    return np.array(kept, dtype=np.float64).reshape(-1, width), skipped


# ---------------------------------------------------------------------------
# writing


def _fmt(value: float) -> str:
    if float(value).is_integer():
        return str(int(value))
    return repr(float(value))


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def format_cairn(cairn: Cairn) -> str:
    parts = [
        "Cairn:",
        cairn.type,
        _fmt(cairn.x),
        _fmt(cairn.y),
        _fmt(cairn.theta),
        _quote(cairn.internal_name),
        cairn.icon or "ICON",
        _quote(cairn.label),
    ]
    if cairn.extra is not None:
        parts += [_fmt(v) for v in cairn.extra]
    if cairn.description is not None:
        parts.append(_quote(cairn.description))
    return " ".join(parts)


def _rows(arr: FloatArray) -> Iterable[str]:
    if len(arr) and np.all(np.mod(arr, 1.0) == 0.0):
        ints = arr.astype(np.int64)
        return (" ".join(map(str, row)) for row in ints.tolist())
    return (" ".join(_fmt(v) for v in row) for row in arr.tolist())


def _min_max(arr: FloatArray, pairs: bool) -> tuple[str, str]:
    xy = arr.reshape(-1, 2) if pairs else arr
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    return f"{_fmt(lo[0])} {_fmt(lo[1])}", f"{_fmt(hi[0])} {_fmt(hi[1])}"


def format_map(amap: ArnlMap) -> str:
    """The map as ARNL text; counts and extents are recomputed from the data."""
    out = [amap.magic]
    derived: dict[str, str] = {"NumPoints": str(len(amap.points)), "NumLines": str(len(amap.lines))}
    if len(amap.points):
        derived["MinPos"], derived["MaxPos"] = _min_max(amap.points, False)
    if len(amap.lines):
        derived["LineMinPos"], derived["LineMaxPos"] = _min_max(amap.lines, True)
    written: set[str] = set()
    for key, value in amap.header:
        if key in _DERIVED_KEYS:
            if key in derived and key not in written:
                out.append(f"{key}: {derived[key]}")
                written.add(key)
            continue
        out.append(f"{key}: {value}" if value else f"{key}:")
    for key in ("MinPos", "MaxPos", "NumPoints", "LineMinPos", "LineMaxPos", "NumLines"):
        if key in derived and key not in written:
            out.append(f"{key}: {derived[key]}")
    out += [format_cairn(c) for c in amap.cairns]
    if len(amap.lines):
        out.append("LINES")
        out.extend(_rows(amap.lines))
    for sensor, arr in amap.sensor_lines.items():
        out.append(f"{sensor}_LINES")
        out.extend(_rows(arr))
    out.append("DATA")
    out.extend(_rows(amap.points))
    for sensor, arr in amap.sensor_points.items():
        out.append(f"{sensor}_DATA")
        out.extend(_rows(arr))
    return "\n".join(out) + "\n"


def write_map(amap: ArnlMap, path: str | Path) -> None:
    """Write `amap` to `path` (atomically: a temporary file renamed into place)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text(format_map(amap), encoding="utf-8")
        tmp.replace(path)
    except OSError as exc:
        raise MapError(f"cannot write map: {exc.strerror or exc}", str(path)) from exc


def with_cairns(amap: ArnlMap, cairns: list[Cairn]) -> ArnlMap:
    """A copy of `amap` with other cairns (the arrays are shared)."""
    return replace(amap, cairns=list(cairns), header=list(amap.header))


def start_pose(arnl_map: ArnlMap) -> tuple[float, float, float]:
    """Where the robot starts by default: the information desk, else home, else the
    first goal, else the map's centre (metres, radians)."""
    for label in ("information desk", "home"):
        try:
            cairn = arnl_map.goal(label)
        except MapError:
            continue
        return cairn.x / 1000, cairn.y / 1000, math.radians(cairn.theta)
    goals = arnl_map.goals()
    if goals:
        return goals[0].x / 1000, goals[0].y / 1000, math.radians(goals[0].theta)
    x0, y0, x1, y1 = arnl_map.bounds()
    return (x0 + x1) / 2000, (y0 + y1) / 2000, 0.0
