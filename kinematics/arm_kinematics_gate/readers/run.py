"""Run every independent reader of an arm against MuJoCo: the readers a user has, by name.

ikpy's MJCF reader always runs; pinocchio's readers run when pinocchio is installed (the
``[readers]`` extra), and the URDF readers when the arm has a URDF twin. A reader that cannot
run is reported as :class:`NotRun` with the reason, never silently left out. One that cannot
read a valid file because of a known limitation of its own is :class:`Unreadable`, with the
limitation explained and proven (:mod:`arm_kinematics_gate.readers.limits`).

Neither ikpy's nor pinocchio's MJCF reader follows ``<include>`` (how a scene brings in its
arm): one that cannot read a file that has one reads MuJoCo's writing of it instead
(:func:`~arm_kinematics_gate.readers.limits.rewritten` with no edit: the authored form at full
precision, every body, joint, default class and orientation form as written, includes spliced
in). Resolving an include composes files and reads no kinematics, so the reader's reading of
that text is still an independent reading of the chain; reports name the text it read.
"""

from __future__ import annotations

import shutil
import tempfile
import weakref
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from arm_kinematics_gate.arm import Arm
from arm_kinematics_gate.errors import ReaderMismatchError
from arm_kinematics_gate.model.sampling import uniform_configs
from arm_kinematics_gate.model.twin import UrdfTwin
from arm_kinematics_gate.readers.chain import ReaderName, Reading
from arm_kinematics_gate.readers.compare import compare
from arm_kinematics_gate.readers.ikpy_mjcf import IkpyMjcfReading, explain_ikpy
from arm_kinematics_gate.readers.limits import Explanation, rewritten
from arm_kinematics_gate.readers.measure import ReaderReport
from arm_kinematics_gate.readers.pinocchio_reader import (
    MISSING,
    PinocchioReading,
    explain_pinocchio,
    pinocchio_available,
)
from arm_kinematics_gate.readers.reference import MujocoReference
from arm_kinematics_gate.readers.urdf import IkpyUrdfReading

NO_TWIN = "the arm names no URDF twin (urdf and urdf_tip in its spec, or --urdf FILE --tip LINK)"
# Configurations the rewritten arm of an unreadable file is compared at (a fixed sample).
PROOF_SAMPLES = 32


@dataclass(frozen=True)
class NotRun:
    """A reader that could not run here, and why (not a disagreement).

    Attributes:
        reader: the reader.
        reason: why it did not run, with what would make it run.
    """

    reader: ReaderName
    reason: str

    def text(self) -> str:
        """One line for a terminal."""
        return f"{self.reader}: not run ({self.reason})"


@dataclass(frozen=True)
class Unreadable:
    """An MJCF reader that cannot read a valid file, by a known limitation of its own.

    Attributes:
        reader: the reader.
        problem: how its reading fails.
        why: the limitation, explained and proven.
        source: the text it could not read, when not the file itself (MuJoCo's writing of it).
    """

    reader: ReaderName
    problem: str
    why: Explanation
    source: str | None = None

    @property
    def agrees(self) -> bool:
        """Never: it could not read the file."""
        return False

    def text(self) -> str:
        """Lines for a terminal or an xfail reason."""
        what = "this valid MJCF" if self.source is None else self.source
        return f"{self.reader}: cannot read {what} ({self.problem})\n  why: {self.why.text()}"

    def to_json(self) -> dict[str, Any]:
        """The outcome as JSON-ready fields (``note``: the explanation, as in a report)."""
        return {
            "reader": str(self.reader),
            "agrees": False,
            "readable": False,
            "source": self.source,
            "problem": self.problem,
            "limitations": [str(f) for f in self.why.limitations],
            "note": self.why.text(),
        }


def reading(name: ReaderName, arm: Arm, twin: UrdfTwin | None) -> Reading | NotRun | Unreadable:
    """Build one reader's reading of the arm, or say why it cannot run or cannot read it.

    Raises:
        UrdfError, ReaderMismatchError: the twin is unreadable or does not match the arm, or
            an MJCF reader fails on the file for no known reason.
    """
    if name in (ReaderName.IKPY_URDF, ReaderName.PINOCCHIO_URDF) and twin is None:
        return NotRun(name, NO_TWIN)
    if name in (ReaderName.PINOCCHIO_MJCF, ReaderName.PINOCCHIO_URDF) and not pinocchio_available():
        return NotRun(name, MISSING)
    if name in (ReaderName.IKPY_MJCF, ReaderName.PINOCCHIO_MJCF):
        return _mjcf_reading(name, arm)
    assert twin is not None  # checked above, for the URDF readers
    if name is ReaderName.IKPY_URDF:
        return IkpyUrdfReading(arm, twin)
    return PinocchioReading(arm, twin=twin)


def _mjcf_reading(name: ReaderName, arm: Arm) -> Reading | Unreadable:
    """An MJCF reader's reading of the file, or of MuJoCo's writing of it, or why it cannot."""
    ikpy = name is ReaderName.IKPY_MJCF
    build = IkpyMjcfReading if ikpy else PinocchioReading.from_mjcf
    try:
        return build(arm)
    except ReaderMismatchError as exc:
        failure = exc
    source = None
    if (flat := _flattened(arm)) is not None:
        try:
            return build(flat, _described(arm, name, failure.problem))
        except ReaderMismatchError as exc:
            arm, failure, source = flat, exc, _described(arm, name)
    q = uniform_configs(arm.spec, np.random.default_rng(0), PROOF_SAMPLES)
    why = (explain_ikpy if ikpy else explain_pinocchio)(arm, q)
    if why is None:
        raise failure
    return Unreadable(name, failure.problem, why, source)


def read_all(
    arm: Arm, twin: UrdfTwin | None, q: np.ndarray
) -> tuple[ReaderReport | NotRun | Unreadable, ...]:
    """Every reader compared with MuJoCo at joint values q (N, n), in :class:`ReaderName` order."""
    # Every reading is built first: a twin that does not fit the arm is bad input, found before
    # any comparison runs.
    built = [reading(name, arm, twin) for name in ReaderName]
    reference = MujocoReference(arm)
    return tuple(
        b if isinstance(b, NotRun | Unreadable) else compare(b, reference, q) for b in built
    )


def _flattened(arm: Arm) -> Arm | None:
    """The arm loaded from MuJoCo's writing of its file, when the file has an ``<include>``.

    None when it has none (its element structure alone says; no value read) or when MuJoCo's
    writing is not the same chain. The text lives in a temporary folder as long as the returned
    arm (readers read the file again).
    """
    try:
        root = ET.parse(arm.mjcf).getroot()
    except (ET.ParseError, OSError):
        return None
    if next(root.iter("include"), None) is None:
        return None
    folder = Path(tempfile.mkdtemp(prefix="kinematics-readers-"))
    flat = rewritten(arm, [], folder)
    if flat is None:
        shutil.rmtree(folder, ignore_errors=True)
    else:
        weakref.finalize(flat, shutil.rmtree, folder, True)
    return flat


def _described(arm: Arm, reader: ReaderName, problem: str | None = None) -> str:
    """How reports name MuJoCo's writing of the arm's file, and why the reader reads it.

    ``problem``: how the reader fails on the file itself, to say beside it (None: nothing).
    """
    itself = "" if problem is None else f": on the file itself, {problem}"
    return (
        f"MuJoCo's writing of {arm.mjcf} with its <include>s resolved ({reader} does not follow "
        f"<include>{itself})"
    )
