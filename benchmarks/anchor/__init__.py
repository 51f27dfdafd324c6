"""The anchor (gymnasium-robotics Fetch v4 on mujoco 3.11) in its side virtual environment.

`anchor_env` creates the venv and starts the workers (`_speed`, `_rollouts`, `_chunk_worker`) in either side's
interpreter as `python -m benchmarks.anchor.<worker>` from the repository root.
"""
