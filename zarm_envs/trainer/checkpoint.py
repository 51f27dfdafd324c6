"""Checkpoint files: an atomic ``torch.save`` of a payload dict tagged with its format version, and loading one.

What a payload holds is `run_state.checkpoint_payload`'s business; this module only reads and writes files,
so that the deployable policy can load a checkpoint without the training code. torch is imported on use.
A checkpoint is a pickle (torch.load with weights_only=False): load only checkpoints you trust.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from zarm_envs.atomic_write import atomic_path
from zarm_envs.trainer.errors import CheckpointError

FORMAT_VERSION = 2
"""2: the replay's episodes, priorities and beta under one "replay" key (1: separate "replay",
"prioritizer" and "prioritizer_beta" keys, before the trainer's restructure)."""
CHECKPOINT_NAME = "checkpoint.pt"


def save(path: str | Path, payload: dict[str, Any]) -> None:
    """Write ``payload`` to ``path`` atomically (a crash leaves the previous checkpoint intact)."""
    import torch

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(path) as tmp:
        torch.save({**payload, "format_version": FORMAT_VERSION}, tmp)


def resolve(path: str | Path) -> Path:
    """A checkpoint file, given either the file or its run folder."""
    path = Path(path)
    if path.is_dir():
        path = path / CHECKPOINT_NAME
    if not path.is_file():
        raise CheckpointError(f"no checkpoint at {str(path)!r} (give a run folder holding {CHECKPOINT_NAME} or the file)")
    return path


def load(path: str | Path, map_location: str = "cpu") -> dict[str, Any]:
    """Read a checkpoint written by ``save`` (``path`` may be the run folder).

    Raises:
        CheckpointError: no file, not a readable checkpoint, or one of another format version.
    """
    import torch

    path = resolve(path)
    try:
        payload = torch.load(path, map_location=map_location, weights_only=False)
    except Exception as exc:
        raise CheckpointError(f"cannot read checkpoint {str(path)!r}: {exc}") from exc
    version = payload.get("format_version") if isinstance(payload, dict) else None
    if version is None:
        raise CheckpointError(f"{str(path)!r} is not a zarm-train checkpoint")
    if version != FORMAT_VERSION:
        raise CheckpointError(f"{str(path)!r} is a zarm-train checkpoint of format {version}; this version reads "
                              f"format {FORMAT_VERSION} only (format 1 was written before the trainer's restructure: "
                              f"resume or evaluate it with the zarm-envs version that wrote it, or train again)")
    return payload
