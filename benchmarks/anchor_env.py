"""The side virtual environment that holds the anchor (gymnasium-robotics Fetch v4 on mujoco 3.11).

Shared by the equivalence and speed benchmarks: `anchor_python()` creates it on first use.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ANCHOR_VENV = Path(__file__).resolve().parent / ".anchor-venv"
ANCHOR_PACKAGES = ["mujoco==3.11.0", "gymnasium-robotics==1.4.2"]
ANCHOR_IDS = {"reach": "FetchReach-v4", "push": "FetchPush-v4", "pick_and_place": "FetchPickAndPlace-v4"}
OUR_IDS = {
    "reach": "zarm_envs/FetchReach-v0",
    "push": "zarm_envs/FetchPush-v0",
    "pick_and_place": "zarm_envs/FetchPickAndPlace-v0",
}


def anchor_python() -> str:
    """Path of the anchor venv's interpreter, creating the venv if it does not exist."""
    python = ANCHOR_VENV / "bin" / "python"
    if not python.exists():
        print(f"creating the anchor venv in {ANCHOR_VENV} ({' '.join(ANCHOR_PACKAGES)})", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(ANCHOR_VENV)], check=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", *ANCHOR_PACKAGES], check=True)
    return str(python)


def make(side: str, task: str):
    """gym.make the task on one side ("ours" or "anchor"), run inside that side's interpreter."""
    import gymnasium as gym

    if side == "anchor":
        import gymnasium_robotics

        gym.register_envs(gymnasium_robotics)
        return gym.make(ANCHOR_IDS[task])
    import zarm_envs  # noqa: F401

    return gym.make(OUR_IDS[task])


def run_side(script: str, python: str, side: str, *args: str) -> dict:
    """Run a benchmark script of this folder in one side's interpreter; return its `RESULT {json}` line."""
    return start_side(script, python, side, *args)()


def start_side(script: str, python: str, side: str, *args: str):
    """Start a benchmark script in one side's interpreter; the returned call waits for its result."""
    command = [python, str(Path(__file__).resolve().parent / script), "--side", side, *args]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def result() -> dict:
        out, err = process.communicate()
        if process.returncode:
            raise subprocess.CalledProcessError(process.returncode, command, out, err)
        return json.loads(next(line for line in out.splitlines() if line.startswith("RESULT "))[len("RESULT ") :])

    return result
