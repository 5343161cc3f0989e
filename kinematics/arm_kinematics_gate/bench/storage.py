"""Saved runs in pytest-benchmark's file storage, and naming them on the command line.

pytest-benchmark saves ``--benchmark-save NAME`` as ``STORAGE/<machine id>/NNNN_NAME.json``,
numbering each machine folder's runs upwards (it never reuses a number). A run is named by
a JSON path, its number (``3`` or ``0003``), its name, its file stem (``0003_NAME``) or
``<machine id>/<stem>``; a name that fits several saved runs is refused with the candidates.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path
from typing import Any

from pytest_benchmark.storage.file import FileStorage
from pytest_benchmark.utils import get_machine_id

from arm_kinematics_gate.errors import BenchmarkOptionError, BenchmarkRunError

_SAVED = re.compile(r"^(?P<number>\d{4})_(?P<name>.+)$")
# pytest-benchmark puts the name into a file name; keep it to characters every OS accepts.
_SAVE_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")


def saved_runs(storage: Path) -> list[Path]:
    """The saved run files under a storage folder, by machine folder then number."""
    if not storage.is_dir():
        return []
    files = [p for p in storage.glob("*/*.json") if _SAVED.match(p.stem)]
    return sorted(files, key=lambda p: (p.parent.name, p.name))


def save_run(storage: Path, name: str, document: dict[str, Any]) -> Path:
    """Save a run's document as pytest-benchmark's ``--benchmark-save NAME`` would.

    The run is this machine's next number in ``storage`` (pytest-benchmark's own storage
    class numbers and writes it).

    Returns:
        The file written.
    """
    before = set(saved_runs(storage))
    machine = get_machine_id()  # type: ignore[no-untyped-call]  # untyped upstream
    files = FileStorage(storage, logging.getLogger(__name__), default_machine_id=machine)  # type: ignore[no-untyped-call]
    files.save(document, check_save_name(name))  # type: ignore[no-untyped-call]  # untyped upstream
    (added,) = set(saved_runs(storage)) - before
    return added


def check_save_name(name: str) -> str:
    """Return a ``--save`` name unchanged after checking it makes a portable file name.

    Raises:
        BenchmarkOptionError: empty, or characters other than letters, digits, ``._-``.
    """
    if not _SAVE_NAME.match(name):
        raise BenchmarkOptionError(
            "--save",
            name,
            "use letters, digits, '.', '_' and '-' (starting with a letter or digit)",
        )
    return name


def resolve_run(ref: str, storage: Path) -> Path:
    """The JSON file a run reference names.

    Args:
        ref: a path to a JSON file, or a saved run's number, name, stem or machine/stem.
        storage: the pytest-benchmark storage folder of saved runs.

    Raises:
        BenchmarkRunError: nothing or more than one saved run matches (the message lists the
            saved runs, or the matching ones).
    """
    path = Path(ref)
    if path.is_file():
        return path
    saved = saved_runs(storage)
    if path.suffix == ".json":
        raise BenchmarkRunError(ref, "no such file; saved runs", _labels(saved, storage))
    matches = [p for p in saved if _matches(p, ref)]
    if len(matches) == 1:
        return matches[0]
    if matches:
        raise BenchmarkRunError(
            ref,
            "several saved runs match, name one by machine/stem or path",
            _labels(matches, storage),
        )
    raise BenchmarkRunError(
        ref, f"not saved in {str(storage)!r}; saved runs", _labels(saved, storage)
    )


def _matches(path: Path, ref: str) -> bool:
    """Whether ``ref`` names the saved run ``path``: its name, stem, machine/stem or number."""
    found = _SAVED.match(path.stem)
    return found is not None and (
        ref in (found["name"], path.stem, f"{path.parent.name}/{path.stem}")
        or (ref.isdigit() and int(ref) == int(found["number"]))
    )


def _labels(paths: list[Path], storage: Path) -> list[str]:
    return [f"{p.parent.name}/{p.stem}" if p.parent.parent == storage else str(p) for p in paths]
