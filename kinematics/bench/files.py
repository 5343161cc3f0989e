"""Atomic file writes: a reader never sees a half-written report."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

# Reports are meant to be read by everyone; mkstemp alone would leave them owner-only (0600).
_REPORT_MODE = 0o644


def write_atomically(path: Path, write: Callable[[Path], None]) -> None:
    """Produce ``path`` by writing a temporary file beside it and renaming it into place.

    Args:
        path: the file to (re)place.
        write: writes the complete content to the temporary path it is given.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    temporary = Path(name)
    try:
        write(temporary)
        publish(temporary, path)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise


def publish(temporary: Path, path: Path) -> None:
    """Rename a complete temporary file (in ``path``'s folder) onto ``path``, world-readable."""
    temporary.chmod(_REPORT_MODE)
    os.replace(temporary, path)


def write_text_atomically(path: Path, text: str) -> None:
    """Write a UTF-8 text file atomically."""

    def write(temporary: Path) -> None:
        temporary.write_text(text, encoding="utf-8")

    write_atomically(path, write)
