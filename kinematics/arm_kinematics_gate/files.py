"""Atomic file output: a reader sees the old file or the whole new one, never half of it."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

from arm_kinematics_gate.errors import OutputError


def write_atomic(path: str | Path, content: str | bytes) -> Path:
    """Write ``content`` to ``path`` through a temporary file in the same folder and a rename.

    ``os.replace`` within one folder is atomic, so an interrupted or failed write leaves the
    previous file untouched, and the temporary file is removed on any error. The folder is
    created if needed.

    Args:
        path: file to create or replace.
        content: text (written as UTF-8) or bytes.

    Returns:
        The path written.

    Raises:
        OutputError: the folder cannot be created or written, or ``path`` is a directory.
    """
    target = Path(path)
    payload = content.encode("utf-8") if isinstance(content, str) else content
    ensure_dir(target.parent)
    try:
        # A unique temporary name: concurrent writers (xdist workers) never share one.
        fd, tmp = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    except OSError as exc:
        raise OutputError(target, exc.strerror or str(exc)) from None
    try:
        # mkstemp creates the file 0600; give it the mode a plain open() would have.
        os.fchmod(fd, _mode_for(target))
        with os.fdopen(fd, "wb") as out:
            out.write(payload)
        os.replace(tmp, target)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise OutputError(target, exc.strerror or str(exc)) from None
        raise
    return target


def _mode_for(target: Path) -> int:
    """Permission bits of the file being replaced, or 0666 less the umask for a new one."""
    try:
        return target.stat().st_mode & 0o777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def ensure_dir(path: str | Path) -> Path:
    """Create a directory (and its parents) if needed.

    Raises:
        OutputError: it cannot be created, e.g. a file of that name exists.
    """
    folder = Path(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputError(folder, exc.strerror or str(exc)) from None
    return folder
