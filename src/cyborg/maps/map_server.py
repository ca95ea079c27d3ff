"""ROS map_server maps: a YAML file naming an image (PGM or PNG) of occupancy cells.

The format of the ROS navigation stack (map_server, Nav2's map_server, map_saver):
`image`, `resolution` (m per cell), `origin` ([x, y, yaw] of the lower-left
pixel), `negate`, `occupied_thresh`, `free_thresh` and `mode` (trinary, scale or
raw), read as map_server does: p = (255 - value) / 255 (value / 255 with
`negate`); p > occupied_thresh is occupied, p < free_thresh free, the rest
unknown (in `raw` mode the value is the occupancy 0..100 itself).

Inside cyborg a map is an `ArnlMap` (mm): an occupied cell becomes a point at the
cell's centre, so the planner's grid at the image's resolution has exactly the
image's walls. Unknown cells are not obstacles (as the ROS planners' default
`allow_unknown`). What an image cannot hold (goals, forbidden areas and lines,
ARNL header lines) lives in `<stem>.places.yaml` beside the YAML file
(`cyborg.maps.places_file`).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
import yaml

from cyborg.maps.arnl_map import ArnlMap, Cairn, MapError
from cyborg.maps.occupancy import DEFAULT_RESOLUTION, MAX_GRID_CELLS, obstacle_layer
from cyborg.nesting import MAX_DEPTH, yaml_too_deep

MODES = ("trinary", "scale", "raw")
DEFAULT_OCCUPIED_THRESH = 0.65
DEFAULT_FREE_THRESH = 0.196
FREE_VALUE = 254
OCCUPIED_VALUE = 0
"""Pixel values map_saver writes for free and occupied cells (unknown: 205)."""
UNKNOWN_VALUE = 205
MAX_YAML_BYTES = 1_000_000


@dataclass(frozen=True)
class MapServerInfo:
    """The YAML file's settings, checked."""

    image: Path
    resolution: float
    origin: tuple[float, float, float]
    negate: bool = False
    occupied_thresh: float = DEFAULT_OCCUPIED_THRESH
    free_thresh: float = DEFAULT_FREE_THRESH
    mode: str = "trinary"


@dataclass(frozen=True)
class Occupancy:
    """A map_server map read: cell classes with row 0 at the bottom (min y)."""

    info: MapServerInfo
    occupied: npt.NDArray[np.bool_]
    unknown: npt.NDArray[np.bool_]


# -- reading -----------------------------------------------------------------------
def _line_of(text: str, key: str) -> int | None:
    match = re.search(rf"^\s*{re.escape(key)}\s*:", text, re.MULTILINE)
    return None if match is None else text.count("\n", 0, match.start()) + 1


def _number(doc: dict[str, Any], key: str, name: str, text: str) -> float:
    value = doc[key]
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise MapError(f"'{key}' must be a finite number, got {value!r}", name, _line_of(text, key))
    return float(value)


def read_info(path: str | Path) -> MapServerInfo:
    """The checked settings of a map_server YAML file; MapError names the file,
    the line and the problem."""
    path = Path(path)
    name = str(path)
    try:
        if path.is_dir():
            raise MapError("is a folder, not a map file", name)
        if path.stat().st_size > MAX_YAML_BYTES:
            raise MapError(
                f"is {path.stat().st_size:,} bytes; a map_server YAML file is a few lines", name
            )
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise MapError("is not UTF-8 text (is it the image rather than the YAML?)", name) from None
    except OSError as exc:
        raise MapError(f"cannot read map: {exc.strerror or exc}", name) from exc
    deep = yaml_too_deep(text)
    if deep is not None:
        raise MapError(f"nested deeper than {MAX_DEPTH} levels: not a map_server map", name, deep)
    try:
        doc = yaml.safe_load(text)
    except yaml.MarkedYAMLError as exc:
        line = exc.problem_mark.line + 1 if exc.problem_mark is not None else None
        raise MapError(f"not valid YAML: {exc.problem or exc}", name, line) from None
    except yaml.YAMLError as exc:
        raise MapError(f"not valid YAML: {exc}", name) from None
    if not isinstance(doc, dict):
        raise MapError("a map_server map is a YAML mapping with image, resolution and origin", name)
    for key in ("image", "resolution", "origin"):
        if key not in doc:
            raise MapError(
                f"missing '{key}' (a map_server map needs image, resolution, origin)", name
            )
    image = doc["image"]
    if not isinstance(image, str) or not image.strip():
        raise MapError(
            f"'image' must name an image file, got {image!r}", name, _line_of(text, "image")
        )
    resolution = _number(doc, "resolution", name, text)
    if resolution <= 0:
        raise MapError(
            f"'resolution' must be > 0 (metres per cell), got {resolution!r}",
            name,
            _line_of(text, "resolution"),
        )
    origin = doc["origin"]
    if (
        not isinstance(origin, list)
        or len(origin) not in (2, 3)
        or not all(
            isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)
            for v in origin
        )
    ):
        raise MapError(
            f"'origin' must be [x, y, yaw] (finite numbers), got {origin!r}",
            name,
            _line_of(text, "origin"),
        )
    negate = doc.get("negate", 0)
    if negate not in (0, 1):  # True and False are 1 and 0
        raise MapError(f"'negate' must be 0 or 1, got {negate!r}", name, _line_of(text, "negate"))
    occupied = (
        _number(doc, "occupied_thresh", name, text)
        if "occupied_thresh" in doc
        else (DEFAULT_OCCUPIED_THRESH)
    )
    free = _number(doc, "free_thresh", name, text) if "free_thresh" in doc else DEFAULT_FREE_THRESH
    if not (0.0 <= free < occupied <= 1.0):
        raise MapError(
            f"thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1, got"
            f" free_thresh {free:g} and occupied_thresh {occupied:g}",
            name,
            _line_of(text, "free_thresh") or _line_of(text, "occupied_thresh"),
        )
    mode = doc.get("mode", "trinary")
    if mode not in MODES:
        raise MapError(
            f"'mode' must be one of {', '.join(MODES)}, got {mode!r}", name, _line_of(text, "mode")
        )
    x, y, *rest = (float(v) for v in origin)
    image_path = Path(image)
    if not image_path.is_absolute():
        image_path = path.parent / image_path
    return MapServerInfo(
        image_path, resolution, (x, y, rest[0] if rest else 0.0), bool(negate), occupied, free, mode
    )


def _pixels(info: MapServerInfo, yaml_name: str) -> tuple[npt.NDArray[np.float64], Any]:
    """Grey values 0..255 (the mean of the colour channels) and the alpha channel or None."""
    from PIL import Image, UnidentifiedImageError

    name = str(info.image)
    if not info.image.is_file():
        raise MapError(f"its image {name} does not exist", yaml_name)
    try:
        with Image.open(info.image) as opened:
            img: Image.Image = opened
            if img.width * img.height > MAX_GRID_CELLS:
                raise MapError(
                    f"image is {img.width} x {img.height} pixels, more than the limit of"
                    f" {MAX_GRID_CELLS:,} cells",
                    name,
                )
            if img.mode in ("I", "I;16", "I;16B", "I;16L", "F"):
                raise MapError(
                    f"is a {img.mode} image (16-bit or float); map_server reads 8-bit images:"
                    " save it as 8-bit grey",
                    name,
                )
            if img.mode == "1" or img.mode == "P":
                img = img.convert("RGBA" if "transparency" in img.info else "L")
            arr = np.asarray(img, dtype=np.float64)
            bands = img.getbands()
    except MapError:
        raise
    except (UnidentifiedImageError, OSError, ValueError, SyntaxError) as exc:
        raise MapError(f"not an image that can be read (PGM or PNG): {exc}", name) from None
    except Image.DecompressionBombError as exc:
        raise MapError(f"image too large: {exc}", name) from None
    if arr.ndim == 2:
        return arr, None
    alpha = arr[:, :, bands.index("A")] if "A" in bands else None
    colour = [i for i, b in enumerate(bands) if b != "A"]
    return arr[:, :, colour].mean(axis=2), alpha


def read_occupancy(path: str | Path) -> Occupancy:
    """The cells of the map_server map at `path` (YAML), classified as map_server does."""
    info = read_info(path)
    grey, alpha = _pixels(info, str(path))
    if info.mode == "raw":
        occupied = (grey >= info.occupied_thresh * 100) & (grey <= 100)
        unknown = grey > 100
    else:
        p = grey / 255.0 if info.negate else (255.0 - grey) / 255.0
        occupied = p > info.occupied_thresh
        unknown = ~occupied & ~(p < info.free_thresh)
        if info.mode == "scale" and alpha is not None:
            unknown |= alpha < 255
            occupied &= ~unknown
    # image row 0 is the top of the map: flip so that row 0 is the bottom (min y)
    return Occupancy(info, occupied[::-1].copy(), unknown[::-1].copy())


def cell_centres(occ: Occupancy, mask: npt.NDArray[np.bool_]) -> npt.NDArray[np.float64]:
    """World coordinates (m) of the centres of the cells in `mask`, rows of x y."""
    rows, cols = np.nonzero(mask)
    res = occ.info.resolution
    ox, oy, yaw = occ.info.origin
    lx, ly = (cols + 0.5) * res, (rows + 0.5) * res
    c, s = math.cos(yaw), math.sin(yaw)
    return np.column_stack([ox + c * lx - s * ly, oy + s * lx + c * ly])


def read_map_server(path: str | Path) -> ArnlMap:
    """A map_server map (YAML) as an ArnlMap: occupied cells as points (mm), and the
    goals and forbidden areas of the places file beside it, if there is one."""
    from cyborg.maps.places_file import places_path, read_places

    path = Path(path)
    occ = read_occupancy(path)
    points = np.round(cell_centres(occ, occ.occupied) * 1000.0, 3)
    header: list[tuple[str, str]] = [("Resolution", f"{occ.info.resolution * 1000:g}")]
    cairns: list[Cairn] = []
    extra = places_path(path)
    if extra.exists():
        header, cairns = read_places(extra, header)
    amap = ArnlMap("2D-Map", header, points, np.zeros((0, 4)), cairns, filename=str(path))
    if occ.unknown.any():
        amap.warnings.append(
            f"{path}: {int(occ.unknown.sum()):,} unknown cells are taken as free (as the ROS"
            " planners' allow_unknown)"
        )
    return amap


# -- writing -----------------------------------------------------------------------
@dataclass(frozen=True)
class Written:
    yaml: Path
    image: Path
    places: Path | None
    shape: tuple[int, int]
    """rows, columns"""
    objects: int
    """goals, forbidden areas and lines written to the places file"""


def _fmt(value: float) -> float:
    return round(value, 9) + 0.0


def write_map_server(
    amap: ArnlMap, path: str | Path, resolution: float = DEFAULT_RESOLUTION, margin: float = 1.0
) -> Written:
    """Write `amap` as a map_server map: `path` (YAML), a PGM image beside it (walls
    black, the rest free) and, when the map has goals or forbidden objects,
    `<stem>.places.yaml`. The grid is laid out as the planner's is."""
    from PIL import Image

    from cyborg.maps.places_file import places_path, write_places

    path = Path(path)
    origin, layer = obstacle_layer(amap, resolution, margin)
    pixels = np.where(layer[::-1], OCCUPIED_VALUE, FREE_VALUE).astype(np.uint8)
    image = path.with_suffix(".pgm")
    doc = {
        "image": image.name,
        "mode": "trinary",
        "resolution": _fmt(resolution),
        "origin": [_fmt(origin[0]), _fmt(origin[1]), 0.0],
        "negate": 0,
        "occupied_thresh": DEFAULT_OCCUPIED_THRESH,
        "free_thresh": DEFAULT_FREE_THRESH,
    }
    places = places_path(path)
    try:
        Image.fromarray(pixels, mode="L").save(image, format="PPM")
        path.write_text(
            f"# map_server map written by cyborg from {Path(amap.filename).name}\n"
            + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None),
            encoding="utf-8",
        )
        objects = write_places(amap, places)
    except OSError as exc:
        raise MapError(f"cannot write map: {exc.strerror or exc}", str(path)) from exc
    return Written(path, image, places if objects else None, layer.shape, objects)
