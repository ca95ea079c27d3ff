"""The README's quick start in a fresh virtual environment, up to the demo's first idle state.

    python3 -m venv .venv && .venv/bin/pip install . && .venv/bin/cyborg demo

The checkout under test is the repository this file is in. Installing takes
about a minute when pip finds the dependencies in its cache or local index.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow  # a minute of pip: CI's long step (scripts/wheel_smoke.sh covers the wheel too)
@pytest.mark.timeout(300)
def test_quick_start_in_a_fresh_venv_reaches_idle(tmp_path: Path) -> None:
    if not (ROOT / "pyproject.toml").exists():
        pytest.skip("not run from a checkout")
    if shutil.which("python3") is None:
        pytest.skip("no python3 on PATH")
    venv = tmp_path / "venv"
    subprocess.run(["python3", "-m", "venv", str(venv)], check=True, timeout=120)
    bindir = venv / ("Scripts" if sys.platform == "win32" else "bin")
    install = subprocess.run(
        [str(bindir / "pip"), "install", "-q", "--disable-pip-version-check", str(ROOT)],
        capture_output=True,
        text=True,
        timeout=240,
    )
    if install.returncode != 0 and "Could not find a version" in install.stderr:
        pytest.skip("dependencies not reachable from this machine: " + install.stderr[-200:])
    assert install.returncode == 0, install.stderr[-2000:]
    script = tmp_path / "first.txt"
    script.write_text("/until idle 10\n/wait 1\n")
    env = dict(os.environ, CYBORG_HOME=str(tmp_path / "home"))
    env.pop("PYTHONPATH", None)
    demo = subprocess.run(
        [str(bindir / "cyborg"), "demo", "--script", str(script)],
        capture_output=True,
        text=True,
        timeout=60,
        env=env,
        cwd=tmp_path,
    )
    assert demo.returncode == 0, demo.stderr
    assert "(start) --start--> idle" in demo.stdout
    assert "Traceback" not in demo.stdout + demo.stderr
