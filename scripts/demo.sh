#!/usr/bin/env bash
# Main job on the built-in default: a scripted rollout of every env, written to out/demo.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export MUJOCO_GL="${MUJOCO_GL:-egl}"
.venv/bin/zarm-demo --out out/demo.png "$@"
