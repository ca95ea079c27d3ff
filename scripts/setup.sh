#!/usr/bin/env bash
# Set up .venv with cyborg installed (not editable), ready to run `.venv/bin/cyborg demo`.
# The venv sees Debian's ROS 1 when it is installed (scripts/venv.sh says how).
# Ends with `cyborg doctor`: what else is there, and how to install what is not.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/venv.sh
make_venv setup
.venv/bin/python -m pip install -q --disable-pip-version-check '.[voice]'
echo "setup: cyborg installed in .venv"
.venv/bin/cyborg doctor
