"""A ROS 2 benchmark's private namespace leaves nothing running when it closes, even a
process that left its starter's session (a module whose launcher was killed first)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cyborg.bench.ros2_bench import _Namespace
from cyborg.launch.processes import processes_in_namespace

ORPHAN = (
    "import subprocess; p = subprocess.Popen(['sleep', '600'], start_new_session=True); "
    "print(p.pid, flush=True)"
)


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


@pytest.mark.skipif(
    os.geteuid() != 0 or shutil.which("unshare") is None, reason="needs root and unshare"
)
def test_closing_the_namespace_ends_a_process_in_a_session_of_its_own(tmp_path: Path) -> None:
    space = _Namespace(tmp_path, dict(os.environ))
    try:
        starter = space.start([sys.executable, "-c", ORPHAN], stdout=subprocess.PIPE)
        assert starter.stdout is not None
        orphan = int(starter.stdout.readline())
        starter.wait(timeout=10)
        assert _alive(orphan)
        assert orphan in processes_in_namespace(space.holder.pid)
    finally:
        space.close()
    deadline = time.monotonic() + 5
    while _alive(orphan) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not _alive(orphan)
