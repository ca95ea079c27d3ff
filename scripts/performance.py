#!/usr/bin/env python3
"""Run every benchmark (`cyborg bench --json`) and write `docs/performance.md`.

Usage: `.venv/bin/python scripts/performance.py [--quick] [--output FILE] [AREA ...]`.
The table lists each figure with its unit, the target the issues give for it
(if any) and whether this run met it, then the machine it ran on. Ratios
against a baseline measured in the same run (ROS against stock actionlib) are
derived rows.
"""

from __future__ import annotations

import argparse
import datetime as dt
import fnmatch
import json
import os
import platform
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# (name pattern, comparison, bound, where the target comes from)
TARGETS: list[tuple[str, str, float, str]] = [
    ("controller.event_to_active_p99_ms", "<", 1.0, "issues 2 and 9"),
    ("controller.load_1000_states_s", "<", 1.0, "issue 2"),
    ("controller.flood_invariant_violations", "==", 0.0, "issue 9"),
    ("motivator.decision_10k_events_ms", "<", 5.0, "issue 3"),
    ("planner.route_50x100m_ms", "<", 200.0, "issue 4"),
    ("map.load_100k_points_ms", "<", 1000.0, "issue 4"),
    ("ros.event_to_active_p99_ms", "<", 10.0, "issue 7"),
    ("ros.event_to_active_p99_vs_stock", "<=", 3.0, "issue 9"),
    ("ros.event_to_active_p99_vs_stock", "<=", 0.5, "issue 19"),
    ("*.state_change_to_page_p50_ms", "<", 100.0, "issue 8"),
    ("*.state_change_to_page_max_ms", "<", 100.0, "issue 8"),
    ("understanding.intent_accuracy_test", ">=", 95.0, "issue 14"),
    ("understanding.out_of_scope_false_positive_rate", "<=", 5.0, "issue 14"),
    ("system.sim_seconds_per_wall_second", ">=", 3000.0, "issue 19"),
    ("system.soak_rss_growth_percent", "<", 2.0, "issue 19"),
    ("ros.module_process_rss_mb", "<", 40.0, "issue 19"),
    ("ros.event_to_active_p50_vs_stock", "<=", 0.8, "issue 19"),
    ("ros2.event_to_active_p99_ms", "<", 5.0, "issue 13"),
    ("ros2.event_to_active_p99_vs_stock", "<=", 0.7, "issue 13"),
    ("ros2.composed_up_total_rss_mb", "<=", 300.0, "issue 35"),
    ("ros2.composed_up_ready_s", "<", 5.0, "issue 35"),
]
RATIOS = [
    # derived name, figure, baseline measured in the same run
    (
        "ros.event_to_active_p50_vs_stock",
        "ros.event_to_active_p50_ms",
        "ros.stock_actionlib_event_to_active_p50_ms",
    ),
    (
        "ros.event_to_active_p99_vs_stock",
        "ros.event_to_active_p99_ms",
        "ros.stock_actionlib_event_to_active_p99_ms",
    ),
]


@dataclass
class Row:
    name: str
    value: float
    unit: str
    note: str = ""

    def target(self) -> tuple[str, str]:
        """(target text, 'yes'/'no'), or empty strings when no issue sets one. A figure
        two issues set targets for shows both, and is met only when both are."""
        texts, met = [], True
        for pattern, op, bound, source in TARGETS:
            if fnmatch.fnmatchcase(self.name, pattern):
                met &= {
                    "<": self.value < bound,
                    "<=": self.value <= bound,
                    ">=": self.value >= bound,
                    "==": self.value == bound,
                }[op]
                unit = "x" if self.name.endswith("_vs_stock") else self.unit
                texts.append(f"{op} {bound:g} {unit} ({source})")
        if not texts:
            return "", ""
        return "; ".join(texts), "yes" if met else "**no**"


def run_benchmarks(quick: bool, areas: list[str]) -> tuple[list[Row], list[str], list[str]]:
    """The figures, the benchmarks that failed, and those that cannot run here (no ROS 2,
    no espeak-ng...: they log why and give no figures), as the bench command printed them."""
    command = [sys.executable, "-m", "cyborg.cli.main", "bench", "--json", *areas]
    if quick:
        command.append("--quick")
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, check=False)
    rows = []
    for line in done.stdout.splitlines():
        line = line.strip()
        if not line.startswith("{"):
            continue
        item = json.loads(line)
        rows.append(Row(item["name"], float(item["value"]), item["unit"], item.get("note", "")))
    lines = done.stderr.splitlines()
    failed = [line for line in lines if "benchmark" in line and "failed" in line]
    missing = [
        line for line in lines if line.startswith("WARNING cyborg.bench") and "figures" in line
    ]
    return rows, failed, missing


def add_ratios(rows: list[Row]) -> None:
    values = {r.name: r.value for r in rows}
    for name, figure, baseline in RATIOS:
        if figure in values and values.get(baseline):
            rows.append(
                Row(
                    name,
                    values[figure] / values[baseline],
                    "ratio",
                    f"{figure} / {baseline}, same run",
                )
            )


def machine() -> list[tuple[str, str]]:
    model = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    memory = "unknown"
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal"):
                memory = f"{int(line.split()[1]) / 2**20:.1f} GiB"
    except OSError:
        pass
    return [
        ("CPU", model),
        ("cores", str(os.cpu_count())),
        ("memory", memory),
        ("OS", f"{platform.system()} {platform.release()}"),
        ("Python", platform.python_version()),
        ("load average at start (1, 5, 15 min)", load_average()),
        ("CPU reference: a 10 M-step pure Python loop", f"{cpu_reference_s():.2f} s"),
        ("date (UTC)", dt.datetime.now(dt.UTC).strftime("%Y-%m-%d %H:%M")),
    ]


def cpu_reference_s() -> float:
    """The best of three runs of a fixed loop: how fast this CPU is right now. A shared VM's
    speed changes by the hour (the same code measured 0.83 s and 1.33 s for one figure on
    one day, with the machine idle both times): compare runs by this line, not the date."""
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        total = 0
        for i in range(10_000_000):
            total += i
        best = min(best, time.perf_counter() - start)
    return best


def load_average() -> str:
    return ", ".join(f"{v:.2f}" for v in os.getloadavg())


def render(rows: list[Row], quick: bool, failures: str, host: list[tuple[str, str]]) -> str:
    form = "short form (`--quick`, as CI runs it)" if quick else "full form"
    out = [
        "# Performance",
        "",
        f"Every figure of `cyborg bench --json`, {form}, written by `scripts/performance.py`.",
        "Regenerate: `.venv/bin/python scripts/performance.py` (full) or `--quick`.",
        "Benchmarks measure and never assert; the *met* column compares with the targets",
        "the issues set. Figures in wall time depend on the machine and its load (below):",
        "with other jobs on the 2 cores, p99 latencies measure the scheduler more than the",
        "code, so compare runs at similar load averages.",
        "",
        "| figure | value | unit | target | met | note |",
        "|---|---:|---|---|---|---|",
    ]
    for row in rows:
        target, met = row.target()
        note = row.note.replace("|", "/")
        out.append(f"| `{row.name}` | {row.value:.4g} | {row.unit} | {target} | {met} | {note} |")
    if failures:
        out += [
            "",
            "Benchmarks that failed or gave no figures in this run:",
            "",
            "```",
            failures,
            "```",
        ]
    out += ["", "## Machine", "", "| | |", "|---|---|"]
    out += [f"| {key} | {value} |" for key, value in host]
    return "\n".join(out) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("areas", nargs="*", help="benchmark areas (default: all)")
    parser.add_argument("--quick", action="store_true", help="the short form (CI)")
    parser.add_argument("--output", type=Path, default=ROOT / "docs" / "performance.md")
    args = parser.parse_args(argv)
    host = machine()
    rows, failed, missing = run_benchmarks(args.quick, args.areas)
    failures = "\n".join(failed + missing)
    host.append(("load average at end (1, 5, 15 min)", load_average()))
    if not rows:
        print(f"performance: no figures came back\n{failures}", file=sys.stderr)
        return 1
    add_ratios(rows)
    args.output.write_text(render(rows, args.quick, failures, host), encoding="utf-8")
    print(f"wrote {len(rows)} figures to {args.output}")
    return 1 if failed else 0  # a benchmark that cannot run here is listed, not an error


if __name__ == "__main__":
    sys.exit(main())
