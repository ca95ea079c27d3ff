"""One loader for every place a map is taken: ARNL `.map` or map_server `.yaml`.

The rest of cyborg works on `ArnlMap` (mm); a map_server map is read into one
(`cyborg.maps.map_server`). `save_map` writes either format by the suffix, which
is what `cyborg map convert IN OUT` does.
"""

from __future__ import annotations

from pathlib import Path

from cyborg.maps import arnl_map as _arnl
from cyborg.maps.arnl_map import ArnlMap, MapError, write_map
from cyborg.maps.occupancy import DEFAULT_RESOLUTION

YAML_SUFFIXES = (".yaml", ".yml")


def is_map_server(path: str | Path) -> bool:
    return Path(path).suffix.lower() in YAML_SUFFIXES


def load_map(path: str | Path) -> ArnlMap:
    """The map at `path`: map_server YAML by its suffix, else ARNL. MapError (a
    CyborgError, one line naming the file) on any problem."""
    if is_map_server(path):
        from cyborg.maps.map_server import read_map_server

        return read_map_server(path)
    if Path(path).suffix.lower() in (".pgm", ".png"):
        raise MapError("is an image: a map_server map is the .yaml file that names it", str(path))
    return _arnl.read_map(path)  # looked up on its module, so it can be stood in for


def wall_agreement(a: ArnlMap, b: ArnlMap, resolution: float = DEFAULT_RESOLUTION) -> float:
    """The share of cells (0..1) on which `a` and `b` agree about walls and obstacles,
    on one grid of `resolution` over both maps' bounds (as the planner lays it out)."""
    from cyborg.maps.occupancy import obstacle_layer

    ax0, ay0, ax1, ay1 = a.bounds()
    bx0, by0, bx1, by1 = b.bounds()
    both = (min(ax0, bx0), min(ay0, by0), max(ax1, bx1), max(ay1, by1))
    _, first = obstacle_layer(a, resolution, bounds_mm=both)
    _, second = obstacle_layer(b, resolution, bounds_mm=both)
    return float((first == second).mean())


def checked_map_path(text: str | Path) -> Path:
    """A `--map` option's file, read once now (so a bad map is one line before anything
    starts) and made absolute (nodes may run in another folder)."""
    path = Path(text).expanduser()
    load_map(path)
    return path.resolve()


def save_map(amap: ArnlMap, path: str | Path, resolution: float = DEFAULT_RESOLUTION) -> list[str]:
    """Write `amap` to `path` in the format its suffix names; lines saying what was
    written (`resolution` is the cell size of a map_server image)."""
    path = Path(path)
    if is_map_server(path):
        from cyborg.maps.map_server import write_map_server

        out = write_map_server(amap, path, resolution)
        rows, cols = out.shape
        lines = [
            f"wrote {out.yaml} and {out.image.name} ({cols} x {rows} cells of {resolution:g} m)"
        ]
        if out.places is not None:
            lines.append(
                f"{out.objects} goals and forbidden areas (an image cannot hold them) went to"
                f" {out.places.name} beside it"
            )
        return lines
    if path.suffix.lower() != ".map":
        raise MapError("a map file must end in .map (ARNL) or .yaml (map_server)", str(path))
    write_map(amap, path)
    return [f"wrote {path} ({len(amap.points)} points, {len(amap.cairns)} objects)"]
