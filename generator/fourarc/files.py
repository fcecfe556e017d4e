"""Writing output files atomically: a temporary file in the same folder, then a rename,
so an interrupted or failed run leaves no half-written file behind."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path


def umask() -> int:
    """The process umask (read without changing it for good)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def staged(path: Path) -> Iterator[Path]:
    """A temporary sibling of ``path`` (same suffix, usual permissions) for a writer to fill;
    renamed onto ``path`` when the block ends normally, removed in every case otherwise."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=path.suffix, dir=path.parent)
    tmp = Path(name)
    try:
        os.fchmod(fd, 0o666 & ~umask())  # mkstemp makes 0600; outputs get the usual permissions
        os.close(fd)
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` via a temporary sibling and os.replace."""
    with staged(path) as tmp:
        tmp.write_bytes(data)


def write_files(folder: Path, files: Mapping[str, str]) -> list[Path]:
    """Create ``folder`` if needed and write each file atomically; returns the paths written.

    Only the named files are touched; anything else in the folder stays.
    """
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for name, text in files.items():
        path = folder / name
        write_atomic(path, text.encode("utf-8"))
        written.append(path)
    return written
