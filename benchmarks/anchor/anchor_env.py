"""The side virtual environment that holds the anchor (gymnasium-robotics Fetch v4 on mujoco 3.11).

Shared by the env and twin benchmarks: `anchor_python()` creates it on first use, in benchmarks/.anchor-venv or
wherever the environment variable ZARM_ANCHOR_VENV points (an existing venv with the same packages). Workers run
as modules (`python -m benchmarks.anchor.<worker>`) with the repository root as working directory, so that
either interpreter imports this checkout's `benchmarks` and `zarm_envs`.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import gymnasium as gym

REPO_ROOT = Path(__file__).resolve().parents[2]
"""The working directory of every worker process (where `benchmarks` and `zarm_envs` are importable)."""
ANCHOR_VENV = Path(os.environ.get("ZARM_ANCHOR_VENV") or REPO_ROOT / "benchmarks" / ".anchor-venv")
ANCHOR_PACKAGES = ["mujoco==3.11.0", "gymnasium-robotics==1.4.2"]
ANCHOR_IDS = {
    "reach": "FetchReach-v4",
    "push": "FetchPush-v4",
    "slide": "FetchSlide-v4",
    "pick_and_place": "FetchPickAndPlace-v4",
}
OUR_IDS = {
    "reach": "zarm_envs/FetchReach-v0",
    "push": "zarm_envs/FetchPush-v0",
    "slide": "zarm_envs/FetchSlide-v0",
    "pick_and_place": "zarm_envs/FetchPickAndPlace-v0",
}
TASKS = tuple(ANCHOR_IDS)
"""Every task both sides have, by its short name."""


def anchor_python() -> str:
    """Path of the anchor venv's interpreter, creating the venv if it does not exist."""
    python = ANCHOR_VENV / "bin" / "python"
    if not python.exists():
        print(f"creating the anchor venv in {ANCHOR_VENV} ({' '.join(ANCHOR_PACKAGES)})", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(ANCHOR_VENV)], check=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", *ANCHOR_PACKAGES], check=True)
    return str(python)


def make(side: str, task: str) -> gym.Env:
    """gym.make the task on one side ("ours" or "anchor"), run inside that side's interpreter."""
    import gymnasium as gym

    if side == "anchor":
        import gymnasium_robotics

        gym.register_envs(gymnasium_robotics)
        return gym.make(ANCHOR_IDS[task])
    import zarm_envs  # noqa: F401

    return gym.make(OUR_IDS[task])


def worker_command(python: str, module: str, *args: str) -> list[str]:
    """The command line that runs `module` (e.g. "benchmarks.anchor._speed") in `python`; run it from REPO_ROOT."""
    return [python, "-m", module, *args]


def run_side(module: str, python: str, side: str, *args: str) -> dict:
    """Run a worker module in one side's interpreter; return its `RESULT {json}` line."""
    return start_side(module, python, side, *args)()


def start_side(module: str, python: str, side: str, *args: str) -> Callable[[], dict]:
    """Start a worker module in one side's interpreter; the returned call waits for its result."""
    command = worker_command(python, module, "--side", side, *args)
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=REPO_ROOT)

    def result() -> dict:
        out, err = process.communicate()
        if process.returncode:
            raise subprocess.CalledProcessError(process.returncode, command, out, err)
        return json.loads(next(line for line in out.splitlines() if line.startswith("RESULT "))[len("RESULT ") :])

    return result
