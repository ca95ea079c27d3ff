"""An occupancy grid built from an ARNL map, in metres.

Two layers: `obstacles` (physical: map points, map lines and obstacles added at
run time) and `forbidden` (forbidden lines and areas: not physical, but the robot
may not enter them). Clearance is modelled the way ROS costmaps inflate obstacles:
with a Euclidean distance transform (scipy) to both layers, a cell is `blocked`
(lethal) when it lies within the inscribed radius of the robot's footprint (no
orientation fits), and otherwise costs more the closer it is, the extra cost
decaying exponentially to nothing at the inflation radius. The planner minimises
that cost, so routes keep to the middle of corridors where there is room and
still pass through doors only a little wider than the robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy import ndimage
from skimage.draw import polygon as fill_polygon

from cyborg.errors import CyborgError
from cyborg.maps.arnl_map import ArnlMap

BoolGrid = npt.NDArray[np.bool_]
FloatGrid = npt.NDArray[np.float64]

DEFAULT_RESOLUTION = 0.1
"""Cell size in metres."""
PIONEER_LX_LENGTH = 0.70
PIONEER_LX_WIDTH = 0.50
DEFAULT_INFLATION = 1.0
"""Inflation radius (m): beyond it a cell costs nothing extra. A 3 m corridor has a
1 m wide band in its middle at the base cost."""
COST_SCALE = 20.0
"""Extra cost (in multiples of the base cost of a cell) at the inscribed radius."""
COST_DECAY = 4.0
"""Exponential decay (per metre) of the extra cost outside the inscribed radius."""


class GridError(CyborgError, ValueError):
    """No grid for these arguments: a bad resolution or inflation, an absurd map extent."""


class GridTooLargeError(GridError):
    """The grid a map and resolution need is over the cell limit."""


@dataclass(frozen=True, slots=True)
class Footprint:
    """A rectangular robot footprint in metres, centred on the robot's centre."""

    length: float = PIONEER_LX_LENGTH
    width: float = PIONEER_LX_WIDTH

    def __post_init__(self) -> None:
        for name, value in (("length", self.length), ("width", self.width)):
            if not (math.isfinite(value) and value > 0):
                raise GridError(f"footprint {name} must be a finite number > 0 m, got {value!r}")

    @property
    def inscribed_radius(self) -> float:
        """Within this distance of an obstacle the robot collides in every orientation."""
        return min(self.length, self.width) / 2

    @property
    def circumscribed_radius(self) -> float:
        """Beyond this distance the robot is clear in every orientation."""
        return math.hypot(self.length / 2, self.width / 2)

    @classmethod
    def parse(cls, text: str) -> Footprint:
        """`LENGTHxWIDTH` in metres, e.g. `0.70x0.50`."""
        parts = text.lower().replace("*", "x").split("x")
        try:
            if len(parts) != 2:
                raise ValueError
            length, width = float(parts[0]), float(parts[1])
        except ValueError:
            raise GridError(
                f"footprint must be LENGTHxWIDTH in metres, e.g. 0.70x0.50, got {text!r}"
            ) from None
        return cls(length, width)


PIONEER_LX = Footprint()
MAX_GRID_CELLS = 20_000_000
"""The largest grid built: building and planning take about 100 bytes a cell (a
25-million-cell grid peaked at 2.6 GB), so 20 million cells stay near 2 GB. That is
a 450 x 450 m building at the default 0.1 m."""


@dataclass
class OccupancyGrid:
    """Cells are `[row, col]` = `[y, x]`; cell (0, 0) has its lower-left corner at `origin`."""

    resolution: float
    origin: tuple[float, float]
    obstacles: BoolGrid
    forbidden: BoolGrid
    inflation: float = DEFAULT_INFLATION
    """Inflation radius (m): the distance out to which obstacles raise the cost."""
    footprint: Footprint = PIONEER_LX

    def __post_init__(self) -> None:
        self.refresh()

    # -- derived layers --------------------------------------------------------
    def refresh(self) -> None:
        """Recompute clearances after the obstacle or forbidden layers changed."""
        self.obstacle_clearance = self._clearance(self.obstacles)
        """Distance (m) from each cell centre to the nearest physical obstacle cell,
        lowered by half a cell diagonal so it never overstates the true distance."""
        self.clearance = np.minimum(self.obstacle_clearance, self._clearance(self.forbidden))
        inscribed = self.footprint.inscribed_radius
        self.blocked: BoolGrid = self.clearance < inscribed
        self.costs: FloatGrid = cost_of_clearance(self.clearance, inscribed, self.inflation)
        """Cost of each cell for the planner: 1 far from obstacles, up to
        1 + COST_SCALE at the inscribed radius, inf where blocked."""
        self.version = getattr(self, "version", 0) + 1
        """Bumped on every change, so planners can cache per grid state."""

    def _clearance(self, layer: BoolGrid) -> FloatGrid:
        if not layer.any():
            return np.full(layer.shape, np.inf)
        dist = ndimage.distance_transform_edt(~layer) * self.resolution
        out: FloatGrid = np.maximum(dist - self.resolution * math.sqrt(0.5), 0.0)
        out[layer] = 0.0
        return out

    @property
    def shape(self) -> tuple[int, int]:
        return (int(self.obstacles.shape[0]), int(self.obstacles.shape[1]))

    # -- coordinates -----------------------------------------------------------
    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """(row, col) of the cell holding the point (x, y) in metres (may be outside)."""
        return (
            math.floor((y - self.origin[1]) / self.resolution),
            math.floor((x - self.origin[0]) / self.resolution),
        )

    def centre_of(self, row: int, col: int) -> tuple[float, float]:
        return (
            self.origin[0] + (col + 0.5) * self.resolution,
            self.origin[1] + (row + 0.5) * self.resolution,
        )

    def inside(self, row: int, col: int) -> bool:
        return 0 <= row < self.obstacles.shape[0] and 0 <= col < self.obstacles.shape[1]

    def is_free(self, x: float, y: float) -> bool:
        """Whether a robot centred at (x, y) is in free space (away from obstacles and
        forbidden zones by the inflation radius). Outside the grid is not free."""
        row, col = self.cell_of(x, y)
        return self.inside(row, col) and not bool(self.blocked[row, col])

    def is_clear(self, x: float, y: float) -> bool:
        """Whether a robot centred at (x, y) can turn on the spot there: its clearance is
        at least the footprint's circumscribed radius plus half a cell. Wandering keeps
        to such places; routes may pass closer (through doors, heading along them)."""
        return self.clearance_at(x, y) >= self.turn_clearance

    @property
    def turn_clearance(self) -> float:
        return self.footprint.circumscribed_radius + self.resolution / 2

    def clearance_at(self, x: float, y: float) -> float:
        """Clearance (m) of the cell holding (x, y); 0 outside the grid. Called some
        160,000 times an hour by wander's probes: the cell is computed inline and read
        with `item` (a Python float), the same value as `cell_of` and indexing give."""
        clearance = self.clearance
        row = math.floor((y - self.origin[1]) / self.resolution)
        col = math.floor((x - self.origin[0]) / self.resolution)
        rows, cols = clearance.shape
        if 0 <= row < rows and 0 <= col < cols:
            value: float = clearance.item(row, col)
            return value
        return 0.0

    def occupied_at(self, x: float, y: float) -> bool:
        """Whether (x, y) lies in a physical obstacle cell (outside the grid counts)."""
        row, col = self.cell_of(x, y)
        return not self.inside(row, col) or bool(self.obstacles[row, col])

    # -- run-time changes ------------------------------------------------------
    def add_disc(self, x: float, y: float, radius: float) -> None:
        """Mark a physical obstacle: a disc of `radius` metres at (x, y)."""
        rows, cols = np.ogrid[: self.shape[0], : self.shape[1]]
        cx = self.origin[0] + (cols + 0.5) * self.resolution
        cy = self.origin[1] + (rows + 0.5) * self.resolution
        disc = (cx - x) ** 2 + (cy - y) ** 2 <= max(radius, self.resolution / 2) ** 2
        self.obstacles |= disc
        self.refresh()

    def cost_at(self, x: float, y: float) -> float:
        row, col = self.cell_of(x, y)
        if not self.inside(row, col):
            return math.inf
        return float(self.costs[row, col])


def cost_of_clearance(clearance: FloatGrid, inscribed: float, inflation: float) -> FloatGrid:
    """Costmap-style inflation: inf within `inscribed`, then 1 + COST_SCALE decaying
    exponentially with distance and reaching exactly 1 at `inflation` (continuous)."""
    costs: FloatGrid = np.ones(clearance.shape, dtype=np.float64)
    if inflation > inscribed:
        floor = math.exp(-COST_DECAY * (inflation - inscribed))
        near = clearance < inflation
        decay = np.exp(-COST_DECAY * (clearance[near] - inscribed))
        costs[near] = 1.0 + COST_SCALE * np.maximum(decay - floor, 0.0) / (1.0 - floor)
    costs[clearance < inscribed] = np.inf
    return costs


def _mark_segments(
    layer: BoolGrid, segments: npt.NDArray[np.float64], res: float, origin: tuple[float, float]
) -> None:
    """Rasterise segments (metres, rows of x1 y1 x2 y2) by sampling every quarter cell."""
    if len(segments) == 0:
        return
    lengths = np.hypot(segments[:, 2] - segments[:, 0], segments[:, 3] - segments[:, 1])
    counts = np.maximum(2, np.ceil(lengths / (res / 4)).astype(np.int64) + 1)
    seg_index = np.repeat(np.arange(len(segments)), counts)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    t = (np.arange(counts.sum()) - np.repeat(starts, counts)) / np.repeat(counts - 1, counts)
    s = segments[seg_index]
    xs = s[:, 0] + t * (s[:, 2] - s[:, 0])
    ys = s[:, 1] + t * (s[:, 3] - s[:, 1])
    _mark_points(layer, np.column_stack([xs, ys]), res, origin)


def _mark_points(
    layer: BoolGrid, pts: npt.NDArray[np.float64], res: float, origin: tuple[float, float]
) -> None:
    if len(pts) == 0:
        return
    cols = np.floor((pts[:, 0] - origin[0]) / res).astype(np.int64)
    rows = np.floor((pts[:, 1] - origin[1]) / res).astype(np.int64)
    ok = (rows >= 0) & (rows < layer.shape[0]) & (cols >= 0) & (cols < layer.shape[1])
    layer[rows[ok], cols[ok]] = True


def grid_from_map(
    amap: ArnlMap,
    resolution: float = DEFAULT_RESOLUTION,
    inflation: float = DEFAULT_INFLATION,
    margin: float = 1.0,
    max_cells: int = MAX_GRID_CELLS,
    footprint: Footprint = PIONEER_LX,
) -> OccupancyGrid:
    """Rasterise `amap` (mm) into a grid (m) covering its bounds plus `margin` metres.
    GridTooLargeError (a CyborgError) when that takes more than `max_cells` cells."""
    if not (math.isfinite(resolution) and resolution > 0):
        raise GridError(f"grid resolution must be a finite number > 0 m, got {resolution!r}")
    if not (math.isfinite(inflation) and inflation >= 0):
        raise GridError(f"inflation must be a finite number >= 0 m, got {inflation!r}")
    bounds = tuple(v / 1000.0 for v in amap.bounds())
    if not all(math.isfinite(v) for v in bounds):
        raise GridError(f"{amap.filename}: map extent is not finite: {bounds}")
    min_x, min_y, max_x, max_y = bounds
    origin, rows, cols = _grid_layout(bounds, resolution, margin)
    if rows * cols > max_cells:
        smallest = smallest_resolution(bounds, margin, max_cells)
        raise GridTooLargeError(
            f"{amap.filename}: a {max_x - min_x:.4g} x {max_y - min_y:.4g} m map at"
            f" {resolution:g} m per cell needs {rows:,} x {cols:,} = {rows * cols:,} cells,"
            f" more than the limit of {max_cells:,}; the smallest resolution that fits"
            f" is {smallest:g} m"
        )
    obstacles = np.zeros((rows, cols), dtype=bool)
    forbidden = np.zeros((rows, cols), dtype=bool)
    _mark_points(obstacles, amap.points / 1000.0, resolution, origin)
    _mark_segments(obstacles, amap.lines / 1000.0, resolution, origin)
    flines = [c.extra for c in amap.forbidden_lines() if c.extra is not None]
    if flines:
        _mark_segments(forbidden, np.array(flines, dtype=np.float64) / 1000.0, resolution, origin)
    for area in amap.forbidden_areas():
        corners = np.array(area.area_corners()) / 1000.0
        # cells whose centre lies inside, plus the outline so thin areas still count
        rr, cc = fill_polygon(
            (corners[:, 1] - origin[1]) / resolution - 0.5,
            (corners[:, 0] - origin[0]) / resolution - 0.5,
            shape=forbidden.shape,
        )
        forbidden[rr, cc] = True
        outline = np.hstack([corners, np.roll(corners, -1, axis=0)])
        _mark_segments(forbidden, outline, resolution, origin)
    return OccupancyGrid(resolution, origin, obstacles, forbidden, inflation, footprint)


def obstacle_layer(
    amap: ArnlMap,
    resolution: float = DEFAULT_RESOLUTION,
    margin: float = 1.0,
    bounds_mm: tuple[float, float, float, float] | None = None,
) -> tuple[tuple[float, float], BoolGrid]:
    """The origin (m) and physical obstacle cells (points and lines) of `amap`, laid
    out as `grid_from_map` lays out its grid over the map's bounds (or `bounds_mm`);
    forbidden objects are not included."""
    bounds = tuple(v / 1000.0 for v in (bounds_mm or amap.bounds()))
    origin, rows, cols = _grid_layout(bounds, resolution, margin)
    if rows * cols > MAX_GRID_CELLS:
        raise GridTooLargeError(
            f"{amap.filename}: {rows:,} x {cols:,} cells at {resolution:g} m is more than"
            f" the limit of {MAX_GRID_CELLS:,}; choose a coarser resolution"
        )
    layer = np.zeros((rows, cols), dtype=bool)
    _mark_points(layer, amap.points / 1000.0, resolution, origin)
    _mark_segments(layer, amap.lines / 1000.0, resolution, origin)
    return origin, layer


def _grid_layout(
    bounds: tuple[float, ...], resolution: float, margin: float
) -> tuple[tuple[float, float], int, int]:
    """Origin (m), rows and columns of the grid covering `bounds` plus `margin`."""
    min_x, min_y, max_x, max_y = bounds
    origin = (
        math.floor((min_x - margin) / resolution) * resolution,
        math.floor((min_y - margin) / resolution) * resolution,
    )
    cols = max(1, math.ceil((max_x + margin - origin[0]) / resolution))
    rows = max(1, math.ceil((max_y + margin - origin[1]) / resolution))
    return origin, rows, cols


def smallest_resolution(bounds: tuple[float, ...], margin: float, max_cells: int) -> float:
    """About the smallest cell size (m, three significant digits, rounded up) whose
    grid over `bounds` plus `margin` has at most `max_cells` cells."""
    min_x, min_y, max_x, max_y = bounds
    width, height = max_x - min_x + 2 * margin, max_y - min_y + 2 * margin
    guess = max(math.sqrt(width * height / max_cells), width / max_cells, height / max_cells)
    while True:
        nice = _round_up(guess)
        _, rows, cols = _grid_layout(bounds, nice, margin)
        if rows * cols <= max_cells:
            return nice
        guess = nice * 1.001


def _round_up(value: float, digits: int = 3) -> float:
    """`value` rounded up to `digits` significant digits."""
    scale = 10.0 ** (math.floor(math.log10(value)) - digits + 1)
    return math.ceil(value / scale - 1e-9) * scale
