#!/usr/bin/env bash
# Set up the virtual environment (.venv) and run the whole test suite.
# Extra arguments go to pytest, e.g. `scripts/test.sh -x tests/controller`.
# The venv sees Debian's ROS 1 when it is installed (scripts/venv.sh says how), so the
# ROS tests run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/venv.sh
make_venv test.sh >&2
.venv/bin/python -m pip install -q --disable-pip-version-check -e '.[test]'
exec .venv/bin/python -m pytest "$@"
