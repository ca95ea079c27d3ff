"""Running `cyborg` as a user does, in its own process: a crash (a signal, a
MemoryError) or a resource limit must not take the test runner with it."""

from __future__ import annotations

import os
import resource
import signal
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

_MAIN = "import sys; from cyborg.cli.main import main; sys.exit(main())"


def limited(
    *, address_space: int | None = None, file_size: int | None = None
) -> Callable[[], None]:
    """A `preexec_fn` lowering RLIMIT_AS and RLIMIT_FSIZE; SIGXFSZ is ignored so a write
    past the size limit fails with EFBIG, as a full disk fails with ENOSPC."""

    def apply() -> None:
        if address_space is not None:
            resource.setrlimit(resource.RLIMIT_AS, (address_space, address_space))
        if file_size is not None:
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (file_size, file_size))

    return apply


def run_cyborg(
    home: Path,
    *argv: str,
    preexec: Callable[[], None] | None = None,
    timeout: float = 120.0,
    stdin: str = "",
    cwd: Path | None = None,
) -> subprocess.CompletedProcess[str]:
    """`cyborg ARGV...` under CYBORG_HOME=home; its exit code, stdout and stderr."""
    env = {**os.environ, "CYBORG_HOME": str(home)}
    return subprocess.run(
        [sys.executable, "-c", _MAIN, *argv],
        env=env,
        input=stdin,
        capture_output=True,
        text=True,
        timeout=timeout,
        preexec_fn=preexec,
        cwd=cwd,
        check=False,
    )
