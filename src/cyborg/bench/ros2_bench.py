"""ROS 2 benchmark: event -> next goal EXECUTING, ours against a stock rclpy.action controller.

Both systems run as separate processes with the ROS 2 env's interpreter inside a private
network namespace made for the run (`unshare -n`, loopback up: DDS traffic never leaves
the machine; needs root). Ours is the real controller node on the ROS 2 adapter with two
adapter action servers (separate processes, and composed: the three nodes in one process
with twelve idle module nodes beside them, the fifteen nodes of a composed robot); stock
is a minimal `rclpy.action.ActionClient` controller with two `rclpy.action.ActionServer`s
(see `cyborg.middleware.ros2.bench_nodes`). The same plain rclpy driver times both in the
same run. Without ROS 2 (or root) it yields no figures and logs why.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import random
import shutil
import signal
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

from cyborg.bench.registry import Figure, benchmark

log = logging.getLogger("cyborg.bench.ros2")
NODES = "cyborg.middleware.ros2.bench_nodes"
COMPOSED_NODES = 15
"""Nodes in the composed variant's process: as many as `cyborg ros2 up --compose` puts in
its one process (the fifteen modules). The switch involves three of them; the others are
idle, but what a process holds is part of what a composed switch costs (rclpy's executor
once walked every entity of every node on each wake)."""
COMPOSED_NOTE = (
    "{} switches, the controller and the two servers composed in one process of "
    f"{COMPOSED_NODES} nodes (the others idle; the driver apart), private netns (loopback)"
)
INTERVAL_DRAWS = 1000


def composed_modules() -> str:
    """The composed variant's `ros2 node` argument: the servers, the controller, and idle
    modules up to `COMPOSED_NODES`."""
    idle = [f"cyborg_bench_idle_{i}={NODES}:idle_module" for i in range(COMPOSED_NODES - 2)]
    return ",".join([f"cyborg_bench_servers={NODES}:start_servers", "controller", *idle])


def _percentile(values: list[float], q: float) -> float:
    if len(values) == 1:
        return values[0]
    return statistics.quantiles(values, n=100, method="inclusive")[int(q) - 1]


def bench_env(home: Path, **extra: str) -> dict[str, str]:
    """The environment of a benchmark's processes: this one's, with its own home and log
    folder, any ROS_DOMAIN_ID left out (the namespace is private), `extra` (the distribution
    to run), and what a ROS 2 process needs (`process_env`: no PYTHONPATH, this cyborg's
    site for the env, the DDS profile)."""
    from cyborg.middleware.ros2 import env as ros2env

    env = dict(os.environ, CYBORG_HOME=str(home), ROS_LOG_DIR=str(home / "ros_log"), **extra)
    env.pop("ROS_DOMAIN_ID", None)
    return ros2env.process_env(env)


class _Namespace:
    """A private network namespace held by a sleeping process; processes join with nsenter."""

    def __init__(self, home: Path, env: dict[str, str]) -> None:
        ready = home / "netns.ready"
        self.env = env
        self.procs: list[subprocess.Popen[bytes]] = []
        self.holder = subprocess.Popen(
            ["unshare", "-n", "sh", "-c", 'ip link set lo up && touch "$0" && exec sleep 3600',
             str(ready)],
            start_new_session=True,
        )  # fmt: skip
        deadline = time.monotonic() + 10.0
        while not ready.exists():
            if self.holder.poll() is not None or time.monotonic() > deadline:
                self.close()
                raise RuntimeError("no private network namespace (unshare -n failed)")
            time.sleep(0.02)

    def start(
        self, argv: list[str], stdout: int | None = subprocess.DEVNULL
    ) -> subprocess.Popen[bytes]:
        proc = subprocess.Popen(
            ["nsenter", f"--net=/proc/{self.holder.pid}/ns/net", "--", *argv],
            env=self.env, stdout=stdout, stderr=subprocess.DEVNULL, start_new_session=True,
        )  # fmt: skip
        self.procs.append(proc)
        return proc

    def stop_all(self) -> None:
        from cyborg.launch.processes import stop_group

        for proc in reversed(self.procs):
            stop_group(proc, grace=3.0)
        self.procs.clear()

    def close(self) -> None:
        from cyborg.launch.processes import processes_in_namespace

        self.stop_all()
        for pid in processes_in_namespace(self.holder.pid):  # nothing of a bench outlives it
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
        if self.holder.poll() is None:
            os.killpg(self.holder.pid, signal.SIGKILL)
            self.holder.wait(timeout=5)


def _usable() -> str | None:
    """The ROS 2 interpreter, or None (with the reason logged)."""
    from cyborg.middleware.ros2.system import ros2_python

    if os.geteuid() != 0 or shutil.which("unshare") is None or shutil.which("nsenter") is None:
        log.warning("ROS 2 benchmark: needs root and unshare/nsenter (private netns): no figures")
        return None
    python = ros2_python()
    probe = subprocess.run(
        [python, "-c", "import rclpy.action, cyborg_controller.action"],
        capture_output=True, timeout=120, check=False,
    )  # fmt: skip
    if probe.returncode != 0:
        log.warning("ROS 2 is not set up (`cyborg ros2 setup`): no ros2 figures")
        return None
    return python


def _run_variant(
    space: _Namespace, python: str, variant: str, count: int, home: Path
) -> tuple[list[float], int]:
    try:
        if variant == "stock":
            space.start([python, "-m", NODES, "stock_servers"])
            space.start([python, "-m", NODES, "stock_controller"])
        else:
            from cyborg.middleware.ros1.bench_nodes import BEHAVIOUR

            behaviour = home / "bench.yaml"
            behaviour.write_text(BEHAVIOUR)
            module = "controller"
            if variant == "composed":  # the servers' node in the controller's process
                module = composed_modules()
            else:
                space.start([python, "-m", NODES, "our_servers"])
            space.start([python, "-m", "cyborg.cli.main", "ros2", "node", module,
                         "--behaviour", str(behaviour)])  # fmt: skip
        driver = space.start([python, "-m", NODES, "driver", str(count)], stdout=subprocess.PIPE)
        out, _ = driver.communicate(timeout=90 + count * 2 * 2.0)
        report = json.loads(out.decode().strip().splitlines()[-1])
        if "error" in report:
            raise RuntimeError(report["error"])
        return list(report["latencies_ms"]), int(report["missed"])
    finally:
        space.stop_all()


def _other_distributions() -> list[tuple[str, str]]:
    """(name, interpreter) of every other ROS 2 distribution whose env is set up here
    (none when `$CYBORG_ROS2_ENV` names the one env to use)."""
    from cyborg.middleware.ros2 import env as ros2env
    from cyborg.middleware.ros2.env.distro import DISTROS, selected

    if os.environ.get("CYBORG_ROS2_ENV"):
        return []
    chosen = selected()
    found = []
    for distro in DISTROS.values():
        python = ros2env.python(ros2env.venv_dir(distro))
        if distro is not chosen and python.is_file():
            found.append((distro.name, str(python)))
    return found


@benchmark("ros2", middleware="ros2")
def event_to_active(quick: bool) -> list[Figure]:
    """Ours against stock rclpy.action on the chosen distribution (`ros2.event_to_active_*`)
    and, in the same run, on every other distribution set up here (`ros2.DISTRO.*`)."""
    from cyborg.middleware.ros2.env.distro import selected

    python = _usable()
    if python is None:
        return []
    count = 40 if quick else 400
    figures = _event_to_active_on(python, count, "ros2", selected().name)
    for name, other in _other_distributions():
        figures += _event_to_active_on(other, count, f"ros2.{name}", name)
    return figures


BLOCKS = ("ours", "composed", "composed", "ours")
"""The order separate and composed runs alternate in (ABBA): the machine's speed drifts over
minutes here (the same run took 6 ms one minute and 10 ms a few later), so the two forms are
compared over the same stretch of time, each run in a fresh network namespace (DDS's memory of
the last run's participants stays in a namespace for their lease)."""


def _in_fresh_namespace(
    home: Path, env: dict[str, str], python: str, variant: str, count: int
) -> tuple[list[float], int]:
    run = Path(tempfile.mkdtemp(prefix=f"{variant}-", dir=home))
    space = _Namespace(run, env)
    try:
        return _run_variant(space, python, variant, count, run)
    finally:
        space.close()


def ratio_interval(
    separate: list[list[float]], composed: list[list[float]], q: float, draws: int = INTERVAL_DRAWS
) -> tuple[float, float]:
    """The 95 % interval of (composed's q-th percentile / separate's) by a block bootstrap:
    each draw takes each form's runs with replacement, then the values within each run, so
    the spread between runs (the machine's drift) counts as well as that within them."""
    rng = random.Random(0)

    def draw(blocks: list[list[float]]) -> list[float]:
        values: list[float] = []
        for block in rng.choices(blocks, k=len(blocks)):
            values += rng.choices(block, k=len(block))
        return values

    ratios = sorted(
        _percentile(draw(composed), q) / _percentile(draw(separate), q) for _ in range(draws)
    )
    return ratios[int(0.025 * draws)], ratios[int(0.975 * draws) - 1]


def _event_to_active_on(python: str, count: int, area: str, distro: str) -> list[Figure]:
    rounds = 1 if count < 100 else 4  # ABBA once (quick) or four times
    per_block = count // (len(BLOCKS) // 2 * rounds)
    blocks: dict[str, list[list[float]]] = {"ours": [], "composed": []}
    """Each form's runs, one list of latencies per run (the interval resamples runs)."""
    missed_by = {"ours": 0, "composed": 0}
    with tempfile.TemporaryDirectory(prefix="cyborg-ros2-bench-") as tmp:
        home = Path(tmp)
        env = bench_env(home, CYBORG_ROS2_PYTHON=python, CYBORG_ROS2_DISTRO=distro)
        for variant in BLOCKS * rounds:
            values, lost = _in_fresh_namespace(home, env, python, variant, per_block)
            missed_by[variant] += lost
            if values:
                blocks[variant].append(values)
        stock_run = _in_fresh_namespace(home, env, python, "stock", count)
    runs = {v: ([x for block in blocks[v] for x in block], missed_by[v]) for v in blocks}
    runs["stock"] = stock_run
    separate = f"{count} switches, separate processes, private netns (loopback), {distro}"
    composed_note = f"{COMPOSED_NOTE.format(count)}, {distro}"
    figures: list[Figure] = []
    p50: dict[str, float] = {}
    p99: dict[str, float] = {}
    for prefix, (values, missed) in (
        (f"{area}.event_to_active", runs["ours"]),
        (f"{area}.stock_rclpy_event_to_active", runs["stock"]),
        (f"{area}.composed_event_to_active", runs["composed"]),
    ):
        note = composed_note if prefix.startswith(f"{area}.composed") else separate
        if values:
            p50[prefix] = statistics.median(values)
            p99[prefix] = _percentile(values, 99)
            figures += [
                Figure(f"{prefix}_p50_ms", round(p50[prefix], 3), "ms", note),
                Figure(f"{prefix}_p99_ms", round(p99[prefix], 3), "ms", note),
                Figure(f"{prefix}_max_ms", round(max(values), 3), "ms", note),
            ]
        figures.append(
            Figure(f"{prefix}_missed", float(missed), "count", "no EXECUTING within 2 s")
        )
    for name, table in (("p50", p50), ("p99", p99)):
        ours, composed = (
            table.get(f"{area}.event_to_active"),
            table.get(f"{area}.composed_event_to_active"),
        )
        if ours and composed is not None:
            prefix = f"{area}.composed_event_to_active_{name}_vs_separate"
            figures.append(
                Figure(prefix, round(composed / ours, 3), "ratio",
                       f"composed {name} / separate {name}, runs alternating (ABBA) in the same "
                       f"run, {distro}; target <= 1")
            )  # fmt: skip
            low, high = ratio_interval(blocks["ours"], blocks["composed"], float(name[1:]))
            how = f"95 % interval of that ratio (block bootstrap over {len(blocks['ours'])} runs"
            figures += [
                Figure(f"{prefix}_ci95_low", round(low, 3), "ratio",
                       f"{how} each), {distro}; at most 1: not measurably worse"),
                Figure(f"{prefix}_ci95_high", round(high, 3), "ratio", f"{how} each), {distro}"),
            ]  # fmt: skip
    ours, stock = p99.get(f"{area}.event_to_active"), p99.get(f"{area}.stock_rclpy_event_to_active")
    if ours is not None and stock:
        figures.append(
            Figure(f"{area}.event_to_active_p99_vs_stock", round(ours / stock, 3), "ratio",
                   f"ours p99 / stock rclpy.action p99, same run, {distro}; target <= 0.5")
        )  # fmt: skip
    return figures
