"""Machine instructions a simulated second of the whole system costs, counted by valgrind.

Wall time on a shared 2-core VM measures the other jobs as much as the code (the same
run took 2.0 s and 2.5 s minutes apart). Valgrind's cachegrind, without its cache
simulation, counts the instructions the CPU executed (`Ir`), which does not depend on
the machine's load. The seeded run (`system_bench --seconds N`) is counted twice, for
`N` simulated seconds and for none, and the difference divided by `N`: start-up
(imports, the map's grid) drops out. What is left still depends a little on wall time
(the motivator groups its database commits by wall second, the loop looks at sockets
once a wall millisecond), so two counts of the same code differ by a fraction of a
per cent; a change worth having moves it by far more. Without valgrind there is no
figure.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

_SUMMARY = re.compile(r"^summary:\s+(\d+)", re.MULTILINE)


def valgrind_available() -> bool:
    """Whether the instruction count can be taken here."""
    return shutil.which("valgrind") is not None


def instructions_of_run(seconds: float, seed: int = 0) -> int:
    """The instructions of a whole `system_bench` process running `seconds` simulated
    seconds (start-up included), under cachegrind with no cache simulation."""
    with tempfile.TemporaryDirectory(prefix="cyborg-ir-") as tmp:
        out = Path(tmp) / "cachegrind.out"
        subprocess.run(
            [
                "valgrind",
                "--tool=cachegrind",
                "--cache-sim=no",
                f"--cachegrind-out-file={out}",
                sys.executable,
                "-m",
                "cyborg.bench.system_bench",
                "--seconds",
                str(seconds),
                "--seed",
                str(seed),
            ],
            check=True,
            capture_output=True,
            env={**os.environ, "PYTHONHASHSEED": "0"},
            timeout=3600,
        )
        found = _SUMMARY.search(out.read_text())
        if found is None:
            raise RuntimeError(f"no instruction summary in {out}")
        return int(found.group(1))


def instructions_per_simulated_second(seconds: float, seed: int = 0) -> float:
    """Instructions per simulated second of the seeded run, start-up subtracted."""
    return (instructions_of_run(seconds, seed) - instructions_of_run(0.0, seed)) / seconds
