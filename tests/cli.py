"""Running the `cyborg` command line in-process, for the CLI tests of every part."""

from __future__ import annotations

import logging

import pytest

from cyborg.cli.main import main


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """(exit code, stdout, stderr) of `cyborg ARGV...`; argparse's own exits included.
    A traceback on stderr fails the test: users never see one. The `cyborg` logger's level,
    which a command may quiet for its own process, is put back for the tests after it."""
    logger = logging.getLogger("cyborg")
    level = logger.level
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    finally:
        logger.setLevel(level)
    out, err = capsys.readouterr()
    assert "Traceback" not in err, err
    return code, out, err
