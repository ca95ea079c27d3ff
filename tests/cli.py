"""Running the `cyborg` command line in-process, for the CLI tests of every part."""

from __future__ import annotations

import pytest

from cyborg.cli.main import main


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of `cyborg ARGV...`; argparse's own exits included.
    A traceback on stderr fails the test: users never see one."""
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    assert "Traceback" not in err, err
    return code, out, err
