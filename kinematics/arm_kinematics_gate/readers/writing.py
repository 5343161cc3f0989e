"""MuJoCo's writing of an arm's MJCF, for a reader that cannot follow the file's ``<include>``.

ikpy's and pinocchio's MJCF readers parse the one file they are given: neither follows
``<include>``, MJCF's splice of another file in its place (how a scene brings in its arm), so
the bodies an include brings are not in their model. Resolving an include composes files; it
reads no kinematics. MuJoCo's own writing of the model (:func:`~.limits.authored_spec`: the
authored form, at full precision) splices them and keeps every body, joint, default class and
orientation form as written, for the reader to parse itself: its reading of that text is still
an independent reading of the chain. A reader is given it only for a file that has an
``<include>`` and that it cannot read; reports name the text it read.
"""

from __future__ import annotations

import shutil
import tempfile
import weakref
import xml.etree.ElementTree as ET
from pathlib import Path

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.readers.limits import rewritten


def includes(mjcf: str | Path) -> bool:
    """Whether the MJCF file has an ``<include>`` (its element structure only; no value read)."""
    try:
        root = ET.parse(mjcf).getroot()
    except (ET.ParseError, OSError):
        return False
    return next(root.iter("include"), None) is not None


def flattened(arm: Arm) -> Arm | None:
    """The arm loaded from MuJoCo's writing of its file, every ``<include>`` resolved.

    The text is saved in a temporary folder that lives as long as the returned arm (readers
    and their explanations read the file again).

    Returns:
        The arm, or None when MuJoCo's writing is not the same chain (to round-off).
    """
    folder = Path(tempfile.mkdtemp(prefix="kinematics-readers-"))
    flat = rewritten(arm, [], folder)
    if flat is None:
        shutil.rmtree(folder, ignore_errors=True)
    else:
        weakref.finalize(flat, shutil.rmtree, folder, True)
    return flat


def described(arm: Arm, reader: str, problem: str | None = None) -> str:
    """How reports name MuJoCo's writing of the arm's file, and why the reader reads it.

    ``problem``: how the reader fails on the file itself, to say beside it (None: nothing).
    """
    itself = "" if problem is None else f": on the file itself, {problem}"
    return (
        f"MuJoCo's writing of {arm.mjcf} with its <include>s resolved ({reader} does not follow "
        f"<include>{itself})"
    )
