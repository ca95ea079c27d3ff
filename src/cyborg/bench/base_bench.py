"""Benchmarks of the simulated base: planning, map loading, simulation speed."""

from __future__ import annotations

import math
import statistics
import time

import numpy as np

from cyborg.bench.registry import Figure, benchmark
from cyborg.maps.arnl_map import ArnlMap, format_map, parse_map
from cyborg.maps.default_map import load_default_map
from cyborg.maps.occupancy import grid_from_map
from cyborg.maps.planner import plan_route


def office_block(width_m: float = 100.0, height_m: float = 50.0, room: float = 10.0) -> ArnlMap:
    """A width x height building of room x room cells, each wall with a 2 m door."""
    lines: list[tuple[float, float, float, float]] = [
        (0, 0, width_m, 0),
        (0, height_m, width_m, height_m),
        (0, 0, 0, height_m),
        (width_m, 0, width_m, height_m),
    ]
    for i in range(1, round(width_m / room)):
        x = i * room
        for j in range(round(height_m / room)):
            y0, y1 = j * room, (j + 1) * room
            lines += [(x, y0, x, y0 + 4), (x, y0 + 6, x, y1)]
    for j in range(1, round(height_m / room)):
        y = j * room
        for i in range(round(width_m / room)):
            x0, x1 = i * room, (i + 1) * room
            lines += [(x0, y, x0 + 4, y), (x0 + 6, y, x1, y)]
    return ArnlMap(lines=np.array(lines, dtype=np.float64) * 1000.0)


@benchmark("planner")
def bench_planner(quick: bool) -> list[Figure]:
    amap = office_block()
    began = time.perf_counter()
    grid = grid_from_map(amap, 0.1)  # the default footprint and inflation
    grid_ms = (time.perf_counter() - began) * 1000
    times = []
    length = 0.0
    for _ in range(3 if quick else 10):
        route = plan_route(grid, (1.0, 1.0), (99.0, 49.0))
        times.append(route.plan_ms)
        length = route.length_m
    return [
        Figure(
            "planner.route_50x100m_ms",
            statistics.median(times),
            "ms",
            f"corner to corner, {grid.shape[0]}x{grid.shape[1]} cells, {length:.1f} m",
        ),
        Figure(
            "planner.grid_50x100m_ms", grid_ms, "ms", "rasterise, distance transform, cost layer"
        ),
    ]


@benchmark("map")
def bench_map_load(quick: bool) -> list[Figure]:
    rng = np.random.default_rng(0)
    amap = ArnlMap(points=np.round(rng.uniform(-50000, 50000, size=(100_000, 2))))
    text = format_map(amap)
    times = []
    for _ in range(2 if quick else 5):
        began = time.perf_counter()
        loaded = parse_map(text, "bench.map")
        times.append((time.perf_counter() - began) * 1000)
        assert len(loaded.points) == 100_000
    return [
        Figure(
            "map.load_100k_points_ms",
            statistics.median(times),
            "ms",
            f"{len(text) / 1e6:.1f} MB of text",
        ),
        _map_server_load(quick),
    ]


def _map_server_load(quick: bool) -> Figure:
    """A 100 x 50 m building as a map_server map at 0.05 m (YAML + PGM), read back."""
    import tempfile
    from pathlib import Path

    from cyborg.maps.map_files import load_map, save_map

    with tempfile.TemporaryDirectory(prefix="cyborg-bench-") as tmp:
        path = Path(tmp) / "office.yaml"
        save_map(office_block(), path, 0.05)
        times = []
        for _ in range(2 if quick else 5):
            began = time.perf_counter()
            loaded = load_map(path)
            times.append((time.perf_counter() - began) * 1000)
        size = path.with_suffix(".pgm").stat().st_size
    return Figure(
        "map.load_map_server_ms",
        statistics.median(times),
        "ms",
        f"{size / 1e6:.1f} MB PGM at 0.05 m, {len(loaded.points):,} occupied cells",
    )


@benchmark("base")
def bench_sim_speed(quick: bool) -> list[Figure]:
    from cyborg.base.simulator import BaseSimulator
    from cyborg.middleware.embedded.system import EmbeddedSystem

    amap = load_default_map()
    names = ["el6", "entrance 2", "elevator", "cafeteria", "information desk"]
    sim_seconds = 120.0 if quick else 600.0
    with EmbeddedSystem(seed=0) as system:
        node = system.node("rosarnl_node")
        sim = BaseSimulator(node, amap)
        began_wall, began_sim = time.perf_counter(), node.now()

        async def drive() -> None:
            i = 0
            while node.now() - began_sim < sim_seconds:
                goal = amap.goal(names[i % len(names)])
                await sim.drive_to(goal.x / 1000, goal.y / 1000, math.radians(goal.theta))
                i += 1

        system.run(drive())
        wall = time.perf_counter() - began_wall
        simulated = node.now() - began_sim
    return [
        Figure(
            "base.sim_seconds_per_wall_second",
            simulated / wall,
            "x",
            f"driving between goals at 10 Hz, {sim.stats.distance_m:.0f} m",
        )
    ]
