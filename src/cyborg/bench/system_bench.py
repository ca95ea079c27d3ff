"""Whole-system benchmarks: simulated seconds per wall second and peak memory.

The proof-of-concept system (every module of the catalog, launched by
`EmbeddedLauncher` on simulated time, flat out) runs in a child process with a
user who says something every minute, so the peak resident memory measured is
the system's alone, not that of the benchmark runner and its other figures.
Run it alone: `python -m cyborg.bench.system_bench --seconds 3600`. (The demo's
`demo.simulated_per_wall_second` is the same system without a user, for a minute.)

The wall figure is the best of `RUNS` runs, with the load average beside
it: on a shared machine the best run is the one least disturbed by the other jobs.
Two counts do not depend on the load: the loop's own iterations per simulated second
(deterministic) and, where valgrind is installed, the instructions executed per
simulated second (`cyborg.bench.instructions`).
"""

from __future__ import annotations

import argparse
import gc
import json
import logging
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from cyborg.bench.registry import Figure, benchmark
from cyborg.bench.system_run import drive


def run_system(seconds: float, seed: int = 0) -> dict[str, float]:
    """Run the whole system for `seconds` of simulated time; its figures as a dict."""
    from cyborg.launch.config import SystemConfig
    from cyborg.launch.embedded import EmbeddedLauncher

    logging.disable(logging.WARNING)
    with (
        tempfile.TemporaryDirectory(prefix="cyborg-bench-") as home,
        EmbeddedLauncher(SystemConfig(home=Path(home), seed=seed)) as launcher,
    ):
        run_start, cpu_start = time.perf_counter(), time.process_time()
        drive(launcher, seconds)
        wall = time.perf_counter() - run_start
        cpu = time.process_time() - cpu_start
        transitions = len(launcher.recorder.transitions)
        turns = getattr(launcher.system.loop, "turns", 0)
    return {
        "simulated_s": seconds,
        "wall_s": wall,
        "cpu_s": cpu,
        "transitions": float(transitions),
        "loop_turns": float(turns),
        "peak_rss_mb": peak_rss_mb(),
    }


def soak(hours: float, seed: int = 0, warm_s: float = 3600.0) -> dict[str, float]:
    """Run the whole system for `hours` simulated hours; resident memory after the first
    `warm_s` simulated seconds and at the end (after a garbage collection each)."""
    from cyborg.launch.config import SystemConfig
    from cyborg.launch.embedded import EmbeddedLauncher

    samples: dict[float, float] = {}

    def sample(_launcher: EmbeddedLauncher, elapsed: float) -> None:
        if elapsed % 3600.0 == 0.0 or elapsed == warm_s:
            samples[elapsed] = rss_mb()

    logging.disable(logging.WARNING)
    with (
        tempfile.TemporaryDirectory(prefix="cyborg-soak-") as home,
        EmbeddedLauncher(SystemConfig(home=Path(home), seed=seed)) as launcher,
    ):
        run_start = time.perf_counter()
        drive(launcher, hours * 3600.0, every=sample)
        wall = time.perf_counter() - run_start
        transitions = len(launcher.recorder.transitions)
    warm, end = samples[warm_s], samples[max(samples)]
    return {
        "simulated_s": hours * 3600.0,
        "wall_s": wall,
        "transitions_kept": float(transitions),
        "rss_warm_mb": warm,
        "rss_end_mb": end,
        "growth_percent": 100.0 * (end - warm) / warm,
        "hourly_rss_mb": [round(samples[k], 2) for k in sorted(samples)],  # type: ignore[dict-item]
    }


def rss_mb() -> float:
    """This process's resident memory now (after collecting garbage)."""
    gc.collect()
    pages = int(Path("/proc/self/statm").read_text().split()[1])
    return pages * resource.getpagesize() / 2**20


def peak_rss_mb() -> float:
    """This process's peak resident memory. VmHWM, not ru_maxrss: a child's ru_maxrss
    counts the parent's memory it was forked from, VmHWM starts again at exec."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux


RUNS = 5
"""Runs of the seeded hour in the full form; the wall figure is the best of them."""


def load_average() -> str:
    """The 1, 5 and 15 minute load averages, as the figures' notes print them."""
    return ", ".join(f"{v:.2f}" for v in os.getloadavg())


def run_in_child(seconds: float, *, soak_hours: float | None = None) -> dict[str, float]:
    """One run in a fresh interpreter (its memory is the system's alone); its figures."""
    args = ["--seconds", str(seconds)]
    if soak_hours is not None:
        args = ["--soak-hours", str(soak_hours)]
    out = subprocess.run(
        [sys.executable, "-m", "cyborg.bench.system_bench", *args],
        check=True,
        capture_output=True,
        text=True,
        timeout=3600,
    )
    figures: dict[str, float] = json.loads(out.stdout.strip().splitlines()[-1])
    return figures


@benchmark("system")
def whole_system(quick: bool) -> list[Figure]:
    seconds = 300.0 if quick else 3600.0
    load_before = load_average()
    runs = [run_in_child(seconds) for _ in range(1 if quick else RUNS)]
    best = min(runs, key=lambda r: r["wall_s"])
    note = (
        f"every module, {seconds:g} simulated s, a line of user speech a minute, "
        f"{best['transitions']:.0f} transitions"
    )
    best_of = f"best of {len(runs)} runs, load average {load_before} before, {load_average()} after"
    figures = [
        Figure(
            "system.sim_seconds_per_wall_second",
            best["simulated_s"] / best["wall_s"],
            "s/s",
            f"{note}; {best_of}",
        ),
        Figure(
            "system.sim_seconds_per_cpu_second",
            best["simulated_s"] / min(r["cpu_s"] for r in runs),
            "s/s",
            "the same runs over their CPU time (best): less dependent on the machine's load",
        ),
        Figure(
            "system.loop_turns_per_simulated_second",
            best["loop_turns"] / seconds,
            "1/s",
            "iterations of the virtual-time loop: deterministic, independent of the machine",
        ),
        Figure("system.peak_rss_mb", best["peak_rss_mb"], "MB", "peak resident memory, " + note),
    ]
    from cyborg.bench.instructions import instructions_per_simulated_second, valgrind_available

    if valgrind_available():
        figures.append(
            Figure(
                "system.instructions_per_simulated_second",
                instructions_per_simulated_second(seconds),
                "1/s",
                f"valgrind cachegrind Ir of the seeded {seconds:g} s run minus a 0 s run, "
                "over the simulated seconds: independent of the machine's load",
            )
        )
    return figures


@benchmark("system")
def soak_memory(quick: bool) -> list[Figure]:
    hours = 3.0 if quick else 24.0
    run = run_in_child(0.0, soak_hours=hours)
    return [
        Figure(
            f"system.soak_{hours:g}h_wall_s",
            run["wall_s"],
            "s",
            f"wall time of {hours:g} simulated hours, every module, a line of user speech a "
            f"minute (load average {load_average()} after)",
        ),
        Figure(
            "system.soak_rss_growth_percent",
            run["growth_percent"],
            "%",
            f"resident memory after {hours:g} simulated hours against after the first "
            f"({run['rss_warm_mb']:.1f} -> {run['rss_end_mb']:.1f} MB; every module, a line "
            f"of user speech a minute, {run['wall_s']:.0f} s of wall time)",
        ),
    ]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=3600.0, help="simulated seconds")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--soak-hours", type=float, help="instead: the memory soak, this many simulated hours"
    )
    args = parser.parse_args(argv)
    if args.soak_hours is not None:
        print(json.dumps(soak(args.soak_hours, args.seed)))
    else:
        print(json.dumps(run_system(args.seconds, args.seed)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
