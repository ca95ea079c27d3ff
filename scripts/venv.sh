# Sourced by setup.sh and test.sh: `make_venv WHO` makes .venv if it is missing.
# With ROS 1 from Debian installed (rospy imports in /usr/bin/python3) the venv is made
# from /usr/bin/python3 with the system site packages, so that rospy, actionlib and genpy
# (not on PyPI) are importable; otherwise from `python3` (or $PYTHON, which always wins).
# A .venv that cannot import rospy although /usr/bin/python3 can was made before ROS 1
# was installed: it is made again, or the ROS commands would fail and the ROS tests skip.
make_venv() {
  local who=$1 python=${PYTHON:-python3}
  local flags=()
  if [ -z "${PYTHON:-}" ] && [ -x /usr/bin/python3 ] \
    && /usr/bin/python3 -c 'import rospy' 2>/dev/null; then
    python=/usr/bin/python3
    flags=(--system-site-packages)
  fi
  if [ -x .venv/bin/python ] && [ ${#flags[@]} -gt 0 ] \
    && ! .venv/bin/python -c 'import rospy' 2>/dev/null; then
    echo "$who: .venv cannot import rospy (made without the system's packages): making it again"
    rm -rf .venv
  fi
  if [ ! -x .venv/bin/python ]; then
    if [ ${#flags[@]} -gt 0 ]; then
      echo "$who: ROS 1 found for /usr/bin/python3: the venv sees the system's packages"
    fi
    "$python" -m venv "${flags[@]}" .venv
  fi
}
