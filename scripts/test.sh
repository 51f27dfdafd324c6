#!/usr/bin/env bash
# The test suite (what CI runs). pytest exits non-zero on any failure and with 5 when no test ran.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL="${MUJOCO_GL:-egl}"
.venv/bin/python -m pytest -q "$@"
