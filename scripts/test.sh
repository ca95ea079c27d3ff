#!/usr/bin/env bash
# Set up the virtual environment (.venv) and run the whole test suite.
# Extra arguments go to pytest, e.g. `scripts/test.sh -x tests/controller`.
# With ROS 1 from Debian installed, the venv is made from /usr/bin/python3 with
# the system site packages so that rospy, actionlib and genpy are importable.
set -euo pipefail
cd "$(dirname "$0")/.."

python=${PYTHON:-python3}
venv_flags=()
if [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import rospy' 2>/dev/null; then
  python=/usr/bin/python3
  venv_flags=(--system-site-packages)
fi
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv "${venv_flags[@]}" .venv
fi
.venv/bin/python -m pip install -q --disable-pip-version-check -e '.[test]'
exec .venv/bin/python -m pytest "$@"
