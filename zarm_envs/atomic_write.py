"""The one atomic-write helper: write to a temporary file beside the target, then `os.replace` it.

A reader sees the old file or the new one, never half of one; a crash or Ctrl-C while writing leaves the
old file untouched and no temporary behind. Every output of the package (checkpoints, CSVs, plots, GIFs,
calibration files) is written through it.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a fresh temporary path in `path`'s folder; on a clean exit it replaces `path` atomically.

    The temporary keeps `path`'s suffix (writers such as matplotlib and PIL pick the format from it).
    On an exception it is removed and `path` is left as it was.

    Raises:
        NotADirectoryError / FileNotFoundError / PermissionError: the folder cannot hold the file (raised
            before anything is written, with the folder named).
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise NotADirectoryError(f"cannot write {str(path)!r}: {str(folder)!r} is not a folder")
    fd, tmp_name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=f".tmp{path.suffix}", dir=folder)
    os.close(fd)
    tmp = Path(tmp_name)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # as a plain open() would create it (mkstemp makes it 0600)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write `text` to `path` atomically; returns the path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return Path(path)


def write_bytes_atomic(path: str | Path, data: bytes) -> Path:
    """Write `data` to `path` atomically; returns the path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)
