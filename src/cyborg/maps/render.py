"""Draw a map (walls, forbidden zones, goals, an optional route) to an image with matplotlib."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.backend_bases import FigureCanvasBase
from matplotlib.collections import LineCollection
from matplotlib.patches import Polygon

from cyborg.errors import CyborgError, NotAvailableError
from cyborg.maps.arnl_map import ArnlMap
from cyborg.maps.planner import Route


def image_formats() -> list[str]:
    """The file suffixes (without the dot) matplotlib can write: png, svg, pdf, jpg, ..."""
    return sorted(FigureCanvasBase.get_supported_filetypes())


def check_output(output: str | Path) -> Path:
    """The image path, or CyborgError when it is a folder, is in a missing folder, or
    its suffix names no format matplotlib writes (matplotlib would otherwise add
    `.png` to a name without a suffix and write somewhere else than asked)."""
    path = Path(output)
    if path.is_dir():
        raise CyborgError(f"{output}: is a folder; give an image file such as {path / 'map.png'}")
    if not path.parent.is_dir():
        raise CyborgError(f"{output}: folder {str(path.parent)!r} does not exist")
    suffix = path.suffix[1:].lower()
    formats = image_formats()
    listed = ", ".join(f".{f}" for f in formats)
    if not suffix:
        raise CyborgError(f"{output}: no suffix to choose the image format ({listed})")
    if suffix not in formats:
        raise CyborgError(f"{output}: cannot write .{suffix} images; the formats are {listed}")
    return path


def render_map(arnl_map: ArnlMap, output: str | Path, route: Route | None = None) -> None:
    """Draw the map to `output`; the suffix chooses the format (see `check_output`)."""
    output = check_output(output)
    min_x, min_y, max_x, max_y = (v / 1000 for v in arnl_map.bounds())
    width = max(1.0, max_x - min_x)
    height = max(1.0, max_y - min_y)
    scale = min(16 / width, 12 / height)
    fig, ax = plt.subplots(figsize=(max(4.0, width * scale), max(3.0, height * scale + 0.6)))
    try:
        if len(arnl_map.points):
            pts = arnl_map.points / 1000
            ax.scatter(pts[:, 0], pts[:, 1], s=0.3, c="#555555", linewidths=0, zorder=1)
        if len(arnl_map.lines):
            segs = (arnl_map.lines / 1000).reshape(-1, 2, 2)
            ax.add_collection(LineCollection(list(segs), colors="black", linewidths=1.2, zorder=2))
        for area in arnl_map.forbidden_areas():
            corners = [(x / 1000, y / 1000) for x, y in area.area_corners()]
            ax.add_patch(
                Polygon(
                    corners,
                    closed=True,
                    facecolor="#ff000040",
                    edgecolor="red",
                    hatch="//",
                    zorder=2,
                )
            )
        for fl in arnl_map.forbidden_lines():
            x1, y1, x2, y2 = (v / 1000 for v in fl.extra or (0, 0, 0, 0))
            ax.plot([x1, x2], [y1, y2], color="red", linewidth=2.5, zorder=3)
        for goal in arnl_map.goals():
            x, y = goal.x / 1000, goal.y / 1000
            marker = "s" if goal.type in ("Dock", "RobotHome") else "o"
            ax.plot(x, y, marker, color="tab:blue", markersize=6, zorder=4)
            ax.annotate(
                goal.label,
                (x, y),
                xytext=(4, 4),
                textcoords="offset points",
                fontsize=8,
                color="tab:blue",
                zorder=5,
            )
        if route is not None:
            xs, ys = zip(*route.waypoints, strict=True)
            ax.plot(
                xs,
                ys,
                "-",
                color="tab:green",
                linewidth=2,
                zorder=6,
                label=f"route {route.length_m:.1f} m",
            )
            ax.plot(xs[0], ys[0], "^", color="tab:green", markersize=8, zorder=7)
            ax.plot(xs[-1], ys[-1], "*", color="tab:green", markersize=11, zorder=7)
            ax.legend(loc="upper right", fontsize=8)
        ax.set_aspect("equal")
        ax.set_xlim(min_x - 1, max_x + 1)
        ax.set_ylim(min_y - 1, max_y + 1)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(Path(arnl_map.filename).name)
        ax.grid(True, linewidth=0.3, alpha=0.5)
        fig.tight_layout()
        suffix = output.suffix[1:].lower()
        try:
            fig.savefig(str(output), dpi=110, format=suffix)
        except RuntimeError as exc:  # .pgf needs a TeX installation
            raise NotAvailableError(f"{output}: cannot write .{suffix}: {exc}") from exc
    finally:
        plt.close(fig)
