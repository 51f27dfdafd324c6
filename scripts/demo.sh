#!/usr/bin/env bash
# Main job on the built-in default: a short PHER training (TD3 + rank-based prioritized HER) on the Z-Arm
# twin's Reach task; writes runs/zarm-reach/{progress.csv,curve.png,checkpoint.pt,tb/} and an evaluation GIF.
# Extra arguments go to zarm-train (e.g. --env ZArmPickAndPlace-v0 --epochs 50 for a full run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL="${MUJOCO_GL:-egl}" OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
RUN_DIR="${RUN_DIR:-runs/zarm-reach}"
.venv/bin/zarm-train --env ZArmReach-v0 --algo td3 --replay pher-rank --seed 0 --epochs 10 --cycles-per-epoch 10 \
    --n-test-episodes 20 --stop-success 0.95 --stop-patience 3 --run-dir "$RUN_DIR" --overwrite "$@"
.venv/bin/zarm-eval "$RUN_DIR" --episodes 20 --gif "$RUN_DIR/episodes.gif"
echo "learning curve: $RUN_DIR/curve.png"
