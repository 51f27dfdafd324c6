#!/usr/bin/env bash
# The test suite (what CI runs). pytest exits non-zero on any failure and with 5 when no test ran.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL="${MUJOCO_GL:-egl}"
# Small linear algebra on few cores: multi-threaded BLAS only adds contention (one SVD ran 70x slower).
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}" OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
.venv/bin/python -m pytest -q "$@"
