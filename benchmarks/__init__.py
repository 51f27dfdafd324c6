"""Benchmarks of zarm-envs, grouped by concern; run each as a module from the repository root.

    python -m benchmarks.envs.equivalence        # ours against the anchor (Fetch v4), same seeds
    python -m benchmarks.twin.speed              # the Z-Arm twin's steps/s, IK included
    python -m benchmarks.trainer.curves --help   # learning curves, HER against PHER
    python -m benchmarks.calibration.accuracy    # hand-eye fit against OpenCV's closed forms

`benchmarks.anchor` holds the anchor's side virtual environment and the workers that run inside it.
"""
