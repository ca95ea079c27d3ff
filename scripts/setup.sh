#!/usr/bin/env bash
# Set up .venv with cyborg installed (not editable), ready to run `.venv/bin/cyborg demo`.
# With ROS 1 from Debian installed (rospy imports in /usr/bin/python3), the venv is made from
# /usr/bin/python3 with the system site packages, so that `cyborg ros up` and
# `cyborg scenario A --ros` find rospy and actionlib; otherwise from `python3` (or $PYTHON).
# Ends with `cyborg doctor`: what else is there, and how to install what is not.
set -euo pipefail
cd "$(dirname "$0")/.."

python=${PYTHON:-python3}
venv_flags=()
if [ -z "${PYTHON:-}" ] && [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import rospy' 2>/dev/null; then
  python=/usr/bin/python3
  venv_flags=(--system-site-packages)
  echo "setup: ROS 1 found for /usr/bin/python3: the venv sees the system's packages"
fi
if [ -x .venv/bin/python ] && [ ${#venv_flags[@]} -gt 0 ] \
  && ! .venv/bin/python -c 'import rospy' 2>/dev/null; then
  echo "setup: .venv cannot import rospy (made without the system's packages): making it again"
  rm -rf .venv
fi
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv "${venv_flags[@]}" .venv
fi
.venv/bin/python -m pip install -q --disable-pip-version-check '.[voice]'
echo "setup: cyborg installed in .venv"
.venv/bin/cyborg doctor
